#include "pcofm/geometry/geodesics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <set>

#include "pcofm/error.h"
#include "pcofm/tools/shapes.h"
#include "support/test_shapes.h"

namespace pcofm {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

Eigen::VectorXd GreatCircle(const Mesh& m, int source, double r) {
  const Eigen::Vector3d s = m.V.row(source).normalized();
  Eigen::VectorXd d(m.num_vertices());
  for (int i = 0; i < m.num_vertices(); ++i)
    d(i) = r * std::acos(std::clamp(m.V.row(i).normalized().dot(s), -1.0, 1.0));
  return d;
}

double MeanAbs(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return (a - b).cwiseAbs().mean();
}

// Sets PCOFM_THREADS for the lifetime of the object.
class ScopedThreads {
 public:
  explicit ScopedThreads(int n) { setenv("PCOFM_THREADS", std::to_string(n).c_str(), 1); }
  ~ScopedThreads() { unsetenv("PCOFM_THREADS"); }
};

TEST(Geodesics, SphereAgainstGreatCircle) {
  // Level-4 icosphere, radius 2: distances up to 2 pi = 6.28. Measured mean
  // errors: exact 0.002, heat 0.02, Dijkstra 0.24 (edge paths zig-zag).
  const double r = 2.0;
  const Mesh m = MakeIcosphere(4, r);
  const int src = 7;
  const Eigen::VectorXd gc = GreatCircle(m, src, r);
  const Eigen::VectorXd exact = ExactGeodesicDistances(m.V, m.F, {src}).col(0);
  const Eigen::VectorXd heat = HeatGeodesicDistance(m.V, m.F, {src});
  const Eigen::VectorXd dijkstra = DijkstraDistances(m.V, m.F, {src});
  EXPECT_LT(MeanAbs(exact, gc), 0.005);
  EXPECT_LT((exact - gc).cwiseAbs().maxCoeff(), 0.01);
  EXPECT_LT(MeanAbs(heat, gc), 0.05);
  EXPECT_LT((heat - gc).cwiseAbs().maxCoeff(), 0.1);
  EXPECT_LT(MeanAbs(dijkstra, gc), 0.4);
  // An edge path is a path on the surface: Dijkstra is an upper bound of exact.
  EXPECT_GE((dijkstra - exact).minCoeff(), -1e-9);
  EXPECT_GT(MeanAbs(dijkstra, exact), 5 * MeanAbs(heat, exact));
  EXPECT_EQ(exact(src), 0.0);
  EXPECT_EQ(heat(src), 0.0);
  EXPECT_EQ(dijkstra(src), 0.0);
}

TEST(Geodesics, HeatWithinToleranceOfExact) {
  // On the deformed blob the default heat method is within 2% (mean) and 6%
  // (max) of the exact distance, relative to the largest distance.
  const Mesh m = testing::MirrorSymmetricBlob(3);
  for (int src : {0, 101, 400}) {
    const Eigen::VectorXd exact = ExactGeodesicDistances(m.V, m.F, {src}).col(0);
    const Eigen::VectorXd heat = HeatGeodesicDistance(m.V, m.F, {src});
    const double scale = exact.maxCoeff();
    EXPECT_LT(MeanAbs(heat, exact), 0.02 * scale) << src;
    EXPECT_LT((heat - exact).cwiseAbs().maxCoeff(), 0.06 * scale) << src;
  }
}

TEST(Geodesics, IntrinsicDelaunayAtLeastAsAccurateOnBadMesh) {
  // A sheared planar grid split along the long diagonals: every interior edge
  // has two opposite angles of 153 degrees. The domain is convex, so the exact
  // geodesic distance is the Euclidean one.
  Mesh m = testing::PlanarGrid(25);
  for (int v = 0; v < m.num_vertices(); ++v) {
    const double x = m.V(v, 0), y = m.V(v, 1);
    m.V(v, 0) = x + 2.0 * y;
  }
  // Re-split each quad along the long diagonal (b, c) -> (a, d) is long here.
  const int n = 25;
  int f = 0;
  for (int j = 0; j + 1 < n; ++j)
    for (int i = 0; i + 1 < n; ++i) {
      const int a = j * n + i, b = a + 1, c = a + n, d = c + 1;
      m.F.row(f++) << a, b, d;
      m.F.row(f++) << a, d, c;
    }
  const int src = testing::NearestVertex(m, 1.5, 0.5, 0);
  Eigen::VectorXd euclid(m.num_vertices());
  for (int v = 0; v < m.num_vertices(); ++v) euclid(v) = (m.V.row(v) - m.V.row(src)).norm();
  HeatGeodesicsOptions direct, idt;
  direct.intrinsic_delaunay = false;
  idt.intrinsic_delaunay = true;
  const HeatGeodesics solver(m.V, m.F, idt);
  EXPECT_GT(solver.num_flips(), 0);
  const double err_direct = MeanAbs(HeatGeodesicDistance(m.V, m.F, {src}, direct), euclid);
  const double err_idt = MeanAbs(solver.Distance({src}), euclid);
  EXPECT_LE(err_idt, err_direct);
  EXPECT_LT(err_idt, 0.02 * euclid.maxCoeff());
  // A Delaunay mesh needs no flip.
  EXPECT_EQ(HeatGeodesics(testing::PlanarGrid(5).V, testing::PlanarGrid(5).F).num_flips(), 0);
}

TEST(Geodesics, CgalBackendAgrees) {
  const Mesh m = MakeIcosphere(3, 1.0);
  HeatGeodesicsOptions cgal;
  cgal.backend = HeatBackend::kCgal;
  const Eigen::VectorXd a = HeatGeodesicDistance(m.V, m.F, {5});
  const Eigen::VectorXd b = HeatGeodesicDistance(m.V, m.F, {5}, cgal);
  // Different time steps (RMS vs mean edge length), nearly equal on this mesh.
  EXPECT_LT(MeanAbs(a, b), 0.01);
  cgal.time_factor = 2.0;
  EXPECT_THROW(HeatGeodesics(m.V, m.F, cgal), Error);
}

TEST(Geodesics, DistanceMatrixIsBatchAndThreadIndependent) {
  const Mesh m = testing::MirrorSymmetricBlob(3);
  const HeatGeodesics solver(m.V, m.F);
  std::vector<int> sources;
  for (int s = 0; s < 37; ++s) sources.push_back((s * 97) % m.num_vertices());
  Eigen::MatrixXd one, two;
  {
    ScopedThreads t(1);
    one = solver.DistanceMatrix(sources);
  }
  {
    ScopedThreads t(2);
    two = solver.DistanceMatrix(sources);
  }
  EXPECT_EQ(one, two);
  ASSERT_EQ(one.cols(), 37);
  for (int j : {0, 16, 36}) {
    const Eigen::VectorXd single = solver.Distance({sources[j]});
    EXPECT_LT((one.col(j) - single).cwiseAbs().maxCoeff(), 1e-9) << j;
  }
  EXPECT_EQ(solver.DistanceMatrix({}).cols(), 0);
}

TEST(Geodesics, MultipleSourcesGiveTheNearest) {
  const Mesh m = MakeIcosphere(3, 1.0);
  const Eigen::VectorXd a = DijkstraDistances(m.V, m.F, {3}), b = DijkstraDistances(m.V, m.F, {77});
  EXPECT_EQ(DijkstraDistances(m.V, m.F, {3, 77}), a.cwiseMin(b));
  const HeatGeodesics solver(m.V, m.F);
  const Eigen::VectorXd both = solver.Distance({3, 77});
  const Eigen::VectorXd nearest = solver.Distance({3}).cwiseMin(solver.Distance({77}));
  // Less accurate than one source (the shift of phi is shared): 5% of the radius.
  EXPECT_LT(MeanAbs(both, nearest), 0.05);
}

TEST(Geodesics, ExactThroughANonManifoldVertex) {
  // Two unit right-corner tetrahedra sharing only vertex 3 (a pinch).
  Eigen::MatrixXd V(7, 3);
  V << 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, -1, 0, 0, 0, -1, 0, 0, 0, -1;
  Eigen::MatrixXi F(8, 3);
  F << 0, 1, 2, 3, 1, 0, 3, 2, 1, 3, 0, 2,  // first tetrahedron (0, 1, 2, 3)
      3, 4, 5, 3, 5, 6, 3, 6, 4, 4, 6, 5;   // second one (3, 4, 5, 6)
  const Eigen::MatrixXd D = ExactGeodesicDistances(V, F, {0, 3});
  EXPECT_NEAR(D(3, 0), 1.0, 1e-12);
  EXPECT_NEAR(D(4, 0), 2.0, 1e-12);  // 0 -> 3 -> 4 along the axes
  EXPECT_NEAR(D(6, 1), 1.0, 1e-12);
  EXPECT_NEAR(D(1, 0), std::sqrt(2.0), 1e-12);
}

TEST(Geodesics, OrientationDoesNotMatter) {
  const Mesh m = MakeIcosphere(2, 1.0);
  Mesh flipped = m;
  for (int t = 0; t < m.num_faces(); t += 3) std::swap(flipped.F(t, 1), flipped.F(t, 2));
  const Eigen::MatrixXd a = ExactGeodesicDistances(m.V, m.F, {4});
  const Eigen::MatrixXd b = ExactGeodesicDistances(flipped.V, flipped.F, {4});
  EXPECT_LT((a - b).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((HeatGeodesicDistance(m.V, m.F, {4}) - HeatGeodesicDistance(flipped.V, flipped.F, {4}))
                .cwiseAbs()
                .maxCoeff(),
            1e-9);
}

TEST(Geodesics, OtherComponentsAreUnreachable) {
  const Mesh a = MakeIcosphere(1, 1.0);
  Mesh two;
  two.V.resize(2 * a.num_vertices(), 3);
  two.V << a.V, (a.V.rowwise() + Eigen::RowVector3d(5, 0, 0));
  two.F.resize(2 * a.num_faces(), 3);
  two.F << a.F, (a.F.array() + a.num_vertices()).matrix();
  const int far = a.num_vertices() + 2;
  EXPECT_EQ(DijkstraDistances(two.V, two.F, {0})(far), kInf);
  EXPECT_EQ(HeatGeodesicDistance(two.V, two.F, {0})(far), kInf);
  EXPECT_EQ(ExactGeodesicDistances(two.V, two.F, {0})(far, 0), kInf);
  EXPECT_LT(HeatGeodesicDistance(two.V, two.F, {0})(3), 4.0);
  // FPS puts its second sample in the other component.
  FarthestPointOptions o;
  o.count = 2;
  o.first = 0;
  const auto s = FarthestPointSampling(two.V, two.F, o);
  EXPECT_GE(s[1], a.num_vertices());
}

TEST(FarthestPointSampling, PackingAtLeastCovering) {
  const Mesh m = testing::MirrorSymmetricBlob(3);
  FarthestPointOptions o;
  o.count = 25;
  Eigen::MatrixXd D;
  const std::vector<int> s = FarthestPointSampling(m.V, m.F, o, &D);
  ASSERT_EQ(s.size(), 25u);
  ASSERT_EQ(D.cols(), 25);
  EXPECT_EQ(std::set<int>(s.begin(), s.end()).size(), 25u);
  // Each column is the Dijkstra distance from its sample.
  for (int j : {0, 12, 24}) EXPECT_EQ(D.col(j), DijkstraDistances(m.V, m.F, {s[j]}));
  // First sample: the vertex farthest from vertex 0.
  Eigen::Index far;
  DijkstraDistances(m.V, m.F, {0}).maxCoeff(&far);
  EXPECT_EQ(s[0], far);
  // Greedy farthest-point property: the smallest distance between two samples
  // is at least the covering radius (every vertex is that close to a sample).
  double packing = kInf;
  for (int i = 0; i < 25; ++i)
    for (int j = 0; j < 25; ++j)
      if (i != j) packing = std::min(packing, D(s[i], j));
  const double covering = D.rowwise().minCoeff().maxCoeff();
  EXPECT_GE(packing, covering);
  EXPECT_GT(covering, 0);
  // Results do not depend on the thread count.
  Eigen::MatrixXd D1;
  ScopedThreads t(1);
  EXPECT_EQ(FarthestPointSampling(m.V, m.F, o, &D1), s);
  EXPECT_EQ(D1, D);
}

TEST(FarthestPointSampling, NeverSamplesIsolatedVertices) {
  // Vertex 0 and two more vertices belong to no face (as in the raw gorilla meshes).
  const Mesh s = MakeIcosphere(2, 1.0);
  Mesh m;
  m.V.resize(s.num_vertices() + 3, 3);
  m.V << Eigen::RowVector3d(9, 9, 9), s.V, Eigen::RowVector3d(-9, 0, 0),
      Eigen::RowVector3d(0, 9, 0);
  m.F = (s.F.array() + 1).matrix();
  for (auto method : {GeodesicMethod::kDijkstra, GeodesicMethod::kHeat}) {
    FarthestPointOptions o;
    o.count = 20;
    o.method = method;
    for (int v : FarthestPointSampling(m.V, m.F, o)) {
      EXPECT_GE(v, 1);
      EXPECT_LE(v, s.num_vertices());
    }
  }
  FarthestPointOptions o;
  o.count = s.num_vertices() + 1;
  EXPECT_THROW(FarthestPointSampling(m.V, m.F, o), Error);
}

TEST(FarthestPointSampling, HeatAndExactMethods) {
  const Mesh m = MakeIcosphere(2, 1.0);
  for (auto method : {GeodesicMethod::kHeat, GeodesicMethod::kExact}) {
    FarthestPointOptions o;
    o.count = 6;
    o.first = 0;
    o.method = method;
    Eigen::MatrixXd D;
    const auto s = FarthestPointSampling(m.V, m.F, o, &D);
    EXPECT_EQ(s[0], 0);
    // On the sphere the second sample is (nearly) antipodal to the first.
    EXPECT_GT(m.V.row(s[1]).dot(m.V.row(0)), -1.01);
    EXPECT_LT(m.V.row(s[1]).dot(m.V.row(0)), -0.95);
    EXPECT_NEAR(D(s[0], 0), 0.0, 1e-12);
  }
}

TEST(FarthestPointSampling, RejectsBadOptions) {
  const Mesh m = MakeIcosphere(1);
  FarthestPointOptions o;
  o.count = 0;
  EXPECT_THROW(FarthestPointSampling(m.V, m.F, o), Error);
  o.count = m.num_vertices() + 1;
  EXPECT_THROW(FarthestPointSampling(m.V, m.F, o), Error);
  o.count = 3;
  o.first = m.num_vertices();
  EXPECT_THROW(FarthestPointSampling(m.V, m.F, o), Error);
  EXPECT_THROW(DijkstraDistances(m.V, m.F, {-1}), Error);
  EXPECT_THROW(DijkstraDistances(m.V, m.F, {}), Error);
  EXPECT_THROW(HeatGeodesics(m.V, m.F).Distance({m.num_vertices()}), Error);
}

TEST(GeodesicRegions, DiskAndStrips) {
  Eigen::VectorXd d(8);
  d << 0.0, 0.1, 0.25, 0.5, 0.75, 0.99, 1.0, kInf;
  EXPECT_EQ(GeodesicDisk(d, 1.0), (std::vector<int>{0, 1, 2, 3, 4, 5}));
  EXPECT_EQ(GeodesicDisk(d, 0.0), (std::vector<int>{}));
  const Eigen::MatrixXd S = GeodesicStrips(d, 1.0, 4);
  ASSERT_EQ(S.cols(), 4);
  // Strip s covers [s/4, (s+1)/4): 0, 0.1 | 0.25 | 0.5 | 0.75, 0.99.
  Eigen::MatrixXd expected = Eigen::MatrixXd::Zero(8, 4);
  expected(0, 0) = expected(1, 0) = expected(2, 1) = expected(3, 2) = 1;
  expected(4, 3) = expected(5, 3) = 1;
  EXPECT_EQ(S, expected);
  EXPECT_THROW(GeodesicStrips(d, 0.0, 4), Error);
  EXPECT_THROW(GeodesicStrips(d, 1.0, 0), Error);
  EXPECT_THROW(GeodesicDisk(d, -1.0), Error);
  // On a mesh: strips partition the disk.
  const Mesh m = MakeIcosphere(3, 1.0);
  const Eigen::VectorXd dist = HeatGeodesicDistance(m.V, m.F, {0});
  const auto disk = GeodesicDisk(dist, 1.2);
  const Eigen::MatrixXd strips = GeodesicStrips(dist, 1.2, 5);
  EXPECT_EQ(strips.sum(), static_cast<double>(disk.size()));
  EXPECT_LE(strips.rowwise().sum().maxCoeff(), 1.0);
  for (int v : disk) EXPECT_EQ(strips.row(v).sum(), 1.0);
}

}  // namespace
}  // namespace pcofm
