// pcofm/geometry/coarse_to_fine_eigenbasis.h - an approximate Laplace-Beltrami
// eigenbasis for large meshes, cheaper than the exact shift-invert Lanczos.
//
// The exact solver (eigenbasis.h) spends most of its time on a big mesh in the
// Lanczos re-orthogonalisation against ~2.5k vectors of #V entries (memory bound)
// and in ~2.5k single-vector triangular solves. This one does block work instead:
//
//  1. Coarse space (smoothed aggregation). The mesh graph (W's pattern) is cut
//     into aggregates: seeds at hop distance > r from each other (greedy, in
//     vertex order), every vertex joined to its nearest seed by hops; r grows
//     until there are at most #V / ratio aggregates. P0 (#V x m) is the
//     aggregates' indicator, smoothed once by damped Jacobi,
//     P = (I - omega D^-1 W) P0, omega = 4 / (3 rho), D = diag(W), rho the
//     Gershgorin bound of D^-1 W; P 1 = 1 (W 1 = 0).
//  2. Coarse problem: Wc = P^T W P, Bc = diag(P^T b) (lumped), solved exactly
//     for p = k + extra pairs (eigenbasis.h); X = P Yc.
//  3. Refinement on the mesh, repeated until every one of the first k Ritz pairs
//     has relative residual ||W x - theta B x||_{B^-1} / (theta - sigma) <=
//     tolerance (or max_iterations): X <- (W - sigma B)^-1 B X (p independent
//     solves with one factorisation, on the library's threads), then
//     Rayleigh-Ritz: (X^T W X) y = theta (X^T B X) y, X <- X Y.
//
// Inverse iteration damps each component of the error by (lambda_i - sigma) /
// (lambda_j - sigma); the prolongation's error sits in high frequencies, so one or
// two iterations usually meet the tolerance. The pairs returned are exact Ritz
// pairs of a p-dimensional subspace: Phi^T B Phi = I and Phi^T W Phi = diag(theta)
// to rounding, theta_i >= lambda_i (Courant-Fischer), and eigenvalues that are
// close or repeated come out together (it is a block method).
//
// Input: W (#V x #V stiffness, symmetric positive semidefinite), mass (#V, used
// with kLumpedMass), options as for ComputeEigenbasis (k, normalization, solver:
// the fine factorisation, kSparseLU meaning SimplicialLDLT here; sigma;
// coarse_to_fine). Output as ComputeEigenbasis, with coarse_size, max_residual,
// iterations (subspace iterations) and operations (column solves) filled. On a
// mesh too small for a coarse problem of at least 4 p unknowns it returns the
// exact basis. \throw pcofm::Error("eigenbasis", ...) as ComputeEigenbasis.
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "pcofm/geometry/eigenbasis.h"

namespace pcofm {

Eigenbasis ComputeCoarseToFineEigenbasis(const Eigen::SparseMatrix<double>& W,
                                         const Eigen::VectorXd& mass,
                                         const EigenbasisOptions& options = {});

}  // namespace pcofm
