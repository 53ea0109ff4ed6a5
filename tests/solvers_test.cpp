#include "pcofm/fmap/solvers.h"
#include "support/random_matrices.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>
#include <random>

#include <Eigen/LU>
#include <Eigen/QR>

#include "pcofm/error.h"

namespace pcofm {
namespace {

using testing::Gaussian;
using testing::RandomOrthogonal;

// Plus(C, d) on the Cayley manifold for a random tangent d of the given norm.
Eigen::MatrixXd Perturb(const Eigen::MatrixXd& C, double norm, std::mt19937& rng) {
  const int k = static_cast<int>(C.rows());
  const OrthogonalGroupManifold m(k);
  Eigen::VectorXd d = Gaussian(m.TangentSize(), 1, rng);
  d *= norm / d.norm();
  OrthogonalGroupManifold::RowMatrix X = C, Y(k, k);
  EXPECT_TRUE(m.Plus(X.data(), d.data(), Y.data()));
  return Y;
}

// An instance with a known orthogonal optimum C*: B = C* A (A full row rank, so C* is
// the unique zero of the descriptor term) and eigenvalues repeated in blocks of 3, C*
// block-diagonal in them (so C* commutes with R). f(C*) = 0.
struct KnownOptimum {
  FunctionalMapProblem problem;
  Eigen::MatrixXd C_star;
};

KnownOptimum MakeKnownOptimum(int k, int det, std::mt19937& rng) {
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(k, k);
  Eigen::VectorXd lambda(k);
  for (int b = 0; b < k; b += 3) {
    const int size = std::min(3, k - b);
    C.block(b, b, size, size) = RandomOrthogonal(size, +1, rng);
    lambda.segment(b, size).setConstant(0.5 * b);
  }
  if (det < 0) C.row(k - 1) *= -1.0;
  const Eigen::MatrixXd A = Gaussian(k, 2 * k, rng);
  KnownOptimum out{FunctionalMapProblem(k), C};
  out.problem.AddDescriptorTerm("descriptors", A, C * A);
  out.problem.AddLaplacianCommutativity("laplacian", lambda, 0.1);
  return out;
}

const SolverType kConstrained[] = {SolverType::kRiemannianTrustRegion, SolverType::kCeresLbfgs,
                                   SolverType::kCeresTrustRegion, SolverType::kWenYin};

TEST(Solvers, NamesRoundTrip) {
  for (SolverType t : AllSolverTypes()) EXPECT_EQ(ParseSolverType(SolverName(t)), t);
  EXPECT_EQ(AllSolverTypes().size(), 7u);
  EXPECT_TRUE(IsConstrained(SolverType::kRiemannianTrustRegion));
  EXPECT_FALSE(IsConstrained(SolverType::kLeastSquares));
  EXPECT_THROW(ParseSolverType("newton"), Error);
}

TEST(Solvers, ConstrainedSolversRecoverAKnownOptimumInBothComponents) {
  std::mt19937 rng(10);
  const int k = 12;
  for (int det : {+1, -1}) {
    const KnownOptimum inst = MakeKnownOptimum(k, det, rng);
    ASSERT_NEAR(inst.problem.Evaluate(inst.C_star), 0.0, 1e-10);
    const Eigen::MatrixXd start = Perturb(inst.C_star, 1.0, rng);
    for (SolverType type : kConstrained) {
      SCOPED_TRACE(SolverName(type) + " det " + std::to_string(det));
      SolverOptions options;
      options.solver = type;
      options.gradient_tolerance = 1e-10;
      const SolverResult r = OptimizeMap(inst.problem, options, start);
      EXPECT_EQ(r.solver, SolverName(type));
      EXPECT_TRUE(r.converged) << r.termination;
      EXPECT_LT((r.C - inst.C_star).cwiseAbs().maxCoeff(), 1e-6) << r.termination;
      EXPECT_LT(r.orthogonality_error, 1e-12);
      EXPECT_NEAR(r.determinant, det, 1e-10);
      EXPECT_LT(r.objective, 1e-10);
      EXPECT_GT(r.iterations, 0);
      EXPECT_GE(r.seconds, 0.0);
      // Ceres's own parameter tolerance may stop L-BFGS a little earlier.
      EXPECT_LE(r.gradient_norm, type == SolverType::kRiemannianTrustRegion ? 1e-10 : 1e-6)
          << r.termination;
      EXPECT_GT(r.initial_gradient_norm, 0.0);
      ASSERT_EQ(r.breakdown.size(), 2u);
      EXPECT_NEAR(r.breakdown[0].weighted + r.breakdown[1].weighted, r.objective, 1e-10);
    }
  }
}

TEST(Solvers, ExponentialRetractionAlsoConverges) {
  std::mt19937 rng(11);
  const KnownOptimum inst = MakeKnownOptimum(9, -1, rng);
  const Eigen::MatrixXd start = Perturb(inst.C_star, 0.8, rng);
  for (SolverType type :
       {SolverType::kRiemannianTrustRegion, SolverType::kCeresLbfgs, SolverType::kWenYin}) {
    SolverOptions options;
    options.solver = type;
    options.retraction = OrthogonalGroupManifold::Retraction::kExponential;
    options.gradient_tolerance = 1e-10;
    const SolverResult r = OptimizeMap(inst.problem, options, start);
    EXPECT_LT((r.C - inst.C_star).cwiseAbs().maxCoeff(), 1e-6) << SolverName(type);
  }
}

// Noisy constraints, fewer columns than k, distinct eigenvalues: no exact solution.
FunctionalMapProblem MakeHardProblem(int k, std::mt19937& rng) {
  const Eigen::MatrixXd C = RandomOrthogonal(k, -1, rng);
  const Eigen::MatrixXd A = Gaussian(k, k / 2 + 3, rng);
  FunctionalMapProblem p(k);
  p.AddDescriptorTerm("descriptors", A, C * A + 0.3 * Gaussian(k, A.cols(), rng));
  const Eigen::MatrixXd A2 = Gaussian(k, 4, rng);
  p.AddRegionTerm("regions", A2, C * A2 + 0.1 * Gaussian(k, 4, rng), 2.0);
  Eigen::VectorXd lambda(k);
  for (int i = 0; i < k; ++i) lambda(i) = 0.05 * i * i;
  p.AddLaplacianCommutativity("laplacian", lambda, 0.1);
  return p;
}

TEST(Solvers, ConstrainedSolversAgreeOnAHarderInstance) {
  std::mt19937 rng(12);
  const int k = 12;
  const FunctionalMapProblem p = MakeHardProblem(k, rng);
  const Eigen::MatrixXd start = DefaultStart(p);
  std::vector<double> objectives;
  for (SolverType type : kConstrained) {
    SolverOptions options;
    options.solver = type;
    options.gradient_tolerance = 1e-10;
    const SolverResult r = OptimizeMap(p, options, start);
    EXPECT_TRUE(r.converged) << SolverName(type) << ": " << r.termination;
    EXPECT_LT(r.orthogonality_error, 1e-12);
    EXPECT_NEAR(r.determinant, start.determinant(), 1e-9);
    objectives.push_back(r.objective);
  }
  for (double f : objectives) EXPECT_NEAR(f, objectives[0], 1e-6 * objectives[0]);
  // The constrained optimum is no worse than the projected least-squares start.
  EXPECT_LT(objectives[0], p.Evaluate(start));
}

TEST(Solvers, DefaultStartIsTheProjectedLeastSquaresSolution) {
  std::mt19937 rng(13);
  const KnownOptimum inst = MakeKnownOptimum(10, -1, rng);
  // B = C* A and C* R = R C*: least squares is exact, and so is its projection.
  SolverOptions options;
  options.solver = SolverType::kLeastSquares;
  const SolverResult ls = OptimizeMap(inst.problem, options);
  EXPECT_LT((ls.C - inst.C_star).norm(), 1e-9);
  EXPECT_EQ(ls.iterations, 0);
  EXPECT_LT((DefaultStart(inst.problem) - inst.C_star).norm(), 1e-9);
  // Forcing the other component gives the nearest matrix there.
  const Eigen::MatrixXd plus = DefaultStart(inst.problem, +1);
  EXPECT_NEAR(plus.determinant(), 1.0, 1e-10);
  EXPECT_LT(OrthogonalityError(plus), 1e-12);
}

TEST(Solvers, LeastSquaresIsStationary) {
  std::mt19937 rng(14);
  const int k = 10;
  FunctionalMapProblem p(k);  // well posed: 2k descriptor columns
  const Eigen::MatrixXd A = Gaussian(k, 2 * k, rng);
  p.AddDescriptorTerm("descriptors", A, Gaussian(k, 2 * k, rng));
  p.AddLaplacianCommutativity("laplacian", Eigen::VectorXd::LinSpaced(k, 0.0, 3.0), 0.1);
  SolverOptions options;
  options.solver = SolverType::kLeastSquares;
  Eigen::MatrixXd G;
  const SolverResult direct = OptimizeMap(p, options);
  p.Evaluate(direct.C, &G);
  EXPECT_LT(G.norm(), 1e-9 * (1.0 + p.quadratic_part().L.norm()));
  EXPECT_EQ(direct.termination, "direct solve");
  EXPECT_EQ(direct.termination_type, Termination::kDirectSolve);
  EXPECT_TRUE(std::isnan(direct.gradient_norm));  // C is not on O(k)
  EXPECT_EQ(direct.iterations, 0);
  // With a term that does not fold, ls falls back to unconstrained L-BFGS.
  const Eigen::MatrixXd X = Gaussian(k, k, rng);
  p.AddOperatorCommutativity("orientation", X, -X, 0.01);
  options.gradient_tolerance = 1e-10;
  options.function_tolerance = 1e-16;  // f stays large: stop on the gradient instead
  const SolverResult lbfgs = OptimizeMap(p, options);
  p.Evaluate(lbfgs.C, &G);
  Eigen::MatrixXd G0;
  p.Evaluate(direct.C, &G0);
  EXPECT_LT(G.norm(), 1e-5 * G0.norm()) << lbfgs.termination;
  EXPECT_LT(lbfgs.objective, p.Evaluate(direct.C));
  EXPECT_GT(lbfgs.iterations, 0);
}

TEST(Solvers, DeterminantOptionPicksTheComponent) {
  std::mt19937 rng(15);
  const FunctionalMapProblem p = MakeHardProblem(8, rng);
  for (int det : {+1, -1}) {
    SolverOptions options;
    options.determinant = det;
    const SolverResult r = OptimizeMap(p, options);
    EXPECT_NEAR(r.determinant, det, 1e-10);
  }
}

TEST(Solvers, RejectsBadOptionsAndStarts) {
  std::mt19937 rng(16);
  const FunctionalMapProblem p = MakeHardProblem(6, rng);
  SolverOptions options;
  options.max_iterations = -1;
  EXPECT_THROW(OptimizeMap(p, options), Error);
  options = {};
  EXPECT_THROW(OptimizeMap(p, options, Eigen::MatrixXd::Identity(5, 5)), Error);
  EXPECT_THROW(OptimizeMap(p, options, 2.0 * Eigen::MatrixXd::Identity(6, 6)), Error);
  options.solver = SolverType::kIterativeRefinement;
  EXPECT_THROW(OptimizeMap(p, options), Error);  // no basis
  options.solver = SolverType::kCeresTrustRegion;
  FunctionalMapProblem q = p;
  class Opaque : public FunctionalMapTerm {
   public:
    int size() const override { return 6; }
    std::string kind() const override { return "opaque"; }
    double Evaluate(const Eigen::MatrixXd& C, Eigen::MatrixXd* g) const override {
      if (g) *g = 2 * C;
      return C.squaredNorm();
    }
  };
  q.AddTerm("opaque", std::make_shared<Opaque>());
  EXPECT_THROW(OptimizeMap(q, options), Error);  // no residual form
}

// A basis with an exact symmetry: n = 2m points, T(x) = x + m mod n, columns even or
// odd under T (random orthonormal combinations), so P Phi = Phi D with D = diag(+-1).
struct SymmetricBasis {
  Eigenbasis basis;
  std::vector<int> T;
  Eigen::MatrixXd C;  // the exact functional map, D
};

SymmetricBasis MakeSymmetricBasis(int m, int k, std::mt19937& rng) {
  const int n = 2 * m;
  std::vector<int> parity(k);
  for (int j = 0; j < k; ++j) parity[j] = (j % 3 == 1) ? -1 : 1;
  const int ke = static_cast<int>(std::count(parity.begin(), parity.end(), 1));
  Eigen::HouseholderQR<Eigen::MatrixXd> qe(Gaussian(m, m, rng)), qo(Gaussian(m, m, rng));
  const Eigen::MatrixXd Ue = Eigen::MatrixXd(qe.householderQ()).leftCols(ke);
  const Eigen::MatrixXd Uo = Eigen::MatrixXd(qo.householderQ()).leftCols(k - ke);
  SymmetricBasis out;
  out.basis.eigenvectors.resize(n, k);
  out.basis.weights = Eigen::VectorXd::Ones(n);
  out.basis.eigenvalues = Eigen::VectorXd::LinSpaced(k, 0.0, 1.0);
  int ie = 0, io = 0;
  for (int j = 0; j < k; ++j) {
    const Eigen::VectorXd u = parity[j] > 0 ? Ue.col(ie++) : Uo.col(io++);
    out.basis.eigenvectors.col(j).head(m) = u / std::sqrt(2.0);
    out.basis.eigenvectors.col(j).tail(m) = parity[j] * u / std::sqrt(2.0);
  }
  out.T.resize(n);
  for (int x = 0; x < n; ++x) out.T[x] = (x + m) % n;
  out.C = Eigen::VectorXd::Map(std::vector<double>(parity.begin(), parity.end()).data(), k)
              .asDiagonal();
  return out;
}

TEST(Solvers, IcpAndZoomOutRecoverAnExactSymmetry) {
  std::mt19937 rng(17);
  const int k = 12;
  const SymmetricBasis s = MakeSymmetricBasis(150, k, rng);
  // Icp from a noisy, non-orthogonal guess.
  int iterations = -1;
  const Eigen::MatrixXd guess = s.C + 0.05 * Gaussian(k, k, rng);
  const Eigen::MatrixXd icp = RefineIcp(guess, s.basis, {}, &iterations);
  EXPECT_LT((icp - s.C).norm(), 1e-10);
  EXPECT_LT(iterations, 20);  // stops once the pointwise map is stable
  // ZoomOut from the leading 4 x 4 block.
  const Eigen::MatrixXd zoomed = ZoomOut(s.C.topLeftCorner(4, 4), s.basis, k, {}, &iterations);
  EXPECT_EQ(iterations, k - 4);
  EXPECT_LT((zoomed - s.C).norm(), 1e-10);

  // Through OptimizeMap: descriptors f and f o T give B = C A exactly.
  const Eigen::MatrixXd f = Gaussian(300, 2 * k, rng);
  Eigen::MatrixXd fT(300, 2 * k);
  for (int x = 0; x < 300; ++x) fT.row(x) = f.row(s.T[x]);  // T is an involution
  const Eigen::MatrixXd& Phi = s.basis.eigenvectors;
  FunctionalMapProblem p(k);
  p.AddDescriptorTerm("f", Phi.transpose() * f, Phi.transpose() * fT);
  ASSERT_LT(p.Evaluate(s.C), 1e-10);
  for (SolverType type : {SolverType::kIterativeRefinement, SolverType::kZoomOut}) {
    SolverOptions options;
    options.solver = type;
    options.basis = &s.basis;
    options.zoomout.start_k = 5;
    const SolverResult r = OptimizeMap(p, options);
    EXPECT_LT((r.C - s.C).norm(), 1e-8) << SolverName(type) << " " << r.termination;
    EXPECT_LT(r.objective, 1e-12);
  }
}

// The pipeline's mix at a size where first-order methods need thousands of
// iterations: smooth descriptors (coefficients decaying with frequency), few region
// columns, a spectrum with close eigenvalues, two block-confined orientation terms.
FunctionalMapProblem MakeIllConditionedProblem(int k, std::mt19937& rng) {
  const Eigen::MatrixXd C = RandomOrthogonal(k, -1, rng);
  Eigen::MatrixXd A = Gaussian(k, 40, rng);
  for (int i = 0; i < k; ++i) A.row(i) *= std::exp(-0.15 * i);
  FunctionalMapProblem p(k);
  p.AddDescriptorTerm("descriptors", A, C * A + 0.01 * Gaussian(k, 40, rng));
  p.AddRegionTerm("regions", Gaussian(k, 6, rng), Gaussian(k, 6, rng), 0.3);
  Eigen::VectorXd lambda(k);
  for (int i = 0; i < k; ++i) lambda(i) = std::sqrt(double(i)) / std::sqrt(double(k));
  p.AddLaplacianCommutativity("laplacian", lambda, 0.1);
  const int m = k / 3;
  for (int t = 0; t < 2; ++t) {
    Eigen::MatrixXd X = Eigen::MatrixXd::Zero(k, k);
    X.topLeftCorner(m, m) = 0.1 * Gaussian(m, m, rng);
    p.AddOperatorCommutativity("orientation_" + std::to_string(t), X, -X, 1.0);
  }
  return p;
}

TEST(RiemannianTrustRegion, ConvergesToTheToleranceInFewIterationsAndReportsIt) {
  std::mt19937 rng(20);
  const FunctionalMapProblem p = MakeIllConditionedProblem(40, rng);
  SolverOptions options;
  options.solver = SolverType::kRiemannianTrustRegion;
  options.trace = true;
  const SolverResult r = OptimizeMap(p, options);
  EXPECT_TRUE(r.converged) << r.termination;
  EXPECT_EQ(r.termination_type, Termination::kGradientTolerance);
  EXPECT_LE(r.gradient_norm, options.gradient_tolerance);
  EXPECT_LT(r.iterations, 60);  // second order: tens of outer iterations, not thousands
  EXPECT_GT(r.inner_iterations, 0);
  EXPECT_GE(r.hessian_products, r.inner_iterations);
  // The reported gradient is the real one at C.
  Eigen::MatrixXd G;
  p.EvaluateOrthogonal(r.C, &G);
  const Eigen::MatrixXd M = r.C.transpose() * G;
  EXPECT_NEAR(0.5 * (M - M.transpose()).norm() / r.initial_gradient_norm, r.gradient_norm,
              1e-3 * r.gradient_norm + 1e-14);
  // The trace: one point per accepted step plus the start, f never increasing.
  ASSERT_GE(r.trace.size(), 2u);
  EXPECT_DOUBLE_EQ(r.trace.front().gradient_norm, 1.0);
  for (size_t i = 1; i < r.trace.size(); ++i) {
    EXPECT_LE(r.trace[i].objective,
              r.trace[i - 1].objective + 1e-12 * std::abs(r.trace[0].objective));
    EXPECT_GE(r.trace[i].seconds, r.trace[i - 1].seconds);
  }
  EXPECT_NEAR(r.trace.back().gradient_norm, r.gradient_norm, 1e-15);
}

TEST(RiemannianTrustRegion, AgreesWithTheFirstOrderSolversRunToConvergence) {
  std::mt19937 rng(21);
  const FunctionalMapProblem p = MakeIllConditionedProblem(24, rng);
  const Eigen::MatrixXd start = DefaultStart(p);
  std::vector<SolverResult> results;
  for (SolverType type :
       {SolverType::kRiemannianTrustRegion, SolverType::kCeresLbfgs, SolverType::kWenYin}) {
    SolverOptions options;
    options.solver = type;
    options.max_iterations = 100000;
    options.function_tolerance = 0;
    options.parameter_tolerance = 0;
    options.gradient_tolerance = 1e-9;
    results.push_back(OptimizeMap(p, options, start));
    EXPECT_TRUE(results.back().converged) << SolverName(type) << " " << results.back().termination;
  }
  for (const auto& r : results) {
    EXPECT_NEAR(r.objective, results[0].objective, 1e-9 * std::abs(results[0].objective))
        << r.solver;
    EXPECT_LT((r.C - results[0].C).norm(), 1e-5) << r.solver;
  }
  EXPECT_LT(results[0].iterations * 10, results[1].iterations) << "RTR vs L-BFGS iterations";
}

// Wen-Yin's preconditioned steps (WenYinOptions::precondition): the same optimum in a
// fraction of the plain gradient steps.
TEST(WenYin, PreconditionedStepsReachTheSameOptimumSooner) {
  std::mt19937 rng(23);
  const FunctionalMapProblem p = MakeIllConditionedProblem(24, rng);
  const Eigen::MatrixXd start = DefaultStart(p);
  std::vector<SolverResult> results;
  for (bool precondition : {false, true}) {
    SolverOptions options;
    options.solver = SolverType::kWenYin;
    options.wen_yin.precondition = precondition;
    options.max_iterations = 100000;
    options.function_tolerance = 0;
    options.parameter_tolerance = 0;
    options.gradient_tolerance = 1e-9;
    results.push_back(OptimizeMap(p, options, start));
    EXPECT_TRUE(results.back().converged) << results.back().termination;
  }
  EXPECT_NEAR(results[1].objective, results[0].objective, 1e-9 * std::abs(results[0].objective));
  EXPECT_LT((results[1].C - results[0].C).norm(), 1e-5);
  EXPECT_NE(results[1].termination.find("preconditioned"), std::string::npos);
  EXPECT_LT(results[1].iterations * 3, results[0].iterations)
      << results[1].iterations << " preconditioned against " << results[0].iterations;
}

TEST(RiemannianTrustRegion, PreconditionerSavesInnerIterations) {
  std::mt19937 rng(22);
  const FunctionalMapProblem p = MakeIllConditionedProblem(40, rng);
  SolverOptions options;
  options.solver = SolverType::kRiemannianTrustRegion;
  options.trust_region.preconditioner = Preconditioner::kNone;
  const SolverResult plain = OptimizeMap(p, options);
  options.trust_region.preconditioner = Preconditioner::kDiagonal;
  const SolverResult diagonal = OptimizeMap(p, options);
  EXPECT_TRUE(plain.converged && diagonal.converged);
  EXPECT_NEAR(plain.objective, diagonal.objective, 1e-9 * std::abs(plain.objective));
  EXPECT_LT(diagonal.hessian_products, plain.hessian_products);
}

// A flat block over every rotation is the exact Hessian where it is built: from a start
// near a minimum, the first truncated-CG run is a Newton step (one CG step with the
// exact inverse), and the gradient falls quadratically; the diagonal preconditioner's
// first run stops at the residual kappa asks for.
TEST(RiemannianTrustRegion, FlatBlockOverEveryRotationIsANewtonStep) {
  std::mt19937 rng(24);
  const int k = 24;
  FunctionalMapProblem p = MakeIllConditionedProblem(k, rng);
  // Strong orientation-like terms (X skew, Y = -X): a Hessian far from diagonal in any
  // eigenbasis of S.
  for (int t = 0; t < 2; ++t) {
    const Eigen::MatrixXd G = Gaussian(k, k, rng);
    p.AddOperatorCommutativity("strong_" + std::to_string(t), G - G.transpose(), G.transpose() - G,
                               5.0);
  }
  SolverOptions options;
  options.solver = SolverType::kRiemannianTrustRegion;
  const SolverResult minimum = OptimizeMap(p, options);
  ASSERT_TRUE(minimum.converged);
  const OrthogonalGroupManifold manifold(k);
  Eigen::MatrixXd S = 1e-2 * Gaussian(k, k, rng);
  S = 0.5 * (S - S.transpose()).eval();
  const Eigen::MatrixXd start =
      minimum.C * Eigen::MatrixXd(manifold.Retract(OrthogonalGroupManifold::RowMatrix(S)));
  options.trace = true;
  options.trust_region.precondition_below = 2.0;  // from the start
  const SolverResult diagonal = OptimizeMap(p, options, start);
  options.trust_region.preconditioner = Preconditioner::kEigenbasisBlock;
  options.trust_region.block_threshold = 1.0;
  options.trust_region.block_size = k;
  options.trust_region.block_below = 2.0;
  const SolverResult block = OptimizeMap(p, options, start);
  for (const SolverResult* r : {&diagonal, &block}) {
    EXPECT_TRUE(r->converged);
    EXPECT_LE(r->gradient_norm, options.gradient_tolerance);
    EXPECT_NEAR(r->objective, minimum.objective, 1e-10 * std::abs(minimum.objective));
    ASSERT_GE(r->trace.size(), 2u);
  }
  std::cerr << "after the first step: gradient x " << block.trace[1].gradient_norm << " (block), x "
            << diagonal.trace[1].gradient_norm << " (diagonal)\n";
  EXPECT_LT(block.trace[1].gradient_norm, 2e-2);
  EXPECT_GT(diagonal.trace[1].gradient_norm, 0.1);
}

// f = ||C - P||^2 / 2 on O(k) without a Hessian product: the finite-difference fallback.
class PullTerm : public FunctionalMapTerm {
 public:
  explicit PullTerm(Eigen::MatrixXd P) : P_(std::move(P)) {}
  int size() const override { return static_cast<int>(P_.rows()); }
  std::string kind() const override { return "pull"; }
  double Evaluate(const Eigen::MatrixXd& C, Eigen::MatrixXd* g) const override {
    if (g != nullptr) *g = C - P_;
    return 0.5 * (C - P_).squaredNorm();
  }

