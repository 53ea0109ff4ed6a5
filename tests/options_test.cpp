#include "pcofm/symmetry/options.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "pcofm/error.h"

namespace pcofm {
namespace {

TEST(DetectOptions, DefaultsAreThePapers) {
  const DetectOptions o;
  EXPECT_EQ(o.basis.k, 100);
  EXPECT_EQ(o.invariant_set.num_samples, 24);  // a cap (the paper's 9 in Paper())
  EXPECT_EQ(DetectOptions::Paper().invariant_set.num_samples, 9);
  EXPECT_DOUBLE_EQ(o.compete_below, 0.95);  // beyond the paper (0 in Paper())
  EXPECT_EQ(o.solve_k, 50);                 // beyond the paper (0 = basis.k in Paper())
  EXPECT_EQ(DetectOptions::Paper().solve_k, 0);
  EXPECT_DOUBLE_EQ(o.invariant_set.radius_factor, 0.2);
  EXPECT_EQ(o.sdf_threshold.clusters, 4);
  EXPECT_DOUBLE_EQ(o.voting.asym_factor, 0.07);
  EXPECT_DOUBLE_EQ(o.voting.vote_fraction, 0.5);
  EXPECT_DOUBLE_EQ(o.voting.wks_threshold, 0.15);
  EXPECT_DOUBLE_EQ(o.lambda, 0.1);
  EXPECT_EQ(o.agd.num_sources, 150);
  EXPECT_EQ(o.hks.num_scales, 10);
  EXPECT_EQ(o.wks.num_energies, 100);
}

TEST(DetectOptions, SetAndGetEveryOptionRoundTrips) {
  for (const auto& info : ListDetectOptions()) {
    DetectOptions o;
    const std::string v = GetDetectOption(o, info.name);
    EXPECT_EQ(v, info.default_value) << info.name;
    SetDetectOption(&o, info.name, v);
    EXPECT_EQ(GetDetectOption(o, info.name), v) << info.name;
  }
}

TEST(DetectOptions, SetChangesTheField) {
  DetectOptions o;
  SetDetectOption(&o, "voting.asym_factor", "0.05");
  EXPECT_DOUBLE_EQ(o.voting.asym_factor, 0.05);
  SetDetectOption(&o, "basis.normalization", "none");
  EXPECT_EQ(o.basis.normalization, LaplacianNormalization::kNone);
  SetDetectOption(&o, "solver.name", "wen-yin");
  EXPECT_EQ(o.solver.solver, SolverType::kWenYin);
  SetDetectOption(&o, "use_voting", "false");
  EXPECT_FALSE(o.use_voting);
}

TEST(DetectOptions, BadNamesAndValuesNameTheOption) {
  DetectOptions o;
  try {
    SetDetectOption(&o, "voting.nonsense", "1");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.subject(), "voting.nonsense");
  }
  try {
    SetDetectOption(&o, "basis.k", "ten");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.subject(), "basis.k");
  }
  EXPECT_THROW(SetDetectOption(&o, "lambda", "nan"), Error);
  EXPECT_THROW(SetDetectOption(&o, "use_voting", "maybe"), Error);
  EXPECT_THROW(SetDetectOption(&o, "solver.name", "newton"), Error);
}

TEST(DetectOptions, JsonNestedAndFlatAndYaml) {
  DetectOptions a, b, c;
  ParseDetectOptions(
      R"({"voting": {"asym_factor": 0.05}, "basis": {"k": 60}, "use_voting": false})", "a.json",
      false, &a);
  ParseDetectOptions(R"({"voting.asym_factor": 0.05, "basis.k": 60, "use_voting": false})",
                     "b.json", false, &b);
  ParseDetectOptions(
      "# comment\nvoting:\n  asym_factor: 0.05\nbasis:\n  k: 60\nuse_voting: false\n", "c.yaml",
      true, &c);
  for (const DetectOptions* o : {&a, &b, &c}) {
    EXPECT_DOUBLE_EQ(o->voting.asym_factor, 0.05);
    EXPECT_EQ(o->basis.k, 60);
    EXPECT_FALSE(o->use_voting);
  }
  EXPECT_THROW(ParseDetectOptions("{not json", "x.json", false, &a), Error);
  EXPECT_THROW(ParseDetectOptions("voting\n", "x.yaml", true, &a), Error);
}

