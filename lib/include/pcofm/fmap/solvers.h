// pcofm/fmap/solvers.h - minimise a FunctionalMapProblem, with or without C^T C = I.
//
//   min_C  f(C) = sum_t w_t f_t(C)   s.t.  C^T C = I        (Eq. 6 and generalisations)
//
// One call, OptimizeMap(problem, options[, start]), runs one of seven solvers:
//   riemannian-trust-region  the Riemannian trust region with truncated CG (Absil,
//                       Baker & Gallivan 2007) on O(k), with exact Hessian-vector
//                       products (riemannian_hessian.h) and a preconditioner (see
//                       TrustRegionOptions). Second order: tens of outer iterations
//                       where the first-order methods need thousands at k = 100.
//   ceres-lbfgs         ceres::GradientProblemSolver (L-BFGS, Wolfe line search) on
//                       OrthogonalGroupManifold: O(k^3) per iteration, never forms a
//                       Jacobian.
//   ceres-trust-region  ceres::Problem with one residual block per term on the same
//                       manifold (Levenberg-Marquardt, dense QR on the k(k-1)/2 tangent
//                       coordinates). Needs a residual form for every term; its dense
//                       Jacobians grow like k^4, so it is for small k (docs/solvers.md
//                       gives the measured limit).
//   wen-yin             the feasible Cayley-transform method of Wen & Yin (2013) with
//                       Barzilai-Borwein steps and the non-monotone (Zhang-Hager)
//                       curvilinear search: the solver the paper used. Below
//                       trust_region.precondition_below its steps follow -P^{-1} grad f,
//                       P the trust region's eigenbasis diagonal (wen_yin.precondition).
//   ls                  unconstrained least squares of Eq. 3 + 4 (no orthogonality).
//                       When every term folds into the QuadraticForm (descriptor, region,
//                       laplacian) the problem separates by rows: row i of C solves
//                       (Q + diag(W(i, :))) c_i = L(i, :)^T. With operator terms too f is
//                       still quadratic: conjugate gradients on grad f(C) = 0,
//                       preconditioned by that row solve. With other terms the row
//                       solution starts an unconstrained L-BFGS.
//   ir                  ls, then the functional-map ICP of Ovsjanikov et al. (2012):
//                       alternate T(y) = argmin_z ||Phi_z - (Phi C^T)_y|| (pointwise_map.h)
//                       and the orthogonal Procrustes C = argmin_{C^T C = I}
//                       sum_y w_y ||C Phi_y^T - Phi_T(y)^T||^2, `icp.iterations` times
//                       (20, as in the paper) or until T stops changing. Needs the basis.
//   zoomout             riemannian-trust-region on the leading zoomout.start_k block of
//                       the problem (problem.Truncated), then ZoomOut (Melzi et al. 2019)
//                       up to k in steps of zoomout.step. Needs the basis. The result is
//                       not exactly orthogonal (ZoomOut's maps are pointwise maps pushed
//                       to functions).
//
// Start point (constrained solvers): `start` if given, else DefaultStart: the orthogonal
// projection U V^T (U S V^T the SVD) of the unconstrained least-squares solution, as the
// authors do. The row-separable solution covers the terms that fold into the quadratic
// form; when the others are operator terms (the orientation terms), start_iterations
// preconditioned CG steps bring it towards the minimiser of the whole quadratic f (on
// TOSCA cat0 that lowers f at the start from 175 to 9 and keeps the solvers out of a
// local minimum at f = 21; docs/solvers.md). A retraction never changes det(C), so the
// start picks the component: a reflection's C has det = (-1)^(number of odd
// eigenfunctions), and starting from I would be stuck in det = +1. options.determinant =
// +1 / -1 forces the component (the nearest matrix of that determinant:
// U diag(1, ..., 1, -1) V^T if the sign is wrong).
//
// Stopping (the iterative solvers):
//   ||grad_R f(C)||_F <= gradient_tolerance * g_ref   (relative), or
//   |f_t - f_{t-1}| <= function_tolerance * f_{t-1} (not riemannian-trust-region), or
//   ||C_t - C_{t-1}||_F <= parameter_tolerance * (||C_t||_F + parameter_tolerance)
//     (riemannian-trust-region: a rejected step's radius below parameter_tolerance sqrt(k)), or
//   max_iterations, or max_seconds.
// g_ref = max(||grad_R f(C_0)||_F, 1e-6 Gamma), Gamma = 2 (||Q||_F + ||L||_F + ||W||_F)
// the scale of the folded quadratic form's gradient: the floor only matters for a start
// that is already optimal to round-off (it would otherwise ask for a drop below rounding).
// grad_R f(C) = C skewpart(C^T dF/dC) is the Riemannian gradient in the Frobenius
// metric. Wen-Yin and the trust region measure it exactly; the Ceres solvers stop on
// Ceres's IterationSummary::gradient_norm = ||C - Plus(C, -g)||_F with g the tangent
// gradient, which equals it to first order. Wen-Yin tests the function and parameter
// conditions on the mean of the last five iterations (its search is non-monotone).
// Ceres's own absolute gradient test is switched off in favour of the relative one.
// SolverResult says which test stopped the solver (termination_type), whether that is
// convergence (`converged`: a tolerance, not a limit) and the relative Riemannian
// gradient norm at the result, measured exactly for every constrained solver.
//
// Non-finite values: when a term's value, gradient or Hessian product is not finite
// at an iterate, every constrained solver stops with pcofm::Error(term name, ...);
// it never returns a C computed from NaNs.
//
// Result: C, the objective f(C) for every solver including ls/ir/zoomout (the sum of
// the per-term breakdown, each term from its residual form where it has one, so it
// has no cancellation error and is never negative; problem.Evaluate agrees to
// ~1e-15 ||B||^2), ||C^T C - I||_F, det(C), iterations, wall-clock seconds of the
// whole call (start point included), the per-term breakdown, the solver's name, the
// termination, gradient norms and, with options.trace, f and the gradient per iteration.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "pcofm/fmap/functional_map.h"
#include "pcofm/fmap/pointwise_map.h"
#include "pcofm/geometry/eigenbasis.h"
#include "pcofm/manifolds/orthogonal_group.h"
#include "pcofm/option_fields.h"

