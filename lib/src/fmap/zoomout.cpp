#include "pcofm/fmap/zoomout.h"

#include <algorithm>
#include <numeric>
#include <random>
#include <string>

#include <Eigen/QR>

#include "pcofm/error.h"
#include "pcofm/fmap/solvers.h"

namespace pcofm {

std::vector<int> SampleVertices(int n, int count, unsigned seed) {
  if (n < 1) throw Error("sample", "needs at least one vertex");
  if (count < 1) throw Error("sample", "needs a positive sample size");
  const int m = std::min(n, count);
  std::vector<int> idx(static_cast<size_t>(n));
  std::iota(idx.begin(), idx.end(), 0);
  std::mt19937 rng(seed);
  for (int i = 0; i < m; ++i) {  // partial Fisher-Yates
    const int j = i + static_cast<int>(rng() % static_cast<unsigned>(n - i));
    std::swap(idx[i], idx[j]);
  }
  idx.resize(static_cast<size_t>(m));
  std::sort(idx.begin(), idx.end());
  return idx;
}

ZoomOutRun ZoomOutOnSample(const Eigen::MatrixXd& C0, const Eigen::MatrixXd& phi,
                           const Eigen::VectorXd& weights, int k_end,
                           const ZoomOutLoopOptions& options) {
  const Eigen::Index k0 = C0.rows(), m = phi.rows();
  if (C0.cols() != k0 || k0 < 1) throw Error("zoomout", "C0 must be a non-empty square matrix");
  if (k_end < k0) throw Error("zoomout", "k_end must be at least the size of C0");
  if (phi.cols() < k_end)
    throw Error("zoomout", "the basis has " + std::to_string(phi.cols()) +
                               " columns, fewer than k_end = " + std::to_string(k_end));
  if (m < k_end)
    throw Error("zoomout", "the sample has " + std::to_string(m) +
                               " rows, fewer than k_end = " + std::to_string(k_end));
  if (weights.size() != 0 && weights.size() != m)
    throw Error("zoomout", "weights and the sample disagree on the row count");
  if (options.step < 1) throw Error("zoomout.step", "must be >= 1");
  ZoomOutRun run;
  run.C = C0;
  if (k_end == k0 && options.iterations_at_start < 1) return run;
  // One thin QR of W^1/2 Phi_S serves every step: the QR of its first k' columns is
  // Q(:, 1:k') R(1:k', 1:k').
  Eigen::MatrixXd A = phi.leftCols(k_end);
  Eigen::VectorXd sqrt_w;
  if (weights.size() != 0) {
    sqrt_w = weights.cwiseSqrt();
    A = sqrt_w.asDiagonal() * A;
  }
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(A);
  const Eigen::MatrixXd Q = qr.householderQ() * Eigen::MatrixXd::Identity(m, k_end);
  const Eigen::MatrixXd R = qr.matrixQR().topRows(k_end).triangularView<Eigen::Upper>();
  int at_start = options.iterations_at_start;
  for (int k = static_cast<int>(k0); k < k_end || at_start > 0;) {
    const Eigen::MatrixXd queries = phi.leftCols(k) * run.C.transpose();
    run.map = NearestRows(phi.leftCols(k), queries, options.search);
    const int kn = at_start > 0 ? k : std::min(k_end, k + options.step);
    if (at_start > 0) --at_start;
    Eigen::MatrixXd target(m, kn);
    for (Eigen::Index i = 0; i < m; ++i) target.row(i) = phi.row(run.map[i]).leftCols(kn);
    if (sqrt_w.size() != 0) target = sqrt_w.asDiagonal() * target;
    const Eigen::MatrixXd rhs = Q.leftCols(kn).transpose() * target;
    run.C = R.topLeftCorner(kn, kn).triangularView<Eigen::Upper>().solve(rhs).transpose();
    if (options.symmetric) run.C = (0.5 * (run.C + run.C.transpose())).eval();
    if (options.orthogonal) run.C = ProjectToOrthogonal(run.C);
    ++run.steps;
    k = kn;
  }
  return run;
}

Eigen::MatrixXd SampledZoomOut(const Eigen::MatrixXd& C0, const Eigenbasis& basis, int k_end,
                               const SampledZoomOutOptions& options) {
  const int k0 = static_cast<int>(C0.rows());
  if (C0.cols() != k0 || k0 < 1 || k_end < k0 || k_end > basis.k())
    throw Error("zoomout", "needs 1 <= k0 <= k_end <= basis size");
  const int n = static_cast<int>(basis.eigenvectors.rows());
  const std::vector<int> idx =
      SampleVertices(n, std::max(options.num_samples, k_end + 1), options.seed);
  Eigen::MatrixXd phi(static_cast<Eigen::Index>(idx.size()), k_end);
  for (size_t i = 0; i < idx.size(); ++i)
    phi.row(static_cast<Eigen::Index>(i)) = basis.eigenvectors.row(idx[i]).leftCols(k_end);
  ZoomOutLoopOptions lo;
  lo.step = std::max(1, options.step);
  lo.symmetric = options.symmetric;
  lo.search.method = NearestNeighborMethod::kBruteForce;
  lo.search.num_threads = std::max(1, options.num_threads);  // queries are independent
  return ZoomOutOnSample(C0, phi, Eigen::VectorXd(), k_end, lo).C;
}

}  // namespace pcofm
