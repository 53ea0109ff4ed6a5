// pcofm/geometry/eigenbasis.h - the first k Laplace-Beltrami eigenpairs.
//
// Solves W phi_i = lambda_i B phi_i for the k smallest eigenvalues with Spectra's
// shift-invert Lanczos (sigma slightly below zero, so W - sigma B is positive
// definite), where B = diag(M) (kLumpedMass, the default) or B = I (kNone, the
// paper's variant). With kCholmod / kSimplicialLDLT the generalised problem is
// solved as the standard one for D^-1 W D^-1 (D = B^1/2), whose shift-inverted
// operator is D (W - sigma B)^-1 D: Lanczos then needs no B inner products, and
// phi = D^-1 z is B-orthonormal. kSparseLU is Spectra's own generalised
// SymGEigsShiftSolver with SymShiftInvert, unchanged, as the reference.
// With method kCoarseToFine (or kAuto on a mesh of at least approximate_above
// vertices) the basis is approximate: the exact solver runs on a Galerkin coarse
// problem (smoothed aggregation of the mesh graph, about #V / coarse_to_fine.ratio
// unknowns), its eigenvectors are prolonged to the mesh and refined there by
// block shift-invert subspace iteration with Rayleigh-Ritz
// (geometry/coarse_to_fine_eigenbasis.h gives the maths). The result is still
// B-orthonormal with Phi^T W Phi = diag(eigenvalues) (Ritz pairs), and each
// pair's relative residual ||W phi - lambda B phi||_{B^-1} / (lambda - sigma) is at
// most coarse_to_fine.tolerance.
// Lumped mass is the default: its eigenvalues approximate the continuous
// Laplace-Beltrami ones at any resolution (l(l+1)/r^2 on a sphere), whereas W's
// own eigenvalues scale with the vertex areas (4x smaller for each icosphere
// subdivision), so bases and descriptors of two meshes of one shape agree only
// with the mass. Output:
//   eigenvalues   k, ascending, eigenvalues(0) ~ 0
//   eigenvectors  #V x k, B-orthonormal: Phi^T B Phi = I
//   weights       #V, the diagonal of B (M or ones): the inner product used to
//                 project a function f (#V x m) onto the basis: Phi^T diag(w) f.
// The sign of each eigenvector is fixed deterministically: its entry of largest
// magnitude is positive, entries within a relative 1e-6 of that magnitude
// counting as tied (lowest index wins), so that the odd eigenfunctions of a
// mirror-symmetric mesh (two extreme entries of opposite sign) get a sign
// that rounding cannot flip. Results are reproducible across solvers.
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include "pcofm/option_fields.h"

