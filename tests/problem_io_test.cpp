// .npy matrices (npy.h) and saved Eq. 6 instances (problem_io.h).
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "pcofm/error.h"
#include "pcofm/fmap/problem_io.h"
#include "pcofm/fmap/solvers.h"
#include "pcofm/mesh/npy.h"
#include "support/mesh_fixtures.h"
#include "support/random_matrices.h"
#include "support/testing.h"

namespace pcofm {
namespace {

using testing::Gaussian;

using testing::TempDir;
using testing::WriteFile;

// A .npy file as numpy writes it by default: C order, header padded to 64 bytes.
std::string COrderNpy(const std::string& descr, int rows, int cols, const void* data,
                      size_t bytes) {
  std::string header = "{'descr': '" + descr + "', 'fortran_order': False, 'shape': (" +
                       std::to_string(rows) + ", " + std::to_string(cols) + "), }";
  header.append((64 - (10 + header.size() + 1) % 64) % 64, ' ');
  header.push_back('\n');
  std::string s("\x93NUMPY\x01\x00", 8);
  s.push_back(static_cast<char>(header.size() & 0xff));
  s.push_back(static_cast<char>(header.size() >> 8));
  s += header;
  s.append(static_cast<const char*>(data), bytes);
  return s;
}

TEST(Npy, RoundTripsDoublesAndIntegers) {
  TempDir dir;
  std::mt19937 rng(1);
  const Eigen::MatrixXd M = Gaussian(7, 3, rng);
  SaveNpy(dir.File("m.npy"), M);
  EXPECT_EQ(LoadNpy(dir.File("m.npy")), M);  // bit-exact
  Eigen::MatrixXi I(2, 4);
  I << 1, -2, 3, 4, 5, 6, 7, 2147483647;
  SaveNpy(dir.File("i.npy"), I);
  EXPECT_EQ(LoadNpy(dir.File("i.npy")), I.cast<double>());
  // The header is padded to a multiple of 64 bytes, as the format asks.
  const std::string bytes = testing::ReadFile(dir.File("m.npy"));
  const size_t header =
      static_cast<unsigned char>(bytes[8]) | (static_cast<unsigned char>(bytes[9]) << 8);
  EXPECT_EQ((10 + header) % 64, 0u);
  EXPECT_EQ(bytes.size(), 10 + header + 8 * 21);
}

TEST(Npy, ReadsCOrderAndOtherTypes) {
  TempDir dir;
  // numpy.arange(6).reshape(2, 3) as int64, C order.
  const long long v[6] = {0, 1, 2, 3, 4, 5};
  WriteFile(dir.File("c.npy"), COrderNpy("<i8", 2, 3, v, sizeof v));
  Eigen::MatrixXd expected(2, 3);
  expected << 0, 1, 2, 3, 4, 5;
  EXPECT_EQ(LoadNpy(dir.File("c.npy")), expected);
  const float f[2] = {0.5f, -1.25f};
  WriteFile(dir.File("f.npy"), COrderNpy("<f4", 2, 1, f, sizeof f));
  EXPECT_EQ(LoadNpy(dir.File("f.npy")), Eigen::Vector2d(0.5, -1.25));
}

TEST(Npy, BadFilesGiveOneClearError) {
  TempDir dir;
  auto message = [&](const std::string& name) {
    try {
      LoadNpy(dir.File(name));
    } catch (const Error& e) {
      EXPECT_EQ(e.subject(), dir.File(name));
      return std::string(e.problem());
    }
    ADD_FAILURE() << name << " loaded";
    return std::string();
  };
  EXPECT_NE(message("missing.npy"), "");
  WriteFile(dir.File("text.npy"), "hello, world");
  EXPECT_NE(message("text.npy").find("not a .npy file"), std::string::npos);
  const double d[4] = {1, 2, 3, 4};
  WriteFile(dir.File("short.npy"), COrderNpy("<f8", 2, 3, d, sizeof d));
  EXPECT_NE(message("short.npy").find("truncated"), std::string::npos);
  WriteFile(dir.File("complex.npy"), COrderNpy("<c16", 1, 2, d, sizeof d));
  EXPECT_NE(message("complex.npy").find("unsupported .npy dtype"), std::string::npos);
  WriteFile(dir.File("big.npy"), COrderNpy(">f8", 2, 2, d, sizeof d));
  EXPECT_NE(message("big.npy").find("unsupported .npy dtype"), std::string::npos);
}

class Opaque : public FunctionalMapTerm {
 public:
  explicit Opaque(int k) : k_(k) {}
  int size() const override { return k_; }
  std::string kind() const override { return "opaque"; }
  double Evaluate(const Eigen::MatrixXd& C, Eigen::MatrixXd* g) const override {
    if (g != nullptr) *g = 2 * C;
    return C.squaredNorm();
  }