 private:
  Eigen::MatrixXd P_;
};

TEST(RiemannianTrustRegion, UserTermWithoutHessianConvergesByFiniteDifferences) {
  std::mt19937 rng(23);
  const int k = 16;
  FunctionalMapProblem p = MakeIllConditionedProblem(k, rng);
  p.AddTerm("pull", std::make_shared<PullTerm>(RandomOrthogonal(k, -1, rng)), 0.5);
  SolverOptions options;
  options.solver = SolverType::kRiemannianTrustRegion;
  const SolverResult r = OptimizeMap(p, options);
  EXPECT_TRUE(r.converged) << r.termination;
  EXPECT_LE(r.gradient_norm, 1e-8);
  options.solver = SolverType::kWenYin;
  options.max_iterations = 100000;
  options.gradient_tolerance = 1e-10;
  const SolverResult reference = OptimizeMap(p, options);
  EXPECT_NEAR(r.objective, reference.objective, 1e-8 * std::abs(reference.objective));
}

TEST(RiemannianTrustRegion, IterationLimitIsReportedAsNotConverged) {
  std::mt19937 rng(24);
  const FunctionalMapProblem p = MakeIllConditionedProblem(16, rng);
  for (SolverType type : kConstrained) {
    SolverOptions options;
    options.solver = type;
    options.max_iterations = 2;
    const SolverResult r = OptimizeMap(p, options);
    EXPECT_FALSE(r.converged) << SolverName(type);
    EXPECT_EQ(r.termination_type, Termination::kIterationLimit) << SolverName(type);
    EXPECT_EQ(r.termination.rfind("iteration limit", 0), 0u) << SolverName(type) << r.termination;
    EXPECT_GT(r.gradient_norm, options.gradient_tolerance) << SolverName(type);
  }
}

// NaN from a user term ends every constrained solve with an error naming it.
class NanTerm : public FunctionalMapTerm {
 public:
  explicit NanTerm(int k) : k_(k) {}
  int size() const override { return k_; }
  std::string kind() const override { return "nan"; }
  double Evaluate(const Eigen::MatrixXd& C, Eigen::MatrixXd* g) const override {
    // Finite at the start, NaN once the iterate moves away from it.
    const double bad = std::abs(C(0, 1) - start01_) > 1e-9 ? std::nan("") : 0.0;
    if (g != nullptr) g->setZero(k_, k_);
    return bad;
  }
  double start01_ = 0;

 private:
  int k_;
};

TEST(Solvers, NonFiniteUserTermEndsTheSolveWithAnErrorNamingIt) {
  std::mt19937 rng(25);
  const int k = 10;
  FunctionalMapProblem base = MakeIllConditionedProblem(k, rng);
  const Eigen::MatrixXd start = DefaultStart(base);
  for (SolverType type : kConstrained) {
    FunctionalMapProblem p = base;
    auto term = std::make_shared<NanTerm>(k);
    term->start01_ = start(0, 1);
    p.AddTerm("exploding_prior", term);
    SolverOptions options;
    options.solver = type;
    try {
      const SolverResult r = OptimizeMap(p, options, start);
      ADD_FAILURE() << SolverName(type) << " returned (" << r.termination << ")";
    } catch (const Error& e) {
      EXPECT_EQ(e.subject(), "exploding_prior") << SolverName(type) << ": " << e.what();
    }
  }
}

}  // namespace
}  // namespace pcofm
