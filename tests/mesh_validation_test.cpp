#include "pcofm/mesh/mesh_validation.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <random>
#include <string>

#include "pcofm/error.h"
#include "pcofm/mesh/mesh_io.h"
#include "pcofm/tools/shapes.h"
#include "support/mesh_fixtures.h"

namespace pcofm {
namespace {

using testing::Concat;
using ::testing::HasSubstr;
using testing::UnitCube;
using Level = MeshFinding::Level;

const MeshFinding* Find(const MeshInfo& info, const std::string& code) {
  for (const auto& f : info.findings)
    if (f.code == code) return &f;
  return nullptr;
}

std::vector<std::string> Codes(const MeshInfo& info) {
  std::vector<std::string> out;
  for (const auto& f : info.findings) out.push_back(f.code);
  return out;
}

// The index maps of a cleaned mesh agree with its vertices.
void ExpectMapsConsistent(const Mesh& in, const CleanedMesh& c) {
  ASSERT_EQ(c.new_to_old.size(), static_cast<size_t>(c.mesh.num_vertices()));
  ASSERT_EQ(c.old_to_new.size(), static_cast<size_t>(in.num_vertices()));
  for (int i = 0; i < c.mesh.num_vertices(); ++i) {
    ASSERT_GE(c.new_to_old[i], 0);
    ASSERT_LT(c.new_to_old[i], in.num_vertices());
    EXPECT_TRUE(testing::Same(c.mesh.V.row(i), in.V.row(c.new_to_old[i])));
  }
  for (int j = 0; j < in.num_vertices(); ++j)
    if (c.old_to_new[j] >= 0) {
      EXPECT_EQ(c.new_to_old[c.old_to_new[j]], j);
    }
  EXPECT_GE(c.mesh.F.minCoeff(), 0);
  EXPECT_LT(c.mesh.F.maxCoeff(), c.mesh.num_vertices());
}

// After cleaning, nothing is left to repair, and cleaning again changes nothing.
void ExpectCleanIsFixedPoint(const CleanedMesh& c) {
  const MeshInfo info = InspectMesh(c.mesh);
  for (const auto& f : info.findings) EXPECT_NE(f.level, Level::kRepaired) << f.message;
  const CleanedMesh again = CleanMesh(c.mesh, "again");
  EXPECT_TRUE(again.repairs.empty()) << again.repairs.front();
  EXPECT_TRUE(testing::Same(again.mesh.V, c.mesh.V));
  EXPECT_TRUE(testing::Same(again.mesh.F, c.mesh.F));
}

TEST(InspectMesh, UnitCube) {
  const MeshInfo info = InspectMesh(UnitCube());
  EXPECT_EQ(info.num_vertices, 8);
  EXPECT_EQ(info.num_faces, 12);
  EXPECT_EQ(info.num_edges, 18);
  EXPECT_DOUBLE_EQ(info.surface_area, 6.0);
  EXPECT_EQ(info.num_components, 1);
  EXPECT_EQ(info.num_boundary_loops, 0);
  EXPECT_EQ(info.euler_characteristic, 2);
  EXPECT_EQ(info.genus, 0);
  EXPECT_EQ(info.bbox_min, Eigen::Vector3d(0, 0, 0));
  EXPECT_EQ(info.bbox_max, Eigen::Vector3d(1, 1, 1));
  EXPECT_TRUE(info.consistently_oriented);
  EXPECT_TRUE(info.orientable);
  EXPECT_TRUE(info.findings.empty()) << info.findings.front().message;
  EXPECT_FALSE(info.HasErrors());
  EXPECT_GT(testing::SignedVolume(UnitCube()), 0.0);
}

TEST(InspectMesh, IcosphereIsATopologicalSphere) {
  for (int level = 0; level <= 3; ++level) {
    const MeshInfo info = InspectMesh(MakeIcosphere(level));
    EXPECT_EQ(info.euler_characteristic, 2) << level;
    EXPECT_EQ(info.genus, 0);
    EXPECT_EQ(info.num_edges, 30 << (2 * level));
    EXPECT_EQ(info.num_boundary_loops, 0);
    EXPECT_TRUE(info.consistently_oriented);
    EXPECT_TRUE(info.findings.empty());
    // Inscribed in the unit sphere: the area approaches 4 pi from below.
    EXPECT_LT(info.surface_area, 4 * M_PI);
    if (level == 3) {
      EXPECT_GT(info.surface_area, 0.99 * 4 * M_PI);
    }
  }
}

TEST(InspectMesh, OpenCylinderHasTwoBoundaryLoops) {
  const MeshInfo info = InspectMesh(testing::OpenCylinder(12, 4));
  EXPECT_EQ(info.num_vertices, 48);
  EXPECT_EQ(info.num_boundary_loops, 2);
  EXPECT_EQ(info.num_boundary_edges, 24);
  EXPECT_EQ(info.euler_characteristic, 0);
  EXPECT_EQ(info.genus, 0);
  EXPECT_EQ(info.num_components, 1);
  ASSERT_NE(Find(info, "boundary"), nullptr);
  EXPECT_EQ(Find(info, "boundary")->level, Level::kNote);
  EXPECT_EQ(Find(info, "boundary")->message, "2 boundary loops (24 boundary edges)");
  EXPECT_FALSE(info.HasErrors());
}

TEST(InspectMesh, CubeWithoutOneSideHasOneLoop) {
  Mesh m = UnitCube();
  m.F = m.F.bottomRows(10).eval();  // drop the two bottom triangles
  const MeshInfo info = InspectMesh(m);
  EXPECT_EQ(info.num_boundary_loops, 1);
  EXPECT_EQ(info.num_boundary_edges, 4);
  EXPECT_EQ(info.euler_characteristic, 1);
  EXPECT_EQ(info.genus, 0);
}

TEST(InspectMesh, TorusHasGenusOne) {
  const MeshInfo info = InspectMesh(testing::Torus(16, 8));
  EXPECT_EQ(info.euler_characteristic, 0);
  EXPECT_EQ(info.genus, 1);
  EXPECT_EQ(info.num_boundary_loops, 0);
  EXPECT_TRUE(info.findings.empty());
}

TEST(InspectMesh, TwoDisjointTetrahedra) {
  const Mesh m = Concat(testing::Tetrahedron(1.0), testing::Tetrahedron(2.0, {5, 0, 0}));
  const MeshInfo info = InspectMesh(m);
  EXPECT_EQ(info.num_components, 2);
  EXPECT_EQ(info.euler_characteristic, 4);
  EXPECT_EQ(info.genus, -1);  // not one component
  EXPECT_EQ(info.num_edges, 12);
  const MeshFinding* f = Find(info, "components");
  ASSERT_NE(f, nullptr);
  EXPECT_EQ(f->level, Level::kRepaired);
  // Areas 1.5 + sqrt(3)/2 and four times that: the larger holds 80%.
  EXPECT_EQ(f->message, "2 connected components; the largest holds 80.00% of the area");
}

TEST(InspectMesh, BookHasANonManifoldEdge) {
  const MeshInfo info = InspectMesh(testing::Book());
  EXPECT_EQ(info.num_nonmanifold_edges, 1);
  EXPECT_EQ(info.num_nonmanifold_vertices, 2);  // the ends of the spine
  EXPECT_EQ(info.num_edges, 7);
  EXPECT_EQ(info.genus, -1);
  ASSERT_TRUE(info.HasErrors());
  EXPECT_EQ(info.FirstError()->code, "non_manifold_edges");
  EXPECT_EQ(info.FirstError()->message, "1 non-manifold edge (more than two faces on one edge)");
  try {
    ValidateMesh(testing::Book(), "book.off");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.subject(), "book.off");
    EXPECT_THAT(e.problem(), HasSubstr("non-manifold edge"));
  }
  EXPECT_THROW(CleanMesh(testing::Book(), "book.off"), Error);
}

TEST(InspectMesh, IsolatedVertices) {
  Mesh m = UnitCube();
  m.V.conservativeResize(11, 3);
  m.V.bottomRows(3) = Eigen::MatrixXd::Constant(3, 3, 9.0);
  const MeshInfo info = InspectMesh(m);
  EXPECT_EQ(info.num_isolated_vertices, 3);
  EXPECT_EQ(info.euler_characteristic, 2);  // isolated vertices do not count
  EXPECT_EQ(info.num_components, 1);
  EXPECT_EQ(info.bbox_max, Eigen::Vector3d(9, 9, 9));  // the box is over all vertices
  ASSERT_NE(Find(info, "isolated_vertices"), nullptr);
  EXPECT_EQ(Find(info, "isolated_vertices")->message, "3 isolated vertices (used by no face)");

  const CleanedMesh c = CleanMesh(m, "m");
  EXPECT_EQ(c.mesh.num_vertices(), 8);
  EXPECT_TRUE(testing::Same(c.mesh.F, UnitCube().F));
  EXPECT_THAT(c.repairs, ::testing::ElementsAre("removed 3 isolated vertices"));
  EXPECT_EQ(c.old_to_new[8], -1);
  EXPECT_EQ(c.old_to_new[3], 3);
  ExpectMapsConsistent(m, c);
  ExpectCleanIsFixedPoint(c);

  CleanOptions keep;
  keep.remove_isolated_vertices = false;
  EXPECT_EQ(CleanMesh(m, "m", keep).mesh.num_vertices(), 11);
}

TEST(InspectMesh, DuplicateFacesAreNotNonManifold) {
  Mesh m = UnitCube();
  m.F.conservativeResize(14, 3);
  m.F.row(12) = m.F.row(0);
  m.F.row(13) << m.F(1, 0), m.F(1, 2), m.F(1, 1);  // the same face, turned
  const MeshInfo info = InspectMesh(m);
  EXPECT_EQ(info.num_duplicate_faces, 2);
  EXPECT_EQ(info.num_nonmanifold_edges, 0);
  EXPECT_EQ(info.euler_characteristic, 2);
  EXPECT_DOUBLE_EQ(info.surface_area, 6.0);
  EXPECT_FALSE(info.HasErrors());
  EXPECT_THAT(Codes(info), ::testing::ElementsAre("duplicate_faces"));

  const CleanedMesh c = CleanMesh(m, "m");
  EXPECT_TRUE(testing::Same(c.mesh.F, UnitCube().F));
  EXPECT_THAT(c.repairs, ::testing::ElementsAre("removed 2 duplicate faces"));
  ExpectCleanIsFixedPoint(c);

  // Kept duplicates make the edges non-manifold, which cannot be repaired.
  CleanOptions keep;
  keep.remove_duplicate_faces = false;
  EXPECT_THROW(CleanMesh(m, "m", keep), Error);
}

TEST(InspectMesh, DegenerateFaces) {
  Mesh m = UnitCube();
  m.V.conservativeResize(9, 3);
  m.V.row(8) << 0.5, 0, 0;  // on the edge (0, 1)
  m.F.conservativeResize(14, 3);
  m.F.row(12) << 0, 0, 1;  // repeated corner
  m.F.row(13) << 0, 1, 8;  // zero area
  const MeshInfo info = InspectMesh(m);
  EXPECT_EQ(info.num_degenerate_faces, 2);
  ASSERT_NE(Find(info, "degenerate_faces"), nullptr);
  EXPECT_EQ(Find(info, "degenerate_faces")->message,
            "2 degenerate faces (1 with a repeated corner, 1 with zero area)");
  // The sliver on edge (0, 1) does not make that edge non-manifold: the
  // statistics are over the faces the clean-up keeps.
  EXPECT_FALSE(info.HasErrors());
  EXPECT_EQ(info.num_nonmanifold_edges, 0);
  EXPECT_EQ(info.euler_characteristic, 2);
  EXPECT_EQ(info.num_isolated_vertices, 0);

  const CleanedMesh c = CleanMesh(m, "m");
  EXPECT_EQ(c.mesh.num_vertices(), 8);
  EXPECT_TRUE(testing::Same(c.mesh.F, UnitCube().F));
  EXPECT_THAT(c.repairs,
              ::testing::ElementsAre(
                  "removed 2 degenerate faces (1 with a repeated corner, 1 with zero area)",
                  "removed 1 vertex used only by removed faces"));
  ExpectMapsConsistent(m, c);
  ExpectCleanIsFixedPoint(c);
}

TEST(InspectMesh, ZeroAreaIsRelativeToTheMeshScale) {
  // A tiny but well-shaped mesh is not degenerate.
  Mesh m = UnitCube();
  m.V *= 1e-9;
  EXPECT_EQ(InspectMesh(m).num_degenerate_faces, 0);
  // Coincident positions make a zero-area face at any scale.
  m = UnitCube();
  m.V.row(1) = m.V.row(0);
  EXPECT_EQ(InspectMesh(m).num_degenerate_faces, 2);  // the faces with both 0 and 1
}

TEST(InspectMesh, InconsistentOrientationIsRepaired) {
  Mesh m = UnitCube();
  for (int f : {2, 7}) std::swap(m.F(f, 1), m.F(f, 2));
  const MeshInfo info = InspectMesh(m);
  EXPECT_FALSE(info.consistently_oriented);
  EXPECT_TRUE(info.orientable);
  EXPECT_EQ(info.genus, 0);
  ASSERT_NE(Find(info, "inconsistent_orientation"), nullptr);
  EXPECT_EQ(Find(info, "inconsistent_orientation")->level, Level::kRepaired);
  EXPECT_EQ(Find(info, "inconsistent_orientation")->message,
            "inconsistent orientation: 2 faces are turned against their neighbours (6 edges are "
            "traversed the same way by both faces)");
  const CleanedMesh c = CleanMesh(m, "m");
  EXPECT_TRUE(testing::Same(c.mesh.F, UnitCube().F));
  EXPECT_THAT(c.repairs,
              ::testing::ElementsAre("turned 2 faces to make the orientation consistent"));
}

TEST(InspectMesh, InwardFacingClosedMeshIsTurned) {
  Mesh m = UnitCube();
  m.F.col(1).swap(m.F.col(2));
  EXPECT_LT(testing::SignedVolume(m), 0);
  const MeshInfo info = InspectMesh(m);
  EXPECT_TRUE(info.consistently_oriented);
  EXPECT_THAT(Codes(info), ::testing::ElementsAre("inward_orientation"));
  const CleanedMesh c = CleanMesh(m, "m");
  EXPECT_TRUE(testing::Same(c.mesh.F, UnitCube().F));
  EXPECT_NEAR(testing::SignedVolume(c.mesh), 1.0, 1e-12);
  // An open mesh has no inside: nothing is turned.
  Mesh open = m;
  open.F = open.F.bottomRows(10).eval();
  EXPECT_EQ(Find(InspectMesh(open), "inward_orientation"), nullptr);
}

TEST(InspectMesh, MoebiusStripIsNotOrientable) {
  const Mesh m = testing::MoebiusStrip(9);
  const MeshInfo info = InspectMesh(m);
  EXPECT_FALSE(info.orientable);
  EXPECT_FALSE(info.consistently_oriented);
  EXPECT_EQ(info.num_boundary_loops, 1);
  EXPECT_EQ(info.num_boundary_edges, 18);
  EXPECT_EQ(info.euler_characteristic, 0);
  EXPECT_EQ(info.genus, -1);
  ASSERT_NE(Find(info, "non_orientable"), nullptr);
  EXPECT_EQ(Find(info, "non_orientable")->level, Level::kNote);
  // Clean-up leaves a non-orientable surface as it is.
  EXPECT_TRUE(testing::Same(CleanMesh(m, "m").mesh.F, m.F));
}

TEST(InspectMesh, NonManifoldVertexIsSplit) {
  // Two tetrahedra sharing vertex 3, the second one larger.
  Mesh m = Concat(testing::Tetrahedron(1.0), testing::Tetrahedron(2.0, {0, 0, 1}));
  for (Eigen::Index f = 4; f < 8; ++f)
    for (int j = 0; j < 3; ++j)
      if (m.F(f, j) == 4) m.F(f, j) = 3;  // identify the second one's first vertex with vertex 3
  const MeshInfo info = InspectMesh(m);
  EXPECT_EQ(info.num_nonmanifold_vertices, 1);
  EXPECT_EQ(info.num_nonmanifold_edges, 0);
  EXPECT_EQ(info.num_components, 1);
  EXPECT_EQ(info.num_isolated_vertices, 1);  // the replaced vertex 4
  EXPECT_EQ(info.euler_characteristic, 3);
  EXPECT_EQ(info.genus, -1);
  EXPECT_FALSE(info.HasErrors());

  CleanOptions all;
  all.keep_largest_component = false;
  const CleanedMesh split = CleanMesh(m, "m", all);
  EXPECT_EQ(split.mesh.num_vertices(), 8);  // 7 used vertices + one copy
  EXPECT_EQ(split.new_to_old.back(), 3);
  ExpectMapsConsistent(m, split);
  const MeshInfo after = InspectMesh(split.mesh);
  EXPECT_EQ(after.num_nonmanifold_vertices, 0);
  EXPECT_EQ(after.num_components, 2);
  EXPECT_EQ(after.euler_characteristic, 4);

  // By default the split pieces are components, and the larger one is kept.
  const CleanedMesh c = CleanMesh(m, "m");
  EXPECT_EQ(c.mesh.num_vertices(), 4);
  EXPECT_EQ(c.mesh.num_faces(), 4);
  EXPECT_NEAR(InspectMesh(c.mesh).surface_area, 4 * (1.5 + std::sqrt(3.0) / 2), 1e-12);
  // The larger tetrahedron holds the copy of the shared vertex: the last one.
  EXPECT_THAT(c.new_to_old, ::testing::ElementsAre(5, 6, 7, 3));
  EXPECT_EQ(c.old_to_new[3], 3);
  EXPECT_EQ(c.old_to_new[0], -1);
  ExpectMapsConsistent(m, c);
  ExpectCleanIsFixedPoint(c);
}

TEST(CleanMesh, KeepsTheLargestComponent) {
  const Mesh m = Concat(testing::Tetrahedron(1.0), testing::Tetrahedron(2.0, {5, 0, 0}));
  const CleanedMesh c = CleanMesh(m, "two.off");
  EXPECT_EQ(c.mesh.num_vertices(), 4);
  EXPECT_TRUE(testing::Same(c.mesh.V, testing::Tetrahedron(2.0, {5, 0, 0}).V));
  EXPECT_TRUE(testing::Same(c.mesh.F, testing::Tetrahedron(2.0).F));
  EXPECT_THAT(c.old_to_new, ::testing::ElementsAre(-1, -1, -1, -1, 0, 1, 2, 3));
  EXPECT_THAT(c.new_to_old, ::testing::ElementsAre(4, 5, 6, 7));
  EXPECT_THAT(c.repairs,
              ::testing::ElementsAre("kept the largest of 2 components (dropped 1 component with 4 "
                                     "vertices, 20.00% of the area)"));
  ExpectCleanIsFixedPoint(c);

  CleanOptions all;
  all.keep_largest_component = false;
  EXPECT_EQ(CleanMesh(m, "two.off", all).mesh.num_vertices(), 8);
}

TEST(CleanMesh, CleanMeshIsUntouched) {
  const Mesh m = MakeIcosphere(2);
  const CleanedMesh c = CleanMesh(m, "ico");
  EXPECT_TRUE(testing::Same(c.mesh.V, m.V));
  EXPECT_TRUE(testing::Same(c.mesh.F, m.F));
  EXPECT_TRUE(c.repairs.empty());
}

TEST(InspectMesh, ErrorsAreFindingsNotCrashes) {
  Mesh m = UnitCube();
  m.V(2, 1) = std::numeric_limits<double>::quiet_NaN();
  m.V(5, 0) = std::numeric_limits<double>::infinity();
  MeshInfo info = InspectMesh(m);
  ASSERT_TRUE(info.HasErrors());
  EXPECT_EQ(info.FirstError()->code, "non_finite_coordinates");
  EXPECT_EQ(info.FirstError()->message,
            "2 vertices have non-finite coordinates (the first is vertex 2)");
  EXPECT_THROW(CleanMesh(m, "m"), Error);

  m = UnitCube();
  m.F(3, 1) = 8;
  m.F(7, 0) = -1;
  info = InspectMesh(m);
  ASSERT_TRUE(info.HasErrors());
  EXPECT_EQ(info.FirstError()->message,
            "2 faces refer to vertices outside [0, 8) (the first is face 3)");
  EXPECT_EQ(info.num_faces, 12);
  EXPECT_EQ(info.num_edges, 18);  // over the 10 valid faces
  EXPECT_EQ(info.num_boundary_edges, 6);
  try {
    CleanMesh(m, "bad.off");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              "bad.off: 2 faces refer to vertices outside [0, 8) (the first is face 3)");
  }

