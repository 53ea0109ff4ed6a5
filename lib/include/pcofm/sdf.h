// pcofm/sdf.h - Shape Diameter Function (Shapira et al. 2008), via CGAL.
//
// CGAL::sdf_values casts `num_rays` rays in a cone of `cone_angle` opposite to
// each face normal and takes a robust mean of the hit distances: the local
// thickness of the volume. Face values are moved to vertices (area-weighted
// mean of the incident faces) and divided by their maximum, so the result is in
// [0, 1]: small on thin parts (fingers, legs), large on the body.
#pragma once

#include <Eigen/Core>

namespace pcofm {

struct SdfOptions {
  int num_rays = 25;
  double cone_angle = 2.0 * 3.14159265358979323846 / 3.0;
  bool postprocess = true;  // CGAL's bilateral smoothing of the face values
};

// V: #V x 3, F: #F x 3. Returns #V values in [0, 1].
Eigen::VectorXd ShapeDiameterFunction(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                                      const SdfOptions& options = {});

}  // namespace pcofm
