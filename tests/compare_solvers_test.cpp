// BuildSymmetryProblem (the pipeline's Eq. 6 instance) and `pcofm compare-solvers`.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "pcofm/fmap/solvers.h"
#include "pcofm/mesh/mesh_io.h"
#include "pcofm/symmetry/pipeline.h"
#include "pcofm/tools/bend.h"
#include "pcofm/tools/shapes.h"
#include "support/testing.h"

namespace pcofm {
namespace {

using testing::RunCommand;
using testing::TempDir;

const std::string kCli = PCOFM_CLI;

// Bent, so that no orthogonal C satisfies every constraint exactly (on the exactly
// mirror-symmetric unbent mesh every solver reaches f = 0 up to rounding).
Mesh SmallAnimal() {
  AnimalOptions ao;
  ao.target_vertices = 1500;
  return BendNearIsometric(MakeMirrorAnimal(ao),
                           {{"front_left_leg", 0.5}, {"tail", 0.6}, {"neck", 0.3}})
      .mesh;
}

TEST(BuildSymmetryProblem, ReproducesThePipelinesC1) {
  DetectOptions o;
  o.basis.k = 30;
  o.solve_k = 24;  // the leading block, as the pipeline solves it
  o.agd.num_sources = 60;
  o.use_voting = false;
  o.refine_zoomout = false;
  const PreparedShape shape = PrepareShape(SmallAnimal(), o);
  const SymmetryResult r = DetectSymmetry(shape, o);
  ASSERT_EQ(r.path, "pairs");
  ASSERT_FALSE(r.regions.empty());
  const FunctionalMapProblem problem = BuildSymmetryProblem(shape, r.regions, o);
  EXPECT_EQ(problem.k(), 24);
  EXPECT_TRUE(problem.HasTerm("descriptors"));
  EXPECT_TRUE(problem.HasTerm("regions"));
  EXPECT_TRUE(problem.HasTerm("laplacian"));
  EXPECT_DOUBLE_EQ(problem.Weight("laplacian"), o.lambda);
  SolverOptions solver = o.solver;
  solver.basis = &shape.basis;
  const SolverResult c1 = OptimizeMap(problem, solver);
  ASSERT_EQ(c1.C.rows(), r.C1.rows());
  EXPECT_LT((c1.C - r.C1).norm(), 1e-12);
}

// The report of `pcofm compare-solvers` on a small generated animal.
class CompareSolversCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir;
    SaveMesh(dir_->File("animal.off"), SmallAnimal());
    std::string err;
    // k = 24: below the trust-region limit (25), above zoomout's start (20).
    status_ = RunCommand(kCli + " compare-solvers --k 24 --quiet --report " +
                             dir_->File("report.json") + " " + dir_->File("animal.off"),
                         &out_, &err);
    err_ = err;
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static nlohmann::json Report() {
    std::ifstream f(dir_->File("report.json"));
    return nlohmann::json::parse(f);
  }
  static const nlohmann::json& Solver(const nlohmann::json& j, const std::string& name) {
    for (const auto& s : j["solvers"])
      if (s["name"] == name) return s;
    ADD_FAILURE() << "no solver " << name;
    static const nlohmann::json none;
    return none;
  }

