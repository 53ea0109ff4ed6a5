// `pcofm info`: output, JSON, exit codes and the single error line.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "pcofm/mesh/mesh_io.h"
#include "pcofm/tools/shapes.h"
#include "support/mesh_fixtures.h"
#include "support/testing.h"

namespace pcofm {
namespace {

using ::testing::HasSubstr;
using testing::RunCommand;
using ::testing::StartsWith;
using testing::TempDir;

const std::string kCli = PCOFM_CLI;

struct CliRun {
  int status = -1;
  std::string out, err;
};

CliRun Info(const std::string& args) {
  CliRun r;
  r.status = RunCommand(kCli + " info " + args, &r.out, &r.err);
  return r;
}

int Lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

// A bad input: exit 1, nothing on stdout, one line "pcofm: FILE: problem" on stderr.
void ExpectBadInput(const std::string& path, const std::string& problem) {
  const CliRun r = Info("'" + path + "'");
  EXPECT_EQ(r.status, 1) << path;
  EXPECT_EQ(r.out, "") << path;
  EXPECT_EQ(Lines(r.err), 1) << r.err;
  EXPECT_EQ(r.err, "pcofm: " + path + ": " + problem + "\n");
  // The same with --json.
  const CliRun j = Info("--json '" + path + "'");
  EXPECT_EQ(j.status, 1);
  EXPECT_EQ(j.out, "");
  EXPECT_EQ(j.err, r.err);
}

TEST(CliInfo, PrintsTheTable) {
  TempDir dir;
  SaveMesh(dir.File("cube.off"), testing::UnitCube());
  const CliRun r = Info(dir.File("cube.off"));
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_THAT(r.out, HasSubstr("vertices               8\n"));
  EXPECT_THAT(r.out, HasSubstr("faces                  12\n"));
  EXPECT_THAT(r.out, HasSubstr("edges                  18\n"));
  EXPECT_THAT(r.out, HasSubstr("surface area           6\n"));
  EXPECT_THAT(r.out, HasSubstr("euler characteristic   2\n"));
  EXPECT_THAT(r.out, HasSubstr("genus                  0\n"));
  EXPECT_THAT(r.out, HasSubstr("bbox max               [1, 1, 1]\n"));
  EXPECT_THAT(r.out, HasSubstr("findings               none\n"));
}

TEST(CliInfo, JsonHoldsTheSameNumbersAndEveryFinding) {
  TempDir dir;
  Mesh m = testing::Concat(testing::OpenCylinder(10, 3), testing::Tetrahedron(0.1, {5, 5, 5}));
  m.V.conservativeResize(m.V.rows() + 1, 3);
  m.V.bottomRows(1).setConstant(7.0);  // one isolated vertex
  SaveMesh(dir.File("m.ply"), m, Eigen::MatrixXd::Constant(m.V.rows(), 3, 0.5),
           SaveOptions{MeshFormat::kAuto, true, {}});
  const CliRun r = Info("--json " + dir.File("m.ply"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, "");
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["file"], dir.File("m.ply"));
  EXPECT_EQ(j["format"], "ply");
  EXPECT_EQ(j["vertices"], 35);
  EXPECT_EQ(j["faces"], 44);
  EXPECT_EQ(j["edges"], 76);
  EXPECT_EQ(j["components"], 2);
  EXPECT_EQ(j["boundary_loops"], 2);
  EXPECT_EQ(j["boundary_edges"], 20);
  EXPECT_EQ(j["euler_characteristic"], 2);  // cylinder 0 + tetrahedron 2
  EXPECT_TRUE(j["genus"].is_null());
  EXPECT_EQ(j["isolated_vertices"], 1);
  EXPECT_EQ(j["vertex_colors"], true);
  EXPECT_EQ(j["has_errors"], false);
  EXPECT_EQ(j["bbox"]["max"][0], 7.0);
  std::vector<std::string> codes;
  for (const auto& f : j["findings"]) codes.push_back(f["code"]);
  EXPECT_THAT(codes, ::testing::ElementsAre("isolated_vertices", "components", "boundary"));
  EXPECT_EQ(j["findings"][0]["level"], "repaired");
  EXPECT_EQ(j["findings"][0]["message"], "1 isolated vertex (used by no face)");
  EXPECT_EQ(j["findings"][2]["level"], "note");
}

TEST(CliInfo, ErrorsInTheMeshAreFindingsNotFailures) {
  TempDir dir;
  SaveMesh(dir.File("book.obj"), testing::Book());
  const CliRun r = Info("--json " + dir.File("book.obj"));
  EXPECT_EQ(r.status, 0);
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["has_errors"], true);
  EXPECT_EQ(j["findings"][0]["level"], "error");
  EXPECT_EQ(j["findings"][0]["code"], "non_manifold_edges");
}

TEST(CliInfo, BadInputIsOneLineAndExitOne) {
  TempDir dir;
  ExpectBadInput(dir.File("missing.off"), "no such file");
  ExpectBadInput(dir.path(), "is a directory");
  testing::WriteFile(dir.File("empty.off"), "");
  ExpectBadInput(dir.File("empty.off"), "empty file");
  testing::WriteFile(dir.File("m.xyz"), "1 2 3\n");
  ExpectBadInput(dir.File("m.xyz"), "unknown mesh format (expected .off, .obj, .ply or .stl)");
  testing::WriteFile(dir.File("t.off"), "OFF\n8 12 0\n0 0 0\n");
  ExpectBadInput(dir.File("t.off"),
                 "truncated: the header announces 8 vertices and 12 faces, more than the "
                 "remaining 6 bytes can hold");
  testing::WriteFile(dir.File("nan.off"), "OFF\n4 1 0\n0 0 0\n1 0 0\nnan 1 0\n0 0 1\n3 0 1 2\n");
  ExpectBadInput(dir.File("nan.off"), "line 5: vertex 2 has a non-finite coordinate");
  testing::WriteFile(dir.File("junk.ply"), std::string("\x01\x02\x03\x00\xff", 5));
  ExpectBadInput(dir.File("junk.ply"),
                 "not a PLY file (binary data where the 'ply' header should be)");
  testing::WriteFile(dir.File("has space.off"), "OFF\n");
  ExpectBadInput(dir.File("has space.off"), "header only: the vertex and face counts are missing");
}

TEST(CliInfo, UsageErrors) {
  CliRun r;
  r.status = RunCommand(kCli + " info", &r.out, &r.err);
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.err, StartsWith("pcofm: info: missing MESH\n"));
  r = Info("a.off b.off");
  EXPECT_EQ(r.status, 2);
  r = Info("--frobnicate a.off");
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.err, StartsWith("pcofm: info: unknown argument '--frobnicate'"));
  r = Info("--format xyz a.off");
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.err, "pcofm: --format: expected off, obj, ply or stl, got 'xyz'\n");
  r = Info("--help");
  EXPECT_EQ(r.status, 0);
  EXPECT_THAT(r.out, StartsWith("usage: pcofm info MESH"));
}

TEST(CliInfo, ReadsStandardInput) {
  TempDir dir;
  SaveMesh(dir.File("ico.off"), MakeIcosphere(1));
  SaveMesh(dir.File("ico.off.xz"), MakeIcosphere(1));
  SaveMesh(dir.File("ico.obj"), MakeIcosphere(1));
  for (const std::string& cmd :
       {"info - < " + dir.File("ico.off"), "info --json - < " + dir.File("ico.off.xz"),
        "info --format obj - < " + dir.File("ico.obj"),
        "info --format=off - < " + dir.File("ico.off")}) {
    CliRun r;
    r.status = RunCommand(kCli + " " + cmd, &r.out, &r.err);
    EXPECT_EQ(r.status, 0) << cmd << ": " << r.err;
    EXPECT_THAT(r.out, HasSubstr("42")) << cmd;
  }
  CliRun r;
  r.status = RunCommand(kCli + " info - < /dev/null", &r.out, &r.err);
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.err, "pcofm: <stdin>: empty file\n");
}

}  // namespace
}  // namespace pcofm
