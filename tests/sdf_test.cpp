#include "pcofm/geometry/sdf.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <vector>

#include <Eigen/Geometry>

#include "pcofm/error.h"
#include "pcofm/mesh/mesh_validation.h"
#include "pcofm/tools/shapes.h"
#include "support/test_shapes.h"

namespace pcofm {
namespace {

// A sphere stretched along x into a body thick at x < 0 (radius 1) and thin at
// x > 0 (radius 0.3).
Mesh Club() {
  Mesh m = MakeIcosphere(3, 1.0);
  for (int v = 0; v < m.num_vertices(); ++v) {
    const double x = m.V(v, 0);
    const double radius = 0.65 - 0.35 * std::tanh(3.0 * x);
    m.V(v, 0) = 3.0 * x;
    m.V(v, 1) *= radius;
    m.V(v, 2) *= radius;
  }
  return m;
}

// Mean SDF at x < -1.5 (the club's thick end) and at x > 1.5 (its thin end), with
// the vertex counts behind them.
struct EndMeans {
  double thick = 0, thin = 0;
  int n_thick = 0, n_thin = 0;
};

EndMeans MeansAtTheEnds(const Mesh& m, const Eigen::VectorXd& sdf) {
  EndMeans e;
  for (int v = 0; v < m.num_vertices(); ++v) {
    if (m.V(v, 0) < -1.5) e.thick += sdf(v), ++e.n_thick;
    if (m.V(v, 0) > 1.5) e.thin += sdf(v), ++e.n_thin;
  }
  if (e.n_thick > 0) e.thick /= e.n_thick;
  if (e.n_thin > 0) e.thin /= e.n_thin;
  return e;
}

TEST(ShapeDiameterFunction, ThickerPartHasLargerSdf) {
  const Mesh m = Club();
  const Eigen::VectorXd sdf = ShapeDiameterFunction(m.V, m.F);
  ASSERT_EQ(sdf.size(), m.num_vertices());
  EXPECT_NEAR(sdf.maxCoeff(), 1.0, 1e-15);
  EXPECT_GE(sdf.minCoeff(), 0.0);
  const EndMeans e = MeansAtTheEnds(m, sdf);
  ASSERT_GT(e.n_thick, 10);
  ASSERT_GT(e.n_thin, 10);
  // Diameters 2 and 0.6: the ratio of the means is well above 2.
  EXPECT_GT(e.thick, 2.0 * e.thin);
}

TEST(ShapeDiameterFunction, SampledModeKeepsThickAndThinApart) {
  // Rays from 300 of the 1280 faces only, the rest filled along edges.
  const Mesh m = Club();
  SdfOptions o;
  o.max_samples = 300;
  const Eigen::VectorXd sdf = ShapeDiameterFunction(m.V, m.F, o);
  o.max_samples = 0;
  const Eigen::VectorXd full = ShapeDiameterFunction(m.V, m.F, o);
  EXPECT_NEAR(sdf.maxCoeff(), 1.0, 1e-15);
  double thick = 0, thin = 0;
  int n_thick = 0, n_thin = 0;
  for (int v = 0; v < m.num_vertices(); ++v) {
    if (m.V(v, 0) < -1.5) thick += sdf(v), ++n_thick;
    if (m.V(v, 0) > 1.5) thin += sdf(v), ++n_thin;
  }
  EXPECT_GT(thick / n_thick, 2.0 * thin / n_thin);
  const Eigen::VectorXd a = sdf.array() - sdf.mean(), b = full.array() - full.mean();
  EXPECT_GT(a.dot(b) / (a.norm() * b.norm()), 0.9);
  setenv("PCOFM_THREADS", "1", 1);
  o.max_samples = 300;
  EXPECT_EQ(ShapeDiameterFunction(m.V, m.F, o), sdf);
  unsetenv("PCOFM_THREADS");
}

TEST(ShapeDiameterFunction, NearlyConstantOnASphere) {
  const Mesh m = MakeIcosphere(3, 2.0);
  const Eigen::VectorXd sdf = ShapeDiameterFunction(m.V, m.F);
  EXPECT_GT(sdf.minCoeff(), 0.95);
}

TEST(ShapeDiameterFunction, InvariantToScaleTranslationAndOrientation) {
  const Mesh m = Club();
  Mesh moved = m;
  moved.V = ((0.4 * m.V).rowwise() + Eigen::RowVector3d(1, 2, 3)).eval();
  // Faces flipped inward: the orientation is repaired (outward) first.
  for (int t = 0; t < moved.num_faces(); ++t) std::swap(moved.F(t, 1), moved.F(t, 2));
  const Eigen::VectorXd a = ShapeDiameterFunction(m.V, m.F);
  EXPECT_LT((a - ShapeDiameterFunction(moved.V, moved.F)).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(ShapeDiameterFunction, OpenMeshesAreTurnedOutwardsToo) {
  // The club with its thin end cut open: an open surface, which no closed-volume rule
  // orients. Its faces all turned, or every other one, are repaired to the same
  // orientation (outward about the centroid), so the SDF does not change.
  Mesh cut = Club();
  std::vector<int> keep;
  for (int t = 0; t < cut.num_faces(); ++t) {
    bool far = true;
    for (int c = 0; c < 3; ++c) far = far && cut.V(cut.F(t, c), 0) > 2.4;
    if (!far) keep.push_back(t);
  }
  ASSERT_LT(static_cast<int>(keep.size()), cut.num_faces());
  Eigen::MatrixXi F(static_cast<Eigen::Index>(keep.size()), 3);
  for (size_t i = 0; i < keep.size(); ++i) F.row(static_cast<Eigen::Index>(i)) = cut.F.row(keep[i]);
  cut.F = F;
  const Mesh open = CleanMesh(cut, "cut").mesh;  // drops the vertices of the cap
  Mesh all = open, every_other = open;
  for (int t = 0; t < open.num_faces(); ++t) {
    std::swap(all.F(t, 1), all.F(t, 2));
    if (t % 2 == 1) std::swap(every_other.F(t, 1), every_other.F(t, 2));
  }
  const Eigen::VectorXd a = ShapeDiameterFunction(open.V, open.F);
  EXPECT_LT((a - ShapeDiameterFunction(all.V, all.F)).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((a - ShapeDiameterFunction(every_other.V, every_other.F)).cwiseAbs().maxCoeff(), 1e-9);
  // Outward normals matter: the open club is still thick at x < 0 and thin at x > 0.
  const EndMeans e = MeansAtTheEnds(open, a);
  ASSERT_GT(e.n_thin, 10);
  EXPECT_GT(e.thick, 2.0 * e.thin);
}

TEST(ShapeDiameterFunction, NearlyInvariantToRotation) {
  // CGAL builds each face's ray cone in a frame tied to the coordinate axes, so a
  // rotation changes which directions are sampled: 25 rays leave a sampling
  // noise of about 1.5% (mean), 7% (max) here (with 10 rays: 2%, 22%).
  const Mesh m = Club();
  Mesh moved = m;
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(1.1, Eigen::Vector3d(0.3, -1, 2).normalized()).toRotationMatrix();
  moved.V = m.V * R.transpose();
  SdfOptions o;
  o.num_rays = 25;
  const Eigen::VectorXd a = ShapeDiameterFunction(m.V, m.F, o);
  const Eigen::VectorXd b = ShapeDiameterFunction(moved.V, moved.F, o);
  EXPECT_LT((a - b).cwiseAbs().mean(), 0.03);
  EXPECT_LT((a - b).cwiseAbs().maxCoeff(), 0.15);
}

TEST(ShapeDiameterFunction, ThreadCountDoesNotMatter) {
  const Mesh m = Club();
  setenv("PCOFM_THREADS", "1", 1);
  const Eigen::VectorXd a = ShapeDiameterFunction(m.V, m.F);
  setenv("PCOFM_THREADS", "2", 1);
  const Eigen::VectorXd b = ShapeDiameterFunction(m.V, m.F);
  unsetenv("PCOFM_THREADS");
  EXPECT_EQ(a, b);
}

// A flat sheet has no thickness: no ray hits it. By default that is an error; with
// zero_without_hits (what DetectSymmetry asks for) the SDF is zero, in both modes.
TEST(ShapeDiameterFunction, FlatSheetHasNoHits) {
  const Mesh m = testing::PlanarGrid(30);
  EXPECT_THROW(ShapeDiameterFunction(m.V, m.F), Error);
  SdfOptions o;
  o.zero_without_hits = true;
  for (int samples : {0, 200}) {
    o.max_samples = samples;
    const Eigen::VectorXd s = ShapeDiameterFunction(m.V, m.F, o);
    ASSERT_EQ(s.size(), m.num_vertices());
    EXPECT_EQ(s.cwiseAbs().maxCoeff(), 0.0) << "max_samples " << samples;
  }
  // A closed surface is unaffected by the flag.
  const Mesh sphere = MakeIcosphere(2);
  EXPECT_EQ(ShapeDiameterFunction(sphere.V, sphere.F, o).maxCoeff(), 1.0);
}

TEST(ShapeDiameterFunction, RejectsBadOptionsAndMeshes) {
  const Mesh m = MakeIcosphere(1);
  SdfOptions o;
  o.num_rays = 0;
  EXPECT_THROW(ShapeDiameterFunction(m.V, m.F, o), Error);
  o.num_rays = 25;
  o.cone_angle = 4.0;
  EXPECT_THROW(ShapeDiameterFunction(m.V, m.F, o), Error);
  o.cone_angle = 1.0;
  o.max_samples = -1;
  EXPECT_THROW(ShapeDiameterFunction(m.V, m.F, o), Error);
  // An edge with three faces.
  Eigen::MatrixXd V(5, 3);
  V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1;
  Eigen::MatrixXi F(3, 3);
  F << 0, 1, 2, 0, 1, 3, 0, 1, 4;
  EXPECT_THROW(ShapeDiameterFunction(V, F), Error);
}

}  // namespace
}  // namespace pcofm
