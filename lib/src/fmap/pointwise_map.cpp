#include "pcofm/fmap/pointwise_map.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <thread>
#include <utility>

#include <Eigen/Eigenvalues>
#include <nanoflann.hpp>
#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define PCOFM_CHUNK_MINIMA_AVX2 1
#endif

#include "pcofm/error.h"
#include "pcofm/parallel.h"

namespace pcofm {
namespace {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

std::string Shape(const Eigen::MatrixXd& M) {
  return std::to_string(M.rows()) + " x " + std::to_string(M.cols());
}

// Rows of a row-major array; the tree may use only the first `dim` of `stride` columns.
struct RowAdaptor {
  const double* data = nullptr;
  size_t count = 0;
  size_t stride = 0;
  size_t kdtree_get_point_count() const { return count; }
  double kdtree_get_pt(size_t i, size_t d) const { return data[i * stride + d]; }
  template <class BBox>
  bool kdtree_get_bbox(BBox&) const {
    return false;
  }
};

using KdTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Adaptor<double, RowAdaptor>,
                                                   RowAdaptor, -1, uint32_t>;

// Squared distance between two d-vectors, stopping early once it exceeds `bound`.
inline double SquaredDistance(const double* a, const double* b, int d, double bound) {
  double s = 0.0;
  int i = 0;
  for (; i + 4 <= d; i += 4) {
    const double d0 = a[i] - b[i], d1 = a[i + 1] - b[i + 1], d2 = a[i + 2] - b[i + 2],
                 d3 = a[i + 3] - b[i + 3];
    s += d0 * d0 + d1 * d1 + d2 * d2 + d3 * d3;
    if (s > bound) return s;
  }
  for (; i < d; ++i) {
    const double di = a[i] - b[i];
    s += di * di;
  }
  return s;
}

// The brute force's scan: the minimum of each chunk of kChunk values of v (n floats; the
// last chunk may be shorter), written to out[0 .. ceil(n / kChunk)). One pass over v
// gives both the overall minimum and the chunks that can hold a survivor.
constexpr Eigen::Index kChunk = 64;

void ChunkMinimaPortable(const float* v, Eigen::Index n, float* out) {
  for (Eigen::Index c = 0, j = 0; c < n; c += kChunk, ++j) {
    const Eigen::Index end = std::min(n, c + kChunk);
    float m = v[c];
    for (Eigen::Index p = c + 1; p < end; ++p) m = v[p] < m ? v[p] : m;
    out[j] = m;
  }
}

#ifdef PCOFM_CHUNK_MINIMA_AVX2
// The same minima with AVX2 (chosen at run time: the binaries stay x86-64 baseline).
// Values are finite or +inf, so min's NaN rules never apply.
__attribute__((target("avx2"))) void ChunkMinimaAvx2(const float* v, Eigen::Index n, float* out) {
  Eigen::Index c = 0, j = 0;
  for (; c + kChunk <= n; c += kChunk, ++j) {
    __m256 m0 = _mm256_loadu_ps(v + c), m1 = _mm256_loadu_ps(v + c + 8);
    for (Eigen::Index p = c + 16; p < c + kChunk; p += 16) {
      m0 = _mm256_min_ps(m0, _mm256_loadu_ps(v + p));
      m1 = _mm256_min_ps(m1, _mm256_loadu_ps(v + p + 8));
    }
    m0 = _mm256_min_ps(m0, m1);
    __m128 h = _mm_min_ps(_mm256_castps256_ps128(m0), _mm256_extractf128_ps(m0, 1));
    h = _mm_min_ps(h, _mm_movehl_ps(h, h));
    h = _mm_min_ss(h, _mm_shuffle_ps(h, h, 1));
    out[j] = _mm_cvtss_f32(h);
  }
  if (c < n) ChunkMinimaPortable(v + c, n - c, out + j);
}

bool HaveAvx2() {
  static const bool have = __builtin_cpu_supports("avx2");
  return have;
}
#endif

void ChunkMinima(const float* v, Eigen::Index n, float* out) {
#ifdef PCOFM_CHUNK_MINIMA_AVX2
  if (HaveAvx2()) return ChunkMinimaAvx2(v, n, out);
#endif
  ChunkMinimaPortable(v, n, out);
}

// Threads for `queries` searches among `points` points of dimension `dim`: one per
// ~2000 kd-tree queries, or per ~2e7 multiply-adds of brute force (about 1 ms).
int NumThreads(const PointwiseMapOptions& options, Eigen::Index queries, Eigen::Index points,
               Eigen::Index dim) {
  int n = options.num_threads > 0 ? options.num_threads : DefaultThreads();
  n = std::max(1, n);
  const double work = options.method == NearestNeighborMethod::kBruteForce
                          ? static_cast<double>(queries) * static_cast<double>(points) *
                                static_cast<double>(dim) / 2e7
                          : static_cast<double>(queries) / 2000.0;
  return static_cast<int>(std::clamp<double>(std::floor(work), 1.0, n));
}

class NearestSearch {
 public:
  NearestSearch(const RowMatrix& points, const PointwiseMapOptions& options)
      : points_(points), options_(options), d_(static_cast<int>(points.cols())) {
    if (options.method == NearestNeighborMethod::kBruteForce) {
      points_f_ = points_.cast<float>();
      sq_norms_f_ = points_f_.rowwise().squaredNorm();
      max_norm_ = points_.rows() > 0 ? points_.rowwise().norm().maxCoeff() : 0.0;
      return;
    }
    tree_dims_ = d_;
    if (options.method == NearestNeighborMethod::kKdTreeReranked) {
      tree_dims_ = std::clamp(options.kdtree_dims, 1, d_);
      // Distances are rotation invariant: rotate to the principal axes of the points so
      // that the tree's leading coordinates carry most of the spread (tighter partial
      // bounds). Queries get the same rotation.
      mean_ = points_.colwise().mean();
      points_.rowwise() -= mean_;
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> pca(points_.transpose() * points_);
      rotation_ = pca.eigenvectors().rowwise().reverse();  // descending variance
      points_ = (points_ * rotation_).eval();
    }
    adaptor_.data = points_.data();
    adaptor_.count = static_cast<size_t>(points_.rows());
    adaptor_.stride = static_cast<size_t>(d_);
    const nanoflann::KDTreeSingleIndexAdaptorParams params(std::max(1, options.leaf_size));
    tree_ = std::make_unique<KdTree>(tree_dims_, adaptor_, params);
    // Store the points in the tree's leaf order (each leaf contiguous in memory) and
    // rebuild: the same splits, ~1.3x faster queries from locality.
    order_.assign(tree_->vAcc.begin(), tree_->vAcc.end());
    RowMatrix sorted(points_.rows(), d_);
    for (size_t i = 0; i < order_.size(); ++i) sorted.row(i) = points_.row(order_[i]);
    points_.swap(sorted);
    adaptor_.data = points_.data();
    tree_ = std::make_unique<KdTree>(tree_dims_, adaptor_, params);
  }

