// pcofm/fmap/convert_map.h - Algorithm 1, step 3.1: T <- ConvertMap(C2).
//
// ConvertMap: the functional map C (k x k) becomes a vertex map by nearest
// neighbours in the spectral embedding, T(y) = argmin_z ||Phi_z - (Phi C^T)_y||
// (the convention of functional_map.h). Section 4.2: the search is limited to
// the symmetric part. The vertices of a reliable disk search only the partner
// disk (and back); a stationary disk searches itself; every other vertex (the
// torso) searches the vertices outside all disks. Without regions this is the
// plain conversion of Ovsjanikov et al.
//
// The search: candidates from a kd-tree on the first `tree_dims` coordinates,
// re-ranked by the full distance, then a descent along mesh edges while the full
// distance decreases. Exact kd-trees degrade to brute force in k = 100
// dimensions (seconds per 10^4 vertices); this is ~100x faster and agrees with
// brute force on all but a small fraction of vertices, where it returns a
// neighbour of the exact answer (tests/pipeline_test.cpp, ConvertMap.*: over 97% the
// same vertex as brute force on the animal, and every answer a local minimum of the
// full distance along mesh edges).
// The ZoomOut refinement of C2 before it is in zoomout.h.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "pcofm/geometry/eigenbasis.h"
#include "pcofm/symmetry/constraints.h"

namespace pcofm {

struct ConvertMapOptions {
  bool restrict_to_parts = true;
  int tree_dims = 12;   // kd-tree dimensions for the candidates
  int candidates = 24;  // candidates re-ranked by the full distance
  int num_threads = 1;
};

// C: k x k (k <= basis.k()); F: the mesh faces (#F x 3, for the descent);
// regions: the reliable disk pairs. Returns #V indices.
std::vector<int> ConvertMap(const Eigen::MatrixXd& C, const Eigenbasis& basis,
                            const Eigen::MatrixXi& F, const std::vector<RegionPair>& regions,
                            const ConvertMapOptions& options = {});

// The same map at the given vertices only: T[v] for v in `vertices` equals ConvertMap's
// (each vertex's search depends only on its own row and its region), every other
// entry is -1. with_images: also at the images T[v] of those vertices (T(T(v)) known
// for every v given), the search structures built once for both. Costs about the
// number of vertices converted / #V of ConvertMap, plus the search structures.
// \throw pcofm::Error("vertices", ...) for an index out of range.
std::vector<int> ConvertMapAt(const Eigen::MatrixXd& C, const Eigenbasis& basis,
                              const Eigen::MatrixXi& F, const std::vector<RegionPair>& regions,
                              const std::vector<int>& vertices, bool with_images = false,
                              const ConvertMapOptions& options = {});

}  // namespace pcofm
