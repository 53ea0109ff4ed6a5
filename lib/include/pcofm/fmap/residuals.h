// pcofm/fmap/residuals.h - Ceres cost functions for the terms of Eq. 6, with hand-written
// Jacobians.
//
// Every cost function here has one parameter block, the functional map C (k x k)
// stored row-major (k^2 doubles: the layout OrthogonalGroupManifold uses), and
// row-major residuals. The term it stands for is ||r(C)||^2: Eq. 6 has no factor
// 1/2 (Ceres's own reported cost is 1/2 sum ||r||^2, so it is half our value).
//
//   LinearConstraintResidual(A, B)        r = vec(C A - B),   A, B: k x q      (k q residuals)
//       dr(i, j) / dC(i, l) = A(l, j)
//   LaplacianCommutativityResidual(lam)   r = vec(C R - R C), R = diag(lam)    (k^2 residuals)
//       r(i, j) = (lam_j - lam_i) C(i, j): a diagonal Jacobian
//   OperatorCommutativityResidual(X, Y)   r = vec(C X - Y C), X, Y: k x k       (k^2 residuals)
//       dr(i, j) / dC(a, b) = [i = a] X(b, j) - Y(i, a) [b = j]
//
// Ceres asks for dense Jacobians (num_residuals x k^2 doubles per block), which is
// what makes the residual-block (trust-region) solver impractical for large k; the
// gradient-only solvers never use these classes (see functional_map.h).
// Derivatives are checked against numeric differentiation in tests.
#pragma once

#include <ceres/cost_function.h>
#include <Eigen/Core>

namespace pcofm {

class LinearConstraintResidual : public ceres::CostFunction {
 public:
  // A, B: k x q with the same q. \throw pcofm::Error("A"/"B", problem) on bad shapes.
  LinearConstraintResidual(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B);
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;
  int k() const { return static_cast<int>(A_.rows()); }

 private:
  Eigen::MatrixXd A_, B_;
};

class LaplacianCommutativityResidual : public ceres::CostFunction {
 public:
  // eigenvalues: k (the diagonal of R).
  explicit LaplacianCommutativityResidual(const Eigen::VectorXd& eigenvalues);
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;
  int k() const { return static_cast<int>(eigenvalues_.size()); }

 private:
  Eigen::VectorXd eigenvalues_;
};

class OperatorCommutativityResidual : public ceres::CostFunction {
 public:
  // X, Y: k x k. \throw pcofm::Error("X"/"Y", problem) on bad shapes.
  OperatorCommutativityResidual(const Eigen::MatrixXd& X, const Eigen::MatrixXd& Y);
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;
  int k() const { return static_cast<int>(X_.rows()); }

 private:
  Eigen::MatrixXd X_, Y_;
};

}  // namespace pcofm
