// Internal: fast nearest neighbours in a spectral embedding of a mesh.
//
// T(y) = argmin_{z in targets} ||Phi_z - q_y|| for many queries q_y, where Phi
// (#V x k) is an eigenbasis of the mesh and q_y = (Phi C^T)_y lies close to the
// embedded surface. Exact kd-tree search degenerates in k = 100 dimensions, so:
//   1. candidates: the `candidates` nearest targets in the first `tree_dims`
//      coordinates (a low-dimensional kd-tree, where kd-trees are fast);
//   2. re-rank the candidates by the full k-dimensional distance;
//   3. descend on the mesh graph: move to a neighbouring target while the full
//      distance decreases.
// The result is a local minimum of the full distance over the targets that is
// at least as good as the best candidate; on spectral embeddings it is almost
// always the global one (measured against brute force in the tests).
#pragma once

#include <memory>
#include <vector>

#include <Eigen/Core>

#include "geometry/edge_graph.h"

namespace pcofm::internal {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

struct SpectralSearchOptions {
  int tree_dims = 12;
  int candidates = 24;
  int num_threads = 1;
};

class SpectralSearch {
 public:
  // points: #V x k embedding (row y = Phi_y); F: #F x 3 faces of the mesh.
  SpectralSearch(RowMatrix points, const Eigen::MatrixXi& F,
                 const SpectralSearchOptions& options = {});

  // The search structure over one target set (vertex ids; empty = all): build it once
  // to query the same targets several times.
  class TargetIndex {
   public:
    TargetIndex();
    TargetIndex(TargetIndex&&) noexcept;
    TargetIndex& operator=(TargetIndex&&) noexcept;
    ~TargetIndex();

   private:
    friend class SpectralSearch;
    struct Impl;
    std::unique_ptr<Impl> impl_;
  };
  TargetIndex Index(const std::vector<int>& targets) const;
  // For each query row, the nearest of the index's targets.
  std::vector<int> Nearest(const RowMatrix& queries, const TargetIndex& index) const;
  // The same with an index built for this call.
  std::vector<int> Nearest(const RowMatrix& queries, const std::vector<int>& targets) const;

  const RowMatrix& points() const { return points_; }

 private:
  RowMatrix points_;
  internal::EdgeGraph graph_;  // mesh edges (no lengths), for the descent
  SpectralSearchOptions options_;
};

}  // namespace pcofm::internal
