#include "pcofm/geometry/agd.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

#include "pcofm/error.h"
#include "support/test_shapes.h"

namespace pcofm {
namespace {

TEST(AverageGeodesicDistance, MaximalAtTheTipsOfAnEllipsoid) {
  // Semi-axes 3, 1, 1: AGD peaks at the two tips (x = +-3) and is smallest on
  // the waist x = 0.
  const Mesh m = testing::Ellipsoid(3, 3.0, 1.0, 1.0);
  AgdOptions o;
  o.num_sources = 40;
  const AgdResult r = AverageGeodesicDistance(m.V, m.F, o);
  Eigen::Index top, bottom;
  EXPECT_NEAR(r.agd.maxCoeff(&top), 1.0, 1e-15);
  r.agd.minCoeff(&bottom);
  EXPECT_GT(std::abs(m.V(top, 0)), 2.95);
  EXPECT_LT(std::abs(m.V(bottom, 0)), 0.75);
  // Both tips are (near) maxima.
  const int tip_plus = testing::NearestVertex(m, 3, 0, 0),
            tip_minus = testing::NearestVertex(m, -3, 0, 0);
  EXPECT_GT(r.agd(tip_plus), 0.97);
  EXPECT_GT(r.agd(tip_minus), 0.97);
  // AGD grows with |x| along the surface: compare waist, shoulder and tip.
  const int shoulder = testing::NearestVertex(m, 2.0, 0.75, 0);
  EXPECT_LT(r.agd(bottom), r.agd(shoulder));
  EXPECT_LT(r.agd(shoulder), r.agd(tip_plus));
  // The diameter estimate: tip to tip is half the meridian ellipse's perimeter,
  // pi (3 (a + b) - sqrt((3a + b)(a + 3b))) / 2 = 6.68 on the smooth ellipsoid;
  // the inscribed mesh has no vertex at the tips (x = +-2.95 at most) and its
  // Dijkstra paths run longer than geodesics.
  EXPECT_GT(r.max_geodesic_distance, 6.3);
  EXPECT_LT(r.max_geodesic_distance, 7.3);
}

TEST(AverageGeodesicDistance, KeepsSourcesAndDistances) {
  const Mesh m = testing::MirrorSymmetricBlob(3);
  AgdOptions o;
  o.num_sources = 30;
  o.normalize = false;
  const AgdResult r = AverageGeodesicDistance(m.V, m.F, o);
  ASSERT_EQ(r.sources.size(), 30u);
  ASSERT_EQ(r.source_distances.rows(), m.num_vertices());
  ASSERT_EQ(r.source_distances.cols(), 30);
  for (int j = 0; j < 30; ++j) EXPECT_EQ(r.source_distances(r.sources[j], j), 0.0f);
  EXPECT_FLOAT_EQ(r.max_geodesic_distance, r.source_distances.maxCoeff());
  // Unnormalised AGD is the row mean of the distance columns.
  const Eigen::VectorXd mean = r.source_distances.cast<double>().rowwise().mean();
  EXPECT_LT((r.agd - mean).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(AverageGeodesicDistance, MethodsAgainstExact) {
  // Same sources for every method; on this coarse stretched mesh the heat AGD is
  // within 0.03 of the exact one (measured 0.017), Dijkstra's within 0.25
  // (measured 0.18: edge paths zig-zag across the stretched triangles).
  const Mesh m = testing::Ellipsoid(3, 3.0, 1.0, 1.0);
  AgdOptions o;
  o.num_sources = 20;
  const AgdResult d = AverageGeodesicDistance(m.V, m.F, o);
  o.method = GeodesicMethod::kHeat;
  const AgdResult h = AverageGeodesicDistance(m.V, m.F, o);
  o.method = GeodesicMethod::kExact;
  const AgdResult e = AverageGeodesicDistance(m.V, m.F, o);
  EXPECT_EQ(d.sources, h.sources);
  EXPECT_EQ(d.sources, e.sources);
  EXPECT_LT((h.agd - e.agd).cwiseAbs().maxCoeff(), 0.03);
  EXPECT_LT((d.agd - e.agd).cwiseAbs().maxCoeff(), 0.25);
  EXPECT_GE(d.max_geodesic_distance, e.max_geodesic_distance - 1e-6);
}

TEST(AverageGeodesicDistance, ThreadCountDoesNotMatter) {
  const Mesh m = testing::MirrorSymmetricBlob(3);
  setenv("PCOFM_THREADS", "1", 1);
  const AgdResult a = AverageGeodesicDistance(m.V, m.F);
  setenv("PCOFM_THREADS", "2", 1);
  const AgdResult b = AverageGeodesicDistance(m.V, m.F);
  unsetenv("PCOFM_THREADS");
  EXPECT_EQ(a.sources, b.sources);
  EXPECT_EQ(a.agd, b.agd);
  EXPECT_EQ(a.source_distances, b.source_distances);
}

TEST(AverageGeodesicDistance, RejectsBadCounts) {
  const Mesh m = testing::Ellipsoid(1, 2, 1, 1);
  AgdOptions o;
  o.num_sources = 0;
  EXPECT_THROW(AverageGeodesicDistance(m.V, m.F, o), Error);
  o.num_sources = m.num_vertices() + 1;
  EXPECT_THROW(AverageGeodesicDistance(m.V, m.F, o), Error);
}

}  // namespace
}  // namespace pcofm
