#include "pcofm/fmap/convert_map.h"

#include <algorithm>
#include <numeric>
#include <string>

#include "fmap/map_conversion.h"
#include "fmap/spectral_search.h"
#include "pcofm/error.h"
#include "pcofm/fmap/pointwise_map.h"

namespace pcofm {

namespace internal {

int SquareSize(const Eigen::MatrixXd& C) {
  if (C.cols() != C.rows()) throw Error("C", "must be square and at most the basis size");
  return static_cast<int>(C.rows());
}

std::shared_ptr<const SpectralSearch> MakeSpectralSearch(const Eigenbasis& basis, int k,
                                                         const Eigen::MatrixXi& F,
                                                         const ConvertMapOptions& options) {
  if (k < 1 || k > basis.k()) throw Error("C", "must be square and at most the basis size");
  SpectralSearchOptions so;
  so.tree_dims = options.tree_dims;
  so.candidates = options.candidates;
  so.num_threads = options.num_threads;
  return std::make_shared<const SpectralSearch>(basis.eigenvectors.leftCols(k), F, so);
}

bool SameSearchRegions(const std::vector<RegionPair>& a, const std::vector<RegionPair>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i)
    if (a[i].source.center != b[i].source.center || a[i].target.center != b[i].target.center ||
        a[i].source.vertices != b[i].source.vertices ||
        a[i].target.vertices != b[i].target.vertices)
      return false;
  return true;
}

// The searches of ConvertMap in order (sources -> targets): all -> all without
// regions; else the rest (outside every disk) -> the rest, then each disk pair's
// source -> target and, for a non-stationary pair, target -> source. Each run's
// kd-tree is built here, once.
MapConversion::MapConversion(std::shared_ptr<const SpectralSearch> search,
                             const std::vector<RegionPair>& regions, bool restrict_to_parts)
    : search_(std::move(search)), regions_(regions), restrict_to_parts_(restrict_to_parts) {
  const int n = static_cast<int>(search_->points().rows());
  std::vector<int> all(n);
  std::iota(all.begin(), all.end(), 0);
  if (!restrict_to_parts || regions.empty()) {
    runs_.push_back({all, all, {}, false});
  } else {
    std::vector<bool> in_part(n, false);
    for (const auto& p : regions) {
      for (int v : p.source.vertices) in_part[v] = true;
      for (int v : p.target.vertices) in_part[v] = true;
    }
    std::vector<int> rest;
    for (int v = 0; v < n; ++v)
      if (!in_part[v]) rest.push_back(v);
    runs_.push_back({rest, rest, {}, false});
    for (const auto& p : regions) {
      runs_.push_back({p.source.vertices, p.target.vertices, {}, false});
      if (p.source.center != p.target.center)
        runs_.push_back({p.target.vertices, p.source.vertices, {}, false});
    }
  }
  for (Run& r : runs_)
    if (!r.sources.empty() && !r.targets.empty()) {
      r.index = search_->Index(r.targets);
      r.indexed = true;
    }
}

// The runs in order, and a vertex in several runs keeps the last run's answer, whichever
// vertices are wanted: the same T as the full map wherever it is computed. Vertices no run
// assigns (a disk whose partner is empty) search every vertex.
std::vector<int> MapConversion::Convert(const Eigen::MatrixXd& C, std::vector<char> wanted,
                                        bool images) const {
  const int k = static_cast<int>(C.rows());
  if (C.cols() != k || k != this->k())
    throw Error("C", "must be square and of the conversion's size " + std::to_string(this->k()));
  const RowMatrix& Phi = search_->points();
  const int n = static_cast<int>(Phi.rows());
  const Eigen::MatrixXd Ct = C.transpose();
  std::vector<int> T(n, -1);
  std::vector<int> sources;
  auto run = [&](const std::vector<int>& candidates, const SpectralSearch::TargetIndex& index) {
    sources.clear();
    for (int v : candidates)
      if (wanted.empty() || wanted[v]) sources.push_back(v);
    if (sources.empty()) return;
    // The queries (Phi C^T)(sources, :), by blocks of gathered rows: no #V x k copy.
    const Eigen::Index m = static_cast<Eigen::Index>(sources.size());
    RowMatrix q(m, k), block;
    constexpr Eigen::Index kRows = 2048;
    for (Eigen::Index b = 0; b < m; b += kRows) {
      const Eigen::Index rows = std::min(kRows, m - b);
      block.resize(rows, k);
      for (Eigen::Index i = 0; i < rows; ++i) block.row(i) = Phi.row(sources[b + i]);
      q.middleRows(b, rows).noalias() = block * Ct;
    }
    const std::vector<int> found = search_->Nearest(q, index);
    for (size_t i = 0; i < sources.size(); ++i) T[sources[i]] = found[i];
  };
  auto pass = [&] {
    for (const Run& r : runs_)
      if (r.indexed) run(r.sources, r.index);
    std::vector<int> unassigned;
    for (int v = 0; v < n; ++v)
      if (T[v] < 0 && (wanted.empty() || wanted[v])) unassigned.push_back(v);
    if (unassigned.empty()) return;
    run(unassigned, search_->Index({}));  // every vertex a target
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

}  // namespace internal

namespace {

std::vector<char> Wanted(Eigen::Index n, const std::vector<int>& vertices) {
  std::vector<char> wanted(static_cast<size_t>(n), 0);
  for (int v : vertices) {
    if (v < 0 || v >= n) throw Error("vertices", "index " + std::to_string(v) + " out of range");
    wanted[static_cast<size_t>(v)] = 1;
  }
  return wanted;
}

internal::MapConversion Conversion(const Eigen::MatrixXd& C, const Eigenbasis& basis,
                                   const Eigen::MatrixXi& F, const std::vector<RegionPair>& regions,
                                   const ConvertMapOptions& options) {
  return internal::MapConversion(
      internal::MakeSpectralSearch(basis, internal::SquareSize(C), F, options), regions,
      options.restrict_to_parts);
}

}  // namespace

std::vector<int> ConvertMap(const Eigen::MatrixXd& C, const Eigenbasis& basis,
                            const Eigen::MatrixXi& F, const std::vector<RegionPair>& regions,
                            const ConvertMapOptions& options) {
  return Conversion(C, basis, F, regions, options).Convert(C, {}, false);
}

std::vector<int> ConvertMapAt(const Eigen::MatrixXd& C, const Eigenbasis& basis,
                              const Eigen::MatrixXi& F, const std::vector<RegionPair>& regions,
                              const std::vector<int>& vertices, bool with_images,
                              const ConvertMapOptions& options) {
  const Eigen::Index n = basis.eigenvectors.rows();
  std::vector<char> wanted = Wanted(n, vertices);
  if (vertices.empty()) return std::vector<int>(static_cast<size_t>(n), -1);
  return Conversion(C, basis, F, regions, options).Convert(C, std::move(wanted), with_images);
}

}  // namespace pcofm