 private:
  int k_;
};

TEST(ProblemIo, SavedProblemHasTheSameObjectiveAndStart) {
  TempDir dir;
  std::mt19937 rng(2);
  const int k = 9;
  FunctionalMapProblem p(k);
  p.AddDescriptorTerm("descriptors", Gaussian(k, 40, rng), Gaussian(k, 40, rng));  // compressed
  p.AddRegionTerm("regions/left arm", Gaussian(k, 3, rng), Gaussian(k, 3, rng), 0.5);
  p.AddLaplacianCommutativity("laplacian", Eigen::VectorXd::LinSpaced(k, 0, 2), 0.1);
  Eigen::MatrixXd X = Eigen::MatrixXd::Zero(k, k);
  X.topLeftCorner(4, 4) = Gaussian(4, 4, rng);
  p.AddOperatorCommutativity("orientation", X, -X, 3.0);
  const Eigen::MatrixXd start = DefaultStart(p);
  SaveProblem(p, dir.File("p"), &start);
  const LoadedProblem q = LoadProblem(dir.File("p"));
  EXPECT_EQ(q.problem.TermNames(), p.TermNames());
  for (const auto& name : p.TermNames()) {
    EXPECT_EQ(q.problem.Weight(name), p.Weight(name));
    EXPECT_EQ(q.problem.Term(name).kind(), p.Term(name).kind());
  }
  EXPECT_EQ(q.start, start);
  for (int trial = 0; trial < 3; ++trial) {
    const Eigen::MatrixXd C = Gaussian(k, k, rng);
    Eigen::MatrixXd g1, g2;
    const double f1 = p.Evaluate(C, &g1), f2 = q.problem.Evaluate(C, &g2);
    EXPECT_NEAR(f1, f2, 1e-12 * std::abs(f1));
    EXPECT_LT((g1 - g2).norm(), 1e-12 * g1.norm());
  }
  // Without a start, none is loaded.
  SaveProblem(p, dir.File("nostart"));
  EXPECT_EQ(LoadProblem(dir.File("nostart")).start.size(), 0);
}

TEST(ProblemIo, ErrorsNameTheTermOrTheFile) {
  TempDir dir;
  const int k = 4;
  FunctionalMapProblem p(k);
  p.AddTerm("my_prior", std::make_shared<Opaque>(k));
  try {
    SaveProblem(p, dir.File("p"));
    FAIL() << "saved a user term";
  } catch (const Error& e) {
    EXPECT_EQ(e.subject(), "my_prior");
  }
  EXPECT_THROW(LoadProblem(dir.File("absent")), Error);
  std::filesystem::create_directories(dir.File("bad"));
  WriteFile(dir.File("bad/problem.json"),
            "{\"format\": \"pcofm-problem\", \"version\": 1, "
            "\"k\": 4, \"terms\": [{\"name\": \"l\", \"type\": "
            "\"laplacian\", \"weight\": 1, \"eigenvalues\": "
            "\"../../etc/passwd\"}]}");
  try {
    LoadProblem(dir.File("bad"));
    FAIL() << "loaded a path outside the directory";
  } catch (const Error& e) {
    EXPECT_EQ(e.subject(), dir.File("bad") + "/problem.json");
  }
}

}  // namespace
}  // namespace pcofm
