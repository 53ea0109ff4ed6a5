#include "pcofm/fmap/functional_map.h"
#include "support/random_matrices.h"

#include <ceres/gradient_checker.h>
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>

#include <Eigen/QR>

#include "pcofm/error.h"
#include "pcofm/fmap/residuals.h"

namespace pcofm {
namespace {

using testing::Gaussian;

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Checks df/dC against central differences in every entry (and a random direction).
template <typename F>
void ExpectGradientMatchesFiniteDifferences(F f, const Eigen::MatrixXd& C, double rel_tol) {
  Eigen::MatrixXd G;
  f(C, &G);
  ASSERT_EQ(G.rows(), C.rows());
  ASSERT_EQ(G.cols(), C.cols());
  const double h = 1e-4;
  Eigen::MatrixXd numeric(C.rows(), C.cols());
  for (Eigen::Index j = 0; j < C.cols(); ++j) {
    for (Eigen::Index i = 0; i < C.rows(); ++i) {
      Eigen::MatrixXd Cp = C, Cm = C;
      Cp(i, j) += h;
      Cm(i, j) -= h;
      numeric(i, j) = (f(Cp, nullptr) - f(Cm, nullptr)) / (2 * h);
    }
  }
  EXPECT_LT((G - numeric).norm(), rel_tol * (1.0 + G.norm())) << "analytic\n"
                                                              << G << "\nnumeric\n"
                                                              << numeric;
}

void ExpectCostFunctionJacobianCorrect(const ceres::CostFunction& cost, int k, std::mt19937& rng) {
  ceres::NumericDiffOptions nd;
  const std::vector<const ceres::Manifold*>* euclidean = nullptr;
  ceres::GradientChecker checker(&cost, euclidean, nd);
  const RowMatrix C = Gaussian(k, k, rng);
  const double* params[] = {C.data()};
  ceres::GradientChecker::ProbeResults results;
  EXPECT_TRUE(checker.Probe(params, 1e-7, &results)) << results.error_log;
}

TEST(Residuals, HandWrittenJacobiansMatchNumericDifferentiation) {
  std::mt19937 rng(1);
  const int k = 5, q = 7;
  const LinearConstraintResidual linear(Gaussian(k, q, rng), Gaussian(k, q, rng));
  EXPECT_EQ(linear.num_residuals(), k * q);
  ExpectCostFunctionJacobianCorrect(linear, k, rng);
  Eigen::VectorXd lambda = Eigen::VectorXd::LinSpaced(k, 0.0, 3.0);
  const LaplacianCommutativityResidual lap(lambda);
  EXPECT_EQ(lap.num_residuals(), k * k);
  ExpectCostFunctionJacobianCorrect(lap, k, rng);
  const OperatorCommutativityResidual op(Gaussian(k, k, rng), Gaussian(k, k, rng));
  ExpectCostFunctionJacobianCorrect(op, k, rng);
}

TEST(Residuals, LaplacianResidualIsCRMinusRC) {
  const int k = 4;
  Eigen::VectorXd lambda(k);
  lambda << 0.0, 1.0, 2.5, 7.0;
  const LaplacianCommutativityResidual lap(lambda);
  std::mt19937 rng(2);
  const RowMatrix C = Gaussian(k, k, rng);
  RowMatrix r(k, k);
  const double* params[] = {C.data()};
  ASSERT_TRUE(lap.Evaluate(params, r.data(), nullptr));
  const Eigen::MatrixXd R = lambda.asDiagonal();
  const RowMatrix expected = C * R - R * C;
  EXPECT_LT((r - expected).norm(), 1e-14);
}

TEST(Terms, GradientsMatchFiniteDifferences) {
  std::mt19937 rng(3);
  const int k = 6;
  const Eigen::MatrixXd C = Gaussian(k, k, rng);
  const LinearTerm small(Gaussian(k, 4, rng), Gaussian(k, 4, rng));
  const LinearTerm compressed(Gaussian(k, 40, rng), Gaussian(k, 40, rng));
  EXPECT_EQ(compressed.num_stored_columns(), 2 * k);
  const LaplacianCommutativityTerm lap(Eigen::VectorXd::LinSpaced(k, 0.0, 2.0));
  const OperatorCommutativityTerm op(Gaussian(k, k, rng), Gaussian(k, k, rng));
  const CostFunctionTerm user(
      k, std::make_shared<OperatorCommutativityResidual>(Gaussian(k, k, rng), Gaussian(k, k, rng)));
  for (const FunctionalMapTerm* t :
       std::initializer_list<const FunctionalMapTerm*>{&small, &compressed, &lap, &op, &user}) {
    SCOPED_TRACE(t->kind());
    ExpectGradientMatchesFiniteDifferences(
        [&](const Eigen::MatrixXd& X, Eigen::MatrixXd* G) { return t->Evaluate(X, G); }, C, 1e-8);
  }
}

TEST(Terms, OperatorOnALeadingBlockMatchesTheDenseEvaluation) {
  // X, Y confined to the leading m x m block take the block path; its value and
  // gradient must equal the dense formula E = C X - Y C (computed here by hand) and
  // the gradient must match finite differences.
  std::mt19937 rng(11);
  const int k = 9, m = 4;
  Eigen::MatrixXd X = Eigen::MatrixXd::Zero(k, k), Y = Eigen::MatrixXd::Zero(k, k);
  X.topLeftCorner(m, m) = Gaussian(m, m, rng);
  Y.topLeftCorner(m, m) = Gaussian(m, m, rng);
  const OperatorCommutativityTerm op(X, Y);
  EXPECT_EQ(op.active_block(), m);
  EXPECT_EQ(OperatorCommutativityTerm(Gaussian(k, k, rng), Gaussian(k, k, rng)).active_block(), k);
  const Eigen::MatrixXd C = Gaussian(k, k, rng);
  const Eigen::MatrixXd E = C * X - Y * C;
  Eigen::MatrixXd G;
  EXPECT_NEAR(op.Evaluate(C, &G), E.squaredNorm(), 1e-12 * E.squaredNorm());
  EXPECT_LT((G - 2.0 * (E * X.transpose() - Y.transpose() * E)).norm(), 1e-12 * G.norm());
  ExpectGradientMatchesFiniteDifferences(
      [&](const Eigen::MatrixXd& Z, Eigen::MatrixXd* g) { return op.Evaluate(Z, g); }, C, 1e-8);
  // On an orthogonal Q the m x m shortcut has the same value and Riemannian gradient
  // (dense and block operators alike).
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(Gaussian(k, k, rng));
  const Eigen::MatrixXd Q = qr.householderQ();
  const OperatorCommutativityTerm dense(Gaussian(k, k, rng), Gaussian(k, k, rng));
  for (const OperatorCommutativityTerm* t : {&op, &dense}) {
    Eigen::MatrixXd g1, g2;
    const double f1 = t->Evaluate(Q, &g1), f2 = t->EvaluateOrthogonal(Q, &g2);
    EXPECT_NEAR(f1, f2, 1e-12 * f1);
    const Eigen::MatrixXd s1 = Q.transpose() * g1, s2 = Q.transpose() * g2;
    EXPECT_LT(((s1 - s1.transpose()) - (s2 - s2.transpose())).norm(), 1e-12 * s1.norm());
  }
}

TEST(Terms, AnalyticValues) {
  // ||C R - R C||^2 = sum C_ij^2 (l_i - l_j)^2; ||C X - Y C||^2 with Y = -X, C = I is 4 ||X||^2.
  const int k = 3;
  Eigen::VectorXd lambda(k);
  lambda << 0.0, 1.0, 3.0;
  Eigen::MatrixXd C = Eigen::MatrixXd::Ones(k, k);
  const LaplacianCommutativityTerm lap(lambda);
  EXPECT_DOUBLE_EQ(lap.Evaluate(C, nullptr), 2 * (1.0 + 9.0 + 4.0));
  std::mt19937 rng(4);
  const Eigen::MatrixXd X = Gaussian(k, k, rng);
  const OperatorCommutativityTerm op(X, -X);
  EXPECT_NEAR(op.Evaluate(Eigen::MatrixXd::Identity(k, k), nullptr), 4 * X.squaredNorm(), 1e-12);
  // A map that satisfies its constraints exactly has zero descriptor error.
  const Eigen::MatrixXd A = Gaussian(k, 5, rng);
  const LinearTerm lin(A, C * A);
  EXPECT_NEAR(lin.Evaluate(C, nullptr), 0.0, 1e-20);
}

TEST(Terms, CompressionGivesTheSameObjectiveAndGradient) {
  std::mt19937 rng(5);
  for (int k : {3, 10}) {
    for (int q : {2 * k + 1, 300}) {
      const Eigen::MatrixXd A = Gaussian(k, q, rng), B = Gaussian(k, q, rng);
      const LinearTerm full(A, B, "descriptor", LinearTermOptions{false});
      const LinearTerm compressed(A, B);
      EXPECT_EQ(full.num_stored_columns(), q);
      EXPECT_EQ(compressed.num_stored_columns(), 2 * k);
      EXPECT_EQ(compressed.num_columns(), q);
      for (int trial = 0; trial < 3; ++trial) {
        const Eigen::MatrixXd C = Gaussian(k, k, rng);
        Eigen::MatrixXd g_full, g_comp;
        const double f_full = full.Evaluate(C, &g_full);
        const double f_comp = compressed.Evaluate(C, &g_comp);
        const double f_direct = (C * A - B).squaredNorm();
        EXPECT_NEAR(f_full, f_direct, 1e-12 * f_direct);
        EXPECT_NEAR(f_comp, f_direct, 1e-12 * f_direct);
        EXPECT_LT((g_comp - g_full).norm(), 1e-12 * g_full.norm());
        // The residual forms agree too (the compression is exact, no offset).
        double offset = -1;
        auto cost = compressed.MakeCostFunction(&offset);
        EXPECT_EQ(offset, 0.0);
        EXPECT_EQ(cost->num_residuals(), k * 2 * k);
        const RowMatrix Crm = C;
        const double* params[] = {Crm.data()};
        Eigen::VectorXd r(cost->num_residuals());
        ASSERT_TRUE(cost->Evaluate(params, r.data(), nullptr));
        EXPECT_NEAR(r.squaredNorm(), f_direct, 1e-12 * f_direct);
      }
    }
  }
}

// A user term: ||C - I||^2, value and gradient only.
class DistanceToIdentity : public FunctionalMapTerm {
 public:
  explicit DistanceToIdentity(int k) : k_(k) {}
  int size() const override { return k_; }
  std::string kind() const override { return "identity"; }
  double Evaluate(const Eigen::MatrixXd& C, Eigen::MatrixXd* gradient) const override {
    const Eigen::MatrixXd E = C - Eigen::MatrixXd::Identity(k_, k_);
    if (gradient) *gradient = 2 * E;
    return E.squaredNorm();
  }

