// `pcofm bench` on a two-pose benchmark the test writes itself: a mirror-built
// animal (pcofm/tools/shapes.h, exact symmetry known) whose file also holds pieces that
// are not part of the body. Its ground truth is in the numbering of the body alone,
// the way Kim et al.'s gorilla points are; the bench must notice and say so.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "pcofm/mesh/mesh_io.h"
#include "pcofm/tools/bend.h"
#include "pcofm/tools/shapes.h"
#include "support/testing.h"

namespace pcofm {
namespace {

using json = nlohmann::json;

// Six isolated vertices and a small closed sphere first, then the animal.
Mesh WithPiecesFirst(const Mesh& body) {
  const Mesh ball = MakeIcosphere(1, 0.01);
  const int ni = 6, nb = ball.num_vertices();
  Mesh m;
  m.V.resize(ni + nb + body.num_vertices(), 3);
  for (int i = 0; i < ni; ++i) m.V.row(i) = Eigen::RowVector3d(0.05 * i, 2.0, 0.0);
  m.V.middleRows(ni, nb) = ball.V.rowwise() + Eigen::RowVector3d(0, 1.8, 0);
  m.V.bottomRows(body.num_vertices()) = body.V;
  m.F.resize(ball.num_faces() + body.num_faces(), 3);
  m.F.topRows(ball.num_faces()) = ball.F.array() + ni;
  m.F.bottomRows(body.num_faces()) = body.F.array() + ni + nb;
  return m;
}

json ShapeResult(const std::string& out, const std::string& name) {
  std::ifstream in(out + "/shapes/" + name + ".json");
  return json::parse(in);
}

TEST(CliBench, GroundTruthInTheBodyNumberingIsDetectedAndScored) {
  testing::TempDir dir;
  const std::string tosca = dir.File("tosca");
  std::filesystem::create_directories(tosca + "/kim");
  AnimalOptions ao;
  ao.target_vertices = 1500;
  const GeneratedShape a = MakeMirrorAnimal(ao);
  SaveMesh(tosca + "/beast0.off", WithPiecesFirst(a.mesh));
  SaveMesh(tosca + "/beast1.off",
           WithPiecesFirst(BendNearIsometric(a, {{"front_left_leg", 0.5}, {"tail", 0.5}}).mesh));
  // 40 pairs in the body's numbering, starting at vertex 0 (which, read in the file's
  // numbering, is an isolated vertex).
  std::string pairs;
  for (int v = 0; v < a.mesh.num_vertices(); v += a.mesh.num_vertices() / 40)
    pairs += std::to_string(v) + " " + std::to_string(a.symmetry[static_cast<size_t>(v)]) + "\n";
  testing::WriteFile(tosca + "/kim/beast.pairs", pairs);

  const std::string common = std::string(PCOFM_CLI) + " bench --data-dir " + dir.path() +
                             " --dataset tosca --gt kim --methods ours --quiet"
                             " --set basis.k=60 --set agd.num_sources=80 --set zoomout_start_k=20";
  std::string out, err;
  ASSERT_EQ(testing::RunCommand(common + " --out " + dir.File("auto"), &out, &err), 0) << err;
  ASSERT_EQ(
      testing::RunCommand(common + " --gt-numbering input --out " + dir.File("input"), &out, &err),
      0)
      << err;
  for (const char* name : {"beast0", "beast1"}) {
    const json a_res = ShapeResult(dir.File("auto"), name);
    EXPECT_EQ(a_res["gt_numbering"], "component") << name;
    EXPECT_GE(a_res["methods"]["ours"]["rate"].get<double>(), 0.9) << name;
    const json i_res = ShapeResult(dir.File("input"), name);
    EXPECT_EQ(i_res["gt_numbering"], "input") << name;
    // Read in the file's numbering the pairs are shifted by 48 vertices: nonsense.
    EXPECT_LT(i_res["methods"]["ours"]["rate"].get<double>(), 0.5) << name;
  }
  EXPECT_NE(
      testing::RunCommand(common + " --gt-numbering sideways --out " + dir.File("bad"), &out, &err),
      0);
  EXPECT_NE(err.find("--gt-numbering"), std::string::npos) << err;
}

TEST(CliBench, ManifestBenchmarksAnyDataSetWithPairs) {
  testing::TempDir dir;
  std::filesystem::create_directories(dir.File("scans/truth"));
  ShapeOptions o;
  o.target_vertices = 1200;
  std::string manifest = "# a data set of our own\nclass,mesh,pairs\n";
  for (const char* kind : {"animal", "humanoid"}) {
    const GeneratedShape g = MakeShape(kind, o);
    SaveMesh(dir.File(std::string("scans/") + kind + "_1.off.xz"), g.mesh);
    std::string pairs;
    for (int v = 0; v < g.mesh.num_vertices(); v += 30)
      pairs += std::to_string(v) + " " + std::to_string(g.symmetry[static_cast<size_t>(v)]) + "\n";
    testing::WriteFile(dir.File(std::string("scans/truth/") + kind + ".pairs"), pairs);
    manifest +=
        std::string(kind) + ",scans/" + kind + "_1.off.xz,\"scans/truth/" + kind + ".pairs\"\n";
  }
  testing::WriteFile(dir.File("m.csv"), manifest);
  const std::string cmd = std::string(PCOFM_CLI) + " bench --manifest " + dir.File("m.csv") +
                          " --methods ours --quiet --set basis.k=40 --out " + dir.File("R");
  std::string out, err;
  ASSERT_EQ(testing::RunCommand(cmd, &out, &err), 0) << err;
  for (const char* name : {"animal_1", "humanoid_1"}) {
    const json r = ShapeResult(dir.File("R"), name);
    EXPECT_EQ(r["class"], std::string(name).substr(0, std::string(name).size() - 2));
    EXPECT_GE(r["methods"]["ours"]["rate"].get<double>(), 0.9) << name;
    // The confidence's factors: a correct mirror map is an involution that reverses
    // orientation, with a small distortion.
    const json& v = r["methods"]["ours"]["verification"];
    EXPECT_GT(v["involution_rate"].get<double>(), 0.9) << name;
    EXPECT_GT(v["orientation_reversal"].get<double>(), 0.9) << name;
    EXPECT_LT(v["distortion"].get<double>(), 0.05) << name;
    EXPECT_GE(v["worst_distortion"].get<double>(), 0.0) << name;  // 0 on an exact mirror mesh
    EXPECT_LT(v["worst_distortion"].get<double>(), 0.05) << name;
  }
  // A method that changes the basis gets its own preparation (not the shared basis of
  // the others); one that changes the clean-up is refused, for that method only.
  const std::string cmd2 = std::string(PCOFM_CLI) + " bench --manifest " + dir.File("m.csv") +
                           " --methods ours,ours+basis.k=30,ours+clean.orient_faces=false"
                           " --only animal_1 --quiet --set basis.k=40 --out " +
                           dir.File("R2");
  ASSERT_EQ(testing::RunCommand(cmd2, &out, &err), 0) << err;
  {
    const json m = ShapeResult(dir.File("R2"), "animal_1")["methods"];
    EXPECT_FALSE(m["ours"].contains("own_prepare_seconds"));
    ASSERT_TRUE(m["ours+basis.k=30"].contains("own_prepare_seconds")) << m.dump();
    EXPECT_GT(m["ours+basis.k=30"]["own_prepare_stages"]["basis"].get<double>(), 0.0);
    EXPECT_FALSE(m["ours+basis.k=30"]["failed"].get<bool>());
    EXPECT_GE(m["ours+basis.k=30"]["rate"].get<double>(), 0.9);
    EXPECT_TRUE(m["ours+clean.orient_faces=false"]["failed"].get<bool>());
    EXPECT_NE(m["ours+clean.orient_faces=false"]["error"].get<std::string>().find(
                  "clean.* options must be the same for every method"),
              std::string::npos);
  }
  // Errors name the manifest's line.
  testing::WriteFile(dir.File("bad.csv"), "mesh,class\nscans/animal_1.off.xz,animal\n");
  EXPECT_EQ(testing::RunCommand(std::string(PCOFM_CLI) + " bench --manifest " +
                                    dir.File("bad.csv") + " --out " + dir.File("B"),
                                &out, &err),
            1);
  EXPECT_NE(err.find("bad.csv:1: the header must name the columns mesh and pairs"),
            std::string::npos)
      << err;
  testing::WriteFile(dir.File("dup.csv"),
                     "mesh,pairs\nscans/animal_1.off.xz,scans/truth/animal.pairs\n"
                     "scans/truth/../animal_1.off.xz,scans/truth/animal.pairs\n");
  EXPECT_EQ(testing::RunCommand(std::string(PCOFM_CLI) + " bench --manifest " +
                                    dir.File("dup.csv") + " --out " + dir.File("B"),
                                &out, &err),
            1);
  EXPECT_NE(err.find("dup.csv:3: a second shape named 'animal_1'"), std::string::npos) << err;
  EXPECT_EQ(testing::RunCommand(std::string(PCOFM_CLI) + " bench --manifest " + dir.File("m.csv") +
                                    " --dataset tosca --out " + dir.File("B"),
                                &out, &err),
            2);
}

}  // namespace
}  // namespace pcofm
