// pcofm/eigenbasis.h - the first k Laplace-Beltrami eigenpairs.
//
// Solves W phi_i = lambda_i B phi_i for the k smallest eigenvalues with Spectra's
// shift-invert Lanczos (sigma slightly below zero, so W - sigma B is positive
// definite), where B = diag(M) (kLumpedMass, the default) or B = I (kNone, the
// paper's variant). Output:
//   eigenvalues   k, ascending, eigenvalues(0) ~ 0
//   eigenvectors  #V x k, B-orthonormal: Phi^T B Phi = I
//   weights       #V, the diagonal of B (M or ones): the inner product used to
//                 project a function f (#V x m) onto the basis: Phi^T diag(w) f.
// The sign of each eigenvector is fixed deterministically (its entry of largest
// magnitude is positive), so results are reproducible.
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>

namespace pcofm {

enum class LaplacianNormalization {
  kLumpedMass,  // W phi = lambda M phi
  kNone,        // W phi = lambda phi (the paper: cotangent weights without area normalisation)
};

enum class ShiftInvertSolver {
  kCholmod,      // CHOLMOD supernodal Cholesky of W - sigma B
  kSimplicialLDLT,  // Eigen::SimplicialLDLT
  kSparseLU,     // Spectra's default SymShiftInvert (Eigen::SparseLU), the reference
};

struct EigenbasisOptions {
  int k = 100;
  LaplacianNormalization normalization = LaplacianNormalization::kLumpedMass;
  ShiftInvertSolver solver = ShiftInvertSolver::kCholmod;
  int ncv = 0;             // Lanczos subspace size; 0 = automatic
  double tolerance = 1e-10;
  int max_iterations = 1000;
};

struct Eigenbasis {
  Eigen::VectorXd eigenvalues;   // k
  Eigen::MatrixXd eigenvectors;  // #V x k
  Eigen::VectorXd weights;       // #V

  int k() const { return static_cast<int>(eigenvalues.size()); }
  // Coefficients of the columns of f (#V x m) in the first `k` basis functions (k x m).
  Eigen::MatrixXd Project(const Eigen::MatrixXd& f, int k = -1) const;
};

// W: #V x #V stiffness, mass: #V lumped mass (used when normalization is kLumpedMass).
// \throw pcofm::Error("eigenbasis", problem) if k >= #V or the solver does not converge.
Eigenbasis ComputeEigenbasis(const Eigen::SparseMatrix<double>& W, const Eigen::VectorXd& mass,
                             const EigenbasisOptions& options = {});

// Convenience: CotangentStiffness + LumpedMass + ComputeEigenbasis.
Eigenbasis ComputeEigenbasis(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                             const EigenbasisOptions& options = {});

}  // namespace pcofm