// Issue 14: these members had no name before the fields were declared beside the structs.
TEST(DetectOptions, EveryStageFieldIsReachableByName) {
  DetectOptions o;
  SetDetectOption(&o, "basis.sigma", "-0.001");
  SetDetectOption(&o, "basis.check_multiplicity", "false");
  SetDetectOption(&o, "hks.normalize", "false");
  SetDetectOption(&o, "wks.normalize", "false");
  SetDetectOption(&o, "agd.normalize", "false");
  SetDetectOption(&o, "sdf.max_samples", "123");
  SetDetectOption(&o, "clean.orient_faces", "false");
  SetDetectOption(&o, "solver.retraction", "exponential");
  SetDetectOption(&o, "solver.determinant", "-1");
  SetDetectOption(&o, "solver.lbfgs_rank", "7");
  SetDetectOption(&o, "solver.parameter_tolerance", "1e-9");
  SetDetectOption(&o, "solver.wen_yin.memory", "0.5");
  SetDetectOption(&o, "solver.zoomout.step", "3");
  SetDetectOption(&o, "solver.zoomout.search.method", "brute-force");
  SetDetectOption(&o, "solver.icp.sample_seed", "4000000000");
  EXPECT_DOUBLE_EQ(o.basis.sigma, -0.001);
  EXPECT_FALSE(o.basis.check_multiplicity);
  EXPECT_FALSE(o.hks.normalize);
  EXPECT_FALSE(o.wks.normalize);
  EXPECT_FALSE(o.agd.normalize);
  EXPECT_EQ(o.sdf.max_samples, 123);
  EXPECT_FALSE(o.clean.orient_faces);
  EXPECT_EQ(o.solver.retraction, OrthogonalGroupManifold::Retraction::kExponential);
  EXPECT_EQ(o.solver.determinant, -1);
  EXPECT_EQ(o.solver.lbfgs_rank, 7);
  EXPECT_DOUBLE_EQ(o.solver.parameter_tolerance, 1e-9);
  EXPECT_DOUBLE_EQ(o.solver.wen_yin.memory, 0.5);
  EXPECT_EQ(o.solver.zoomout.step, 3);
  EXPECT_EQ(o.solver.zoomout.search.method, NearestNeighborMethod::kBruteForce);
  EXPECT_EQ(o.solver.icp.sample_seed, 4000000000u);
  // Every listed name is unique, and every field changed above is listed with its range.
  std::set<std::string> names;
  for (const auto& info : ListDetectOptions()) {
    EXPECT_TRUE(names.insert(info.name).second) << info.name;
    if (info.type == "int" || info.type == "double") {
      EXPECT_FALSE(info.range.empty()) << info.name;
    }
  }
  EXPECT_EQ(names.count("solver.zoomout.search.kdtree_dims"), 1u);
}

TEST(DetectOptions, ValuesOutsideTheRangeAreErrorsNamingTheField) {
  DetectOptions o;
  for (const auto& [name, value] :
       std::vector<std::pair<std::string, std::string>>{{"basis.k", "0"},
                                                        {"voting.vote_fraction", "1.5"},
                                                        {"lambda", "-1"},
                                                        {"solver.determinant", "2"},
                                                        {"basis.sigma", "0.5"},
                                                        {"solver.trust_region.acceptance", "0"},
                                                        {"pairs.max_points", "13"}}) {
    try {
      SetDetectOption(&o, name, value);
      FAIL() << name << " = " << value;
    } catch (const Error& e) {
      EXPECT_EQ(e.subject(), name);
      EXPECT_NE(e.problem().find("must be"), std::string::npos) << e.problem();
    }
  }
  EXPECT_TRUE(o.IsValid());  // nothing was set
  // A struct filled in code is checked by IsValid, which names the first bad field.
  std::string error;
  o.voting.vote_fraction = 2;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_EQ(error.rfind("voting.vote_fraction: must be in [0, 1]", 0), 0u) << error;
  o = DetectOptions();
  o.basis.ncv = 50;  // must exceed k = 100
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_EQ(error.rfind("basis.ncv:", 0), 0u) << error;
  try {
    CheckDetectOptions(o);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.subject(), "basis.ncv");
  }
  o = DetectOptions();
  o.solver.solver = static_cast<SolverType>(99);
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_EQ(error.rfind("solver.name:", 0), 0u) << error;
}

