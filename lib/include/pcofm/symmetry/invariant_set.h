// pcofm/symmetry/invariant_set.h - Algorithm 1, step 1.1: V <- ExtractSet(M, AGD).
//
// A symmetry-invariant set is a point set V with T(V) = V for the symmetry T.
// The extremities of a shape (finger tips, feet, head, tail) are such a set, and
// they are the local maxima of the Average Geodesic Distance at a coarse scale.
// Section 4.1.1 and Fig. 4 of the paper:
//   1. take `num_samples` geodesic farthest-point samples, starting at the
//      global AGD maximum (the paper: 9; pcofm: 24, a cap, not the size: steps 2
//      and 3 decide how many extremities survive, and the rest is the same set on
//      TOSCA and SCAPE, docs/pipeline.md);
//   2. move every sample to the AGD maximum inside the geodesic ball of radius
//      radius_factor (0.2) x the maximum geodesic distance around it, and repeat
//      until it stops moving;
//   3. a sample whose ball holds another sample with an AGD value not smaller
//      than its own is pruned (the two would climb to the same extremity).
// Balls are measured along mesh edges (a slight overestimate of the geodesic).
//
// Inputs: V #V x 3, F #F x 3, agd #V, max_geodesic_distance (the diameter, same
// units as V). Output: the surviving points (ascending AGD rank: points[0] has the
// largest AGD), plus the initial samples and each sample's path for inspection.
#pragma once

#include <vector>

#include <Eigen/Core>
#include "pcofm/option_fields.h"

namespace pcofm {

struct InvariantSetOptions {
  int num_samples = 24;
  double radius_factor = 0.2;  // ball radius / max geodesic distance
  int max_iterations = 100;    // climbing steps per sample (a safety bound)
};

template <class Fields>  // pcofm/option_fields.h
void DeclareFields(Fields& f, InvariantSetOptions& o) {
  f.Int("num_samples", &o.num_samples, "farthest-point samples that climb (the paper: 9)",
        Bounds::Between(1, 1000));
  f.Double("radius_factor", &o.radius_factor, "climbing ball radius / max geodesic (0.2)",
           Bounds::Above(0, 1));
  f.Int("max_iterations", &o.max_iterations, "climbing steps bound", Bounds::AtLeast(1));
}

struct InvariantSet {
  std::vector<int> points;              // the set V, sorted by decreasing AGD
  std::vector<int> samples;             // the initial farthest-point samples
  std::vector<std::vector<int>> paths;  // per sample: the vertices it visited
  std::vector<bool> pruned;             // per sample
};

InvariantSet ExtractInvariantSet(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                                 const Eigen::VectorXd& agd, double max_geodesic_distance,
                                 const InvariantSetOptions& options = {});

}  // namespace pcofm
