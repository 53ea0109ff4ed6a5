// pcofm/solvers.h - minimise a FunctionalMapProblem, with or without C^T C = I.
//
//   min_C  f(C) = sum_t w_t f_t(C)   s.t.  C^T C = I        (Eq. 6 and generalisations)
//
// One call, OptimizeMap(problem, options[, start]), runs one of six solvers:
//   ceres-lbfgs         ceres::GradientProblemSolver (L-BFGS, Wolfe line search) on
//                       OrthogonalGroupManifold: O(k^3) per iteration, never forms a
//                       Jacobian. The default.
//   ceres-trust-region  ceres::Problem with one residual block per term on the same
//                       manifold (Levenberg-Marquardt, dense QR on the k(k-1)/2 tangent
//                       coordinates). Needs a residual form for every term; its dense
//                       Jacobians grow like k^4, so it is for small k (docs/solvers.md
//                       gives the measured limit).
//   wen-yin             the feasible Cayley-transform method of Wen & Yin (2013) with
//                       Barzilai-Borwein steps and the non-monotone (Zhang-Hager)
//                       curvilinear search: the solver the paper used.
//   ls                  unconstrained least squares of Eq. 3 + 4 (no orthogonality).
//                       When every term folds into the QuadraticForm (descriptor, region,
//                       laplacian) the problem separates by rows: row i of C solves
//                       (Q + diag(W(i, :))) c_i = L(i, :)^T. Otherwise that solution starts
//                       an unconstrained L-BFGS on the full objective.
//   ir                  ls, then the functional-map ICP of Ovsjanikov et al. (2012):
//                       alternate T(y) = argmin_z ||Phi_z - (Phi C^T)_y|| (pointwise_map.h)
//                       and the orthogonal Procrustes C = argmin_{C^T C = I}
//                       sum_y w_y ||C Phi_y^T - Phi_T(y)^T||^2, `icp.iterations` times
//                       (20, as in the paper) or until T stops changing. Needs the basis.
//   zoomout             ceres-lbfgs on the leading zoomout.start_k block of the problem
//                       (problem.Truncated), then ZoomOut (Melzi et al. 2019) up to k in
//                       steps of zoomout.step. Needs the basis. The result is not exactly
//                       orthogonal (ZoomOut's maps are pointwise maps pushed to functions).
//
// Start point (constrained solvers): `start` if given, else the orthogonal projection
// U V^T of the row-separable ls solution of the terms that fold into the quadratic
// form (U S V^T its SVD), as the authors do; other terms (operators, user terms) are
// left to the constrained solver (an unconstrained L-BFGS for them would cost more
// than the constrained solve). A retraction never
// changes det(C), so the start picks the component: a reflection's C has
// det = (-1)^(number of odd eigenfunctions), and starting from I would be stuck in
// det = +1. options.determinant = +1 / -1 forces the component (the nearest matrix
// of that determinant: U diag(1, ..., 1, -1) V^T if the sign is wrong).
//
// Stopping (ceres-lbfgs, ceres-trust-region, wen-yin, and ls's L-BFGS fallback):
//   ||grad_R f(C)||_F <= gradient_tolerance * ||grad_R f(C_0)||_F   (relative), or
//   |f_t - f_{t-1}| <= function_tolerance * f_{t-1}, or
//   ||C_t - C_{t-1}||_F <= parameter_tolerance * (||C_t||_F + parameter_tolerance), or
//   max_iterations, or max_seconds.
// grad_R f(C) = C skewpart(C^T dF/dC) is the Riemannian gradient in the Frobenius
// metric. Wen-Yin measures it exactly; the Ceres solvers use Ceres's
// IterationSummary::gradient_norm = ||C - Plus(C, -g)||_F with g the tangent gradient,
// which equals it to first order (the tangent frame of OrthogonalGroupManifold is
// orthonormal). Wen-Yin tests the function and parameter conditions on the mean of
// the last five iterations (its search is non-monotone). Ceres's own absolute gradient
// test is switched off in favour of the relative one.
//
// Result: C, the objective f(C) for every solver including ls/ir/zoomout (the sum of
// the per-term breakdown, each term from its residual form where it has one, so it
// has no cancellation error and is never negative; problem.Evaluate agrees to
// ~1e-15 ||B||^2), ||C^T C - I||_F, det(C), iterations, wall-clock seconds of the
// whole call (start point included), the per-term breakdown and the solver's name.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "pcofm/eigenbasis.h"
#include "pcofm/functional_map.h"
#include "pcofm/manifolds/orthogonal_group.h"
#include "pcofm/pointwise_map.h"

