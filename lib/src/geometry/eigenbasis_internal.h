// Internal: the pieces the exact and the coarse-to-fine eigensolvers share.
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "pcofm/geometry/eigenbasis.h"

namespace pcofm::internal {

// The input checks of ComputeEigenbasis. \throw pcofm::Error naming the input.
void CheckEigenbasisInput(const Eigen::SparseMatrix<double>& W, const Eigen::VectorXd& mass,
                          const EigenbasisOptions& options);

// The automatic shift, -1e-3 / trace(B), unless options.sigma is set.
double EigenbasisShift(const Eigen::VectorXd& weights, const EigenbasisOptions& options);

// Shift-invert Lanczos (options.method ignored); the input is checked already.
Eigenbasis ComputeExactEigenbasis(const Eigen::SparseMatrix<double>& W, const Eigen::VectorXd& mass,
                                  const EigenbasisOptions& options);

// The coarse-to-fine basis (coarse_to_fine_eigenbasis.h); the input is checked already.
Eigenbasis ComputeCheckedCoarseToFineEigenbasis(const Eigen::SparseMatrix<double>& W,
                                                const Eigen::VectorXd& mass,
                                                const EigenbasisOptions& options);

// Ascending order; each eigenvector's entry of largest magnitude made positive
// (ties within a relative 1e-6: the lowest index), as eigenbasis.h describes.
void CanonicalizeEigenbasis(Eigenbasis* basis);

}  // namespace pcofm::internal