  m = Mesh();
  info = InspectMesh(m);
  EXPECT_THAT(Codes(info), ::testing::ElementsAre("too_few_vertices", "no_faces"));

  m.V = Eigen::MatrixXd::Zero(5, 2);
  m.F = Eigen::MatrixXi::Zero(1, 3);
  info = InspectMesh(m);
  EXPECT_THAT(Codes(info), ::testing::ElementsAre("bad_shape"));
  EXPECT_EQ(info.FirstError()->message, "V must have 3 columns, it has 2");

  m = testing::Tetrahedron();
  m.V.conservativeResize(3, 3);
  m.F.conservativeResize(1, 3);
  m.F.row(0) << 0, 1, 2;
  info = InspectMesh(m);
  EXPECT_EQ(info.FirstError()->message, "only 3 vertices; at least 4 are needed");
  EXPECT_THROW(ValidateMesh(m, "tri"), Error);
}

TEST(CleanMesh, NothingLeftIsAnError) {
  Mesh m = UnitCube();
  m.F.setZero();  // every face is (0, 0, 0)
  try {
    CleanMesh(m, "zeros.off");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.subject(), "zeros.off");
    EXPECT_EQ(e.problem(), "no faces are left after clean-up");
  }
}

// Random damage of the kinds CleanMesh repairs. Whatever the mix, cleaning
// succeeds, the maps agree, the result validates, and it is a fixed point.
TEST(CleanMesh, RepairsRandomDamage) {
  std::mt19937 rng(2024);
  auto pick = [&](int n) { return static_cast<int>(rng() % static_cast<unsigned>(n)); };
  for (int trial = 0; trial < 300; ++trial) {
    Mesh m = trial % 3 == 0 ? testing::Torus(8, 6) : MakeIcosphere(1);
    if (trial % 4 == 1) m = Concat(m, testing::Tetrahedron(0.3, {4, 0, 0}));
    if (trial % 5 == 2) {  // glue a second sphere on at one vertex: a non-manifold vertex
      Mesh other = MakeIcosphere(0, 0.5);
      other.V.rowwise() += Eigen::RowVector3d(1.5, 0, 0);
      const int base = m.num_vertices();
      m = Concat(m, other);
      const int shared = pick(base);
      for (Eigen::Index f = 0; f < m.F.rows(); ++f)
        for (int j = 0; j < 3; ++j)
          if (m.F(f, j) == base) m.F(f, j) = shared;
    }
    std::vector<Eigen::RowVector3i> faces;
    for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
      const int r = pick(40);
      if (r == 0) continue;  // a hole
      Eigen::RowVector3i t = m.F.row(f);
      if (r == 1) std::swap(t[1], t[2]);  // turned
      faces.push_back(t);
      if (r == 2) faces.push_back(t);                                     // duplicate
      if (r == 3) faces.push_back(Eigen::RowVector3i(t[2], t[1], t[0]));  // turned duplicate
      if (r == 4) faces.push_back(Eigen::RowVector3i(t[0], t[0], t[1]));  // repeated corner
    }
    std::shuffle(faces.begin(), faces.end(), rng);
    m.F.resize(static_cast<Eigen::Index>(faces.size()), 3);
    for (size_t f = 0; f < faces.size(); ++f) m.F.row(static_cast<Eigen::Index>(f)) = faces[f];
    const int extra = pick(4);  // isolated vertices
    m.V.conservativeResize(m.V.rows() + extra, 3);
    if (extra) m.V.bottomRows(extra).setConstant(9.0);

    CleanedMesh c;
    ASSERT_NO_THROW(c = CleanMesh(m, "damaged")) << trial;
    ExpectMapsConsistent(m, c);
    EXPECT_NO_THROW(ValidateMesh(c.mesh, "cleaned"));
    ExpectCleanIsFixedPoint(c);
    EXPECT_EQ(InspectMesh(c.mesh).num_components, 1);

    // Keeping what could be repaired must not crash either.
    CleanOptions keep;
    keep.remove_degenerate_faces = trial % 2 == 0;
    keep.remove_duplicate_faces = false;
    keep.keep_largest_component = false;
    keep.split_nonmanifold_vertices = trial % 3 != 0;
    keep.orient_faces = trial % 5 != 0;
    try {
      const CleanedMesh k = CleanMesh(m, "damaged", keep);
      ExpectMapsConsistent(m, k);
    } catch (const Error& e) {
      EXPECT_THAT(e.problem(), HasSubstr("non-manifold edge"));
    }
  }
}