  // Nearest row of points_ for each row of queries (same width).
  void Query(const RowMatrix& queries, std::vector<int>* index, Eigen::VectorXd* dist) const {
    const Eigen::Index m = queries.rows();
    index->assign(static_cast<size_t>(m), -1);
    dist->resize(m);
    const int threads = NumThreads(options_, m, points_.rows(), d_);
    if (options_.method == NearestNeighborMethod::kBruteForce) {
      ParallelRanges(m, threads, [&](long long b, long long e) {
        BruteForce(queries, static_cast<Eigen::Index>(b), static_cast<Eigen::Index>(e), index,
                   dist);
      });
      return;
    }
    const bool rotate = rotation_.size() > 0;
    ParallelRanges(m, threads, [&](long long b, long long e) {
      std::vector<uint32_t> idx;
      std::vector<double> d2;
      std::vector<std::pair<uint32_t, double>> matches;
      Eigen::RowVectorXd rotated(d_);
      for (Eigen::Index q = b; q < e; ++q) {
        double best = 0;
        const double* qp = queries.row(q).data();
        if (rotate) {
          rotated.noalias() = (queries.row(q) - mean_) * rotation_;
          qp = rotated.data();
        }
        const int i = Nearest(qp, &best, &idx, &d2, &matches);
        (*index)[q] = order_[i];
        (*dist)(q) = std::sqrt(best);
      }
    });
  }