TEST(DetectOptions, PaperDiffersFromTheDefaultOnlyWhereThePaperDoes) {
  const DetectOptions ours, paper = DetectOptions::Paper();
  EXPECT_TRUE(paper.IsValid());
  std::set<std::string> different;
  for (const auto& info : ListDetectOptions())
    if (GetDetectOption(paper, info.name) != GetDetectOption(ours, info.name))
      different.insert(info.name);
  const std::set<std::string> expected = {"pairs.selection",    "pairs.pair_wks_threshold",
                                          "refine_zoomout",     "restrict_to_parts",
                                          "retry_unreliable",   "separate_parts.enabled",
                                          "orientation_weight", "invariant_set.num_samples",
                                          "compete_below",      "solve_k"};
  EXPECT_EQ(different, expected);
  EXPECT_EQ(paper.pairs.selection, PairSelection::kUnionOfAmbiguous);
  EXPECT_EQ(paper.basis.k, 100);
  EXPECT_DOUBLE_EQ(paper.lambda, 0.1);
}

TEST(DetectOptions, YamlFlowMapsAndQuotedHashes) {
  DetectOptions o;
  ParseDetectOptions(
      "basis: {k: 60, solver: \"sparselu\"}  # a comment\n"
      "voting:\n  asym_factor: 0.05 # another\n",
      "f.yaml", true, &o);
  EXPECT_EQ(o.basis.k, 60);
  EXPECT_EQ(o.basis.solver, ShiftInvertSolver::kSparseLU);
  EXPECT_DOUBLE_EQ(o.voting.asym_factor, 0.05);
  // '#' inside quotes is part of the value, not a comment: the value is quoted whole.
  try {
    ParseDetectOptions("solver:\n  name: \"wen#yin\"\n", "f.yaml", true, &o);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.subject(), "solver.name");
    EXPECT_NE(e.problem().find("'wen#yin'"), std::string::npos) << e.problem();
  }
  try {
    ParseDetectOptions("basis: {k: [1, 2]}\n", "f.yaml", true, &o);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.subject(), "basis.k");
  }
  try {
    ParseDetectOptions("basis: {k: 60\n", "f.yaml", true, &o);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.subject(), "f.yaml");
    EXPECT_NE(e.problem().find("invalid YAML"), std::string::npos) << e.problem();
  }
}

TEST(DetectOptions, ToJsonParsesBackToTheSameOptions) {
  DetectOptions o;
  o.lambda = 0.25;
  o.basis.k = 80;
  DetectOptions back;
  ParseDetectOptions(DetectOptionsToJson(o), "dump.json", false, &back);
  EXPECT_EQ(DetectOptionsToJson(back), DetectOptionsToJson(o));
  EXPECT_DOUBLE_EQ(back.lambda, 0.25);
  EXPECT_EQ(back.basis.k, 80);
}

}  // namespace
}  // namespace pcofm

namespace pcofm {
namespace {

// Found by options_fuzzer: a number too large for a double made nlohmann throw
// out_of_range (not parse_error), which escaped as an internal error.
TEST(DetectOptions, HugeJsonNumberIsAnError) {
  DetectOptions o;
  try {
    ParseDetectOptions(R"({"lambda": 1e99999})", "o.json", false, &o);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.subject(), "o.json");
    EXPECT_EQ(e.problem().rfind("invalid JSON", 0), 0u) << e.problem();
  }
}

// Found by options_fuzzer: control bytes in an option's name or value ended up
// in the one-line error message.
TEST(DetectOptions, ErrorsAreOneLineWhateverTheBytes) {
  DetectOptions o;
  for (const std::string& text :
       {std::string("bas\ris:\n  k: 1\n"), std::string("basis:\n  k: 1\r2\n"),
        std::string("a\0b: 1\n", 7)}) {
    try {
      ParseDetectOptions(text, "o.yaml", true, &o);
      FAIL() << text;
    } catch (const Error& e) {
      EXPECT_EQ(std::string(e.what()).find_first_of(std::string("\r\n\0", 3)), std::string::npos)
          << e.what();
    }
  }
  try {
    ParseDetectOptions("{\"voting.\\nx\": 1}", "o.json", false, &o);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace pcofm