// The TOSCA gorilla: 1,328 isolated vertices and 38 components (README of the data).
TEST(CleanMesh, ToscaGorilla) {
  const char* env = std::getenv("PCOFM_DATA_DIR");
  // The data sits beside the project, ../shared/data (tests/data is two levels below it).
  const std::string root = env ? env : std::string(PCOFM_TEST_DATA_DIR) + "/../../../shared/data";
  const std::string path = root + "/tosca/gorilla1.off.xz";
  if (!std::ifstream(path).good()) GTEST_SKIP() << "no benchmark data at " << path;
  const Mesh m = LoadMesh(path);
  const MeshInfo info = InspectMesh(m);
  EXPECT_EQ(info.num_isolated_vertices, 1328);
  EXPECT_EQ(info.num_components, 38);
  const CleanedMesh c = CleanMesh(m, path);
  EXPECT_THAT(c.repairs, ::testing::Contains("removed 1328 isolated vertices"));
  const MeshInfo after = InspectMesh(c.mesh);
  EXPECT_EQ(after.num_isolated_vertices, 0);
  EXPECT_EQ(after.num_components, 1);
  EXPECT_FALSE(after.HasErrors());
  EXPECT_GT(after.surface_area, 0.97 * info.surface_area);
  ExpectMapsConsistent(m, c);
}

}  // namespace
}  // namespace pcofm