namespace pcofm {

enum class SolverType {
  kCeresLbfgs,
  kCeresTrustRegion,
  kWenYin,
  kLeastSquares,
  kIterativeRefinement,
  kZoomOut,
  kRiemannianTrustRegion,
};

// "ceres-lbfgs", "ceres-trust-region", "wen-yin", "ls", "ir", "zoomout",
// "riemannian-trust-region".
std::string SolverName(SolverType type);
// \throw pcofm::Error("solver", problem) for an unknown name.
SolverType ParseSolverType(const std::string& name);
// All seven, in the order above.
std::vector<SolverType> AllSolverTypes();
// The solvers that minimise f on C^T C = I: riemannian-trust-region, ceres-lbfgs,
// ceres-trust-region, wen-yin.
bool IsConstrained(SolverType type);

// Why a solver stopped. The tolerances count as convergence; the limits do not.
enum class Termination {
  kGradientTolerance,  // ||grad f(C)|| <= gradient_tolerance ||grad f(C_0)||
  kFunctionTolerance,  // relative decrease below function_tolerance
  kStepTolerance,      // relative step (or trust radius) below parameter_tolerance
  kDirectSolve,        // ls: solved exactly
  kFixedPoint,         // ir: the pointwise map stopped changing
  kIterationLimit,     // max_iterations reached
  kTimeLimit,          // max_seconds reached
  kFailure,            // the solver could not go on (see SolverResult::termination)
};
// "gradient tolerance", "function tolerance", "step tolerance", "direct solve",
// "fixed point", "iteration limit", "time limit", "failure".
std::string TerminationName(Termination t);
bool IsConverged(Termination t);

// One iteration of a solver (SolverOptions::trace): wall-clock seconds since the call
// started, f, and the relative Riemannian gradient norm.
struct SolverTracePoint {
  double seconds = 0;
  double objective = 0;
  double gradient_norm = 0;
};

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

template <class Fields>  // pcofm/option_fields.h
void DeclareFields(Fields& f, IcpOptions& o) {
  f.Int("iterations", &o.iterations, "ir: ICP iterations (the paper: 20)", Bounds::AtLeast(0));
  f.Int("num_samples", &o.num_samples, "ir: vertices the ICP works on (0: all)",
        Bounds::AtLeast(0));
  f.Unsigned("sample_seed", &o.sample_seed, "ir: seed of the vertex sample");
  f.Group("search", &o.search);
}

struct ZoomOutOptions {
  int start_k = 20;  // zoomout solver: size of the initial Eq. 6 solve
  int step = 1;      // basis functions added per ZoomOut iteration
  int num_samples = 0;
  unsigned sample_seed = 1;
  PointwiseMapOptions search;
};

template <class Fields>  // pcofm/option_fields.h
void DeclareFields(Fields& f, ZoomOutOptions& o) {
  f.Int("start_k", &o.start_k, "zoomout: size of the initial Eq. 6 solve", Bounds::AtLeast(1));
  f.Int("step", &o.step, "zoomout: basis functions added per iteration", Bounds::AtLeast(1));
  f.Int("num_samples", &o.num_samples, "zoomout: vertices it works on (0: all)",
        Bounds::AtLeast(0));
  f.Unsigned("sample_seed", &o.sample_seed, "zoomout: seed of the vertex sample");
  f.Group("search", &o.search);
}

struct WenYinOptions {
  double initial_step = 1e-3;  // tau_0 (later steps are Barzilai-Borwein)
  double armijo = 1e-4;        // rho: sufficient decrease
  double backtrack = 0.1;      // delta: step shrink factor
  double memory = 0.85;        // eta: weight of the non-monotone reference value
  int max_backtracks = 10;     // then the step is taken anyway (as in Wen & Yin's code)
  // From trust_region.precondition_below on, steps along -P^{-1} grad f with the trust
  // region's eigenbasis-diagonal preconditioner P (rebuilt each time the gradient has
  // fallen 10x) and preconditioned Barzilai-Borwein steps.
  bool precondition = true;
};

template <class Fields>  // pcofm/option_fields.h
void DeclareFields(Fields& f, WenYinOptions& o) {
  f.Double("initial_step", &o.initial_step, "tau_0 (later steps are Barzilai-Borwein)",
           Bounds::Positive());
  f.Double("armijo", &o.armijo, "rho: sufficient decrease", Bounds::Above(0, 1));
  f.Double("backtrack", &o.backtrack, "delta: step shrink factor", Bounds::Above(0, 1));
  f.Double("memory", &o.memory, "eta: weight of the non-monotone reference value",
           Bounds::Between(0, 1));
  f.Int("max_backtracks", &o.max_backtracks, "then the step is taken anyway", Bounds::AtLeast(0));
  f.Bool("precondition", &o.precondition,
         "below trust_region.precondition_below, steps along the eigenbasis-diagonal "
         "preconditioned gradient");
}

// riemannian-trust-region: Absil, Baker & Gallivan (2007), Algorithm 10 of Absil,
// Mahony & Sepulchre (2008). Each outer iteration minimises the second-order model
// m(eta) = f + <grad f, eta> + <Hess f eta, eta> / 2 over ||eta||_P <= radius by the
// truncated conjugate gradients of Steihaug and Toint, preconditioned by P, retracts,
// and accepts the step when rho = (f(C) - f(C+)) / (m(0) - m(eta)) > acceptance.
// The radius shrinks by 4 when rho < 1/4 and doubles (up to max_radius) when rho > 3/4
// and the step reached the boundary. The inner iteration stops at negative curvature,
// at the boundary, or at ||r|| <= ||r_0|| min(kappa, max(g^theta, gradient_tolerance / 2g)),
// g = ||grad f|| / ||grad f(C_0)||: superlinear outer convergence (quadratic with
// theta = 1), without solving the last model more accurately than the outer tolerance
// needs.
enum class Preconditioner {
  kNone,      // P = identity
  kDiagonal,  // P = the diagonal of Hess f in the skew basis E_ij (riemannian_hessian.h),
              //     |entries| clamped below at preconditioner_floor x the largest
  // P = the diagonal of Hess f in the basis V E_ab V^T, V the eigenvectors of the
  // multiplier S = sym(C^T G): there the Sylvester part -skew(Omega S) of the Hessian,
  // which dominates its flat directions, is exactly diagonal. One k x k eigensolve per
  // step, four k x k x k products per application. Falls back to kDiagonal when the
  // folded W is not made of Laplacian terms.
  kEigenbasisDiagonal,
  // kEigenbasisDiagonal, and once the relative gradient is below block_below, the exact
  // Hessian on the flat block as well: the rotations among the (at most block_size)
  // eigenvectors of S whose eigenvalues are within block_threshold x max |eigenvalue| of
  // zero (RiemannianDerivatives::HessianBlock, Cholesky-factorised). That preconditioner
  // is built once and kept to the end of the solve. Falls back to kEigenbasisDiagonal
  // when the terms have no closed-form block or the block is not positive definite.
  kEigenbasisBlock,
};

// The chart ceres-lbfgs works in: the orthonormal skew coordinates of
// OrthogonalGroupManifold, or the diagonally scaled chart (orthogonal_group.h) whose
// scales 1/sqrt(h) come from the diagonal h of the Riemannian Hessian, a fixed
// preconditioner for L-BFGS. kDiagonal runs the orthonormal chart down to
// trust_region.precondition_below, then restarts L-BFGS in the scaled chart built
// there (for the reason given at precondition_below). The stopping test uses the
// Riemannian gradient in either chart.
enum class LbfgsChart { kOrthonormal, kDiagonal };

struct TrustRegionOptions {
  double initial_radius = 0;     // 0: max_radius / 8
  double max_radius = 0;         // 0: pi sqrt(k), the scale of geodesic distances on O(k)
  double acceptance = 0.1;       // rho' in (0, 1/4)
  int max_inner_iterations = 0;  // 0: the dimension k(k-1)/2
  // The truncated-CG stopping rule (docs/solvers.md says how they were chosen).
  double kappa = 0.3;
  double theta = 0.5;
  Preconditioner preconditioner = Preconditioner::kEigenbasisBlock;
  // The preconditioner runs once ||grad f|| / ||grad f(C_0)|| is below this; before, the
  // steps follow the Frobenius metric. Far from a critical point a preconditioned flow
  // leads into other, often worse, local minima of Eq. 6 (docs/solvers.md: the table's
  // C1 ends at f = 14.98 preconditioned from the start, at 3.49 this way, as
  // ceres-lbfgs and wen-yin in the Frobenius metric), and there S is no multiplier.
  double precondition_below = 0.1;
  double preconditioner_floor = 1e-6;
  // kEigenbasisBlock (docs/solvers.md, "The flat block").
  double block_below = 1e-3;
  double block_threshold = 1e-3;
  int block_size = 50;  // at most this many eigenvectors: a block of n(n-1)/2 rotations
};

template <class Fields>  // pcofm/option_fields.h
void DeclareFields(Fields& f, TrustRegionOptions& o) {
  f.Double("initial_radius", &o.initial_radius, "first radius (0: max_radius / 8)",
           Bounds::AtLeast(0));
  f.Double("max_radius", &o.max_radius, "largest radius (0: pi sqrt(k))", Bounds::AtLeast(0));
  f.Double("acceptance", &o.acceptance, "rho': accept a step above this ratio",
           Bounds::Above(0, 0.25));
  f.Int("max_inner_iterations", &o.max_inner_iterations,
        "truncated-CG iterations per step (0: k(k-1)/2)", Bounds::AtLeast(0));
  f.Double("kappa", &o.kappa, "truncated CG stops at ||r|| <= ||r0|| min(kappa, ||r0||^theta)",
           Bounds::Above(0, 1));
  f.Double("theta", &o.theta, "see kappa", Bounds::Positive());
  f.Choice("preconditioner", &o.preconditioner, "truncated-CG preconditioner",
           {{"eigenbasis-diagonal", Preconditioner::kEigenbasisDiagonal},
            {"eigenbasis-block", Preconditioner::kEigenbasisBlock},
            {"diagonal", Preconditioner::kDiagonal},
            {"none", Preconditioner::kNone}});
  f.Double("precondition_below", &o.precondition_below,
           "precondition once the relative gradient is below this", Bounds::AtLeast(0));
  f.Double("preconditioner_floor", &o.preconditioner_floor,
           "diagonal entries clamped below at this x the largest", Bounds::Above(0, 1));
  f.Double("block_below", &o.block_below,
           "eigenbasis-block: add the flat block once the relative gradient is below this",
           Bounds::AtLeast(0));
  f.Double("block_threshold", &o.block_threshold,
           "eigenbasis-block: eigenvalues of S within this x the largest |eigenvalue| of zero",
           Bounds::Above(0, 1));
  f.Int("block_size", &o.block_size,
        "eigenbasis-block: at most this many eigenvectors (0: no block)", Bounds::AtLeast(0));
}

struct SolverOptions {
  SolverType solver = SolverType::kRiemannianTrustRegion;

