// `pcofm detect --out-fmap / --out-fmap-c1` and the global -v / -vv flags.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/LU>

#include "pcofm/geometry/laplacian.h"
#include "pcofm/mesh/mesh_io.h"
#include "pcofm/mesh/npy.h"
#include "pcofm/tools/shapes.h"
#include "support/mesh_fixtures.h"
#include "support/testing.h"

namespace pcofm {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using testing::RunCommand;
using testing::TempDir;

const std::string kCli = PCOFM_CLI;
constexpr int kK = 30;

// Rows of whitespace-separated numbers.
Eigen::MatrixXd ReadTextMatrix(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::vector<double>> rows;
  for (std::string line; std::getline(in, line);) {
    std::istringstream ss(line);
    rows.emplace_back();
    for (double x; ss >> x;) rows.back().push_back(x);
  }
  if (rows.empty()) return {};
  Eigen::MatrixXd M(rows.size(), rows[0].size());
  for (size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(rows[i].size(), rows[0].size()) << "row " << i;
    for (size_t j = 0; j < rows[i].size() && j < rows[0].size(); ++j) M(i, j) = rows[i][j];
  }
  return M;
}

class DetectOutputs : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir;
    ShapeOptions o;
    o.target_vertices = 1500;
    SaveMesh(dir_->File("animal.off"), MakeShape("animal", o).mesh);
  }
  static void TearDownTestSuite() { delete dir_; }
  static std::string Detect(const std::string& extra, int* status, std::string* err) {
    const std::string cmd = kCli + " detect " + dir_->File("animal.off") + " --quiet --k " +
                            std::to_string(kK) + " " + extra;
    *status = RunCommand(cmd, nullptr, err);
    return cmd;
  }
  static TempDir* dir_;
};
TempDir* DetectOutputs::dir_ = nullptr;

TEST_F(DetectOutputs, FunctionalMapsAreWrittenAsNpyOrTextAndAgree) {
  int status = 0;
  std::string err;
  // Two runs (detection is deterministic): each map once as .npy, once as text.
  Detect("--out-fmap " + dir_->File("c2.npy") + " --out-fmap-c1 " + dir_->File("c1.txt"), &status,
         &err);
  ASSERT_TRUE(status == 0 || status == 3) << err;
  Detect("--out-fmap " + dir_->File("c2.txt") + " --out-fmap-c1 " + dir_->File("c1.NPY"), &status,
         &err);
  ASSERT_TRUE(status == 0 || status == 3) << err;

  const Eigen::MatrixXd c1 = LoadNpy(dir_->File("c1.NPY"));
  const Eigen::MatrixXd c1_text = ReadTextMatrix(dir_->File("c1.txt"));
  const Eigen::MatrixXd c2 = LoadNpy(dir_->File("c2.npy"));
  const Eigen::MatrixXd c2_text = ReadTextMatrix(dir_->File("c2.txt"));
  ASSERT_EQ(c1.rows(), kK);
  ASSERT_EQ(c1.cols(), kK);
  ASSERT_EQ(c2.rows(), kK);
  ASSERT_EQ(c2.cols(), kK);
  ASSERT_EQ(c1_text.rows(), kK);
  ASSERT_EQ(c1_text.cols(), kK);
  ASSERT_EQ(c2_text.rows(), kK);
  ASSERT_EQ(c2_text.cols(), kK);
  // 17 significant digits: the text is the binary value.
  EXPECT_EQ((c1 - c1_text).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ((c2 - c2_text).cwiseAbs().maxCoeff(), 0.0);
  // C1 is the Eq. 6 solution: orthogonal, and a reflection of a mirror-built shape
  // maps the constant function (phi_0) to itself.
  EXPECT_LT((c1.transpose() * c1 - Eigen::MatrixXd::Identity(kK, kK)).norm(), 1e-8);
  EXPECT_NEAR(std::abs(c1.determinant()), 1.0, 1e-8);
  EXPECT_NEAR(std::abs(c1(0, 0)), 1.0, 1e-3);
  EXPECT_TRUE(c2.allFinite());
}

TEST_F(DetectOutputs, PlyCarriesThePairDistanceAndTheRegions) {
  int status = 0;
  std::string err;
  Detect("--out-ply " + dir_->File("coloured.ply"), &status, &err);
  ASSERT_EQ(status, 0) << err;
  const std::string text = testing::ReadFile(dir_->File("coloured.ply"));
  ASSERT_THAT(text, HasSubstr("property uchar blue\nproperty float quality\n"
                              "property float pair_distance\nproperty float region\n"));
  const Mesh mesh = LoadMesh(dir_->File("animal.off"));
  std::istringstream in(text.substr(text.find("end_header\n") + 11));
  int matched = 0, labelled = 0;
  double span = mesh.V.col(0).maxCoeff() - mesh.V.col(0).minCoeff();
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    std::string line;
    ASSERT_TRUE(std::getline(in, line));
    std::istringstream row(line);
    std::vector<double> f;
    for (double x; row >> x;) f.push_back(x);
    ASSERT_EQ(f.size(), 9u) << line;
    EXPECT_EQ(f[6], f[7]);
    // The animal is mirror-built in x: its mirror pair is 2 |x| apart.
    if (std::abs(f[7] - 2 * std::abs(mesh.V(v, 0))) < 0.02 * span) ++matched;
    if (f[8] >= 0) ++labelled;
    EXPECT_GE(f[8], -1.0);
  }
  EXPECT_GT(matched, 0.9 * mesh.num_vertices());
  EXPECT_GT(labelled, 0);  // the reliable regions of step 1.3
  EXPECT_LT(labelled, mesh.num_vertices());
}