namespace pcofm {

enum class SolverType {
  kCeresLbfgs,
  kCeresTrustRegion,
  kWenYin,
  kLeastSquares,
  kIterativeRefinement,
  kZoomOut,
};

// "ceres-lbfgs", "ceres-trust-region", "wen-yin", "ls", "ir", "zoomout".
std::string SolverName(SolverType type);
// \throw pcofm::Error("solver", problem) for an unknown name.
SolverType ParseSolverType(const std::string& name);
// All six, in the order above.
std::vector<SolverType> AllSolverTypes();

// ICP and ZoomOut alternate pointwise and functional maps. On large meshes they are
// usually run on a vertex sample (as in both papers): with num_samples > 0, a fixed
// pseudo-random subset S of that many vertices (seed `sample_seed`) is used as both
// the queries and the candidates of every nearest-neighbour search, the Procrustes
// sums run over S, and ZoomOut's pointwise-to-functional step becomes the weighted
// least-squares fit on S, (Phi_S^T W_S Phi_S)^{-1} Phi_S^T W_S P Phi_S (on S the basis
// is not orthonormal). 0 uses every vertex (exact, but one full nearest-neighbour
// search per iteration: ~14 s at 52,565 vertices and k = 100).
struct IcpOptions {
  int iterations = 20;  // Ovsjanikov et al. 2012 and the paper use 20
  int num_samples = 0;
  unsigned sample_seed = 1;
  PointwiseMapOptions search;
};

struct ZoomOutOptions {
  int start_k = 20;  // zoomout solver: size of the initial Eq. 6 solve
  int step = 1;      // basis functions added per ZoomOut iteration
  int num_samples = 0;
  unsigned sample_seed = 1;
  PointwiseMapOptions search;
};

struct WenYinOptions {
  double initial_step = 1e-3;  // tau_0 (later steps are Barzilai-Borwein)
  double armijo = 1e-4;        // rho: sufficient decrease
  double backtrack = 0.1;      // delta: step shrink factor
  double memory = 0.85;        // eta: weight of the non-monotone reference value
  int max_backtracks = 10;     // then the step is taken anyway (as in Wen & Yin's code)
};

struct SolverOptions {
  SolverType solver = SolverType::kCeresLbfgs;

  int max_iterations = 2000;
  double gradient_tolerance = 1e-8;  // relative to the start's Riemannian gradient norm
  double function_tolerance = 1e-12;
  double parameter_tolerance = 1e-12;
  double max_seconds = 1e9;
  int determinant = 0;  // 0: keep the start's; +1 / -1: force that component

  OrthogonalGroupManifold::Retraction retraction = OrthogonalGroupManifold::Retraction::kCayley;
  int lbfgs_rank = 20;  // ceres-lbfgs and the ls fallback
  // Scale the initial L-BFGS Hessian by the approximate eigenvalue of the latest
  // curvature pair (Ceres's use_approximate_eigenvalue_bfgs_scaling): halves the
  // iterations on Eq. 6 at k = 100 (docs/solvers.md).
  bool lbfgs_eigenvalue_scaling = true;
  int num_threads = 1;  // ceres-trust-region Jacobian evaluation
  // On the manifold <C Q, C> = tr(Q): the constrained solvers drop that k^3 product
  // from every evaluation (the Riemannian gradient is unchanged). Exact up to rounding.
  bool use_orthogonality_identity = true;

  WenYinOptions wen_yin;
  IcpOptions icp;
  ZoomOutOptions zoomout;
  // ir and zoomout: the eigenbasis the problem lives in (its first k columns are used).
  // Not owned; must outlive the call.
  const Eigenbasis* basis = nullptr;
  bool verbose = false;  // per-iteration progress via glog (LOG(INFO))
};

struct SolverResult {
  std::string solver;
  Eigen::MatrixXd C;                 // k x k
  double objective = 0.0;            // f(C) = sum of breakdown[t].weighted
  double orthogonality_error = 0.0;  // ||C^T C - I||_F
  double determinant = 0.0;          // det(C)
  int iterations = 0;
  double seconds = 0.0;
  std::vector<TermValue> breakdown;
  std::string termination;  // "gradient tolerance", "function tolerance", ...
  bool converged = false;   // stopped by a tolerance (or solved directly)
};

// \throw pcofm::Error("options"/"start"/"basis"/a term name, problem) for unusable
// options, a start of the wrong shape or not orthogonal (constrained solvers), a missing
// basis (ir, zoomout), or a term without residual form (ceres-trust-region).
SolverResult OptimizeMap(const FunctionalMapProblem& problem, const SolverOptions& options = {});
SolverResult OptimizeMap(const FunctionalMapProblem& problem, const SolverOptions& options,
                         const Eigen::MatrixXd& start);

// Building blocks, each usable on its own.

// The orthogonal matrix nearest to M (k x k) in Frobenius norm, U V^T; with
// determinant = +1 / -1 the nearest one of that determinant.
Eigen::MatrixXd ProjectToOrthogonal(const Eigen::MatrixXd& M, int determinant = 0);
// ||C^T C - I||_F.
double OrthogonalityError(const Eigen::MatrixXd& C);
// The ls solution (see above); *iterations gets the L-BFGS iterations (0 if direct).
Eigen::MatrixXd SolveLeastSquares(const FunctionalMapProblem& problem,
                                  const SolverOptions& options = {}, int* iterations = nullptr);
// ProjectToOrthogonal of the row-separable ls solution of problem.quadratic_part()
// (equal to SolveLeastSquares(problem) when every term folds; the projection of 0
// when none does), with that determinant.
Eigen::MatrixXd DefaultStart(const FunctionalMapProblem& problem, int determinant = 0);
// Functional-map ICP from C (k x k) in the first k columns of basis (weights used for
// the Procrustes step; empty weights = ones). *iterations gets the iterations run.
Eigen::MatrixXd RefineIcp(const Eigen::MatrixXd& C, const Eigenbasis& basis,
                          const IcpOptions& options = {}, int* iterations = nullptr);
// ZoomOut from C0 (k0 x k0) to k x k (k0 <= k <= basis size). *iterations: steps run.
Eigen::MatrixXd ZoomOut(const Eigen::MatrixXd& C0, const Eigenbasis& basis, int k,
                        const ZoomOutOptions& options = {}, int* iterations = nullptr);

}  // namespace pcofm
