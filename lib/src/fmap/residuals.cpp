#include "pcofm/fmap/residuals.h"

#include <string>

#include "pcofm/error.h"

namespace pcofm {
namespace {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

std::string Shape(const Eigen::MatrixXd& M) {
  return std::to_string(M.rows()) + " x " + std::to_string(M.cols());
}

}  // namespace

LinearConstraintResidual::LinearConstraintResidual(const Eigen::MatrixXd& A,
                                                   const Eigen::MatrixXd& B)
    : A_(A), B_(B) {
  if (A.rows() < 1 || A.cols() < 1) throw Error("A", "must be a non-empty k x q matrix");
  if (B.rows() != A.rows() || B.cols() != A.cols())
    throw Error("B", "is " + Shape(B) + " but A is " + Shape(A));
  set_num_residuals(static_cast<int>(A.rows() * A.cols()));
  mutable_parameter_block_sizes()->push_back(static_cast<int>(A.rows() * A.rows()));
}

bool LinearConstraintResidual::Evaluate(double const* const* parameters, double* residuals,
                                        double** jacobians) const {
  const Eigen::Index k = A_.rows(), q = A_.cols();
  Eigen::Map<const RowMatrix> C(parameters[0], k, k);
  Eigen::Map<RowMatrix> r(residuals, k, q);
  r.noalias() = C * A_;
  r -= B_;
  if (jacobians != nullptr && jacobians[0] != nullptr) {
    Eigen::Map<RowMatrix> J(jacobians[0], k * q, k * k);
    J.setZero();
    // Row (i, j) = i q + j, column (i, l) = i k + l: entry A(l, j).
    for (Eigen::Index i = 0; i < k; ++i) J.block(i * q, i * k, q, k) = A_.transpose();
  }
  return true;
}

LaplacianCommutativityResidual::LaplacianCommutativityResidual(const Eigen::VectorXd& eigenvalues)
    : eigenvalues_(eigenvalues) {
  if (eigenvalues.size() < 1) throw Error("eigenvalues", "must not be empty");
  const int k = static_cast<int>(eigenvalues.size());
  set_num_residuals(k * k);
  mutable_parameter_block_sizes()->push_back(k * k);
}

bool LaplacianCommutativityResidual::Evaluate(double const* const* parameters, double* residuals,
                                              double** jacobians) const {
  const Eigen::Index k = eigenvalues_.size();
  double* jac = (jacobians != nullptr) ? jacobians[0] : nullptr;
  if (jac != nullptr) Eigen::Map<RowMatrix>(jac, k * k, k * k).setZero();
  for (Eigen::Index i = 0; i < k; ++i) {
    for (Eigen::Index j = 0; j < k; ++j) {
      const Eigen::Index m = i * k + j;
      const double d = eigenvalues_(j) - eigenvalues_(i);
      residuals[m] = d * parameters[0][m];
      if (jac != nullptr) jac[m * k * k + m] = d;
    }
  }
  return true;
}

OperatorCommutativityResidual::OperatorCommutativityResidual(const Eigen::MatrixXd& X,
                                                             const Eigen::MatrixXd& Y)
    : X_(X), Y_(Y) {
  if (X.rows() < 1 || X.rows() != X.cols())
    throw Error("X", "must be a square k x k matrix, got " + Shape(X));
  if (Y.rows() != X.rows() || Y.cols() != X.cols())
    throw Error("Y", "is " + Shape(Y) + " but X is " + Shape(X));
  const int k = static_cast<int>(X.rows());
  set_num_residuals(k * k);
  mutable_parameter_block_sizes()->push_back(k * k);
}

bool OperatorCommutativityResidual::Evaluate(double const* const* parameters, double* residuals,
                                             double** jacobians) const {
  const Eigen::Index k = X_.rows();
  Eigen::Map<const RowMatrix> C(parameters[0], k, k);
  Eigen::Map<RowMatrix> r(residuals, k, k);
  r.noalias() = C * X_;
  r.noalias() -= Y_ * C;
  if (jacobians != nullptr && jacobians[0] != nullptr) {
    Eigen::Map<RowMatrix> J(jacobians[0], k * k, k * k);
    J.setZero();
    for (Eigen::Index i = 0; i < k; ++i) {
      for (Eigen::Index j = 0; j < k; ++j) {
        const Eigen::Index row = i * k + j;
        for (Eigen::Index b = 0; b < k; ++b) J(row, i * k + b) += X_(b, j);  // [i = a] X(b, j)
        for (Eigen::Index a = 0; a < k; ++a) J(row, a * k + j) -= Y_(i, a);  // Y(i, a) [b = j]
      }
    }
  }
  return true;
}

}  // namespace pcofm