  int max_iterations = 2000;
  double gradient_tolerance = 1e-8;  // relative to g_ref (the start's gradient norm, above)
  double function_tolerance = 1e-12;
  double parameter_tolerance = 1e-12;
  double max_seconds = 1e9;
  int determinant = 0;        // 0: keep the start's; +1 / -1: force that component
  int start_iterations = 10;  // CG steps of DefaultStart on the whole quadratic f

  OrthogonalGroupManifold::Retraction retraction = OrthogonalGroupManifold::Retraction::kCayley;
  int lbfgs_rank = 20;  // ceres-lbfgs and the ls fallback
  // Scale the initial L-BFGS Hessian by the approximate eigenvalue of the latest
  // curvature pair (Ceres's use_approximate_eigenvalue_bfgs_scaling): halves the
  // iterations on Eq. 6 at k = 100 (docs/solvers.md).
  bool lbfgs_eigenvalue_scaling = true;
  LbfgsChart lbfgs_chart = LbfgsChart::kDiagonal;
  int num_threads = 1;  // ceres-trust-region Jacobian evaluation
  // On the manifold <C Q, C> = tr(Q): the constrained solvers drop that k^3 product
  // from every evaluation (the Riemannian gradient is unchanged). Exact up to rounding.
  bool use_orthogonality_identity = true;

