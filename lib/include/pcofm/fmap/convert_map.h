// pcofm/fmap/convert_map.h - Algorithm 1, step 3.1: T <- ConvertMap(C2), and the
// spectral upsampling that refines C before it.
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
// neighbour of the exact answer (measured when it was written; no test compares it
// with brute force: tests/pipeline_test.cpp checks the maps it returns).
//
// SampledZoomOut (Melzi et al. 2019, on a vertex sample): from C0 (k0 x k0),
// repeat  T = NN(Phi_k C_k^T) on the samples;  C_{k+step} = argmin ||Phi_S C^T -
// Phi_{T(S)}||  (least squares on the sample rows)  until k = k_end. Cost is
// independent of #V beyond the samples.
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

struct SampledZoomOutOptions {
  int num_samples = 3000;  // vertices used (all if fewer); chosen deterministically
  int step = 5;
  unsigned seed = 1;
  int num_threads = 2;  // nearest-neighbour queries; the result does not depend on it
};

// C0: k0 x k0 with k0 <= k_end <= basis.k(). Returns k_end x k_end.
Eigen::MatrixXd SampledZoomOut(const Eigen::MatrixXd& C0, const Eigenbasis& basis, int k_end,
                               const SampledZoomOutOptions& options = {});

}  // namespace pcofm