TEST_F(DetectOutputs, AnUnwritableMapFailsTheRunAndLeavesNoOutput) {
  int status = 0;
  std::string err;
  const std::string map = dir_->File("bad_run.map");
  Detect("--out-map " + map + " --out-fmap " + dir_->File("missing_dir/c2.npy"), &status, &err);
  EXPECT_EQ(status, 1) << err;
  EXPECT_THAT(err, HasSubstr("missing_dir/c2.npy"));
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  EXPECT_FALSE(std::ifstream(map).good()) << "the vertex map of a failed run was left behind";
}

// Rows of DIR/summary.csv (header checked, fields split on commas; no quoting in
// these rows but the error's, which is the last field).
std::vector<std::vector<std::string>> ReadSummary(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "mesh,status,exit,confidence,seconds,error");
  std::vector<std::vector<std::string>> rows;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    size_t start = 0;
    for (int i = 0; i < 5; ++i) {
      const size_t comma = line.find(',', start);
      f.push_back(line.substr(start, comma - start));
      start = comma + 1;
    }
    f.push_back(line.substr(start));
    rows.push_back(f);
  }
  return rows;
}

bool Exists(const std::string& path) { return std::ifstream(path).good(); }

TEST_F(DetectOutputs, BatchRunsEveryMeshReportsFailuresAndSkipsFinishedOnes) {
  TempDir in, out;
  SaveMesh(in.File("b_animal.off"), LoadMesh(dir_->File("animal.off")));
  SaveMesh(in.File("c_sphere.off"), MakeIcosphere(3, 1.0));
  {
    std::ofstream bad(in.File("a_bad.off"));
    bad << "OFF\n3 1 0\n0 0 0\n1 0 0\n";  // truncated
  }
  std::ofstream(in.File("notes.txt")) << "not a mesh\n";  // ignored: not a mesh name
  const std::string cmd = kCli + " detect " + in.path() + " --out-dir " + out.path() + " --k " +
                          std::to_string(kK) + " --jobs 2 --quiet";
  std::string err;
  EXPECT_EQ(RunCommand(cmd, nullptr, &err), 1) << err;  // one mesh failed
  EXPECT_THAT(err, HasSubstr("a_bad.off: truncated"));
  auto rows = ReadSummary(out.File("summary.csv"));
  ASSERT_EQ(rows.size(), 3u);
  // Input order (the directory sorted), whatever order the two jobs finished in.
  EXPECT_THAT(rows[0][0], HasSubstr("a_bad.off"));
  EXPECT_EQ(rows[0][1], "error");
  EXPECT_EQ(rows[0][2], "1");
  EXPECT_THAT(rows[0][5], HasSubstr("truncated"));
  EXPECT_FALSE(Exists(out.File("a_bad.map")));
  EXPECT_FALSE(Exists(out.File("a_bad.json")));
  EXPECT_THAT(rows[1][0], HasSubstr("b_animal.off"));
  EXPECT_EQ(rows[1][1], "ok");
  EXPECT_EQ(rows[1][2], "0");
  EXPECT_GT(std::stod(rows[1][3]), 0.5);
  EXPECT_THAT(rows[2][0], HasSubstr("c_sphere.off"));
  EXPECT_TRUE(rows[2][1] == "ok" || rows[2][1] == "no_symmetry") << rows[2][1];
  EXPECT_EQ(rows[2][2], rows[2][1] == "ok" ? "0" : "3");
  for (const char* stem : {"b_animal", "c_sphere"}) {
    EXPECT_TRUE(Exists(out.File(std::string(stem) + ".map"))) << stem;
    EXPECT_TRUE(Exists(out.File(std::string(stem) + ".json"))) << stem;
  }
  // The map is the one a single run writes.
  ASSERT_TRUE(RunCommand(kCli + " detect " + in.File("b_animal.off") + " --quiet --k " +
                             std::to_string(kK) + " --out-map " + out.File("single.map"),
                         nullptr, &err) == 0)
      << err;
  EXPECT_EQ(testing::ReadFile(out.File("single.map")), testing::ReadFile(out.File("b_animal.map")));

  // Again: the finished meshes are skipped (their rows keep the confidence), the
  // failed one is tried again.
  EXPECT_EQ(RunCommand(cmd, nullptr, &err), 1) << err;
  rows = ReadSummary(out.File("summary.csv"));
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0][1], "error");
  EXPECT_EQ(rows[1][1], "skipped");
  EXPECT_EQ(rows[1][2], "0");
  EXPECT_GT(std::stod(rows[1][3]), 0.5);
  EXPECT_EQ(rows[2][1], "skipped");
}

