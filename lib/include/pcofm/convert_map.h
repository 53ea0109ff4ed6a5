// pcofm/convert_map.h - Algorithm 1, step 3.1: T <- ConvertMap(C2).
//
// The functional map C (k x k) becomes a vertex map by nearest neighbours in
// the spectral embedding (pointwise_map.h): T(y) = argmin_z ||Phi_z - (Phi C^T)_y||.
// Section 4.2: the search is limited to the symmetric part. The vertices of a
// reliable disk search only the partner disk (and back); a stationary disk
// searches itself; every other vertex (the torso) searches the vertices outside
// all disks. Without regions this is the plain conversion of Ovsjanikov et al.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "pcofm/constraints.h"
#include "pcofm/eigenbasis.h"
#include "pcofm/pointwise_map.h"

namespace pcofm {

struct ConvertMapOptions {
  bool restrict_to_parts = true;
  PointwiseMapOptions search;
};

// C: k x k (k <= basis.k()); regions: the reliable disk pairs. Returns #V indices.
std::vector<int> ConvertMap(const Eigen::MatrixXd& C, const Eigenbasis& basis,
                            const std::vector<RegionPair>& regions,
                            const ConvertMapOptions& options = {});

}  // namespace pcofm
