// pcofm/symmetry/constraints.h - Algorithm 1, steps 1.3 and 2.2: C A = B <- BuildConstraints.
//
// Linear constraints on the functional map C (k x k) are pairs of coefficient
// columns (a, b) with C a ~ b: a function f and the function f o T^{-1} it must
// map to, both projected onto the eigenbasis (a = Phi^T diag(w) f).
//
// Descriptor preservation (HKS, WKS): the descriptors are symmetric, f o T = f,
// so a = b = the projected descriptor. Each column is scaled to unit norm.
//
// Regional constraints (Section 4.1.3): for a symmetric pair (s, s'), geodesic
// disks of the same radius around s and s'. The radius grows (in steps of
// radius_step x D, D the maximum geodesic distance) while the mean SDF over both
// disks stays below eps_SDF, so that a disk covers a limb but not the body; it
// never reaches half of d(s, s'), so the two disks stay apart. eps_SDF is the
// smallest SDF value of the thickest of four k-means clusters of the SDF
// ("the body", SdfThreshold). Each disk is cut into num_strips rings of equal
// radial width; the indicator of ring r around s must map to ring r around s',
// and back (both directions give columns). A stationary point v gives rings
// around v that map to themselves. Every pair of columns is scaled by one factor
// so that the source column has unit norm.
//
// Inputs: distance fields are #V vectors of geodesic distance from a point (mesh
// units); the basis is the one C is expressed in.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "pcofm/geometry/eigenbasis.h"
#include "pcofm/option_fields.h"

namespace pcofm {

struct SdfThresholdOptions {
  int clusters = 4;
  int iterations = 100;
};

template <class Fields>  // pcofm/option_fields.h
void DeclareFields(Fields& f, SdfThresholdOptions& o) {
  f.Int("clusters", &o.clusters, "k-means clusters of the SDF (4)", Bounds::Between(1, 1000));
  f.Int("iterations", &o.iterations, "k-means iterations at most", Bounds::AtLeast(1));
}

// eps_SDF: 1-D k-means of the SDF values (#V, in [0, 1]) into `clusters`
// clusters (initialised at evenly spaced quantiles); the minimum value of the
// cluster with the largest centre.
double SdfThreshold(const Eigen::VectorXd& sdf, const SdfThresholdOptions& options = {});

struct Region {
  int center = -1;
  double radius = 0;             // mesh units
  std::vector<int> vertices;     // distance < radius, ascending index
  std::vector<double> distance;  // distance of each of `vertices` from the center
};

// A pair of regions that the symmetry swaps (source == target region center
// for a stationary point).
struct RegionPair {
  Region source, target;
};

struct RegionGrowingOptions {
  double min_radius = 0.02;    // x D; a disk is never smaller
  double max_radius = 0.25;    // x D
  double radius_step = 0.005;  // x D
  bool use_sdf = true;         // grow while mean SDF < eps_SDF; false: always max_radius
};

template <class Fields>  // pcofm/option_fields.h
void DeclareFields(Fields& f, RegionGrowingOptions& o) {
  f.Double("min_radius", &o.min_radius, "smallest disk radius / max geodesic",
           Bounds::Between(0, 1));
  f.Double("max_radius", &o.max_radius, "largest disk radius / max geodesic",
           Bounds::Between(0, 1));
  f.Double("radius_step", &o.radius_step, "disk growth step / max geodesic", Bounds::Above(0, 1));
  f.Bool("use_sdf", &o.use_sdf, "grow disks while mean SDF < eps_SDF");
}

// Grows the disks of one pair. d_source, d_target: #V distance fields from the
// two centres (for a stationary point pass the same field twice).
RegionPair GrowRegionPair(int source, int target, const Eigen::VectorXd& d_source,
                          const Eigen::VectorXd& d_target, const Eigen::VectorXd& sdf,
                          double eps_sdf, double max_geodesic_distance,
                          const RegionGrowingOptions& options = {});

// Fixed-radius disks (for the voted pairs P2: "a small geodesic disk per point").
RegionPair FixedRegionPair(int source, int target, const Eigen::VectorXd& d_source,
                           const Eigen::VectorXd& d_target, double radius);

struct ConstraintColumns {
  Eigen::MatrixXd A;  // k x q
  Eigen::MatrixXd B;  // k x q
  void Append(const ConstraintColumns& other);
  int size() const { return static_cast<int>(A.cols()); }
};

// HKS/WKS preservation: descriptors #V x m -> k x m columns with A = B.
ConstraintColumns DescriptorConstraints(const Eigenbasis& basis,
                                        const Eigen::MatrixXd& descriptors);

// Ring indicators of every region pair, both directions (a stationary region
// gives one direction): 2 * num_strips columns per pair.
ConstraintColumns RegionalConstraints(const Eigenbasis& basis,
                                      const std::vector<RegionPair>& regions, int num_strips = 4);

}  // namespace pcofm