  WenYinOptions wen_yin;
  TrustRegionOptions trust_region;
  IcpOptions icp;
  ZoomOutOptions zoomout;
  // ir and zoomout: the eigenbasis the problem lives in (its first k columns are used).
  // Not owned; must outlive the call.
  const Eigenbasis* basis = nullptr;
  bool verbose = false;  // per-iteration progress via glog (LOG(INFO)); also at VLOG level 2
  bool trace = false;    // record SolverResult::trace
};

// Not declared: basis (a pointer the caller sets), num_threads (the detector sets it
// from DetectOptions::num_threads).
template <class Fields>  // pcofm/option_fields.h
void DeclareFields(Fields& f, SolverOptions& o) {
  std::vector<std::pair<std::string, SolverType>> solvers;
  for (SolverType t : AllSolverTypes()) solvers.emplace_back(SolverName(t), t);
  f.Choice("name", &o.solver, "Eq. 6 solver", solvers);
  f.Int("max_iterations", &o.max_iterations, "solver iteration limit", Bounds::AtLeast(0));
  f.Double("gradient_tolerance", &o.gradient_tolerance, "relative Riemannian gradient tolerance",
           Bounds::AtLeast(0));
  f.Double("function_tolerance", &o.function_tolerance, "relative decrease tolerance",
           Bounds::AtLeast(0));
  f.Double("parameter_tolerance", &o.parameter_tolerance, "relative step tolerance",
           Bounds::AtLeast(0));
  f.Double("max_seconds", &o.max_seconds, "time limit per solve", Bounds::Positive());
  f.Int("determinant", &o.determinant, "0: keep the start's; +1 / -1: force that component",
        Bounds::Between(-1, 1));
  f.Int("start_iterations", &o.start_iterations,
        "CG steps of the start on the whole quadratic f (0: row solve only)", Bounds::AtLeast(0));
  f.Choice("retraction", &o.retraction, "retraction of the orthogonal-group manifold",
           {{"cayley", OrthogonalGroupManifold::Retraction::kCayley},
            {"exponential", OrthogonalGroupManifold::Retraction::kExponential}});
  f.Int("lbfgs_rank", &o.lbfgs_rank, "ceres-lbfgs and the ls fallback: L-BFGS memory",
        Bounds::AtLeast(1));
  f.Bool("lbfgs_eigenvalue_scaling", &o.lbfgs_eigenvalue_scaling,
         "ceres-lbfgs: scale the initial Hessian by the latest curvature pair");
  f.Choice("lbfgs_chart", &o.lbfgs_chart,
           "ceres-lbfgs: chart of the manifold (diagonal: preconditioned)",
           {{"diagonal", LbfgsChart::kDiagonal}, {"orthonormal", LbfgsChart::kOrthonormal}});
  f.Bool("use_orthogonality_identity", &o.use_orthogonality_identity,
         "drop the constant <C Q, C> = tr(Q) from evaluations on the manifold");
  f.Group("wen_yin", &o.wen_yin);
  f.Group("trust_region", &o.trust_region);
  f.Group("icp", &o.icp);
  f.Group("zoomout", &o.zoomout);
  f.Bool("verbose", &o.verbose, "per-iteration progress via glog");
  f.Bool("trace", &o.trace, "record the objective and gradient norm per iteration");
}

struct SolverResult {
  std::string solver;
  Eigen::MatrixXd C;                 // k x k
  double objective = 0.0;            // f(C) = sum of breakdown[t].weighted
  double orthogonality_error = 0.0;  // ||C^T C - I||_F
  double determinant = 0.0;          // det(C)
  int iterations = 0;                // outer iterations (trust region), iterations (line search)
  double seconds = 0.0;
  std::vector<TermValue> breakdown;
  Termination termination_type = Termination::kIterationLimit;
  std::string termination;  // TerminationName(termination_type), plus details for zoomout
  bool converged = false;   // IsConverged(termination_type)
  // Riemannian gradient norms ||skewpart(C^T G)||_F (the gradient of f on O(k)): at the
  // start, and at C relative to g_ref (above). For the constrained solvers; NaN for ls, ir and
  // zoomout, whose C is not a point of O(k) (ir's is, but it does not minimise f).
  double initial_gradient_norm = 0.0;
  double gradient_norm = 0.0;
  int inner_iterations = 0;             // riemannian-trust-region: truncated-CG iterations in all
  long hessian_products = 0;            // riemannian-trust-region
  std::vector<SolverTracePoint> trace;  // with SolverOptions::trace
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
// The ls solution (see above); *iterations gets the CG or L-BFGS iterations (0 if
// direct). CG stops at ||r|| <= gradient_tolerance ||r_0|| or max_iterations.
Eigen::MatrixXd SolveLeastSquares(const FunctionalMapProblem& problem,
                                  const SolverOptions& options = {}, int* iterations = nullptr);
// ProjectToOrthogonal, with that determinant, of the row-separable ls solution of
// problem.quadratic_part() refined by start_iterations CG steps on the whole quadratic f
// when the other terms are operator terms (see above); the projection of the row
// solution otherwise (of 0 when nothing folds).
Eigen::MatrixXd DefaultStart(const FunctionalMapProblem& problem, int determinant = 0,
                             int start_iterations = 10);
// Functional-map ICP from C (k x k) in the first k columns of basis (weights used for
// the Procrustes step; empty weights = ones). *iterations gets the iterations run.
Eigen::MatrixXd RefineIcp(const Eigen::MatrixXd& C, const Eigenbasis& basis,
                          const IcpOptions& options = {}, int* iterations = nullptr);
// ZoomOut from C0 (k0 x k0) to k x k (k0 <= k <= basis size). *iterations: steps run.
Eigen::MatrixXd ZoomOut(const Eigen::MatrixXd& C0, const Eigenbasis& basis, int k,
                        const ZoomOutOptions& options = {}, int* iterations = nullptr);

}  // namespace pcofm