 private:
  int k_;
};

FunctionalMapProblem MakeProblem(int k, std::mt19937& rng) {
  FunctionalMapProblem p(k);
  p.AddDescriptorTerm("hks", Gaussian(k, 3 * k, rng), Gaussian(k, 3 * k, rng), 1.0);
  p.AddRegionTerm("regions", Gaussian(k, 4, rng), Gaussian(k, 4, rng), 2.0);
  p.AddLaplacianCommutativity("laplacian", Eigen::VectorXd::LinSpaced(k, 0.0, 1.5), 0.1);
  const Eigen::MatrixXd X = Gaussian(k, k, rng);
  p.AddOperatorCommutativity("orientation", X, -X, 0.5);
  p.AddTerm("identity", std::make_shared<DistanceToIdentity>(k), 0.25);
  p.AddCostFunction(
      "user", std::make_shared<LinearConstraintResidual>(Gaussian(k, 2, rng), Gaussian(k, 2, rng)),
      3.0);
  return p;
}

TEST(Problem, ObjectiveIsTheWeightedSumAndBreakdownAddsUp) {
  std::mt19937 rng(6);
  const int k = 5;
  const FunctionalMapProblem p = MakeProblem(k, rng);
  EXPECT_EQ(p.num_terms(), 6);
  EXPECT_FALSE(p.IsQuadraticForm());
  const Eigen::MatrixXd C = Gaussian(k, k, rng);
  const auto parts = p.Breakdown(C);
  ASSERT_EQ(parts.size(), 6u);
  double sum = 0;
  for (const auto& t : parts) {
    EXPECT_DOUBLE_EQ(t.weighted, t.weight * t.value);
    EXPECT_DOUBLE_EQ(t.value, p.Term(t.name).Evaluate(C, nullptr));
    sum += t.weighted;
  }
  EXPECT_EQ(parts[0].kind, "descriptor");
  EXPECT_EQ(parts[1].kind, "region");
  EXPECT_EQ(parts[2].kind, "laplacian");
  EXPECT_EQ(parts[3].kind, "operator");
  EXPECT_EQ(parts[4].kind, "identity");
  EXPECT_EQ(parts[5].kind, "cost_function");
  EXPECT_NEAR(p.Evaluate(C), sum, 1e-12 * sum);
  ExpectGradientMatchesFiniteDifferences(
      [&](const Eigen::MatrixXd& X, Eigen::MatrixXd* G) { return p.Evaluate(X, G); }, C, 1e-8);
}

TEST(Problem, EvaluateOrthogonalHasTheSameValueAndRiemannianGradient) {
  std::mt19937 rng(7);
  const int k = 6;
  const FunctionalMapProblem p = MakeProblem(k, rng);
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(Gaussian(k, k, rng));
  const Eigen::MatrixXd C = qr.householderQ();
  Eigen::MatrixXd g1, g2;
  const double f1 = p.Evaluate(C, &g1), f2 = p.EvaluateOrthogonal(C, &g2);
  EXPECT_NEAR(f1, f2, 1e-12 * f1);
  auto skew = [&](const Eigen::MatrixXd& G) {
    const Eigen::MatrixXd M = C.transpose() * G;
    return Eigen::MatrixXd(0.5 * (M - M.transpose()));
  };
  EXPECT_LT((skew(g1) - skew(g2)).norm(), 1e-12 * skew(g1).norm());
}

TEST(Problem, TermsAddRemoveAndReweight) {
  std::mt19937 rng(8);
  const int k = 4;
  FunctionalMapProblem p = MakeProblem(k, rng);
  const Eigen::MatrixXd C = Gaussian(k, k, rng);
  const double f = p.Evaluate(C);
  const double hks = p.Term("hks").Evaluate(C, nullptr);
  const double identity = p.Term("identity").Evaluate(C, nullptr);

  p.SetWeight("hks", 3.0);
  EXPECT_EQ(p.Weight("hks"), 3.0);
  EXPECT_NEAR(p.Evaluate(C), f + 2.0 * hks, 1e-11 * f);
  p.SetWeight("identity", 0.0);  // kept, but out of the sum
  EXPECT_TRUE(p.HasTerm("identity"));
  EXPECT_NEAR(p.Evaluate(C), f + 2.0 * hks - 0.25 * identity, 1e-11 * f);
  p.RemoveTerm("hks");
  EXPECT_FALSE(p.HasTerm("hks"));
  EXPECT_EQ(p.num_terms(), 5);
  EXPECT_NEAR(p.Evaluate(C), f - hks - 0.25 * identity, 1e-11 * f);
  const std::vector<std::string> names = {"regions", "laplacian", "orientation", "identity",
                                          "user"};
  EXPECT_EQ(p.TermNames(), names);
  // Re-adding the same name after removal is fine; adding it twice is not.
  p.AddLaplacianCommutativity("hks", Eigen::VectorXd::Zero(k));
  EXPECT_THROW(p.AddLaplacianCommutativity("hks", Eigen::VectorXd::Zero(k)), Error);

  // Only foldable terms left -> the problem is a quadratic form (row-separable ls).
  p.RemoveTerm("orientation");
  p.RemoveTerm("identity");
  p.RemoveTerm("user");
  EXPECT_TRUE(p.IsQuadraticForm());
  const QuadraticForm& q = p.quadratic_part();
  EXPECT_NEAR(q.Evaluate(C), p.Evaluate(C), 1e-12 * p.Evaluate(C));
}

TEST(Problem, RejectsBadInputsWithNamedErrors) {
  const int k = 3;
  FunctionalMapProblem p(k);
  const Eigen::MatrixXd A = Eigen::MatrixXd::Ones(k, 4);
  auto subject = [](auto f) {
    try {
      f();
    } catch (const Error& e) {
      return e.subject() + ": " + e.problem();
    }
    return std::string("no error");
  };
  EXPECT_EQ(subject([&] { p.AddDescriptorTerm("d", A, Eigen::MatrixXd::Ones(k, 5)); }),
            "d: B is 3 x 5 but A is 3 x 4");
  EXPECT_EQ(subject([&] { p.AddDescriptorTerm("d", Eigen::MatrixXd::Ones(2, 4), A); }),
            "d: A is 2 x 4 but the problem has k = 3");
  EXPECT_EQ(subject([&] { p.AddDescriptorTerm("d", A, A, -1.0); }).substr(0, 27),
            "d: weight must be finite an");
  EXPECT_EQ(subject([&] { p.AddDescriptorTerm("", A, A); }), "name: a term needs a non-empty name");
  Eigen::MatrixXd nan = A;
  nan(0, 0) = std::nan("");
  EXPECT_EQ(subject([&] { p.AddRegionTerm("r", nan, A); }), "r: A has non-finite entries");
  EXPECT_EQ(subject([&] { p.AddLaplacianCommutativity("l", Eigen::VectorXd::Ones(2)); }),
            "l: expected 3 eigenvalues, got 2");
  EXPECT_EQ(subject([&] { p.RemoveTerm("missing"); }), "missing: no such term");
  EXPECT_EQ(subject([&] { p.SetWeight("missing", 1.0); }), "missing: no such term");
  EXPECT_EQ(subject([&] {
              p.AddCostFunction(
                  "c", std::make_shared<LaplacianCommutativityResidual>(Eigen::VectorXd::Ones(2)));
            }).substr(0, 32),
            "c: cost_function must have one p");
  EXPECT_EQ(subject([&] { p.Evaluate(Eigen::MatrixXd::Zero(2, 2)); }),
            "C: expected a 3 x 3 matrix, got 2 x 2");
  EXPECT_EQ(p.num_terms(), 0);  // nothing half-added
  EXPECT_THROW(FunctionalMapProblem(0), Error);
}

TEST(Problem, TruncationMatchesTheLeadingBlock) {
  std::mt19937 rng(9);
  const int k = 8, k0 = 5, q = 30;  // q > 2k: the term is stored compressed
  const Eigen::MatrixXd A = Gaussian(k, q, rng), B = Gaussian(k, q, rng);
  const Eigen::VectorXd lambda = Eigen::VectorXd::LinSpaced(k, 0.0, 4.0);
  FunctionalMapProblem p(k);
  p.AddDescriptorTerm("d", A, B, 2.0);
  p.AddLaplacianCommutativity("l", lambda, 0.3);
  const FunctionalMapProblem small = p.Truncated(k0);
  EXPECT_EQ(small.k(), k0);
  const Eigen::MatrixXd C0 = Gaussian(k0, k0, rng);
  const Eigen::VectorXd l0 = lambda.head(k0);
  const Eigen::MatrixXd R0 = l0.asDiagonal();
  const double expected = 2.0 * (C0 * A.topRows(k0) - B.topRows(k0)).squaredNorm() +
                          0.3 * (C0 * R0 - R0 * C0).squaredNorm();
  EXPECT_NEAR(small.Evaluate(C0), expected, 1e-11 * expected);
  p.AddTerm("identity", std::make_shared<DistanceToIdentity>(k));
  EXPECT_THROW(p.Truncated(k0), Error);  // a user term without Truncated()
}

}  // namespace
}  // namespace pcofm
