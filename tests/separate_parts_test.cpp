// MapSeparateParts: pieces that are not part of the body (teeth, eyes, isolated
// vertices) get the mirror of their position under the local mirror of the body
// map. The shapes are mirror-built (pcofm/tools/shapes.h), so the true mirror of every
// vertex, body or piece, is known exactly.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <Eigen/Geometry>

#include "pcofm/error.h"
#include "pcofm/geometry/laplacian.h"
#include "pcofm/symmetry/pipeline.h"
#include "pcofm/symmetry/separate_parts.h"
#include "pcofm/tools/bend.h"
#include "pcofm/tools/shapes.h"

namespace pcofm {
namespace {

// The animal with a row of teeth (small spheres, mirror pairs and one on the plane)
// near its nose and three mirror pairs of isolated vertices above them.
struct Scene {
  Mesh mesh;
  std::vector<int> truth;  // #V: the exact mirror of every vertex
  std::vector<bool> body;  // #V: the animal's vertices
  int body_vertices = 0;
};

Scene MakeScene(const GeneratedShape& animal, const Mesh& posed) {
  Scene s;
  const int nb = posed.num_vertices();
  s.body_vertices = nb;
  const Mesh ball = MakeIcosphere(1, 0.012);
  const int nt = ball.num_vertices();
  // The icosphere is symmetric under x -> -x: its mirror permutation.
  std::vector<int> ball_mirror(static_cast<size_t>(nt));
  for (int i = 0; i < nt; ++i) {
    Eigen::RowVector3d m = ball.V.row(i);
    m(0) = -m(0);
    Eigen::Index best = 0;
    (ball.V.rowwise() - m).rowwise().squaredNorm().minCoeff(&best);
    ball_mirror[static_cast<size_t>(i)] = static_cast<int>(best);
  }
  Eigen::Index nose = 0;
  posed.V.col(2).maxCoeff(&nose);
  const Eigen::RowVector3d mouth = posed.V.row(nose) - Eigen::RowVector3d(0, 0.04, 0.05);
  // Centres: (x, y, z) offsets from the mouth; x > 0 gets a mirror twin.
  std::vector<Eigen::RowVector3d> centres;
  std::vector<int> twin;
  for (int j = 0; j < 4; ++j) {
    const Eigen::RowVector3d c(0.03 * (j + 1), 0.004 * j, -0.01 * j);
    centres.push_back(mouth + c);
    centres.push_back(mouth + Eigen::RowVector3d(-c(0), c(1), c(2)));
    twin.push_back(2 * j + 1);
    twin.push_back(2 * j);
  }
  centres.push_back(mouth);  // on the plane: its own mirror
  twin.push_back(static_cast<int>(centres.size()) - 1);
  const int pieces = static_cast<int>(centres.size());
  const int n_iso = 6;
  const int n = nb + pieces * nt + n_iso;
  s.mesh.V.resize(n, 3);
  s.mesh.V.topRows(nb) = posed.V;
  s.mesh.F.resize(posed.num_faces() + pieces * ball.num_faces(), 3);
  s.mesh.F.topRows(posed.num_faces()) = posed.F;
  s.truth.resize(static_cast<size_t>(n));
  for (int v = 0; v < nb; ++v)
    s.truth[static_cast<size_t>(v)] = animal.symmetry[static_cast<size_t>(v)];
  for (int p = 0; p < pieces; ++p) {
    const int base = nb + p * nt;
    s.mesh.V.middleRows(base, nt) = ball.V.rowwise() + centres[static_cast<size_t>(p)];
    s.mesh.F.middleRows(posed.num_faces() + p * ball.num_faces(), ball.num_faces()) =
        ball.F.array() + base;
    for (int i = 0; i < nt; ++i)
      s.truth[static_cast<size_t>(base + i)] =
          nb + twin[static_cast<size_t>(p)] * nt + ball_mirror[static_cast<size_t>(i)];
  }
  for (int i = 0; i < n_iso; ++i) {
    const int v = nb + pieces * nt + i;
    const double x = 0.02 + 0.02 * (i / 2);
    s.mesh.V.row(v) = mouth + Eigen::RowVector3d(i % 2 == 0 ? x : -x, 0.06, 0.01 * (i / 2));
    s.truth[static_cast<size_t>(v)] = i % 2 == 0 ? v + 1 : v - 1;
  }
  s.body.assign(static_cast<size_t>(n), false);
  for (int v = 0; v < nb; ++v) s.body[static_cast<size_t>(v)] = true;
  return s;
}

const GeneratedShape& Animal() {
  static const GeneratedShape* a = [] {
    AnimalOptions o;
    o.target_vertices = 2000;
    return new GeneratedShape(MakeMirrorAnimal(o));
  }();
  return *a;
}

// eps = sqrt(area / (20 pi)) of the animal.
double Eps(const Mesh& m) { return std::sqrt(SurfaceArea(m.V, m.F) / (20.0 * M_PI)); }

int CountWrongPieces(const Scene& s, const std::vector<int>& map) {
  int wrong = 0;
  for (size_t v = static_cast<size_t>(s.body_vertices); v < map.size(); ++v)
    wrong += map[v] != s.truth[v];
  return wrong;
}

TEST(SeparateParts, ExactBodyMapGivesTheExactMirrorOfEveryPieceAfterARigidMotion) {
  Scene s = MakeScene(Animal(), Animal().mesh);
  // A rotation about a generic axis, a uniform scale and a shift: the mirror plane
  // is no longer x = 0, nothing may depend on the frame.
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(0.9, Eigen::Vector3d(0.3, -0.5, 0.8).normalized()).toRotationMatrix();
  s.mesh.V = ((s.mesh.V * R.transpose() * 3.7).rowwise() + Eigen::RowVector3d(5, -2, 1)).eval();
  std::vector<int> map(s.truth.size(), 0);
  for (int v = 0; v < s.body_vertices; ++v)
    map[static_cast<size_t>(v)] = s.truth[static_cast<size_t>(v)];
  const SeparatePartsResult r = MapSeparateParts(s.mesh.V, map, s.body, Eps(Animal().mesh) * 3.7);
  EXPECT_EQ(r.vertices, s.mesh.num_vertices() - s.body_vertices);
  EXPECT_EQ(CountWrongPieces(s, r.map), 0);
  for (int v = 0; v < s.body_vertices; ++v)
    ASSERT_EQ(r.map[static_cast<size_t>(v)], map[static_cast<size_t>(v)]) << "body map changed";
}

TEST(SeparateParts, BiasedNoisyBodyMapStillPutsEveryToothOnItsTwin) {
  const Scene s = MakeScene(Animal(), Animal().mesh);
  const Mesh& body = Animal().mesh;
  const double eps = Eps(body);
  // The body map slides: each vertex goes to the body vertex nearest its true image
  // moved by 0.021 (eps / 9) up and forward, plus a random vertex within eps / 4 for
  // a third of them. The teeth are 0.024 wide and 0.006 apart, so the local mirror
  // alone is off by about a tooth; the ICP has to bring each tooth onto its twin.
  const Eigen::RowVector3d slide(0, 0.015, 0.015);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<int> map(s.truth.size(), 0);
  for (int v = 0; v < s.body_vertices; ++v) {
    const Eigen::RowVector3d target = body.V.row(s.truth[static_cast<size_t>(v)]) + slide;
    std::vector<int> near;
    Eigen::Index best = 0;
    (body.V.rowwise() - target).rowwise().squaredNorm().minCoeff(&best);
    if (u(rng) < 1.0 / 3.0)
      for (int w = 0; w < s.body_vertices; ++w)
        if ((body.V.row(w) - body.V.row(best)).norm() < eps / 4) near.push_back(w);
    map[static_cast<size_t>(v)] =
        near.empty()
            ? static_cast<int>(best)
            : near[static_cast<size_t>(u(rng) * static_cast<double>(near.size())) % near.size()];
  }
  const SeparatePartsResult r = MapSeparateParts(s.mesh.V, map, s.body, eps);
  EXPECT_EQ(CountWrongPieces(s, r.map), 0);
  // Without the ICP the same map puts piece vertices in the wrong place.
  SeparatePartsOptions no_icp;
  no_icp.icp_iterations = 0;
  EXPECT_GT(CountWrongPieces(s, MapSeparateParts(s.mesh.V, map, s.body, eps, no_icp).map),
            (s.mesh.num_vertices() - s.body_vertices) / 4);
}

TEST(SeparateParts, DetectSymmetryMapsThePiecesOfABentAnimal) {
  const GeneratedShape& a = Animal();
  const Mesh bent = BendNearIsometric(a, {{"front_left_leg", 0.5}, {"tail", 0.6}}).mesh;
  const Scene s = MakeScene(a, bent);
  DetectOptions o;
  o.basis.k = 60;
  o.agd.num_sources = 80;
  o.zoomout_start_k = 20;
  const SymmetryResult r = DetectSymmetry(s.mesh, o);
  const int pieces = s.mesh.num_vertices() - s.body_vertices;
  EXPECT_EQ(r.separate_vertices, pieces);
  EXPECT_EQ(r.separate_clusters, 1);  // teeth and isolated vertices lie within eps / 2
  EXPECT_LE(CountWrongPieces(s, r.vertex_map), pieces / 50) << "at most 2% of piece vertices off";
  // Off: the pieces keep the identity, as before.
  o.separate_parts.enabled = false;
  const SymmetryResult off = DetectSymmetry(s.mesh, o);
  EXPECT_EQ(off.separate_vertices, 0);
  for (int v = s.body_vertices; v < s.mesh.num_vertices(); ++v)
    ASSERT_EQ(off.vertex_map[static_cast<size_t>(v)], v);
}

TEST(SeparateParts, RejectsInconsistentInput) {
  const Scene s = MakeScene(Animal(), Animal().mesh);
  std::vector<int> map(s.truth);
  const double eps = Eps(Animal().mesh);
  EXPECT_THROW(MapSeparateParts(s.mesh.V, std::vector<int>(3, 0), s.body, eps), Error);
  std::vector<int> outside = map;
  outside[0] = s.body_vertices;  // a body vertex mapped onto a piece
  EXPECT_THROW(MapSeparateParts(s.mesh.V, outside, s.body, eps), Error);
  EXPECT_THROW(MapSeparateParts(s.mesh.V, map, s.body, 0.0), Error);
  SeparatePartsOptions bad;
  bad.cluster_radius = -1;
  EXPECT_THROW(MapSeparateParts(s.mesh.V, map, s.body, eps, bad), Error);
  // Nothing dropped: the map comes back unchanged.
  const std::vector<bool> all(s.truth.size(), true);
  EXPECT_EQ(MapSeparateParts(s.mesh.V, map, all, eps).map, map);
}

}  // namespace
}  // namespace pcofm
