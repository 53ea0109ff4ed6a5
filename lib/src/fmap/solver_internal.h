// Internal to the solvers (solvers.cpp, riemannian_trust_region.cpp): what one run of
// an iterative solver hands back to OptimizeMap, which completes the SolverResult.
#pragma once

#include <chrono>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "pcofm/fmap/functional_map.h"
#include "pcofm/fmap/solvers.h"

namespace pcofm {
class RiemannianDerivatives;  // pcofm/fmap/riemannian_hessian.h
}  // namespace pcofm

namespace pcofm::internal {

using Clock = std::chrono::steady_clock;

inline double SecondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

struct RunInfo {
  Eigen::MatrixXd C;
  int iterations = 0;
  Termination termination = Termination::kIterationLimit;
  std::string detail;  // appended to the termination's name, e.g. ZoomOut's steps
  // ||grad f(C_0)|| and ||grad f(C)|| / GradientReference (Riemannian) when the solver
  // measures them; NaN otherwise (OptimizeMap then measures them for C on O(k)).
  double initial_gradient_norm = std::numeric_limits<double>::quiet_NaN();
  double gradient_norm = std::numeric_limits<double>::quiet_NaN();
  int inner_iterations = 0;
  long hessian_products = 0;
  std::vector<SolverTracePoint> trace;
};

// The norm the relative gradient test divides by: max(g0, 1e-6 Gamma) with g0 the
// start's Riemannian gradient norm and Gamma = 2 (||Q||_F + ||L||_F + ||W||_F) the
// scale of the folded form's Euclidean gradient on O(k). The floor keeps a start that
// is already optimal to round-off (g0 ~ 1e-15 Gamma) from asking for a drop
// below rounding; it is far below g0 on any start the pipeline makes.
double GradientReference(const FunctionalMapProblem& problem, double g0);

// *z = P^{-1} r for skew k x k r: the trust region's eigenbasis-diagonal preconditioner
// at the model's point (riemannian_trust_region.cpp), scaled so that the gradient has
// the same norm in P's metric as in the Frobenius one; the identity where it cannot be
// built. (Used by the preconditioned Wen-Yin steps.)
using SkewPreconditioner = std::function<void(const Eigen::MatrixXd& r, Eigen::MatrixXd* z)>;
SkewPreconditioner EigenbasisDiagonalInverse(const RiemannianDerivatives& model,
                                             const TrustRegionOptions& options);

// The Riemannian trust region (riemannian_trust_region.cpp).
RunInfo RiemannianTrustRegion(const FunctionalMapProblem& problem, const Eigen::MatrixXd& start,
                              const SolverOptions& options, Clock::time_point t0);

}  // namespace pcofm::internal