  static TempDir* dir_;
  static int status_;
  static std::string out_, err_;
};

TempDir* CompareSolversCli::dir_ = nullptr;
int CompareSolversCli::status_ = -1;
std::string CompareSolversCli::out_;
std::string CompareSolversCli::err_;

TEST_F(CompareSolversCli, ReportHasTheDocumentedShape) {
  ASSERT_EQ(status_, 0) << err_;
  EXPECT_EQ(err_, "");  // --quiet
  const nlohmann::json j = Report();
  ASSERT_TRUE(j.is_object());
  std::vector<std::string> keys;
  for (auto it = j.begin(); it != j.end(); ++it) keys.push_back(it.key());
  std::sort(keys.begin(), keys.end());
  EXPECT_EQ(keys, (std::vector<std::string>{"best_objective", "input", "instance", "k", "solvers",
                                            "start_seconds"}));
  EXPECT_EQ(j["input"], dir_->File("animal.off"));
  EXPECT_EQ(j["instance"], "c1");
  EXPECT_EQ(j["k"], 24);
  ASSERT_TRUE(j["solvers"].is_array());
  std::vector<std::string> names;
  for (const auto& s : j["solvers"]) {
    names.push_back(s["name"]);
    for (const char* key : {"objective", "orthogonality_error", "seconds"}) {
      ASSERT_TRUE(s.contains(key)) << s["name"] << " " << key;
      EXPECT_TRUE(s[key].is_number()) << s["name"] << " " << key;
    }
    ASSERT_TRUE(s.contains("iterations"));
    EXPECT_TRUE(s["iterations"].is_number_integer()) << s["name"];
    EXPECT_TRUE(s["converged"].is_boolean()) << s["name"];
    EXPECT_TRUE(s["termination"].is_string()) << s["name"];
    // The Riemannian gradient is measured for the constrained solvers only.
    const bool constrained = IsConstrained(ParseSolverType(s["name"]));
    EXPECT_EQ(s["gradient_norm"].is_number(), constrained) << s["name"];
    EXPECT_GE(s["objective"].get<double>(), 0.0);
    EXPECT_GE(s["seconds"].get<double>(), 0.0);
    EXPECT_FALSE(s.contains("skipped")) << "k = 24 is below the trust-region limit";
    EXPECT_FALSE(s.contains("trace")) << "only with --trace";
  }
  EXPECT_EQ(names, (std::vector<std::string>{"ceres-lbfgs", "ceres-trust-region", "wen-yin", "ls",
                                             "ir", "zoomout", "riemannian-trust-region"}));
  // The table on stdout names every solver.
  for (const auto& n : names) EXPECT_NE(out_.find(n), std::string::npos) << n;
}

TEST_F(CompareSolversCli, ConstrainedSolversConvergeAgreeAndAreOrthogonal) {
  ASSERT_EQ(status_, 0) << err_;
  const nlohmann::json j = Report();
  const nlohmann::json& rtr = Solver(j, "riemannian-trust-region");
  EXPECT_TRUE(rtr["converged"].get<bool>());
  EXPECT_LE(rtr["gradient_norm"].get<double>(), 1e-8);
  const double reference = rtr["objective"];
  for (const char* name :
       {"riemannian-trust-region", "ceres-lbfgs", "ceres-trust-region", "wen-yin"}) {
    const nlohmann::json& s = Solver(j, name);
    EXPECT_TRUE(s["converged"].get<bool>()) << name << ": " << s["termination"];
    EXPECT_LT(s["orthogonality_error"].get<double>(), 1e-8) << name;
    EXPECT_NEAR(s["objective"].get<double>(), reference, 1e-4 * reference) << name;
  }
  // ICP's Procrustes step returns orthogonal matrices too.
  EXPECT_LT(Solver(j, "ir")["orthogonality_error"].get<double>(), 1e-8);
}

TEST_F(CompareSolversCli, LeastSquaresIsTheUnconstrainedMinimum) {
  ASSERT_EQ(status_, 0) << err_;
  const nlohmann::json j = Report();
  const double ls = Solver(j, "ls")["objective"];
  // ls minimises the same objective without the constraint: nothing is lower.
  for (const char* name :
       {"riemannian-trust-region", "ceres-lbfgs", "ceres-trust-region", "wen-yin", "ir", "zoomout"})
    EXPECT_LE(ls, Solver(j, name)["objective"].get<double>() * (1 + 1e-8)) << name;
  // ... and it is not orthogonal on this instance (otherwise the test says nothing).
  EXPECT_GT(Solver(j, "ls")["orthogonality_error"].get<double>(), 1e-3);
}

TEST_F(CompareSolversCli, TrustRegionIsSkippedAboveItsLimitUnlessForced) {
  std::string out, err;
  // k = 26: just above the limit.
  ASSERT_EQ(RunCommand(kCli + " compare-solvers --k 26 --quiet --samples 300 --report " +
                           dir_->File("k26.json") + " " + dir_->File("animal.off"),
                       &out, &err),
            0)
      << err;
  std::ifstream f(dir_->File("k26.json"));
  const nlohmann::json j = nlohmann::json::parse(f);
  const nlohmann::json& tr = Solver(j, "ceres-trust-region");
  EXPECT_EQ(tr["skipped"].get<std::string>().rfind("k = 26 > 25: its dense Jacobian", 0), 0u)
      << tr["skipped"];
  EXPECT_TRUE(tr["objective"].is_null());
  EXPECT_NE(out.find("skipped"), std::string::npos);
  EXPECT_TRUE(Solver(j, "ceres-lbfgs")["objective"].is_number());
}

// detect --save-problems writes the instances it solved; compare-solvers re-solves
// one with the same solver and start and gets the same answer; --trace adds the
// iterations; the detect report says how every solve ended.
TEST_F(CompareSolversCli, SavedProblemsReproduceTheDetectSolves) {
  const std::string problems = dir_->File("problems"), report = dir_->File("detect.json");
  std::string out, err;
  ASSERT_EQ(RunCommand(kCli + " detect --k 24 --quiet --save-problems " + problems + " --report " +
                           report + " " + dir_->File("animal.off"),
                       &out, &err),
            0)
      << err;
  std::ifstream rf(report);
  const nlohmann::json detect = nlohmann::json::parse(rf);
  for (const char* name : {"c1", "c2"}) {
    SCOPED_TRACE(name);
    const nlohmann::json& solve = detect["solves"][name];
    ASSERT_TRUE(solve.is_object());
    EXPECT_EQ(solve["solver"], "riemannian-trust-region");
    EXPECT_TRUE(solve["converged"].get<bool>());
    EXPECT_EQ(solve["termination"], "gradient tolerance");
    EXPECT_LE(solve["gradient_norm"].get<double>(), 1e-8);
    ASSERT_TRUE(std::filesystem::exists(problems + "/" + name + "/problem.json"));
    const std::string again = dir_->File(std::string(name) + ".json");
    ASSERT_EQ(
        RunCommand(kCli + " compare-solvers " + problems + "/" + name +
                       " --solvers riemannian-trust-region,ls --trace --quiet --report " + again,
                   &out, &err),
        0)
        << err;
    std::ifstream f(again);
    const nlohmann::json j = nlohmann::json::parse(f);
    const nlohmann::json& rtr = Solver(j, "riemannian-trust-region");
    EXPECT_NEAR(rtr["objective"].get<double>(), solve["objective"].get<double>(),
                1e-9 * solve["objective"].get<double>());
    EXPECT_EQ(rtr["iterations"], solve["iterations"]);
    ASSERT_TRUE(rtr.contains("trace"));
    const auto& trace = rtr["trace"];
    ASSERT_EQ(trace["seconds"].size(), trace["objective"].size());
    ASSERT_EQ(trace["seconds"].size(), trace["gradient_norm"].size());
    EXPECT_GE(trace["seconds"].size(), 2u);
    EXPECT_LE(trace["gradient_norm"].back().get<double>(), 1e-8);
    // ir and zoomout need the mesh's basis, which a problem directory does not hold.
    EXPECT_NE(out.find("riemannian-trust-region"), std::string::npos);
  }
}

// A solve stopped at its iteration limit is reported, and warned about unless --quiet.
TEST_F(CompareSolversCli, DetectWarnsWhenASolveStopsAtItsLimit) {
  const std::string report = dir_->File("limited.json");
  std::string out, err;
  const std::string cmd = kCli + " detect --k 24 --set solver.max_iterations=1 --report " + report +
                          " " + dir_->File("animal.off");
  const int status = RunCommand(cmd, &out, &err);
  ASSERT_TRUE(status == 0 || status == 3) << err;
  EXPECT_NE(err.find("warning: the c1 solve (riemannian-trust-region) did not converge: "
                     "iteration limit after 1 iterations"),
            std::string::npos)
      << err;
  std::ifstream f(report);
  const nlohmann::json j = nlohmann::json::parse(f);
  EXPECT_FALSE(j["solves"]["c1"]["converged"].get<bool>());
  EXPECT_EQ(j["solves"]["c1"]["termination"], "iteration limit");
  EXPECT_GT(j["solves"]["c1"]["gradient_norm"].get<double>(), 1e-8);
  RunCommand(cmd + " --quiet", &out, &err);
  EXPECT_EQ(err.find("warning"), std::string::npos) << err;
}

TEST_F(CompareSolversCli, BadInputWritesNoReport) {
  std::string out, err;
  EXPECT_EQ(RunCommand(kCli + " compare-solvers --k 1 --report " + dir_->File("bad.json") + " " +
                           dir_->File("animal.off"),
                       &out, &err),
            1);
  EXPECT_EQ(err, "pcofm: --k: must be at least 2\n");
  EXPECT_EQ(RunCommand(kCli + " compare-solvers --report " + dir_->File("bad.json") + " " +
                           dir_->File("missing.off"),
                       &out, &err),
            1);
  EXPECT_EQ(out, "");
  EXPECT_FALSE(std::filesystem::exists(dir_->File("bad.json")));
  EXPECT_EQ(
      RunCommand(kCli + " compare-solvers --frobnicate " + dir_->File("animal.off"), &out, &err),
      2);
}

}  // namespace
}  // namespace pcofm
