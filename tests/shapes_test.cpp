#include "pcofm/tools/shapes.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "pcofm/error.h"
#include "pcofm/mesh/mesh_validation.h"

namespace pcofm {
namespace {

TEST(Icosphere, CountsAndRadius) {
  for (int level = 0; level <= 3; ++level) {
    const Mesh m = MakeIcosphere(level, 2.0);
    const int p = 1 << (2 * level);
    EXPECT_EQ(m.num_vertices(), 10 * p + 2);
    EXPECT_EQ(m.num_faces(), 20 * p);
    EXPECT_NEAR(m.V.rowwise().norm().maxCoeff(), 2.0, 1e-12);
    EXPECT_NEAR(m.V.rowwise().norm().minCoeff(), 2.0, 1e-12);
  }
}

// ---------------------------------------------------------------------------
// Checks shared by every generated shape.

double SignedVolume(const Mesh& m) {
  double vol = 0;
  for (int f = 0; f < m.num_faces(); ++f) {
    const Eigen::Vector3d a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), c = m.V.row(m.F(f, 2));
    vol += a.dot(b.cross(c)) / 6.0;
  }
  return vol;
}

// Smallest and largest interior angle of the mesh, in degrees.
std::pair<double, double> AngleRange(const Mesh& m) {
  double lo = 180, hi = 0;
  for (int f = 0; f < m.num_faces(); ++f) {
    for (int j = 0; j < 3; ++j) {
      const Eigen::Vector3d a = m.V.row(m.F(f, j)), b = m.V.row(m.F(f, (j + 1) % 3)),
                            c = m.V.row(m.F(f, (j + 2) % 3));
      const double angle =
          std::atan2((b - a).cross(c - a).norm(), (b - a).dot(c - a)) * 180.0 / M_PI;
      lo = std::min(lo, angle);
      hi = std::max(hi, angle);
    }
  }
  return {lo, hi};
}

// Edges whose two opposite angles sum to more than pi: negative cotangent weight.
int NonDelaunayEdges(const Mesh& m) {
  std::map<std::pair<int, int>, double> opposite;
  for (int f = 0; f < m.num_faces(); ++f)
    for (int j = 0; j < 3; ++j) {
      const int a = m.F(f, j), b = m.F(f, (j + 1) % 3), c = m.F(f, (j + 2) % 3);
      const Eigen::Vector3d u = m.V.row(a) - m.V.row(c), w = m.V.row(b) - m.V.row(c);
      opposite[std::minmax(a, b)] += std::atan2(u.cross(w).norm(), u.dot(w));
    }
  int count = 0;
  for (const auto& [edge, sum] : opposite) count += sum > M_PI + 1e-9;
  return count;
}

std::vector<double> EdgeLengths(const Mesh& m) {
  std::set<std::pair<int, int>> edges;
  for (int f = 0; f < m.num_faces(); ++f)
    for (int j = 0; j < 3; ++j) edges.insert(std::minmax(m.F(f, j), m.F(f, (j + 1) % 3)));
  std::vector<double> out;
  for (const auto& [a, b] : edges) out.push_back((m.V.row(a) - m.V.row(b)).norm());
  return out;
}

// Closed, manifold, connected, genus 0, outward, well shaped, roughly uniform.
void ExpectCleanSphereTopology(const Mesh& m, int target_vertices) {
  const MeshInfo info = InspectMesh(m);
  EXPECT_FALSE(info.HasErrors()) << info.FirstError()->message;
  EXPECT_EQ(info.num_boundary_loops, 0);
  EXPECT_EQ(info.num_boundary_edges, 0);
  EXPECT_EQ(info.num_nonmanifold_edges, 0);
  EXPECT_EQ(info.num_nonmanifold_vertices, 0);
  EXPECT_EQ(info.num_components, 1);
  EXPECT_EQ(info.euler_characteristic, 2);
  EXPECT_EQ(info.num_isolated_vertices, 0);
  EXPECT_EQ(info.num_degenerate_faces, 0);
  EXPECT_EQ(info.num_duplicate_faces, 0);
  EXPECT_TRUE(info.consistently_oriented);
  EXPECT_GT(SignedVolume(m), 0.0) << "faces must be oriented outwards";
  EXPECT_NEAR(m.num_vertices(), target_vertices, 0.05 * target_vertices);
  const auto [lo, hi] = AngleRange(m);
  EXPECT_GT(lo, 18.0) << "sliver triangle";
  EXPECT_LT(hi, 125.0) << "obtuse triangle";
  // Nearly all edges are Delaunay (opposite angles sum to at most pi), so the
  // cotangent Laplacian has (almost) no negative weight.
  EXPECT_LE(NonDelaunayEdges(m), m.num_faces() / 200);
  const std::vector<double> len = EdgeLengths(m);
  double mean = 0;
  for (double l : len) mean += l / static_cast<double>(len.size());
  EXPECT_GT(*std::min_element(len.begin(), len.end()), 0.3 * mean);
  EXPECT_LT(*std::max_element(len.begin(), len.end()), 2.0 * mean);
}

// `sym` is an exact mirror map of m for the coordinate `axis`.
void ExpectExactMirror(const Mesh& m, const std::vector<int>& sym, int axis) {
  ASSERT_EQ(static_cast<int>(sym.size()), m.num_vertices());
  int fixed = 0;
  for (int v = 0; v < m.num_vertices(); ++v) {
    const int w = sym[static_cast<size_t>(v)];
    ASSERT_GE(w, 0);
    ASSERT_LT(w, m.num_vertices());
    EXPECT_EQ(sym[static_cast<size_t>(w)], v) << "not an involution at " << v;
    Eigen::RowVector3d mirrored = m.V.row(v);
    mirrored(axis) = -mirrored(axis);
    EXPECT_TRUE(m.V.row(w) == mirrored) << "vertex " << v << " and " << w << " do not mirror";
    EXPECT_EQ(w == v, m.V(v, axis) == 0.0) << "fixed points must be the plane's vertices";
    fixed += w == v;
  }
  EXPECT_GT(fixed, 0);
  // (a, b, c) a face <=> (sym c, sym b, sym a) a face: the map is a mesh
  // isomorphism that reverses orientation.
  std::set<std::tuple<int, int, int>> faces;
  auto canonical = [](int a, int b, int c) {
    // Rotate so the smallest index comes first (keeps the orientation).
    if (b < a && b < c) return std::make_tuple(b, c, a);
    if (c < a && c < b) return std::make_tuple(c, a, b);
    return std::make_tuple(a, b, c);
  };
  for (int f = 0; f < m.num_faces(); ++f) faces.insert(canonical(m.F(f, 0), m.F(f, 1), m.F(f, 2)));
  for (int f = 0; f < m.num_faces(); ++f) {
    const auto s = [&](int j) { return sym[static_cast<size_t>(m.F(f, j))]; };
    EXPECT_TRUE(faces.count(canonical(s(2), s(1), s(0)))) << "face " << f << " has no mirror";
  }
}

void ExpectMirrorConsistentLimbs(const GeneratedShape& s) {
  ASSERT_EQ(static_cast<int>(s.limb_of_vertex.size()), s.mesh.num_vertices());
  std::vector<int> count(s.limbs.size(), 0);
  for (size_t i = 0; i < s.limbs.size(); ++i) {
    const int m = s.limbs[i].mirror;
    ASSERT_GE(m, 0);
    ASSERT_LT(m, static_cast<int>(s.limbs.size()));
    EXPECT_EQ(s.limbs[static_cast<size_t>(m)].mirror, static_cast<int>(i));
    EXPECT_NEAR(s.limbs[i].direction.norm(), 1.0, 1e-12);
    EXPECT_GT(s.limbs[i].length, 0.0);
    EXPECT_GT(s.limbs[i].radius, 0.0);
    EXPECT_FALSE(s.limbs[i].joints.empty());
    EXPECT_EQ(s.FindLimb(s.limbs[i].name), static_cast<int>(i));
  }
  for (int v = 0; v < s.mesh.num_vertices(); ++v) {
    const int l = s.limb_of_vertex[static_cast<size_t>(v)];
    ASSERT_GE(l, -1);
    ASSERT_LT(l, static_cast<int>(s.limbs.size()));
    if (l >= 0) ++count[static_cast<size_t>(l)];
    const int lm = s.limb_of_vertex[static_cast<size_t>(s.symmetry[static_cast<size_t>(v)])];
    EXPECT_EQ(lm, l < 0 ? -1 : s.limbs[static_cast<size_t>(l)].mirror) << "vertex " << v;
  }
  for (size_t i = 0; i < s.limbs.size(); ++i)
    EXPECT_GT(count[i], 20) << s.limbs[i].name << " has (almost) no vertices";
  EXPECT_EQ(s.FindLimb("no such limb"), -1);
}

struct KindCase {
  std::string kind;
  int vertices;
};

void PrintTo(const KindCase& c, std::ostream* os) { *os << c.kind << " " << c.vertices; }

class GeneratedShapeTest : public ::testing::TestWithParam<KindCase> {};

// One shape per kind, generated once per test: every invariant of shapes.h.
TEST_P(GeneratedShapeTest, Invariants) {
  ShapeOptions o;
  o.target_vertices = GetParam().vertices;
  const GeneratedShape s = MakeShape(GetParam().kind, o);
  EXPECT_EQ(s.kind, GetParam().kind);
  ExpectCleanSphereTopology(s.mesh, GetParam().vertices);
  ASSERT_EQ(static_cast<int>(s.limb_of_vertex.size()), s.mesh.num_vertices());
  if (GetParam().kind == "blob") {
    EXPECT_TRUE(s.symmetry.empty());
  } else {
    ExpectExactMirror(s.mesh, s.symmetry, 0);
  }
  if (GetParam().kind == "table") {
    ExpectExactMirror(s.mesh, s.symmetry_y, 1);
    // The two reflections commute (their product is the half turn about z).
    for (size_t v = 0; v < s.symmetry.size(); ++v)
      EXPECT_EQ(s.symmetry[static_cast<size_t>(s.symmetry_y[v])],
                s.symmetry_y[static_cast<size_t>(s.symmetry[v])]);
  } else {
    EXPECT_TRUE(s.symmetry_y.empty());
  }
  if (!s.limbs.empty()) ExpectMirrorConsistentLimbs(s);
}

INSTANTIATE_TEST_SUITE_P(AllKinds, GeneratedShapeTest,
                         ::testing::Values(KindCase{"animal", 1500}, KindCase{"humanoid", 1500},
                                           KindCase{"insect", 1500}, KindCase{"octopus", 1500},
                                           KindCase{"vase", 1000}, KindCase{"table", 1200},
                                           KindCase{"blob", 1000}),
                         [](const auto& info) { return info.param.kind; });

TEST(MirrorAnimal, LimbsAndProportions) {
  AnimalOptions o;
  o.target_vertices = 1200;
  const GeneratedShape s = MakeMirrorAnimal(o);
  for (const char* name :
       {"front_left_leg", "front_right_leg", "hind_left_leg", "hind_right_leg", "neck", "tail"})
    EXPECT_GE(s.FindLimb(name), 0) << name;
  // The left limbs are on the +x side, their mirrors on -x; neck and tail on the plane.
  const int fl = s.FindLimb("front_left_leg");
  EXPECT_EQ(s.limbs[static_cast<size_t>(fl)].mirror, s.FindLimb("front_right_leg"));
  EXPECT_GT(s.limbs[static_cast<size_t>(fl)].root.x(), 0.0);
  EXPECT_EQ(s.limbs[static_cast<size_t>(s.FindLimb("tail"))].mirror, s.FindLimb("tail"));
  // Head forward (+z), tail back, legs down.
  const Eigen::Vector3d lo = s.mesh.V.colwise().minCoeff(), hi = s.mesh.V.colwise().maxCoeff();
  EXPECT_NEAR(hi.x(), -lo.x(), 0.0);
  EXPECT_GT(hi.z() - lo.z(), 1.5);
  EXPECT_GT(hi.y() - lo.y(), 1.0);
  EXPECT_LT(hi.x() - lo.x(), 0.5);
}

TEST(MirrorAnimal, EarsAreOptional) {
  AnimalOptions with, without;
  with.target_vertices = without.target_vertices = 1200;
  without.ears = false;
  const GeneratedShape a = MakeMirrorAnimal(with), b = MakeMirrorAnimal(without);
  ExpectCleanSphereTopology(b.mesh, 1200);
  // Without ears nothing rises above the head: the top of the ears is gone.
  EXPECT_GT(a.mesh.V.col(1).maxCoeff(), b.mesh.V.col(1).maxCoeff() + 0.05);
}

TEST(MirrorHumanoid, LimbsAndProportions) {
  ShapeOptions o;
  o.target_vertices = 1200;
  const GeneratedShape s = MakeMirrorHumanoid(o);
  for (const char* name : {"left_arm", "right_arm", "left_leg", "right_leg", "neck"})
    EXPECT_GE(s.FindLimb(name), 0) << name;
  const Eigen::Vector3d lo = s.mesh.V.colwise().minCoeff(), hi = s.mesh.V.colwise().maxCoeff();
  EXPECT_NEAR(hi.y() - lo.y(), 1.75, 0.03);  // height
  EXPECT_NEAR(lo.y(), 0.0, 0.01);            // standing on y = 0
  // Front and back differ (feet and nose point to +z), but only by small parts.
  EXPECT_GT(hi.z(), -lo.z() + 0.02);
}

TEST(GeneratedShapes, DeterministicForASeed) {
  AnimalOptions o;
  o.target_vertices = 1000;
  o.seed = 7;
  const GeneratedShape a = MakeMirrorAnimal(o), b = MakeMirrorAnimal(o);
  ASSERT_EQ(a.mesh.num_vertices(), b.mesh.num_vertices());
  EXPECT_TRUE(a.mesh.V == b.mesh.V);
  EXPECT_TRUE(a.mesh.F == b.mesh.F);
  EXPECT_EQ(a.symmetry, b.symmetry);
  EXPECT_EQ(a.limb_of_vertex, b.limb_of_vertex);
  // Another seed: another triangulation of the same surface.
  o.seed = 8;
  const GeneratedShape c = MakeMirrorAnimal(o);
  EXPECT_FALSE(c.mesh.num_vertices() == a.mesh.num_vertices() && c.mesh.V == a.mesh.V);
  EXPECT_NEAR(InspectMesh(c.mesh).surface_area, InspectMesh(a.mesh).surface_area,
              0.01 * InspectMesh(a.mesh).surface_area);
}

TEST(GeneratedShapes, VertexCountFollowsTheBudget) {
  for (int n : {1000, 2500}) {
    ShapeOptions o;
    o.target_vertices = n;
    const GeneratedShape s = MakeMirrorHumanoid(o);
    EXPECT_NEAR(s.mesh.num_vertices(), n, 0.05 * n);
  }
}

TEST(RandomBlob, SeedChangesTheSurfaceAndItIsAsymmetric) {
  BlobOptions o;
  o.target_vertices = 1000;
  const GeneratedShape a = MakeRandomBlob(o);
  o.seed = 1;
  const GeneratedShape b = MakeRandomBlob(o);
  const double area_a = InspectMesh(a.mesh).surface_area, area_b = InspectMesh(b.mesh).surface_area;
  EXPECT_GT(std::abs(area_a - area_b), 0.01 * area_a);
  // The radius stays within [1 - amplitude, 1 + amplitude].
  for (const GeneratedShape* s : {&a, &b}) {
    const Eigen::VectorXd r = s->mesh.V.rowwise().norm();
    EXPECT_GT(r.minCoeff(), 1.0 - o.amplitude - 0.02);
    EXPECT_LT(r.maxCoeff(), 1.0 + o.amplitude + 0.02);
    EXPECT_GT(r.maxCoeff() - r.minCoeff(), 0.3 * o.amplitude);
  }
  // No mirror in a coordinate plane: the mirror image of the vertex cloud is far from it.
  double far = 0;
  for (int v = 0; v < a.mesh.num_vertices(); v += 7) {
    Eigen::RowVector3d m = a.mesh.V.row(v);
    m.x() = -m.x();
    far = std::max(far, (a.mesh.V.rowwise() - m).rowwise().norm().minCoeff());
  }
  EXPECT_GT(far, 0.05);
}

TEST(Vase, SurfaceOfRevolution) {
  ShapeOptions o;
  o.target_vertices = 1000;
  const GeneratedShape s = MakeVase(o);
  // Every vertex at height y lies on the circle of radius r(y) around the y
  // axis: neighbours in height have about the same distance to the axis
  // whatever their angle. Compare vertices in thin height slices.
  std::map<int, std::pair<double, double>> slice;  // min, max radius per slice
  for (int v = 0; v < s.mesh.num_vertices(); ++v) {
    const int key = static_cast<int>(std::floor(s.mesh.V(v, 1) * 100));
    const double r = std::hypot(s.mesh.V(v, 0), s.mesh.V(v, 2));
    auto [it, fresh] = slice.emplace(key, std::make_pair(r, r));
    if (!fresh) it->second = {std::min(it->second.first, r), std::max(it->second.second, r)};
  }
  int checked = 0;
  for (const auto& [key, range] : slice) {
    if (key < 10 || key > 90) continue;  // the rims change radius fast
    EXPECT_LT(range.second - range.first, 0.03) << "slice y = " << key / 100.0;
    ++checked;
  }
  EXPECT_GT(checked, 50);
}

TEST(SphereShape, NearestLevelAndExactMirror) {
  ShapeOptions o;
  o.target_vertices = 2500;
  const GeneratedShape s = MakeSphereShape(o);
  EXPECT_EQ(s.mesh.num_vertices(), 2562);
  ExpectExactMirror(s.mesh, s.symmetry, 0);
}

TEST(GeneratedShapes, RejectsBadOptions) {
  ShapeOptions o;
  o.target_vertices = kMinShapeVertices - 1;
  try {
    MakeMirrorAnimal(AnimalOptions{o});
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.subject(), "target_vertices");
  }
  o.target_vertices = kMaxShapeVertices + 1;
  EXPECT_THROW(MakeMirrorHumanoid(o), Error);
  EXPECT_THROW(MakeShape("unicorn"), Error);
  BlobOptions b;
  b.amplitude = 0.9;
  EXPECT_THROW(MakeRandomBlob(b), Error);
  b.amplitude = 0.3;
  b.num_bumps = 0;
  EXPECT_THROW(MakeRandomBlob(b), Error);
  EXPECT_EQ(ShapeKinds().size(), 8u);
}

}  // namespace
}  // namespace pcofm