 private:
  int Nearest(const double* q, double* best_d2, std::vector<uint32_t>* idx, std::vector<double>* d2,
              std::vector<std::pair<uint32_t, double>>* matches) const {
    if (tree_dims_ == d_) {
      uint32_t i = 0;
      double d = 0;
      tree_->knnSearch(q, 1, &i, &d);
      *best_d2 = d;
      return static_cast<int>(i);
    }
    // Partial-dimension candidates, re-ranked by their full distance.
    const size_t want = static_cast<size_t>(
        std::clamp<Eigen::Index>(options_.rerank_candidates, 1, points_.rows()));
    idx->resize(want);
    d2->resize(want);
    const size_t got = tree_->knnSearch(q, want, idx->data(), d2->data());
    double best = std::numeric_limits<double>::infinity();
    int best_i = -1;
    for (size_t c = 0; c < got; ++c) {
      const double full = SquaredDistance(q, points_.row((*idx)[c]).data(), d_, best);
      if (full < best) {
        best = full;
        best_i = static_cast<int>((*idx)[c]);
      }
    }
    // A partial distance never exceeds the full one: if the farthest candidate is
    // already at least `best` away in the partial dimensions, nobody else can win.
    if (got < static_cast<size_t>(points_.rows()) && (*d2)[got - 1] < best) {
      matches->clear();
      tree_->radiusSearch(q, best, *matches, nanoflann::SearchParams(32, 0.0f, false));
      for (const auto& [i, partial] : *matches) {
        if (partial >= best) continue;
        const double full = SquaredDistance(q, points_.row(i).data(), d_, best);
        if (full < best) {
          best = full;
          best_i = static_cast<int>(i);
        }
      }
    }
    *best_d2 = best;
    return best_i;
  }

  // Single-precision products filter, double precision decides. In float,
  // v(p) = ||p||^2 - 2 p.q is within `margin` of its exact value for every p
  // (rounding of the inputs and of a length-d sum: |error| <= (d + 4) u_f
  // (||p||^2 + 2 ||p|| ||q||), doubled for safety); so every point whose float value
  // exceeds the smallest by more than 2 margin is farther than the float minimiser,
  // and the survivors (usually one or two) are ranked by their exact squared distance.
  // The answer is brute force's in double: the nearest point, ties to the smaller
  // index. Twice the throughput of the double products.
  void BruteForce(const RowMatrix& queries, Eigen::Index begin, Eigen::Index end,
                  std::vector<int>* index, Eigen::VectorXd* dist) const {
    constexpr Eigen::Index kBlock = 256;
    constexpr double kUnitRoundoff = 0.5 * std::numeric_limits<float>::epsilon();
    const double inf = std::numeric_limits<double>::infinity();
    Eigen::MatrixXf D;
    Eigen::MatrixXf Qf;
    Eigen::VectorXf chunk_min;
    for (Eigen::Index b = begin; b < end; b += kBlock) {
      const Eigen::Index rows = std::min(kBlock, end - b);
      Qf = queries.middleRows(b, rows).cast<float>().transpose();
      D.resize(points_f_.rows(), rows);  // v(p, q) = ||p||^2 - 2 p.q, in one product
      D.colwise() = sq_norms_f_;
      D.noalias() -= 2.0F * (points_f_ * Qf);
      const Eigen::Index n = D.rows();
      chunk_min.resize((n + kChunk - 1) / kChunk);
      for (Eigen::Index q = 0; q < rows; ++q) {
        const double* qp = queries.row(b + q).data();
        const double qn = queries.row(b + q).norm();
        const float* v = D.col(q).data();
        ChunkMinima(v, n, chunk_min.data());
        const float lowest = chunk_min.minCoeff();
        const double margin =
            2.0 * (d_ + 4) * kUnitRoundoff * (max_norm_ * max_norm_ + 2.0 * max_norm_ * qn);
        // Rounded up: no value within the cut in exact arithmetic is lost.
        const float cut = std::nextafter(static_cast<float>(lowest + 2.0 * margin),
                                         std::numeric_limits<float>::infinity());
        Eigen::Index best = -1;
        double best_d2 = inf;
        // Chunks whose minimum is above the cut hold no survivor.
        for (Eigen::Index c = 0, j = 0; c < n; c += kChunk, ++j) {
          if (chunk_min(j) > cut) continue;
          for (Eigen::Index p = c, stop = std::min(n, c + kChunk); p < stop; ++p) {
            if (v[p] > cut) continue;
            const double d2 = SquaredDistance(qp, points_.row(p).data(), d_, inf);
            if (d2 < best_d2 || best < 0) {  // (an overflowing distance still gives a point)
              best_d2 = d2;
              best = p;
            }
          }
        }
        (*index)[b + q] = static_cast<int>(best);
        (*dist)(b + q) = std::sqrt(best_d2);
      }
    }
  }