TEST_F(DetectOutputs, BatchRefusesCollidingNamesAndPerFileOutputs) {
  TempDir a, b, out;
  SaveMesh(a.File("m.off"), MakeIcosphere(1, 1.0));
  SaveMesh(b.File("m.off.xz"), MakeIcosphere(1, 1.0));
  std::string err;
  EXPECT_EQ(RunCommand(kCli + " detect " + a.File("m.off") + " " + b.File("m.off.xz") +
                           " --out-dir " + out.path(),
                       nullptr, &err),
            1);
  EXPECT_THAT(err, HasSubstr("same name"));
  EXPECT_FALSE(Exists(out.File("summary.csv")));
  EXPECT_EQ(
      RunCommand(kCli + " detect " + a.File("m.off") + " " + b.File("m.off.xz"), nullptr, &err), 2);
  EXPECT_THAT(err, HasSubstr("--out-dir"));
  EXPECT_EQ(RunCommand(kCli + " detect " + a.File("m.off") + " --out-dir " + out.path() +
                           " --out-map " + out.File("x.map"),
                       nullptr, &err),
            2);
  EXPECT_EQ(RunCommand(kCli + " detect " + a.File("m.off") + " --jobs 2", nullptr, &err), 2);
  EXPECT_THAT(err, HasSubstr("--jobs needs --out-dir"));
}

