#include "pcofm/fmap/convert_map.h"

#include <algorithm>
#include <numeric>
#include <string>

#include "fmap/spectral_search.h"
#include "pcofm/error.h"
#include "pcofm/fmap/pointwise_map.h"

namespace pcofm {

namespace {

// The searches of ConvertMap in order (sources -> targets): all -> all without
// regions; else the rest (outside every disk) -> the rest, then each disk pair's
// source -> target and, for a non-stationary pair, target -> source.
struct Run {
  std::vector<int> sources, targets;
  internal::SpectralSearch::TargetIndex index;  // built on first use
  bool indexed = false;
};

std::vector<Run> SearchRuns(const std::vector<int>& all, const std::vector<RegionPair>& regions,
                            bool restrict_to_parts) {
  const int n = static_cast<int>(all.size());
  std::vector<Run> runs;
  if (!restrict_to_parts || regions.empty()) {
    runs.push_back({all, all, {}, false});
    return runs;
  }
  std::vector<bool> in_part(n, false);
  for (const auto& p : regions) {
    for (int v : p.source.vertices) in_part[v] = true;
    for (int v : p.target.vertices) in_part[v] = true;
  }
  std::vector<int> rest;
  for (int v = 0; v < n; ++v)
    if (!in_part[v]) rest.push_back(v);
  runs.push_back({rest, rest, {}, false});
  for (const auto& p : regions) {
    runs.push_back({p.source.vertices, p.target.vertices, {}, false});
    if (p.source.center != p.target.center)
      runs.push_back({p.target.vertices, p.source.vertices, {}, false});
  }
  return runs;
}

// ConvertMap at the vertices with wanted[v] (all of them when wanted is empty); with
// images, then also at the images of those vertices, with the same search structures.
// The searches run in the order below, and a vertex in several runs keeps the last
// run's answer, whichever vertices are wanted: the same T as the full map wherever
// it is computed.
std::vector<int> Convert(const Eigen::MatrixXd& C, const Eigenbasis& basis,
                         const Eigen::MatrixXi& F, const std::vector<RegionPair>& regions,
                         std::vector<char> wanted, bool images, const ConvertMapOptions& options) {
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

  std::vector<int> all(n);
  std::iota(all.begin(), all.end(), 0);
  std::vector<Run> runs = SearchRuns(all, regions, options.restrict_to_parts);
  Run left{{}, all, {}, false};  // anything left (a disk whose partner is empty): unrestricted

  std::vector<int> T(n, -1);
  std::vector<int> sources;
  auto run = [&](Run& r, const std::vector<int>& candidates) {
    sources.clear();
    for (int v : candidates)
      if (wanted.empty() || wanted[v]) sources.push_back(v);
    if (sources.empty() || r.targets.empty()) return;
    if (!r.indexed) {
      r.index = search.Index(r.targets);
      r.indexed = true;
    }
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
    const std::vector<int> found = search.Nearest(q, r.index);
    for (size_t i = 0; i < sources.size(); ++i) T[sources[i]] = found[i];
  };
  auto pass = [&] {
    for (Run& r : runs) run(r, r.sources);
    std::vector<int> unassigned;
    for (int v = 0; v < n; ++v)
      if (T[v] < 0 && (wanted.empty() || wanted[v])) unassigned.push_back(v);
    run(left, unassigned);
  };
  pass();
  if (images && !wanted.empty()) {
    std::vector<char> next(n, 0);
    bool any = false;
    for (int v = 0; v < n; ++v)
      if (wanted[v] && T[T[v]] < 0) next[T[v]] = 1, any = true;
    if (any) {
      wanted = std::move(next);
      pass();
    }
  }
  return T;
}

}  // namespace

std::vector<int> ConvertMap(const Eigen::MatrixXd& C, const Eigenbasis& basis,
                            const Eigen::MatrixXi& F, const std::vector<RegionPair>& regions,
                            const ConvertMapOptions& options) {
  return Convert(C, basis, F, regions, {}, false, options);
}

std::vector<int> ConvertMapAt(const Eigen::MatrixXd& C, const Eigenbasis& basis,
                              const Eigen::MatrixXi& F, const std::vector<RegionPair>& regions,
                              const std::vector<int>& vertices, bool with_images,
                              const ConvertMapOptions& options) {
  const Eigen::Index n = basis.eigenvectors.rows();
  std::vector<char> wanted(static_cast<size_t>(n), 0);
  for (int v : vertices) {
    if (v < 0 || v >= n) throw Error("vertices", "index " + std::to_string(v) + " out of range");
    wanted[static_cast<size_t>(v)] = 1;
  }
  if (vertices.empty()) return std::vector<int>(static_cast<size_t>(n), -1);
  return Convert(C, basis, F, regions, std::move(wanted), with_images, options);
}

}  // namespace pcofm
