// pcofm/fmap/pointwise_map.h - functional map <-> pointwise map.
//
// Convention (as in functional_map.h): C (k x k) maps coefficients of f to those of
// g = f o T^{-1}, in bases Phi_M (source, #V_M x k) and Phi_N (target, #V_N x k)
// orthonormal in diag(w): Phi^T diag(w) Phi = I. For a self-map M = N.
//
// Functional -> pointwise: row y of Phi_M C^T is close to row T(y) of Phi_N, so
//   T(y) = argmin_z || Phi_N(z, :) - (Phi_M C^T)(y, :) ||_2,
// an exact nearest-neighbour search in R^k (only the first k = C.rows() columns of
// the bases are used). With search groups, the vertices y of group g are matched
// only to the candidates of g (e.g. "vertices of part P map into part P'").
//
// The preimage map comes the same way from the other side: row x of Phi_N C is close
// to row T^{-1}(x) of Phi_M, so T^{-1}(x) = argmin_y ||Phi_M(y, :) - (Phi_N C)(x, :)||,
// which is FunctionalToPointwise(C^T, target_basis, source_basis). For an involution
// (T^{-1} = T; an orthogonal C with C^2 = I is symmetric) both are the same search.
//
// Pointwise -> functional: from the preimage map S = T^{-1} (S[x] = the source vertex
// whose value lands on target vertex x, #V_N entries)
//   C = Phi_N^T diag(w_N) P Phi_M,   P(x, S[x]) = 1   (#V_N x #V_M),
// i.e. C(i, j) = sum_x w_N(x) Phi_N(x, i) Phi_M(S[x], j): the projection onto the target
// basis of f o S for each source basis function f. Every row of P has one entry, so
// P Phi_M is a proper function for any S (bijective or not). For an involution pass
// T itself; for a bijection, the inverse permutation.
//
// Nearest-neighbour methods (all exact; they differ only in speed):
//   kBruteForce      blocked ||p||^2 - 2 q.p with single-precision matrix products
//                    as a filter (every point within the products' rounding bound of
//                    the smallest value survives), the survivors ranked by their
//                    exact double distance: brute force's answer in double at twice
//                    its throughput; threads from ~2e7 multiply-adds on;
//   kKdTree          nanoflann kd-tree on all k dimensions, the points stored in the
//                    tree's leaf order;
//   kKdTreeReranked  the points rotated to their principal axes (distances are
//                    rotation invariant), a kd-tree on the first `kdtree_dims` rotated
//                    coordinates: take the `rerank_candidates` nearest there, re-rank
//                    them by their full distance D, and, unless the last candidate's
//                    partial distance already reaches D (then no other point can be
//                    closer: a partial distance never exceeds the full one), finish
//                    with a radius-D search in the partial coordinates. Exact too, and
//                    the default: 2.8x less arithmetic than kKdTree on real meshes.
// Cost on a 52,565-vertex TOSCA mesh at k = 100 (docs/solvers.md): the spectral
// embedding is far from low-dimensional at the scale of the nearest-neighbour
// distances, so every exact method examines a few percent of the points per query
// (kKdTree ~10%, kKdTreeReranked ~3.5% of brute force's arithmetic): ~14 s on one
// core for all 52,565 vertices. Restricting the search (groups) or sampling
// (IcpOptions / ZoomOutOptions::num_samples) is what makes it cheap.
// Ties are broken towards the smaller index only by the brute-force method; the
// kd-tree methods return one of the tied points.
#pragma once

#include <vector>

#include <Eigen/Core>
#include "pcofm/option_fields.h"

namespace pcofm {

enum class NearestNeighborMethod { kBruteForce, kKdTree, kKdTreeReranked };

struct PointwiseMapOptions {
  NearestNeighborMethod method = NearestNeighborMethod::kKdTreeReranked;
  int kdtree_dims = 24;        // kKdTreeReranked: rotated coordinates in the tree (<= k)
  int rerank_candidates = 16;  // kKdTreeReranked: neighbours re-ranked by full distance
  int leaf_size = 16;          // kd-tree leaf size
  int num_threads = 0;         // query threads; 0 = DefaultThreads() (parallel.h)
};

// num_threads is not declared: the detector sets it from DetectOptions::num_threads.
template <class Fields>  // pcofm/option_fields.h
void DeclareFields(Fields& f, PointwiseMapOptions& o) {
  f.Choice("method", &o.method, "nearest-neighbour search",
           {{"brute-force", NearestNeighborMethod::kBruteForce},
            {"kdtree", NearestNeighborMethod::kKdTree},
            {"kdtree-reranked", NearestNeighborMethod::kKdTreeReranked}});
  f.Int("kdtree_dims", &o.kdtree_dims, "kdtree-reranked: rotated coordinates in the tree",
        Bounds::AtLeast(1));
  f.Int("rerank_candidates", &o.rerank_candidates,
        "kdtree-reranked: neighbours re-ranked by the full distance", Bounds::AtLeast(1));
  f.Int("leaf_size", &o.leaf_size, "kd-tree leaf size", Bounds::AtLeast(1));
}

// For each row of `queries` (m x d) the index of the nearest row of `points` (n x d,
// n >= 1); if `distances` is non-null it receives the m Euclidean distances.
// \throw pcofm::Error("points"/"queries", problem) on empty or mismatched inputs.
std::vector<int> NearestRows(const Eigen::MatrixXd& points, const Eigen::MatrixXd& queries,
                             const PointwiseMapOptions& options = {},
                             Eigen::VectorXd* distances = nullptr);

// A restriction of the search: vertices `sources` map only into `targets`.
struct SearchGroup {
  std::vector<int> sources;  // vertex indices on the source mesh
  std::vector<int> targets;  // candidate vertex indices on the target mesh (non-empty)
};

// T (#V_M entries) for C (k x k), source_basis (#V_M x >= k), target_basis (#V_N x >= k).
std::vector<int> FunctionalToPointwise(const Eigen::MatrixXd& C,
                                       const Eigen::MatrixXd& source_basis,
                                       const Eigen::MatrixXd& target_basis,
                                       const PointwiseMapOptions& options = {});
// Self-map: source = target = basis.
std::vector<int> FunctionalToPointwise(const Eigen::MatrixXd& C, const Eigen::MatrixXd& basis,
                                       const PointwiseMapOptions& options = {});
// Self-map with the search restricted per group. Vertices in no group are searched
// among all vertices if `unrestricted_rest`, else get -1. A vertex in several groups
// takes the last. \throw pcofm::Error("groups", problem) on out-of-range indices or
// an empty candidate set.
std::vector<int> FunctionalToPointwise(const Eigen::MatrixXd& C, const Eigen::MatrixXd& basis,
                                       const std::vector<SearchGroup>& groups,
                                       bool unrestricted_rest = true,
                                       const PointwiseMapOptions& options = {});

// C (k x k; k = source_basis.cols() unless k > 0 is given) from the preimage map S
// (#V_N entries in [0, #V_M)); target_weights: #V_N.
// \throw pcofm::Error("map", problem) on a wrong size or an index out of range.
Eigen::MatrixXd PointwiseToFunctional(const std::vector<int>& preimage,
                                      const Eigen::MatrixXd& source_basis,
                                      const Eigen::MatrixXd& target_basis,
                                      const Eigen::VectorXd& target_weights, int k = 0);
// Self-map.
Eigen::MatrixXd PointwiseToFunctional(const std::vector<int>& preimage,
                                      const Eigen::MatrixXd& basis, const Eigen::VectorXd& weights,
                                      int k = 0);

}  // namespace pcofm
