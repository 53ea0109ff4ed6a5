#include "pcofm/fmap/convert_map.h"

#include <algorithm>
#include <numeric>
#include <random>

#include <Eigen/QR>

#include "fmap/spectral_search.h"
#include "pcofm/error.h"
#include "pcofm/fmap/pointwise_map.h"
#include "pcofm/fmap/solvers.h"

namespace pcofm {

std::vector<int> ConvertMap(const Eigen::MatrixXd& C, const Eigenbasis& basis,
                            const Eigen::MatrixXi& F, const std::vector<RegionPair>& regions,
                            const ConvertMapOptions& options) {
  const int k = static_cast<int>(C.rows());
  if (C.cols() != k || k > basis.k()) throw Error("C", "must be square and at most the basis size");
  const int n = static_cast<int>(basis.eigenvectors.rows());
  internal::SpectralSearchOptions so;
  so.tree_dims = options.tree_dims;
  so.candidates = options.candidates;
  so.num_threads = options.num_threads;
  const internal::SpectralSearch search(basis.eigenvectors.leftCols(k), F, so);
  const internal::RowMatrix Q = search.points() * C.transpose();
  std::vector<int> T(n, -1);
  auto run = [&](const std::vector<int>& sources, const std::vector<int>& targets) {
    if (sources.empty() || targets.empty()) return;
    internal::RowMatrix q(static_cast<Eigen::Index>(sources.size()), k);
    for (size_t i = 0; i < sources.size(); ++i)
      q.row(static_cast<Eigen::Index>(i)) = Q.row(sources[i]);
    const std::vector<int> r = search.Nearest(q, targets);
    for (size_t i = 0; i < sources.size(); ++i) T[sources[i]] = r[i];
  };
  if (!options.restrict_to_parts || regions.empty()) {
    std::vector<int> all(n);
    std::iota(all.begin(), all.end(), 0);
    run(all, all);
    return T;
  }
  std::vector<bool> in_part(n, false);
  for (const auto& p : regions) {
    for (int v : p.source.vertices) in_part[v] = true;
    for (int v : p.target.vertices) in_part[v] = true;
  }
  std::vector<int> rest;
  for (int v = 0; v < n; ++v)
    if (!in_part[v]) rest.push_back(v);
  run(rest, rest);
  for (const auto& p : regions) {
    run(p.source.vertices, p.target.vertices);
    if (p.source.center != p.target.center) run(p.target.vertices, p.source.vertices);
  }
  // Anything left (a disk whose partner is empty): unrestricted.
  std::vector<int> left;
  for (int v = 0; v < n; ++v)
    if (T[v] < 0) left.push_back(v);
  if (!left.empty()) {
    std::vector<int> all(n);
    std::iota(all.begin(), all.end(), 0);
    run(left, all);
  }
  return T;
}

Eigen::MatrixXd SampledZoomOut(const Eigen::MatrixXd& C0, const Eigenbasis& basis, int k_end,
                               const SampledZoomOutOptions& options) {
  const int k0 = static_cast<int>(C0.rows());
  if (C0.cols() != k0 || k0 < 1 || k_end < k0 || k_end > basis.k())
    throw Error("zoomout", "needs 1 <= k0 <= k_end <= basis size");
  const int n = static_cast<int>(basis.eigenvectors.rows());
  // A deterministic sample: Fisher-Yates with mt19937 (fully specified).
  std::vector<int> idx(n);
  std::iota(idx.begin(), idx.end(), 0);
  const int m = std::min(n, std::max(options.num_samples, k_end + 1));
  std::mt19937 rng(options.seed);
  for (int i = 0; i < m; ++i) {
    const int j = i + static_cast<int>(rng() % static_cast<unsigned>(n - i));
    std::swap(idx[i], idx[j]);
  }
  idx.resize(m);
  std::sort(idx.begin(), idx.end());
  Eigen::MatrixXd phiS(m, k_end);
  for (int i = 0; i < m; ++i) phiS.row(i) = basis.eigenvectors.row(idx[i]).leftCols(k_end);
  Eigen::MatrixXd C = C0;
  const int step = std::max(1, options.step);
  PointwiseMapOptions nn;
  nn.method = NearestNeighborMethod::kBruteForce;
  nn.num_threads = std::max(1, options.num_threads);  // queries are independent: same result
  // One thin QR of Phi_S serves every step: the QR of its first kn columns is
  // Q(:, 1:kn) R(1:kn, 1:kn).
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(phiS);
  const Eigen::MatrixXd Q = qr.householderQ() * Eigen::MatrixXd::Identity(m, k_end);
  const Eigen::MatrixXd R = qr.matrixQR().topRows(k_end).triangularView<Eigen::Upper>();
  for (int k = k0;;) {
    const Eigen::MatrixXd q = phiS.leftCols(k) * C.transpose();
    const std::vector<int> T = NearestRows(phiS.leftCols(k), q, nn);
    if (k == k_end) break;
    const int kn = std::min(k_end, k + step);
    Eigen::MatrixXd target(m, kn);
    for (int i = 0; i < m; ++i) target.row(i) = phiS.row(T[i]).leftCols(kn);
    // C^T = argmin ||Phi_S X - Phi_T(S)||: the samples stand for the surface.
    const Eigen::MatrixXd rhs = Q.leftCols(kn).transpose() * target;
    C = R.topLeftCorner(kn, kn).triangularView<Eigen::Upper>().solve(rhs).transpose();
    k = kn;
  }
  return C;
}

}  // namespace pcofm
