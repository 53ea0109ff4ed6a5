// The "adding a user term" example of docs/solvers.md: the code between the
// BEGIN/END markers is quoted there verbatim, so it must keep compiling.
#include <gtest/gtest.h>

#include <memory>
#include <random>
#include <string>

#include "pcofm/fmap/derivative_check.h"
#include "pcofm/fmap/functional_map.h"
#include "pcofm/fmap/solvers.h"
#include "support/random_matrices.h"

namespace pcofm {
namespace {

using testing::Gaussian;

// BEGIN docs/solvers.md user term
// Pull C towards a prior map P: f(C) = ||C - P||_F^2, gradient 2 (C - P).
class PriorTerm : public pcofm::FunctionalMapTerm {
 public:
  explicit PriorTerm(Eigen::MatrixXd P) : P_(std::move(P)) {}
  int size() const override { return static_cast<int>(P_.rows()); }
  std::string kind() const override { return "prior"; }
  double Evaluate(const Eigen::MatrixXd& C, Eigen::MatrixXd* gradient) const override {
    const Eigen::MatrixXd E = C - P_;
    if (gradient != nullptr) *gradient = 2.0 * E;
    return E.squaredNorm();
  }
  // Optional: the derivative of the gradient along E (without it the trust region
  // differentiates the gradient numerically).
  bool HessianProduct(const Eigen::MatrixXd&, const Eigen::MatrixXd& E,
                      Eigen::MatrixXd* product) const override {
    *product = 2.0 * E;
    return true;
  }

 private:
  Eigen::MatrixXd P_;
};

pcofm::SolverResult SolveWithPrior(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                   const Eigen::VectorXd& eigenvalues, const Eigen::MatrixXd& P) {
  const int k = static_cast<int>(A.rows());
  pcofm::FunctionalMapProblem problem(k);
  problem.AddDescriptorTerm("descriptors", A, B);                    // ||C A - B||^2
  problem.AddLaplacianCommutativity("laplacian", eigenvalues, 0.1);  // 0.1 ||C R - R C||^2
  problem.AddTerm("prior", std::make_shared<PriorTerm>(P), 0.5);     // 0.5 ||C - P||^2
  pcofm::SolverOptions options;  // riemannian-trust-region on the orthogonal group
  return pcofm::OptimizeMap(problem, options);
}
// END docs/solvers.md user term

TEST(UserTerm, DocsExampleSolvesAndReportsTheTerm) {
  std::mt19937 rng(3);
  const int k = 8;
  const Eigen::MatrixXd A = Gaussian(k, 20, rng), B = Gaussian(k, 20, rng);
  const Eigen::VectorXd lambda = Eigen::VectorXd::LinSpaced(k, 0.0, 1.0);
  const Eigen::MatrixXd P = Eigen::MatrixXd::Identity(k, k);
  const SolverResult r = SolveWithPrior(A, B, lambda, P);
  EXPECT_TRUE(r.converged) << r.termination;
  EXPECT_LT(r.orthogonality_error, 1e-10);
  ASSERT_EQ(r.breakdown.size(), 3u);
  EXPECT_EQ(r.breakdown[2].name, "prior");
  EXPECT_EQ(r.breakdown[2].kind, "prior");
  EXPECT_NEAR(r.breakdown[2].weighted, 0.5 * (r.C - P).squaredNorm(), 1e-12);
  // The term is not foldable, so the problem is not a pure quadratic form, and its
  // gradient matches finite differences.
  const PriorTerm term(P);
  Eigen::MatrixXd G;
  const Eigen::MatrixXd C = Gaussian(k, k, rng);
  term.Evaluate(C, &G);
  const double h = 1e-6;
  Eigen::MatrixXd dC = Eigen::MatrixXd::Zero(k, k);
  dC(2, 5) = h;
  const double fd = (term.Evaluate(C + dC, nullptr) - term.Evaluate(C - dC, nullptr)) / (2 * h);
  EXPECT_NEAR(fd, G(2, 5), 1e-6);
  // ... and so do its Hessian products (derivative_check.h).
  const TermDerivativeErrors e = CheckTermDerivatives(term, Eigen::MatrixXd::Identity(k, k));
  EXPECT_TRUE(e.has_hessian);
  EXPECT_LT(e.hessian, 1e-7);
  EXPECT_LT(e.riemannian_hessian, 1e-6);
  EXPECT_LE(r.gradient_norm, 1e-8);
}

}  // namespace
}  // namespace pcofm