TEST(EvaluatePly, PerVertexErrorAgainstATruthMap) {
  TempDir dir;
  ShapeOptions o;
  o.target_vertices = 1200;
  const GeneratedShape g = MakeShape("animal", o);  // symmetry: x -> -x
  SaveMesh(dir.File("a.off"), g.mesh);
  const int n = g.mesh.num_vertices();
  std::string truth, identity;
  for (int v = 0; v < n; ++v) {
    truth += std::to_string(g.symmetry[static_cast<size_t>(v)]) + "\n";
    identity += std::to_string(v) + "\n";
  }
  testing::WriteFile(dir.File("truth.map"), truth);
  testing::WriteFile(dir.File("identity.map"), identity);
  std::string err;
  // The identity is wrong by |x_v - x_T(v)| = 2 |x_v| at every vertex.
  ASSERT_EQ(
      RunCommand(kCli + " evaluate " + dir.File("a.off") + " --map " + dir.File("identity.map") +
                     " --truth " + dir.File("truth.map") + " --out-ply " + dir.File("e.ply"),
                 nullptr, &err),
      0)
      << err;
  const std::string text = testing::ReadFile(dir.File("e.ply"));
  ASSERT_THAT(text, HasSubstr("property float quality\nproperty float error\n"));
  const double area = SurfaceArea(g.mesh.V, g.mesh.F);
  const double eps = std::sqrt(area / (20 * M_PI));
  std::istringstream in(text.substr(text.find("end_header\n") + 11));
  for (int v = 0; v < n; ++v) {
    std::string line;
    ASSERT_TRUE(std::getline(in, line));
    std::istringstream row(line);
    std::vector<double> f;
    for (double x; row >> x;) f.push_back(x);
    ASSERT_EQ(f.size(), 8u) << line;
    EXPECT_NEAR(f[7], 2 * std::abs(g.mesh.V(v, 0)) / eps, 1e-4) << v;
  }
  EXPECT_EQ(RunCommand(kCli + " evaluate " + dir.File("a.off") + " --map " + dir.File("truth.map") +
                           " --truth " + dir.File("truth.map") + " --out-ply " + dir.File("e.off"),
                       nullptr, &err),
            1);
  EXPECT_THAT(err, HasSubstr("needs a .ply"));
}

TEST(Verbose, FlagsAnywhereTurnOnTheLibraryLog) {
  TempDir dir;
  SaveMesh(dir.File("sphere.off"), MakeIcosphere(2, 1.0));
  const std::string mesh = dir.File("sphere.off");
  std::string err;
  ASSERT_EQ(RunCommand(kCli + " spectrum --k 8 --quiet " + mesh, nullptr, &err), 0) << err;
  EXPECT_THAT(err, Not(HasSubstr("eigenbasis: n=")));
  ASSERT_EQ(RunCommand(kCli + " -v spectrum --k 8 --quiet " + mesh, nullptr, &err), 0) << err;
  EXPECT_THAT(err, HasSubstr("eigenbasis: n="));
  ASSERT_EQ(RunCommand(kCli + " spectrum " + mesh + " --k 8 --verbose --quiet", nullptr, &err), 0)
      << err;
  EXPECT_THAT(err, HasSubstr("eigenbasis: n="));
  ASSERT_EQ(
      RunCommand("PCOFM_VERBOSE=1 " + kCli + " spectrum --k 8 --quiet " + mesh, nullptr, &err), 0)
      << err;
  EXPECT_THAT(err, HasSubstr("eigenbasis: n="));
}

TEST_F(DetectOutputs, DoubleVerboseLogsEverySolverIteration) {
  std::string err;
  const int status =
      RunCommand(kCli + " -vv detect " + dir_->File("animal.off") + " --quiet --k 20 --no-zoomout",
                 nullptr, &err);
  ASSERT_TRUE(status == 0 || status == 3) << err;
  EXPECT_THAT(err, HasSubstr("rtr iteration 1 "));
  EXPECT_THAT(err, HasSubstr("eigenbasis: n="));
}

}  // namespace
}  // namespace pcofm