namespace pcofm {

enum class LaplacianNormalization {
  kLumpedMass,  // W phi = lambda M phi
  kNone,        // W phi = lambda phi (the paper: cotangent weights without area normalisation)
};

// On TOSCA michael0 (k = 100) the factorisation is a small part of the time; the
// Lanczos work (re-orthogonalisation against up to ncv vectors of 52k entries,
// memory bound) dominates. SimplicialLDLT factors and solves fastest on these
// meshes (small supernodes), so it is the default; see docs/geometry.md.
enum class ShiftInvertSolver {
  kCholmod,         // CHOLMOD supernodal Cholesky of W - sigma B
  kSimplicialLDLT,  // Eigen::SimplicialLDLT of W - sigma B (the default)
  kSparseLU,        // Spectra's default SymShiftInvert (Eigen::SparseLU), the reference
};

enum class EigenbasisMethod {
  kExact,         // shift-invert Lanczos on the mesh (the reference)
  kCoarseToFine,  // coarse Galerkin eigenbasis refined on the mesh (approximate)
  kAuto,          // kCoarseToFine from approximate_above vertices on, else kExact
};

// The coarse-to-fine eigenbasis (geometry/coarse_to_fine_eigenbasis.h).
struct CoarseToFineOptions {
  double ratio = 16;        // mesh vertices per coarse unknown, about
  int extra = 0;            // Ritz pairs kept beyond k (0: automatic, max(10, k / 4))
  double tolerance = 0.15;  // relative residual every returned pair meets
  int max_iterations = 8;   // subspace iterations on the mesh, at most
};

template <class Fields>  // pcofm/option_fields.h
void DeclareFields(Fields& f, CoarseToFineOptions& o) {
  f.Double("ratio", &o.ratio, "mesh vertices per coarse unknown", Bounds::AtLeast(2));
  f.Int("extra", &o.extra, "Ritz pairs beyond k (0: max(10, k / 4))", Bounds::AtLeast(0));
  f.Double("tolerance", &o.tolerance, "relative residual of every returned pair",
           Bounds::Above(0, 1));
  f.Int("max_iterations", &o.max_iterations, "subspace iterations on the mesh, at most",
        Bounds::AtLeast(1));
}

struct EigenbasisOptions {
  int k = 100;
  // kAuto from 20,000 vertices on: there the approximate basis halves the basis's
  // time at the same benchmark rates (docs/geometry.md, "Coarse-to-fine eigenbasis").
  EigenbasisMethod method = EigenbasisMethod::kAuto;
  int approximate_above = 20000;  // kAuto: vertices from which kCoarseToFine runs
  CoarseToFineOptions coarse_to_fine;
  LaplacianNormalization normalization = LaplacianNormalization::kLumpedMass;
  ShiftInvertSolver solver = ShiftInvertSolver::kSimplicialLDLT;
  // Lanczos subspace size, k < ncv <= #V; 0 = automatic: max(20, 2.5 k), the
  // fastest measured for k = 100 (one restart; 2k + 1 needs two, 1.5k five).
  int ncv = 0;
  double tolerance = 1e-10;   // Spectra's relative residual tolerance
  int max_iterations = 1000;  // Lanczos restarts
  // Shift sigma < 0; 0 = automatic, sigma = -1e-3 / trace(B). Since lambda_1 is of
  // order 10 / trace(B) for a connected surface (2 / r^2 on a sphere of area
  // 4 pi r^2), this keeps |sigma| far below lambda_1 at any scale and resolution.
  double sigma = 0.0;
  // Single-vector Lanczos can miss copies of a repeated eigenvalue (exact
  // symmetries: the icosphere). With check_multiplicity, Sylvester's law of
  // inertia (one extra LDL^T factorisation of W - s B, s just below the largest
  // eigenvalue found) counts the eigenvalues below s; if that count exceeds what
  // was found, a small Lanczos run on the complement of the found eigenvectors
  // recovers the missing ones, and the check repeats. Not done for kSparseLU
  // (the unmodified Spectra reference).
  bool check_multiplicity = true;
};

template <class Fields>  // pcofm/option_fields.h
void DeclareFields(Fields& f, EigenbasisOptions& o) {
  f.Int("k", &o.k, "number of Laplace-Beltrami eigenpairs", Bounds::Between(1, 100000));
  f.Choice("method", &o.method,
           "exact: Lanczos on the mesh; coarse-to-fine: approximate; auto: by mesh size",
           {{"exact", EigenbasisMethod::kExact},
            {"coarse-to-fine", EigenbasisMethod::kCoarseToFine},
            {"auto", EigenbasisMethod::kAuto}});
  f.Int("approximate_above", &o.approximate_above,
        "auto: coarse-to-fine on meshes of at least this many vertices", Bounds::AtLeast(0));
  f.Group("coarse_to_fine", &o.coarse_to_fine);
  f.Choice(
      "normalization", &o.normalization, "mass: W x = l M x; none: W x = l x (the paper)",
      {{"mass", LaplacianNormalization::kLumpedMass}, {"none", LaplacianNormalization::kNone}});
  f.Choice("solver", &o.solver, "factorisation of the shift-invert operator",
           {{"cholmod", ShiftInvertSolver::kCholmod},
            {"ldlt", ShiftInvertSolver::kSimplicialLDLT},
            {"sparselu", ShiftInvertSolver::kSparseLU}});
  f.Int("ncv", &o.ncv, "Lanczos subspace size, > k (0: automatic, max(20, 2.5 k))",
        Bounds::AtLeast(0));
  f.Double("tolerance", &o.tolerance, "eigensolver relative tolerance", Bounds::Above(0, 1));
  f.Int("max_iterations", &o.max_iterations, "Lanczos restarts at most", Bounds::AtLeast(1));
  f.Double("sigma", &o.sigma, "shift, < 0 (0: automatic, -1e-3 / trace(B))", Bounds::AtMost(0));
  f.Bool("check_multiplicity", &o.check_multiplicity,
         "count eigenvalues (Sylvester) and recover copies Lanczos missed");
}

struct Eigenbasis {
  Eigen::VectorXd eigenvalues;   // k
  Eigen::MatrixXd eigenvectors;  // #V x k
  Eigen::VectorXd weights;       // #V

  // Diagnostics of the solve that produced the basis.
  double sigma = 0;        // the shift used
  int ncv = 0;             // the Lanczos subspace size used
  int iterations = 0;      // Lanczos restarts
  int operations = 0;      // applications of (W - sigma B)^{-1}
  int merged = 0;          // eigenpairs recovered by check_multiplicity
  int inertia_checks = 0;  // inertia counts (LDL^T factorisations) made by check_multiplicity
  // Coarse-to-fine only (0 otherwise): the coarse problem's size, and the largest
  // relative residual of the returned pairs. `iterations` counts the subspace
  // iterations on the mesh, `operations` the column solves there.
  int coarse_size = 0;
  double max_residual = 0;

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
