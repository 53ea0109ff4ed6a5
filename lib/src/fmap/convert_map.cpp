#include "pcofm/fmap/convert_map.h"

#include <algorithm>
#include <numeric>

#include "fmap/spectral_search.h"
#include "pcofm/error.h"
#include "pcofm/fmap/pointwise_map.h"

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
  const internal::RowMatrix& Phi = search.points();
  const Eigen::MatrixXd Ct = C.transpose();
  std::vector<int> T(n, -1);
  auto run = [&](const std::vector<int>& sources, const std::vector<int>& targets) {
    if (sources.empty() || targets.empty()) return;
    // The queries (Phi C^T)(sources, :), by blocks of gathered rows: no #V x k copy.
    const Eigen::Index m = static_cast<Eigen::Index>(sources.size());
    internal::RowMatrix q(m, k), block;
    constexpr Eigen::Index kRows = 2048;
    for (Eigen::Index b = 0; b < m; b += kRows) {
      const Eigen::Index rows = std::min(kRows, m - b);
      block.resize(rows, k);
      for (Eigen::Index i = 0; i < rows; ++i) block.row(i) = Phi.row(sources[b + i]);
      q.middleRows(b, rows).noalias() = block * Ct;
    }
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

}  // namespace pcofm
