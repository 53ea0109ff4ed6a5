#include "pcofm/solvers.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <random>

#include "pcofm/error.h"

namespace pcofm {
namespace {

Eigen::MatrixXd Gaussian(int rows, int cols, std::mt19937& rng) {
  std::normal_distribution<double> normal;
  Eigen::MatrixXd M(rows, cols);
  for (int j = 0; j < cols; ++j)
    for (int i = 0; i < rows; ++i) M(i, j) = normal(rng);
  return M;
}

Eigen::MatrixXd RandomOrthogonal(int n, int det, std::mt19937& rng) {
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(Gaussian(n, n, rng));
  Eigen::MatrixXd Q = qr.householderQ();
  if ((Q.determinant() > 0) != (det > 0)) Q.col(0) *= -1.0;
  return Q;
}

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

const SolverType kConstrained[] = {SolverType::kCeresLbfgs, SolverType::kCeresTrustRegion,
                                   SolverType::kWenYin};

TEST(Solvers, NamesRoundTrip) {
  for (SolverType t : AllSolverTypes()) EXPECT_EQ(ParseSolverType(SolverName(t)), t);
  EXPECT_EQ(AllSolverTypes().size(), 6u);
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
      ASSERT_EQ(r.breakdown.size(), 2u);
      EXPECT_NEAR(r.breakdown[0].weighted + r.breakdown[1].weighted, r.objective, 1e-10);
    }
  }
}

TEST(Solvers, ExponentialRetractionAlsoConverges) {
  std::mt19937 rng(11);
  const KnownOptimum inst = MakeKnownOptimum(9, -1, rng);
  const Eigen::MatrixXd start = Perturb(inst.C_star, 0.8, rng);
  for (SolverType type : {SolverType::kCeresLbfgs, SolverType::kWenYin}) {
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

}  // namespace
}  // namespace pcofm