  RowMatrix points_;
  PointwiseMapOptions options_;
  int d_;
  int tree_dims_ = 0;
  Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> points_f_;  // brute force
  Eigen::VectorXf sq_norms_f_;
  double max_norm_ = 0.0;
  RowAdaptor adaptor_;
  std::unique_ptr<KdTree> tree_;
  std::vector<int> order_;    // row i of points_ is input row order_[i]
  Eigen::RowVectorXd mean_;   // kKdTreeReranked: centring and
  Eigen::MatrixXd rotation_;  // principal axes (d x d)
};

void CheckBasis(const Eigen::MatrixXd& basis, int k, const std::string& name) {
  if (basis.rows() < 1) throw Error(name, "is empty");
  if (basis.cols() < k)
    throw Error(name, "has " + std::to_string(basis.cols()) + " columns but C is " +
                          std::to_string(k) + " x " + std::to_string(k));
}

void CheckC(const Eigen::MatrixXd& C) {
  if (C.rows() < 1 || C.rows() != C.cols())
    throw Error("C", "must be a non-empty square matrix, got " + Shape(C));
  if (!C.allFinite()) throw Error("C", "has non-finite entries");
}

}  // namespace

std::vector<int> NearestRows(const Eigen::MatrixXd& points, const Eigen::MatrixXd& queries,
                             const PointwiseMapOptions& options, Eigen::VectorXd* distances) {
  if (points.rows() < 1 || points.cols() < 1) throw Error("points", "is empty");
  if (queries.cols() != points.cols())
    throw Error("queries", "is " + Shape(queries) + " but points is " + Shape(points));
  if (!points.allFinite()) throw Error("points", "has non-finite entries");
  if (!queries.allFinite()) throw Error("queries", "has non-finite entries");
  if (points.rows() > std::numeric_limits<int>::max() - 1) throw Error("points", "too many rows");
  const NearestSearch search(points, options);
  std::vector<int> index;
  Eigen::VectorXd dist;
  search.Query(queries, &index, &dist);
  if (distances != nullptr) *distances = dist;
  return index;
}

std::vector<int> FunctionalToPointwise(const Eigen::MatrixXd& C,
                                       const Eigen::MatrixXd& source_basis,
                                       const Eigen::MatrixXd& target_basis,
                                       const PointwiseMapOptions& options) {
  CheckC(C);
  const Eigen::Index k = C.rows();
  CheckBasis(source_basis, static_cast<int>(k), "source_basis");
  CheckBasis(target_basis, static_cast<int>(k), "target_basis");
  const Eigen::MatrixXd queries = source_basis.leftCols(k) * C.transpose();
  return NearestRows(target_basis.leftCols(k), queries, options);
}

std::vector<int> FunctionalToPointwise(const Eigen::MatrixXd& C, const Eigen::MatrixXd& basis,
                                       const PointwiseMapOptions& options) {
  return FunctionalToPointwise(C, basis, basis, options);
}

std::vector<int> FunctionalToPointwise(const Eigen::MatrixXd& C, const Eigen::MatrixXd& basis,
                                       const std::vector<SearchGroup>& groups,
                                       bool unrestricted_rest, const PointwiseMapOptions& options) {
  CheckC(C);
  const Eigen::Index k = C.rows();
  CheckBasis(basis, static_cast<int>(k), "basis");
  const Eigen::Index n = basis.rows();
  const Eigen::MatrixXd Phi = basis.leftCols(k);
  const Eigen::MatrixXd queries = Phi * C.transpose();
  std::vector<int> owner(static_cast<size_t>(n), -1);
  for (size_t g = 0; g < groups.size(); ++g) {
    if (groups[g].targets.empty())
      throw Error("groups", "group " + std::to_string(g) + " has no candidate vertices");
    for (int v : groups[g].sources) {
      if (v < 0 || v >= n)
        throw Error("groups", "group " + std::to_string(g) + " names source vertex " +
                                  std::to_string(v) + " of " + std::to_string(n));
      owner[v] = static_cast<int>(g);
    }
    for (int v : groups[g].targets)
      if (v < 0 || v >= n)
        throw Error("groups", "group " + std::to_string(g) + " names candidate vertex " +
                                  std::to_string(v) + " of " + std::to_string(n));
  }
  std::vector<int> T(static_cast<size_t>(n), -1);
  auto solve = [&](const std::vector<int>& sources, const std::vector<int>* targets) {
    if (sources.empty()) return;
    Eigen::MatrixXd Q(static_cast<Eigen::Index>(sources.size()), k);
    for (size_t i = 0; i < sources.size(); ++i) Q.row(i) = queries.row(sources[i]);
    if (targets == nullptr) {
      const auto idx = NearestRows(Phi, Q, options);
      for (size_t i = 0; i < sources.size(); ++i) T[sources[i]] = idx[i];
      return;
    }
    Eigen::MatrixXd P(static_cast<Eigen::Index>(targets->size()), k);
    for (size_t i = 0; i < targets->size(); ++i) P.row(i) = Phi.row((*targets)[i]);
    const auto idx = NearestRows(P, Q, options);
    for (size_t i = 0; i < sources.size(); ++i) T[sources[i]] = (*targets)[idx[i]];
  };
  for (size_t g = 0; g < groups.size(); ++g) {
    std::vector<int> sources;
    for (int v : groups[g].sources)
      if (owner[v] == static_cast<int>(g)) sources.push_back(v);
    std::sort(sources.begin(), sources.end());
    sources.erase(std::unique(sources.begin(), sources.end()), sources.end());
    solve(sources, &groups[g].targets);
  }
  if (unrestricted_rest) {
    std::vector<int> rest;
    for (Eigen::Index v = 0; v < n; ++v)
      if (owner[v] < 0) rest.push_back(static_cast<int>(v));
    solve(rest, nullptr);
  }
  return T;
}

Eigen::MatrixXd PointwiseToFunctional(const std::vector<int>& preimage,
                                      const Eigen::MatrixXd& source_basis,
                                      const Eigen::MatrixXd& target_basis,
                                      const Eigen::VectorXd& target_weights, int k) {
  if (k <= 0) k = static_cast<int>(source_basis.cols());
  if (k < 1 || source_basis.cols() < k || target_basis.cols() < k)
    throw Error("map", "the bases have fewer than k = " + std::to_string(k) + " columns");
  const Eigen::Index n_target = target_basis.rows(), n_source = source_basis.rows();
  if (static_cast<Eigen::Index>(preimage.size()) != n_target)
    throw Error("map", "has " + std::to_string(preimage.size()) + " entries but the target has " +
                           std::to_string(n_target) + " vertices");
  if (target_weights.size() != n_target)
    throw Error("map", "target_weights has " + std::to_string(target_weights.size()) +
                           " entries but the target has " + std::to_string(n_target) + " vertices");
  // (P Phi_M)(x, :) = Phi_M(S[x], :);  C = Phi_N^T diag(w) (P Phi_M).
  Eigen::MatrixXd PPhi(n_target, k);
  for (Eigen::Index x = 0; x < n_target; ++x) {
    const int y = preimage[static_cast<size_t>(x)];
    if (y < 0 || y >= n_source)
      throw Error("map", "vertex " + std::to_string(x) + " has preimage " + std::to_string(y) +
                             ", outside [0, " + std::to_string(n_source) + ")");
    PPhi.row(x) = target_weights(x) * source_basis.row(y).head(k);
  }
  return target_basis.leftCols(k).transpose() * PPhi;
}

Eigen::MatrixXd PointwiseToFunctional(const std::vector<int>& preimage,
                                      const Eigen::MatrixXd& basis, const Eigen::VectorXd& weights,
                                      int k) {
  return PointwiseToFunctional(preimage, basis, basis, weights, k);
}

}  // namespace pcofm
