#include "pcofm/options.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "pcofm/error.h"

namespace pcofm {
namespace {

TEST(DetectOptions, DefaultsAreThePapers) {
  const DetectOptions o;
  EXPECT_EQ(o.basis.k, 100);
  EXPECT_EQ(o.invariant_set.num_samples, 9);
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
