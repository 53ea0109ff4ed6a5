// `pcofm detect --out-fmap / --out-fmap-c1` and the global -v / -vv flags.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/LU>

#include "pcofm/mesh_io.h"
#include "pcofm/npy.h"
#include "pcofm/shapes.h"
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
