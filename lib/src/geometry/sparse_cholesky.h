// Internal: a sparse symmetric positive definite factorisation with a
// thread-safe multi-right-hand-side Solve, on CHOLMOD (supernodal) or Eigen
// (SimplicialLDLT). Used by the eigensolver and the heat method.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

namespace pcofm::internal {

enum class CholeskyBackend { kCholmodSupernodal, kEigenSimplicialLDLT };

class SparseCholesky {
 public:
  // A: symmetric positive definite, both triangles or the lower one stored (only the
  // lower triangle is read). \throw pcofm::Error(subject, "...not positive definite")
  SparseCholesky(const Eigen::SparseMatrix<double>& A, CholeskyBackend backend,
                 const std::string& subject);
  // CHOLMOD factorisations of matrices with one pattern (lower triangles equal as
  // stored), analysed once. As is taken by value: move it in. \throw pcofm::Error(subject, ...) if
  // the patterns differ or a matrix is not positive definite.
  static std::vector<std::unique_ptr<SparseCholesky>> SamePattern(
      std::vector<Eigen::SparseMatrix<double>> As, const std::string& subject);
  ~SparseCholesky();
  SparseCholesky(const SparseCholesky&) = delete;
  SparseCholesky& operator=(const SparseCholesky&) = delete;

  // X = A^{-1} B for B: n x m. Safe to call from several threads at once. Each
  // column's result is independent of the other columns of B.
  Eigen::MatrixXd Solve(const Eigen::MatrixXd& B) const;
  void Solve(const double* b, double* x) const;  // one column, n entries
  // B <- A^{-1} B in place for a contiguous block (n x m, column stride n), without
  // the copy of B that Solve(B) makes. Safe to call from several threads at once.
  void SolveInPlace(double* B, int m) const;

  int rows() const { return n_; }

 private:
  SparseCholesky();
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int n_ = 0;
};

}  // namespace pcofm::internal
