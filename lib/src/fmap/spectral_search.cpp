#include "fmap/spectral_search.h"
#include "pcofm/parallel.h"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <numeric>
#include <thread>

#include <nanoflann.hpp>

namespace pcofm::internal {
namespace {

// The first `dim` coordinates of the target rows, packed.
struct PackedRows {
  std::vector<double> data;
  size_t count = 0, dim = 0;
  size_t kdtree_get_point_count() const { return count; }
  double kdtree_get_pt(size_t i, size_t d) const { return data[i * dim + d]; }
  template <class BBox>
  bool kdtree_get_bbox(BBox&) const {
    return false;
  }
};

using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, PackedRows>,
                                                 PackedRows, -1, uint32_t>;

inline double Dist2(const double* a, const double* b, int k) {
  double s = 0;
  for (int i = 0; i < k; ++i) {
    const double d = a[i] - b[i];
    s += d * d;
  }
  return s;
}

// Dist2 of `count` rows of `points` to q (out[j] for rows[j]), four rows at a time:
// each row's sum runs in Dist2's order, so every value equals Dist2's bit for bit,
// and the four independent sums hide the add latency a single sum waits on.
void Dist2Rows(const RowMatrix& points, const int* rows, int count, const double* q, int k,
               double* out) {
  int j = 0;
  for (; j + 4 <= count; j += 4) {
    const double* a0 = points.row(rows[j]).data();
    const double* a1 = points.row(rows[j + 1]).data();
    const double* a2 = points.row(rows[j + 2]).data();
    const double* a3 = points.row(rows[j + 3]).data();
    double s0 = 0, s1 = 0, s2 = 0, s3 = 0;
    for (int i = 0; i < k; ++i) {
      const double d0 = a0[i] - q[i], d1 = a1[i] - q[i], d2 = a2[i] - q[i], d3 = a3[i] - q[i];
      s0 += d0 * d0;
      s1 += d1 * d1;
      s2 += d2 * d2;
      s3 += d3 * d3;
    }
    out[j] = s0, out[j + 1] = s1, out[j + 2] = s2, out[j + 3] = s3;
  }
  for (; j < count; ++j) out[j] = Dist2(points.row(rows[j]).data(), q, k);
}

}  // namespace

SpectralSearch::SpectralSearch(RowMatrix points, const Eigen::MatrixXi& F,
                               const SpectralSearchOptions& options)
    : points_(std::move(points)), options_(options) {
  graph_ = internal::BuildEdgeAdjacency(static_cast<int>(points_.rows()), F);
}

struct SpectralSearch::TargetIndex::Impl {
  std::vector<int> targets;
  std::vector<char> allowed;
  PackedRows packed;
  std::unique_ptr<Tree> tree;
};

SpectralSearch::TargetIndex::TargetIndex() = default;
SpectralSearch::TargetIndex::TargetIndex(TargetIndex&&) noexcept = default;
SpectralSearch::TargetIndex& SpectralSearch::TargetIndex::operator=(TargetIndex&&) noexcept =
    default;
SpectralSearch::TargetIndex::~TargetIndex() = default;

SpectralSearch::TargetIndex SpectralSearch::Index(const std::vector<int>& targets_in) const {
  const int n = static_cast<int>(points_.rows());
  const int k = static_cast<int>(points_.cols());
  TargetIndex index;
  index.impl_ = std::make_unique<TargetIndex::Impl>();
  TargetIndex::Impl& x = *index.impl_;
  x.targets = targets_in;
  if (x.targets.empty()) {
    x.targets.resize(n);
    std::iota(x.targets.begin(), x.targets.end(), 0);
  }
  x.allowed.assign(n, 0);
  for (int t : x.targets) x.allowed[t] = 1;
  const int dim = std::max(1, std::min(options_.tree_dims, k));
  x.packed.count = x.targets.size();
  x.packed.dim = dim;
  x.packed.data.resize(x.packed.count * dim);
  for (size_t i = 0; i < x.targets.size(); ++i)
    for (int d = 0; d < dim; ++d) x.packed.data[i * dim + d] = points_(x.targets[i], d);
  x.tree = std::make_unique<Tree>(dim, x.packed, nanoflann::KDTreeSingleIndexAdaptorParams(16));
  x.tree->buildIndex();
  return index;
}

std::vector<int> SpectralSearch::Nearest(const RowMatrix& queries,
                                         const std::vector<int>& targets) const {
  return Nearest(queries, Index(targets));
}

std::vector<int> SpectralSearch::Nearest(const RowMatrix& queries, const TargetIndex& index) const {
  const int k = static_cast<int>(points_.cols());
  const std::vector<int>& targets = index.impl_->targets;
  const std::vector<char>& allowed = index.impl_->allowed;
  const Tree& tree = *index.impl_->tree;
  const int want =
      static_cast<int>(std::min<size_t>(std::max(1, options_.candidates), targets.size()));
  const Eigen::Index m = queries.rows();
  std::vector<int> out(static_cast<size_t>(m));
  auto work = [&](Eigen::Index begin, Eigen::Index end) {
    std::vector<uint32_t> idx(want);
    std::vector<double> d2(want), full;
    std::vector<int> rows;
    for (Eigen::Index q = begin; q < end; ++q) {
      const double* qp = queries.row(q).data();
      const size_t found = tree.knnSearch(qp, want, idx.data(), d2.data());
      // Re-rank the candidates by the full distance (the first of equals wins).
      rows.resize(found);
      for (size_t c = 0; c < found; ++c) rows[c] = targets[idx[c]];
      full.resize(found);
      Dist2Rows(points_, rows.data(), static_cast<int>(found), qp, k, full.data());
      int best = rows[0];
      double bd = full[0];
      for (size_t c = 1; c < found; ++c)
        if (full[c] < bd) bd = full[c], best = rows[c];
      // Descend on the graph within the allowed targets: the neighbours of `at` in
      // order, each one taken when it improves on the best so far.
      for (bool moved = true; moved;) {
        moved = false;
        const int at = best;
        rows.clear();
        for (int e = graph_.offset[at]; e < graph_.offset[at + 1]; ++e)
          if (allowed[graph_.nbr[e]]) rows.push_back(graph_.nbr[e]);
        if (full.size() < rows.size()) full.resize(rows.size());
        Dist2Rows(points_, rows.data(), static_cast<int>(rows.size()), qp, k, full.data());
        for (size_t c = 0; c < rows.size(); ++c)
          if (full[c] < bd) {
            bd = full[c];
            best = rows[c];
            moved = true;
          }
      }
      out[static_cast<size_t>(q)] = best;
    }
  };
  const int threads =
      std::max(1, std::min<int>(options_.num_threads, static_cast<int>(m / 4000) + 1));
  ParallelRanges(m, threads, [&](long long b, long long e) {
    work(static_cast<Eigen::Index>(b), static_cast<Eigen::Index>(e));
  });
  return out;
}

}  // namespace pcofm::internal
