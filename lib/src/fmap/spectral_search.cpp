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
    std::vector<double> d2(want);
    for (Eigen::Index q = begin; q < end; ++q) {
      const double* qp = queries.row(q).data();
      const size_t found = tree.knnSearch(qp, want, idx.data(), d2.data());
      int best = targets[idx[0]];
      double bd = Dist2(points_.row(best).data(), qp, k);
      for (size_t c = 1; c < found; ++c) {
        const int v = targets[idx[c]];
        const double d = Dist2(points_.row(v).data(), qp, k);
        if (d < bd) bd = d, best = v;
      }
      // Descend on the graph within the allowed targets.
      for (bool moved = true; moved;) {
        moved = false;
        const int at = best;
        for (int e = graph_.offset[at]; e < graph_.offset[at + 1]; ++e) {
          const int w = graph_.nbr[e];
          if (!allowed[w]) continue;
          const double d = Dist2(points_.row(w).data(), qp, k);
          if (d < bd) {
            bd = d;
            best = w;
            moved = true;
          }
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
