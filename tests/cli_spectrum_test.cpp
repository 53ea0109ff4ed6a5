// `pcofm spectrum`: table, JSON, and the single error line.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "pcofm/mesh/mesh_io.h"
#include "pcofm/tools/shapes.h"
#include "support/testing.h"

namespace pcofm {
namespace {

using ::testing::HasSubstr;
using testing::RunCommand;
using testing::TempDir;

const std::string kCli = PCOFM_CLI;

TEST(CliSpectrum, JsonEigenvaluesOfASphere) {
  TempDir dir;
  SaveMesh(dir.File("sphere.off"), MakeIcosphere(3, 2.0));
  std::string out, err;
  ASSERT_EQ(RunCommand(kCli + " spectrum --k 10 --json " + dir.File("sphere.off"), &out, &err), 0)
      << err;
  const auto j = nlohmann::json::parse(out);
  EXPECT_EQ(j["vertices"], 642);
  EXPECT_EQ(j["k"], 10);
  EXPECT_EQ(j["normalization"], "mass");
  ASSERT_EQ(j["eigenvalues"].size(), 10u);
  EXPECT_NEAR(j["eigenvalues"][0].get<double>(), 0.0, 1e-9);
  // l = 1: 2 / r^2 = 0.5 (three times), l = 2: 6 / r^2 = 1.5 (five times).
  for (int i = 1; i <= 3; ++i) EXPECT_NEAR(j["eigenvalues"][i].get<double>(), 0.5, 0.005);
  for (int i = 4; i <= 8; ++i) EXPECT_NEAR(j["eigenvalues"][i].get<double>(), 1.5, 0.02);
  EXPECT_GE(j["eigensolve_seconds"].get<double>(), 0.0);
}

TEST(CliSpectrum, TableAndNormalizationNone) {
  TempDir dir;
  SaveMesh(dir.File("sphere.off"), MakeIcosphere(2, 1.0));
  std::string out, err;
  ASSERT_EQ(
      RunCommand(kCli + " spectrum --k 4 --normalization none --quiet " + dir.File("sphere.off"),
                 &out, &err),
      0);
  EXPECT_EQ(err, "");
  EXPECT_THAT(out, HasSubstr("normalization  none\n"));
  EXPECT_THAT(out, HasSubstr("    3  "));
  EXPECT_THAT(out, HasSubstr("time           "));
}

TEST(CliSpectrum, CoarseToFineMethod) {
  // Level 5 (10,242 vertices) is big enough for a coarse problem at k = 10.
  TempDir dir;
  SaveMesh(dir.File("sphere.off"), MakeIcosphere(5, 2.0));
  std::string out, err;
  ASSERT_EQ(RunCommand(kCli + " spectrum --k 10 --json --quiet --method coarse-to-fine " +
                           dir.File("sphere.off"),
                       &out, &err),
            0)
      << err;
  const auto j = nlohmann::json::parse(out);
  EXPECT_EQ(j["method"], "coarse-to-fine");
  EXPECT_GT(j["coarse_size"].get<int>(), 0);
  EXPECT_LE(j["max_residual"].get<double>(), 0.15);
  for (int i = 1; i <= 3; ++i) EXPECT_NEAR(j["eigenvalues"][i].get<double>(), 0.5, 0.005);
  EXPECT_EQ(RunCommand(kCli + " spectrum --method fast " + dir.File("sphere.off"), &out, &err), 1);
  EXPECT_EQ(err, "pcofm: --method: expected exact, coarse-to-fine or auto, got 'fast'\n");
}

TEST(CliSpectrum, BadInputIsOneLine) {
  TempDir dir;
  SaveMesh(dir.File("tiny.off"), MakeIcosphere(0, 1.0));  // 12 vertices
  std::string out, err;
  EXPECT_EQ(RunCommand(kCli + " spectrum --k 12 " + dir.File("tiny.off"), &out, &err), 1);
  EXPECT_EQ(out, "");
  EXPECT_THAT(err, HasSubstr("pcofm: --k: must be smaller than the number of vertices (12)\n"));
  EXPECT_EQ(RunCommand(kCli + " spectrum --normalization area " + dir.File("tiny.off"), &out, &err),
            1);
  EXPECT_EQ(err, "pcofm: --normalization: expected mass or none, got 'area'\n");
  EXPECT_EQ(RunCommand(kCli + " spectrum " + dir.File("missing.off"), &out, &err), 1);
  EXPECT_EQ(out, "");
  EXPECT_EQ(RunCommand(kCli + " spectrum --frobnicate " + dir.File("tiny.off"), &out, &err), 2);
}

}  // namespace
}  // namespace pcofm
