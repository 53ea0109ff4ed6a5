// pcofm/geometry/sdf.h - Shape Diameter Function (Shapira et al. 2008), via CGAL.
//
// For a face, CGAL casts `num_rays` rays in a cone of `cone_angle` opposite to its
// (outward) normal and takes a robust mean of the hit distances: the local
// thickness of the volume. The result is per vertex, divided by its maximum, so
// it is in [0, 1]: small on thin parts (fingers, legs), large on the body.
//
// Two modes:
//  - Every face (max_samples = 0 or >= #F): exactly CGAL::sdf_values with
//    postprocess (faces without a hit filled from neighbours, bilateral
//    smoothing), undone from CGAL's [0, 1] min-max map and moved to vertices by
//    the area-weighted mean of the incident faces. CGAL's own ray casting is run
//    on chunks of faces over up to 2 threads (one shared AABB tree).
//  - Sampled (the default): rays are cast from about max_samples faces spread
//    evenly over the surface (one per cell of a uniform grid on the face
//    centroids). Each vertex takes the value of its nearest sample along mesh
//    edges (multi-source Dijkstra, so values never leak across a thin gap between
//    two fingers), then `smoothing_iterations` rounds of neighbour averaging
//    replace CGAL's bilateral filter. On TOSCA michael0 (105k faces) the defaults
//    (2000 samples, 10 rays) take 0.21 s of CPU against 17.7 s for CGAL's 25 rays
//    on every face, with correlation 0.94 and mean absolute difference 0.046 to it;
//    the pipeline's threshold eps_SDF moves from CGAL's 0.667 to 0.631, and the
//    TOSCA and SCAPE rates are those of 4000 samples, shape by shape (docs/geometry.md).
// Results do not depend on the thread count.
//
// Faces are oriented consistently and outward first (see ToCgalMesh); the mesh
// must be edge-manifold. Rays that hit nothing leave a face without a value.
#pragma once

#include <Eigen/Core>
#include "pcofm/option_fields.h"

namespace pcofm {

struct SdfOptions {
  int num_rays = 10;  // CGAL's default is 25
  double cone_angle = 2.0 * 3.14159265358979323846 / 3.0;
  bool postprocess = true;        // every-face mode: CGAL's bilateral smoothing
  int max_samples = 2000;         // faces that cast rays; 0 = every face (CGAL's sdf_values)
  int smoothing_iterations = 10;  // sampled mode: rounds of neighbour averaging
  // No ray hits the surface (a flat sheet, or an open one that faces nothing): return
  // zeros instead of throwing. Not a declared option: DetectSymmetry sets it, and then
  // grows its regions without the SDF bound (PreparedShape::sdf_defined).
  bool zero_without_hits = false;
};

template <class Fields>  // pcofm/option_fields.h
void DeclareFields(Fields& f, SdfOptions& o) {
  f.Int("num_rays", &o.num_rays, "SDF rays per face", Bounds::Between(1, 10000));
  f.Double("cone_angle", &o.cone_angle, "SDF cone angle (radians)",
           Bounds::Above(0, 3.14159265358979323846));
  f.Bool("postprocess", &o.postprocess, "every-face mode: CGAL's bilateral smoothing");
  f.Int("max_samples", &o.max_samples, "faces that cast rays (0: every face)", Bounds::AtLeast(0));
  f.Int("smoothing_iterations", &o.smoothing_iterations,
        "sampled mode: rounds of neighbour averaging", Bounds::AtLeast(0));
}

// V: #V x 3, F: #F x 3. Returns #V values in [0, 1], maximum 1 (all 0 if no ray hits
// and zero_without_hits).
// \throw pcofm::Error("num_rays" / "cone_angle" / "max_samples" / ..., problem) for bad
// options, ("F", problem) for a mesh CGAL cannot take, ("sdf", problem) if no ray hits
// (unless zero_without_hits).
Eigen::VectorXd ShapeDiameterFunction(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                                      const SdfOptions& options = {});

}  // namespace pcofm
