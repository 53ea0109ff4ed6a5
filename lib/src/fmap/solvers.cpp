#include "pcofm/fmap/solvers.h"

#include <glog/logging.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <functional>
#include <limits>
#include <memory>
#include <utility>

#include <ceres/gradient_problem.h>
#include <ceres/gradient_problem_solver.h>
#include <ceres/iteration_callback.h>
#include <ceres/loss_function.h>
#include <ceres/problem.h>
#include <ceres/solver.h>
#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <Eigen/SVD>

#include "fmap/solver_internal.h"
#include "pcofm/error.h"
#include "pcofm/fmap/riemannian_hessian.h"
#include "pcofm/fmap/zoomout.h"

namespace pcofm {
namespace {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using internal::Clock;
using internal::RunInfo;
using internal::SecondsSince;

// f and df/dC as a solver sees them: EvaluateOrthogonal on the manifold (when allowed),
// Evaluate otherwise.
struct Objective {
  const FunctionalMapProblem* problem;
  bool orthogonal;
  double operator()(const Eigen::MatrixXd& C, Eigen::MatrixXd* G) const {
    return orthogonal ? problem->EvaluateOrthogonal(C, G) : problem->Evaluate(C, G);
  }
};

// Names the term that is not finite at C and throws (a solve never returns a C
// computed from NaNs).
[[noreturn]] void ThrowNonFinite(const Objective& f, const Eigen::MatrixXd& C) {
  Eigen::MatrixXd g;
  for (const auto& t : f.problem->terms()) {
    if (t.weight == 0.0) continue;
    const double v = f.orthogonal ? t.term->EvaluateOrthogonal(C, &g) : t.term->Evaluate(C, &g);
    if (!std::isfinite(v) || !g.allFinite())
      throw Error(t.name,
                  "the term's value or gradient is not finite at an iterate; the solve "
                  "stops");
  }
  throw Error("C", "the objective is not finite at an iterate (the quadratic terms overflow)");
}

class CeresObjective : public ceres::FirstOrderFunction {
 public:
  explicit CeresObjective(Objective f) : f_(f), k_(f.problem->k()) {}
  bool Evaluate(const double* x, double* cost, double* gradient) const override {
    const Eigen::MatrixXd C = Eigen::Map<const RowMatrix>(x, k_, k_);
    Eigen::MatrixXd G;
    *cost = f_(C, gradient != nullptr ? &G : nullptr);
    const bool finite = std::isfinite(*cost) && (gradient == nullptr || G.allFinite());
    if (!finite) {
      // Ceres would shorten the step and go on; the solve stops instead (see below).
      if (failed_at_.size() == 0) failed_at_ = C;
      return false;
    }
    if (gradient != nullptr) Eigen::Map<RowMatrix>(gradient, k_, k_) = G;
    return true;
  }
  int NumParameters() const override { return k_ * k_; }
  // Where a term first returned a non-finite value (empty if never).
  const Eigen::MatrixXd& failed_at() const { return failed_at_; }

 private:
  Objective f_;
  int k_;
  mutable Eigen::MatrixXd failed_at_;
};

// Ends a Ceres solve as soon as the objective reported a non-finite value.
class AbortOnNonFinite : public ceres::IterationCallback {
 public:
  explicit AbortOnNonFinite(const CeresObjective* f) : f_(f) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary&) override {
    return f_->failed_at().size() ? ceres::SOLVER_ABORT : ceres::SOLVER_CONTINUE;
  }

 private:
  const CeresObjective* f_;
};

// Stops Ceres when the gradient norm has dropped by the relative tolerance.
class RelativeGradientStop : public ceres::IterationCallback {
 public:
  RelativeGradientStop(double tolerance, bool verbose,
                       std::vector<SolverTracePoint>* trace = nullptr,
                       Clock::time_point t0 = Clock::now())
      : tolerance_(tolerance), verbose_(verbose), trace_(trace), t0_(t0) {}
  // With a scaled chart Ceres's gradient norm is in the chart's metric: `true_norm`
  // then measures the Riemannian one at the current iterate (the solver must update
  // the parameters every iteration).
  std::function<double()> true_norm;
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    const double g = true_norm ? true_norm() : s.gradient_norm;
    if (s.iteration == 0 && !(initial > 0)) initial = g;
    if (trace_ != nullptr)
      trace_->push_back({SecondsSince(t0_), s.cost, initial > 0 ? g / initial : 0.0});
    if (verbose_) LOG(INFO) << "iteration " << s.iteration << " cost " << s.cost << " |grad| " << g;
    if (g <= tolerance_ * initial) {
      reached_ = true;
      return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
    }
    return ceres::SOLVER_CONTINUE;
  }
  bool reached() const { return reached_; }

 private:
  double tolerance_;
  bool verbose_;
  std::vector<SolverTracePoint>* trace_;
  Clock::time_point t0_;

 public:
  double initial = 0.0;  // the norm the test is relative to; <= 0: the first iteration's

 private:
  bool reached_ = false;
};

// Ceres's termination in our terms; *detail gets Ceres's message for a failure.
Termination FromCeres(ceres::TerminationType type, const std::string& message, bool gradient,
                      std::string* detail) {
  if (gradient || type == ceres::USER_SUCCESS) return Termination::kGradientTolerance;
  auto starts = [&](const char* p) { return message.rfind(p, 0) == 0; };
  if (type == ceres::CONVERGENCE) {
    if (starts("Function tolerance")) return Termination::kFunctionTolerance;
    if (starts("Parameter tolerance")) return Termination::kStepTolerance;
    return Termination::kGradientTolerance;
  }
  if (type == ceres::NO_CONVERGENCE) {
    if (message.find("time") != std::string::npos) return Termination::kTimeLimit;
    return Termination::kIterationLimit;
  }
  *detail = message;
  return Termination::kFailure;
}

// The run a Ceres solve (Solver or GradientProblemSolver) ended with.
template <class Summary>
RunInfo FromCeresRun(const Summary& summary, const RowMatrix& x, const RelativeGradientStop& stop,
                     std::vector<SolverTracePoint> trace, bool verbose) {
  RunInfo out;
  out.C = x;
  out.iterations = std::max(0, static_cast<int>(summary.iterations.size()) - 1);
  out.termination =
      FromCeres(summary.termination_type, summary.message, stop.reached(), &out.detail);
  out.trace = std::move(trace);
  if (verbose) LOG(INFO) << summary.BriefReport();
  return out;
}

// ||skewpart(C^T G)||_F: the Riemannian gradient norm of f at an orthogonal C.
double RiemannianGradientNorm(const FunctionalMapProblem& problem, const Eigen::MatrixXd& C) {
  Eigen::MatrixXd G;
  problem.EvaluateOrthogonal(C, &G);
  const Eigen::MatrixXd M = C.transpose() * G;
  return 0.5 * (M - M.transpose()).norm();
}

}  // namespace

double internal::GradientReference(const FunctionalMapProblem& problem, double g0) {
  const QuadraticForm& q = problem.quadratic_part();
  const double gamma = 2.0 * (q.Q.norm() + q.L.norm() + q.W.norm());
  return std::max(g0, 1e-6 * gamma);
}

namespace {
using internal::EigenbasisDiagonalInverse;
using internal::GradientReference;
using internal::SkewPreconditioner;

// The chart scales s_m = 1 / sqrt(h_m) of LbfgsChart::kDiagonal: h the diagonal of the
// Riemannian Hessian at the start in the skew basis (|h| clamped at 1e-6 of its largest),
// normalised so that the start's gradient has the same norm in both charts.
Eigen::VectorXd DiagonalChartScale(const FunctionalMapProblem& problem, const Eigen::MatrixXd& C) {
  const int k = problem.k();
  RiemannianDerivatives model(problem);
  model.SetPoint(C);
  const Eigen::MatrixXd d = model.HessianDiagonal().cwiseAbs();
  const double floor = 1e-6 * std::max(d.maxCoeff(), 1e-300);
  Eigen::VectorXd s(k * (k - 1) / 2), g(s.size());
  int m = 0;
  for (int i = 0; i < k; ++i)
    for (int j = i + 1; j < k; ++j, ++m) {
      s(m) = 1.0 / std::sqrt(std::max(d(i, j), floor));
      g(m) = model.gradient()(i, j);
    }
  const double scaled = g.cwiseProduct(s).norm(), plain = g.norm();
  if (scaled > 0 && plain > 0) s *= plain / scaled;
  return s;
}

// L-BFGS with Ceres, on the orthogonal group (manifold != nullptr) or unconstrained.
// One Ceres L-BFGS run from `start`: on the orthogonal group (with the scaled chart if
// `scale` is non-empty) or unconstrained; stops at ||grad|| <= tolerance * g0 (g0 <= 0:
// the run's own first gradient norm) or at max_iterations.
RunInfo CeresLbfgsRun(Objective f, const Eigen::MatrixXd& start, const SolverOptions& o,
                      bool on_manifold, const Eigen::VectorXd& scale, double tolerance, double g0,
                      int max_iterations, Clock::time_point t0) {
  const int k = f.problem->k();
  RowMatrix x = start;
  std::unique_ptr<ceres::GradientProblem> gp;
  auto* objective = new CeresObjective(f);  // owned by gp
  const bool scaled = on_manifold && scale.size() > 0;
  if (scaled) {
    gp = std::make_unique<ceres::GradientProblem>(
        objective, new OrthogonalGroupManifold(k, o.retraction, scale));
  } else if (on_manifold) {
    gp = std::make_unique<ceres::GradientProblem>(objective,
                                                  new OrthogonalGroupManifold(k, o.retraction));
  } else {
    gp = std::make_unique<ceres::GradientProblem>(objective);
  }
  ceres::GradientProblemSolver::Options opts;
  opts.line_search_direction_type = ceres::LBFGS;
  opts.max_lbfgs_rank = o.lbfgs_rank;
  opts.use_approximate_eigenvalue_bfgs_scaling = o.lbfgs_eigenvalue_scaling;
  opts.max_num_iterations = max_iterations;
  opts.max_solver_time_in_seconds = o.max_seconds;
  opts.function_tolerance = o.function_tolerance;
  opts.gradient_tolerance = 0.0;  // the relative test below replaces Ceres's absolute one
  opts.parameter_tolerance = o.parameter_tolerance;
  opts.logging_type = ceres::SILENT;
  std::vector<SolverTracePoint> trace;
  RelativeGradientStop stop(tolerance, o.verbose, o.trace ? &trace : nullptr, t0);
  stop.initial = g0;
  if (scaled) {
    opts.update_state_every_iteration = true;
    stop.true_norm = [&] { return RiemannianGradientNorm(*f.problem, Eigen::MatrixXd(x)); };
  }
  opts.callbacks.push_back(&stop);
  AbortOnNonFinite abort(objective);
  opts.callbacks.push_back(&abort);
  ceres::GradientProblemSolver::Summary summary;
  ceres::Solve(opts, *gp, x.data(), &summary);
  if (objective->failed_at().size()) ThrowNonFinite(f, objective->failed_at());
  return FromCeresRun(summary, x, stop, std::move(trace), o.verbose);
}

// L-BFGS with Ceres, on the orthogonal group or unconstrained. The diagonal chart
// (LbfgsChart::kDiagonal) is used from trust_region.precondition_below on (solvers.h).
RunInfo CeresLbfgs(Objective f, const Eigen::MatrixXd& start, const SolverOptions& o,
                   bool on_manifold, Clock::time_point t0 = Clock::now()) {
  const int k = f.problem->k();
  const double below = o.trust_region.precondition_below;
  if (!on_manifold)
    return CeresLbfgsRun(f, start, o, false, {}, o.gradient_tolerance, -1, o.max_iterations, t0);
  const double g0 = GradientReference(*f.problem, RiemannianGradientNorm(*f.problem, start));
  if (o.lbfgs_chart != LbfgsChart::kDiagonal || k < 2 || below <= o.gradient_tolerance)
    return CeresLbfgsRun(f, start, o, true, {}, o.gradient_tolerance, g0, o.max_iterations, t0);
  RunInfo first = CeresLbfgsRun(f, start, o, true, {}, below, g0, o.max_iterations, t0);
  if (first.termination != Termination::kGradientTolerance) return first;
  const int left = o.max_iterations - first.iterations;
  if (left <= 0) {
    first.termination = Termination::kIterationLimit;
    return first;
  }
  RunInfo second = CeresLbfgsRun(f, first.C, o, true, DiagonalChartScale(*f.problem, first.C),
                                 o.gradient_tolerance, g0, left, t0);
  second.iterations += first.iterations;
  second.detail = second.detail.empty()
                      ? "diagonal chart after " + std::to_string(first.iterations) + " iterations"
                      : second.detail;
  if (o.trace) {
    first.trace.insert(first.trace.end(), second.trace.begin(), second.trace.end());
    second.trace = std::move(first.trace);
  }
  return second;
}

RunInfo CeresTrustRegion(const FunctionalMapProblem& problem, const Eigen::MatrixXd& start,
                         const SolverOptions& o) {
  const int k = problem.k();
  RowMatrix x = start;
  ceres::Problem::Options popts;
  popts.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;  // the terms own them
  ceres::Problem p(popts);
  p.AddParameterBlock(x.data(), k * k, new OrthogonalGroupManifold(k, o.retraction));
  std::vector<std::shared_ptr<ceres::CostFunction>> keep;
  for (const auto& t : problem.terms()) {
    if (t.weight == 0.0) continue;
    double offset = 0.0;
    auto cost = t.term->MakeCostFunction(&offset);
    if (!cost) throw Error(t.name, "has no residual form, which ceres-trust-region needs");
    keep.push_back(cost);
    p.AddResidualBlock(cost.get(), new ceres::ScaledLoss(nullptr, t.weight, ceres::TAKE_OWNERSHIP),
                       x.data());
  }
  RunInfo out;
  if (keep.empty()) {
    out.C = start;
    out.termination = Termination::kGradientTolerance;  // f is constant
    return out;
  }
  ceres::Solver::Options opts;
  opts.minimizer_type = ceres::TRUST_REGION;
  opts.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  opts.linear_solver_type = ceres::DENSE_QR;
  opts.max_num_iterations = o.max_iterations;
  opts.max_solver_time_in_seconds = o.max_seconds;
  opts.function_tolerance = o.function_tolerance;
  opts.gradient_tolerance = 0.0;
  opts.parameter_tolerance = o.parameter_tolerance;
  opts.num_threads = std::max(1, o.num_threads);
  opts.logging_type = ceres::SILENT;
  std::vector<SolverTracePoint> trace;
  RelativeGradientStop stop(o.gradient_tolerance, o.verbose, o.trace ? &trace : nullptr);
  opts.callbacks.push_back(&stop);
  ceres::Solver::Summary summary;
  ceres::Solve(opts, &p, &summary);
  return FromCeresRun(summary, x, stop, std::move(trace), o.verbose);
}

// Wen & Yin (2013), Algorithm 2 (curvilinear search with BB steps, non-monotone
// Zhang-Hager reference value) for square X, written with right multiplication:
//   X(tau) = X (I + tau K)^{-1} (I - tau K),  K = skewpart(X^T G),
// i.e. Plus(X, -2 tau K) of the Cayley manifold; X'(0) = -2 X K, f'(0) = -2 ||K||^2.
// Preconditioned (WenYinOptions::precondition, below trust_region.precondition_below):
// K is replaced by Kp = P^{-1} K, so f'(0) = -2 <K, Kp>, and the BB steps are taken in
// P's metric from the step sigma = -2 tau Kp and the gradient change gamma = 2 (K' - K)
// in the skew coordinates: tau = <sigma, P sigma> / <sigma, gamma> (P sigma = -2 tau K)
// or <sigma, gamma> / <gamma, P^{-1} gamma>.
RunInfo WenYin(Objective f, const Eigen::MatrixXd& start, const SolverOptions& o,
               Clock::time_point t0) {
  const int k = f.problem->k();
  const WenYinOptions& w = o.wen_yin;
  const OrthogonalGroupManifold manifold(k, o.retraction);
  RowMatrix X = start, XP(k, k);
  Eigen::MatrixXd G;
  double F = f(X, &G);
  if (!std::isfinite(F) || !G.allFinite()) ThrowNonFinite(f, X);
  auto skew_part = [&](const RowMatrix& Xm, const Eigen::MatrixXd& Gm) {
    const Eigen::MatrixXd M = Xm.transpose() * Gm;
    return Eigen::MatrixXd(0.5 * (M - M.transpose()));
  };
  Eigen::MatrixXd K = skew_part(X, G);
  double gnorm = K.norm();
  const double g0 = GradientReference(*f.problem, gnorm);
  Eigen::MatrixXd dtX = 2.0 * X * K, dtXP;
  double tau = w.initial_step;
  double Qref = 1.0, Cval = F;
  std::deque<std::pair<double, double>> recent;  // (parameter change, function change)
  Eigen::VectorXd d(manifold.TangentSize());
  RunInfo out;
  out.termination = Termination::kIterationLimit;
  out.initial_gradient_norm = gnorm;
  bool done = false;
  if (!(gnorm > o.gradient_tolerance * g0) || g0 == 0.0) {
    out.termination = Termination::kGradientTolerance;
    done = true;
  }
  auto record = [&] {
    if (o.trace) out.trace.push_back({SecondsSince(t0), F, g0 > 0 ? gnorm / g0 : 0.0});
  };
  record();
  // The preconditioner, built at the first point below precondition_below and again
  // each time the relative gradient has fallen 10x (empty: plain gradient steps).
  const bool precondition = w.precondition && k >= 2;
  std::unique_ptr<RiemannianDerivatives> model;
  SkewPreconditioner Pinv;
  double built_at = std::numeric_limits<double>::infinity();
  int rebuilds = 0;
  Eigen::MatrixXd Kp = K, KP, sigma, gamma, Pgamma;
  auto update_direction = [&] {
    const double rel = g0 > 0 ? gnorm / g0 : 0.0;
    if (precondition && rel < o.trust_region.precondition_below && rel <= 0.1 * built_at) {
      if (!model) model = std::make_unique<RiemannianDerivatives>(*f.problem, o.retraction);
      model->SetPoint(Eigen::MatrixXd(X));
      Pinv = EigenbasisDiagonalInverse(*model, o.trust_region);
      built_at = rel;
      ++rebuilds;
    }
    if (Pinv) {
      Pinv(K, &Kp);
    } else {
      Kp = K;
    }
  };
  update_direction();
  int it = 0;
  while (!done && it < o.max_iterations) {
    if (SecondsSince(t0) > o.max_seconds) {
      out.termination = Termination::kTimeLimit;
      break;
    }
    ++it;
    XP = X;
    const double FP = F;
    dtXP = dtX;
    KP = K;
    const bool preconditioned = static_cast<bool>(Pinv);
    const double deriv = 2.0 * K.cwiseProduct(Kp).sum();  // -f'(0)
    for (int nls = 0;; ++nls) {
      sigma = -2.0 * tau * Kp;
      manifold.SkewCoordinates(sigma, d.data());
      manifold.Plus(XP.data(), d.data(), X.data());
      F = f(X, &G);
      if (F <= Cval - w.armijo * tau * deriv || nls >= w.max_backtracks) break;
      tau *= w.backtrack;
    }
    if (!std::isfinite(F) || !G.allFinite()) ThrowNonFinite(f, X);
    K = skew_part(X, G);
    gnorm = K.norm();
    dtX = 2.0 * X * K;
    const Eigen::MatrixXd S = X - XP;
    const double SS = S.squaredNorm();
    // The BB pair <s, s>, <s, y>, <y, y>: in P's metric from sigma and gamma (with
    // <sigma, P sigma> = 4 tau^2 <K, Kp> = 2 tau^2 deriv, <y, P^{-1} y> only where used),
    // else in the ambient coordinates.
    double ss = SS, sy = 0, yy = 0;
    if (preconditioned) {
      gamma = 2.0 * (K - KP);
      ss = 2.0 * tau * tau * deriv;
      sy = std::abs(sigma.cwiseProduct(gamma).sum());
      if (it % 2 != 0 && sy > 0.0) {
        Pinv(gamma, &Pgamma);
        yy = gamma.cwiseProduct(Pgamma).sum();
      }
    } else {
      const Eigen::MatrixXd Y = dtX - dtXP;
      sy = std::abs(S.cwiseProduct(Y).sum());
      yy = Y.squaredNorm();
    }
    if (sy > 0.0 && (it % 2 == 0 || yy > 0.0)) {
      tau = (it % 2 == 0) ? ss / sy : sy / yy;
    } else {
      tau = w.initial_step;
    }
    update_direction();
    tau = std::clamp(tau, 1e-20, 1e20);
    if (o.verbose) LOG(INFO) << "wen-yin iteration " << it << " f " << F << " |grad| " << gnorm;

    const double xdiff = std::sqrt(SS) / (X.norm() + o.parameter_tolerance);
    const double fdiff = std::abs(FP - F) / std::max(std::abs(FP), 1e-300);
    recent.emplace_back(xdiff, fdiff);
    if (recent.size() > 5) recent.pop_front();
    double mx = 0, mf = 0;
    for (const auto& [a, b] : recent) {
      mx += a / recent.size();
      mf += b / recent.size();
    }
    record();
    if (gnorm <= o.gradient_tolerance * g0) {
      out.termination = Termination::kGradientTolerance;
      done = true;
    } else if (recent.size() == 5 && mf <= o.function_tolerance) {
      out.termination = Termination::kFunctionTolerance;
      done = true;
    } else if (recent.size() == 5 && mx <= o.parameter_tolerance) {
      out.termination = Termination::kStepTolerance;
      done = true;
    }
    const double Qnew = w.memory * Qref + 1.0;
    Cval = (w.memory * Qref * Cval + F) / Qnew;
    Qref = Qnew;
  }
  out.C = X;
  out.iterations = it;
  out.gradient_norm = g0 > 0 ? gnorm / g0 : 0.0;
  if (rebuilds > 0) out.detail = "preconditioned, " + std::to_string(rebuilds) + " builds";
  return out;
}

// The folded form's least squares separates by rows: row i of C solves
// (Q + diag(W(i, :))) c_i = L(i, :)^T. RowSolver keeps the k Cholesky factors, so that
// it can also precondition the conjugate gradients of the whole problem.
class RowSolver {
 public:
  explicit RowSolver(const QuadraticForm& q) : k_(q.k()), llt_(k_), ldlt_(k_), use_ldlt_(k_) {
    Eigen::MatrixXd H(k_, k_);
    for (int i = 0; i < k_; ++i) {
      H = q.Q;
      H.diagonal() += q.W.row(i).transpose();
      // A tiny ridge keeps rows with fewer constraints than unknowns at their
      // minimum-norm solution (the right-hand side lies in the range of H).
      const double ridge = 1e-12 * std::max(H.trace() / k_, std::numeric_limits<double>::min());
      H.diagonal().array() += ridge;
      llt_[i].compute(H);
      use_ldlt_[i] = llt_[i].info() != Eigen::Success;
      if (use_ldlt_[i]) ldlt_[i].compute(H);
    }
  }
  // Row i of the result: R(i, :) (Q + diag(W(i, :)))^{-1}.
  Eigen::MatrixXd Solve(const Eigen::MatrixXd& R) const {
    Eigen::MatrixXd Z(k_, k_);
    for (int i = 0; i < k_; ++i) {
      if (use_ldlt_[i])
        Z.row(i) = ldlt_[i].solve(R.row(i).transpose()).transpose();
      else
        Z.row(i) = llt_[i].solve(R.row(i).transpose()).transpose();
    }
    return Z;
  }

 private:
  int k_;
  std::vector<Eigen::LLT<Eigen::MatrixXd>> llt_;
  std::vector<Eigen::LDLT<Eigen::MatrixXd>> ldlt_;
  std::vector<bool> use_ldlt_;
};

Eigen::MatrixXd RowSolve(const QuadraticForm& q) { return RowSolver(q).Solve(q.L); }

// Terms whose f is a known quadratic with an exact Hessian: the folded form and the
// operator terms. Then grad f(C) = H[C] - b is affine and the least squares is linear.
bool QuadraticWithHessian(const FunctionalMapProblem& problem) {
  for (const auto& t : problem.terms()) {
    if (t.weight == 0.0) continue;
    QuadraticForm probe(problem.k());
    if (t.term->AddToQuadraticForm(t.weight, &probe)) continue;
    if (dynamic_cast<const OperatorCommutativityTerm*>(t.term.get()) == nullptr) return false;
  }
  return true;
}

// The unconstrained minimiser of a QuadraticWithHessian problem: conjugate gradients
// on H[C] = b (b = -grad f(0)), preconditioned by the row solve of the folded part,
// from the row solution; at most max_iterations, or down to ||r|| <= tolerance ||r_0||.
Eigen::MatrixXd QuadraticLeastSquares(const FunctionalMapProblem& problem, int max_iterations,
                                      double tolerance, int* iterations) {
  const int k = problem.k();
  const QuadraticForm& q = problem.quadratic_part();
  const RowSolver rows(q);
  const Eigen::MatrixXd zero = Eigen::MatrixXd::Zero(k, k);
  auto H = [&](const Eigen::MatrixXd& E) {
    Eigen::MatrixXd out = 2.0 * (E * q.Q + q.W.cwiseProduct(E)), product;
    for (const auto& t : problem.terms()) {
      if (t.weight == 0.0 ||
          dynamic_cast<const OperatorCommutativityTerm*>(t.term.get()) == nullptr)
        continue;
      t.term->HessianProduct(zero, E, &product);
      out += t.weight * product;
    }
    return out;
  };
  // With the factor 2 of the gradient: H[C] = 2 (C Q + W .* C) + ..., b = 2 L.
  const Eigen::MatrixXd b = 2.0 * q.L;
  Eigen::MatrixXd X = rows.Solve(q.L);
  Eigen::MatrixXd R = b - H(X);
  Eigen::MatrixXd Z = 0.5 * rows.Solve(R);
  Eigen::MatrixXd D = Z;
  double zr = Z.cwiseProduct(R).sum();
  const double r0 = R.norm();
  int it = 0;
  for (; it < max_iterations && R.norm() > tolerance * r0 && zr > 0; ++it) {
    const Eigen::MatrixXd HD = H(D);
    const double dHd = D.cwiseProduct(HD).sum();
    if (!(dHd > 0)) break;
    const double alpha = zr / dHd;
    X += alpha * D;
    R -= alpha * HD;
    Z = 0.5 * rows.Solve(R);
    const double zr_new = Z.cwiseProduct(R).sum();
    D = Z + (zr_new / zr) * D;
    zr = zr_new;
  }
  if (iterations != nullptr) *iterations = it;
  return X;
}

RunInfo LeastSquares(const FunctionalMapProblem& problem, const SolverOptions& options) {
  RunInfo run;
  if (problem.IsQuadraticForm()) {
    run.C = RowSolve(problem.quadratic_part());
    run.termination = Termination::kDirectSolve;
    return run;
  }
  if (QuadraticWithHessian(problem)) {
    run.C = QuadraticLeastSquares(problem, std::max(1, options.max_iterations),
                                  options.gradient_tolerance, &run.iterations);
    run.termination = run.iterations < options.max_iterations ? Termination::kGradientTolerance
                                                              : Termination::kIterationLimit;
    run.detail = "preconditioned conjugate gradients";
    return run;
  }
  run = CeresLbfgs(Objective{&problem, false}, RowSolve(problem.quadratic_part()), options,
                   /*on_manifold=*/false);
  run.detail = "unconstrained l-bfgs";
  return run;
}

void CheckOptions(const SolverOptions& o) {
  auto bad = [](const std::string& name, const std::string& problem) {
    throw Error(name, problem);
  };
  if (o.max_iterations < 0) bad("max_iterations", "must be >= 0");
  for (const auto& [name, v] :
       {std::pair<const char*, double>{"gradient_tolerance", o.gradient_tolerance},
        {"function_tolerance", o.function_tolerance},
        {"parameter_tolerance", o.parameter_tolerance},
        {"max_seconds", o.max_seconds}})
    if (!(v >= 0.0) || std::isnan(v)) bad(name, "must be >= 0");
  if (o.determinant < -1 || o.determinant > 1) bad("determinant", "must be -1, 0 or +1");
  if (o.lbfgs_rank < 1) bad("lbfgs_rank", "must be >= 1");
  if (o.start_iterations < 0) bad("start_iterations", "must be >= 0");
  const TrustRegionOptions& tr = o.trust_region;
  if (!(tr.initial_radius >= 0) || !(tr.max_radius >= 0) || !std::isfinite(tr.initial_radius) ||
      !std::isfinite(tr.max_radius))
    bad("trust_region", "initial_radius and max_radius must be finite and >= 0 (0: automatic)");
  if (!(tr.acceptance > 0 && tr.acceptance < 0.25))
    bad("trust_region.acceptance", "must be in (0, 0.25)");
  if (tr.max_inner_iterations < 0) bad("trust_region.max_inner_iterations", "must be >= 0");
  if (!(tr.kappa > 0 && tr.kappa < 1)) bad("trust_region.kappa", "must be in (0, 1)");
  if (!(tr.theta > 0 && tr.theta <= 1)) bad("trust_region.theta", "must be in (0, 1]");
  if (!(tr.precondition_below >= 0) || std::isnan(tr.precondition_below))
    bad("trust_region.precondition_below", "must be >= 0");
  if (!(tr.preconditioner_floor > 0 && tr.preconditioner_floor <= 1))
    bad("trust_region.preconditioner_floor", "must be in (0, 1]");
  if (!(tr.block_below >= 0) || std::isnan(tr.block_below))
    bad("trust_region.block_below", "must be >= 0");
  if (!(tr.block_threshold > 0 && tr.block_threshold <= 1))
    bad("trust_region.block_threshold", "must be in (0, 1]");
  if (tr.block_size < 0) bad("trust_region.block_size", "must be >= 0");
  if (o.icp.iterations < 0) bad("icp.iterations", "must be >= 0");
  if (o.zoomout.step < 1) bad("zoomout.step", "must be >= 1");
  if (o.zoomout.start_k < 1) bad("zoomout.start_k", "must be >= 1");
  if (!(o.wen_yin.initial_step > 0) || !(o.wen_yin.backtrack > 0 && o.wen_yin.backtrack < 1) ||
      !(o.wen_yin.armijo > 0 && o.wen_yin.armijo < 1) ||
      !(o.wen_yin.memory >= 0 && o.wen_yin.memory <= 1) || o.wen_yin.max_backtracks < 0)
    bad("wen_yin",
        "initial_step > 0, backtrack and armijo in (0, 1), memory in [0, 1] and "
        "max_backtracks >= 0 are required");
}

const Eigenbasis& NeedBasis(const SolverOptions& o, int k, const std::string& solver) {
  if (o.basis == nullptr) throw Error("basis", solver + " needs the eigenbasis (options.basis)");
  const Eigenbasis& b = *o.basis;
  if (b.eigenvectors.cols() < k)
    throw Error("basis", "has " + std::to_string(b.eigenvectors.cols()) +
                             " eigenvectors but the problem has k = " + std::to_string(k));
  if (b.eigenvectors.rows() < 1) throw Error("basis", "has no vertices");
  if (b.weights.size() != 0 && b.weights.size() != b.eigenvectors.rows())
    throw Error("basis", "weights and eigenvectors disagree on the vertex count");
  return b;
}

Eigen::VectorXd WeightsOrOnes(const Eigenbasis& b) {
  return b.weights.size() == 0 ? Eigen::VectorXd::Ones(b.eigenvectors.rows()) : b.weights;
}

int Sign(double x) { return x < 0 ? -1 : 1; }

// The vertices ICP / ZoomOut work on: all, or SampleVertices (zoomout.h).
struct Sample {
  Eigen::MatrixXd Phi;  // |S| x k (first k eigenvectors at the sampled vertices)
  Eigen::VectorXd w;    // |S|
};

Sample MakeSample(const Eigenbasis& basis, int k, int num_samples, unsigned seed) {
  const Eigen::Index n = basis.eigenvectors.rows();
  if (basis.weights.size() != 0 && basis.weights.size() != n)
    throw Error("basis", "weights and eigenvectors disagree on the vertex count");
  if (num_samples < 0) throw Error("num_samples", "must be >= 0");
  const Eigen::VectorXd w = WeightsOrOnes(basis);
  Sample s;
  if (num_samples == 0 || num_samples >= n) {
    s.Phi = basis.eigenvectors.leftCols(k);
    s.w = w;
    return s;
  }
  const std::vector<int> rows = SampleVertices(static_cast<int>(n), num_samples, seed);
  s.Phi.resize(num_samples, k);
  s.w.resize(num_samples);
  for (int i = 0; i < num_samples; ++i) {
    s.Phi.row(i) = basis.eigenvectors.row(rows[i]).head(k);
    s.w(i) = w(rows[i]);
  }
  return s;
}

SolverResult Finish(const FunctionalMapProblem& problem, SolverType type, RunInfo run,
                    const Eigen::MatrixXd& C0, Clock::time_point t0) {
  SolverResult r;
  r.solver = SolverName(type);
  r.C = std::move(run.C);
  r.breakdown = problem.Breakdown(r.C);
  // The sum of the per-term values (residual forms: no cancellation, never negative),
  // rather than the folded quadratic form the solvers iterate with.
  r.objective = 0.0;
  for (const auto& t : r.breakdown) r.objective += t.weighted;
  r.orthogonality_error = OrthogonalityError(r.C);
  r.determinant = r.C.determinant();
  r.iterations = run.iterations;
  r.termination_type = run.termination;
  r.termination = TerminationName(run.termination);
  if (!run.detail.empty()) r.termination += " (" + run.detail + ")";
  r.converged = IsConverged(run.termination);
  r.inner_iterations = run.inner_iterations;
  r.hessian_products = run.hessian_products;
  r.trace = std::move(run.trace);
  if (IsConstrained(type)) {
    r.initial_gradient_norm = std::isnan(run.initial_gradient_norm)
                                  ? RiemannianGradientNorm(problem, C0)
                                  : run.initial_gradient_norm;
    if (std::isnan(run.gradient_norm)) {
      const double g = RiemannianGradientNorm(problem, r.C);
      const double ref = internal::GradientReference(problem, r.initial_gradient_norm);
      r.gradient_norm = ref > 0 ? g / ref : 0.0;
    } else {
      r.gradient_norm = run.gradient_norm;
    }
  } else {
    r.initial_gradient_norm = r.gradient_norm = std::numeric_limits<double>::quiet_NaN();
  }
  r.seconds = SecondsSince(t0);
  return r;
}

SolverResult Optimize(const FunctionalMapProblem& problem, const SolverOptions& options,
                      const Eigen::MatrixXd* start) {
  const auto t0 = Clock::now();
  CheckOptions(options);
  // glog verbosity 2 (pcofm -vv, PCOFM_VERBOSE=2) turns on the per-iteration lines.
  SolverOptions o = options;
  o.verbose = o.verbose || VLOG_IS_ON(2);
  const int k = problem.k();
  if (start != nullptr) {
    if (start->rows() != k || start->cols() != k)
      throw Error("start", "expected a " + std::to_string(k) + " x " + std::to_string(k) +
                               " matrix, got " + std::to_string(start->rows()) + " x " +
                               std::to_string(start->cols()));
    if (!start->allFinite()) throw Error("start", "has non-finite entries");
  }
  const bool constrained = IsConstrained(o.solver);
  Eigen::MatrixXd C0;
  if (constrained) {
    if (start != nullptr) {
      const double err = OrthogonalityError(*start);
      if (err > 1e-6)
        throw Error("start", "is not orthogonal (||C^T C - I|| = " + std::to_string(err) +
                                 "); ProjectToOrthogonal gives the nearest orthogonal matrix");
      const int det = o.determinant != 0 ? o.determinant : Sign(start->determinant());
      C0 = ProjectToOrthogonal(*start, det);
    } else {
      C0 = DefaultStart(problem, o.determinant, o.start_iterations);
    }
  }
  const Objective f{&problem, o.use_orthogonality_identity};
  RunInfo run;
  switch (o.solver) {
    case SolverType::kCeresLbfgs:
      run = CeresLbfgs(f, C0, o, /*on_manifold=*/true, t0);
      break;
    case SolverType::kCeresTrustRegion:
      run = CeresTrustRegion(problem, C0, o);
      break;
    case SolverType::kWenYin:
      run = WenYin(f, C0, o, t0);
      break;
    case SolverType::kRiemannianTrustRegion:
      run = internal::RiemannianTrustRegion(problem, C0, o, t0);
      break;
    case SolverType::kLeastSquares:
      run = LeastSquares(problem, o);
      break;
    case SolverType::kIterativeRefinement: {
      const Eigenbasis& basis = NeedBasis(o, k, "ir");
      const Eigen::MatrixXd C = start != nullptr ? *start : SolveLeastSquares(problem, o);
      run.C = RefineIcp(C, basis, o.icp, &run.iterations);
      run.termination = run.iterations < o.icp.iterations ? Termination::kFixedPoint
                                                          : Termination::kIterationLimit;
      break;
    }
    case SolverType::kZoomOut: {
      const Eigenbasis& basis = NeedBasis(o, k, "zoomout");
      const int k0 = std::min(o.zoomout.start_k, k);
      const FunctionalMapProblem small = problem.Truncated(k0);
      SolverOptions inner = o;
      inner.solver = SolverType::kRiemannianTrustRegion;
      SolverResult first;
      if (start != nullptr) {
        const Eigen::MatrixXd block = start->topLeftCorner(k0, k0);
        const int det = o.determinant != 0 ? o.determinant : Sign(block.determinant());
        first = OptimizeMap(small, inner, ProjectToOrthogonal(block, det));
      } else {
        first = OptimizeMap(small, inner);
      }
      int steps = 0;
      run.C = ZoomOut(first.C, basis, k, o.zoomout, &steps);
      run.iterations = first.iterations + steps;
      run.termination = first.termination_type;
      run.detail =
          "at k = " + std::to_string(k0) + ", then " + std::to_string(steps) + " zoomout steps";
      break;
    }
  }
  return Finish(problem, o.solver, std::move(run), C0, t0);
}

}  // namespace

std::string SolverName(SolverType type) {
  switch (type) {
    case SolverType::kCeresLbfgs:
      return "ceres-lbfgs";
    case SolverType::kCeresTrustRegion:
      return "ceres-trust-region";
    case SolverType::kWenYin:
      return "wen-yin";
    case SolverType::kLeastSquares:
      return "ls";
    case SolverType::kIterativeRefinement:
      return "ir";
    case SolverType::kZoomOut:
      return "zoomout";
    case SolverType::kRiemannianTrustRegion:
      return "riemannian-trust-region";
  }
  return "unknown";
}

std::vector<SolverType> AllSolverTypes() {
  return {SolverType::kCeresLbfgs,           SolverType::kCeresTrustRegion,    SolverType::kWenYin,
          SolverType::kLeastSquares,         SolverType::kIterativeRefinement, SolverType::kZoomOut,
          SolverType::kRiemannianTrustRegion};
}

bool IsConstrained(SolverType type) {
  return type == SolverType::kCeresLbfgs || type == SolverType::kCeresTrustRegion ||
         type == SolverType::kWenYin || type == SolverType::kRiemannianTrustRegion;
}

std::string TerminationName(Termination t) {
  switch (t) {
    case Termination::kGradientTolerance:
      return "gradient tolerance";
    case Termination::kFunctionTolerance:
      return "function tolerance";
    case Termination::kStepTolerance:
      return "step tolerance";
    case Termination::kDirectSolve:
      return "direct solve";
    case Termination::kFixedPoint:
      return "fixed point";
    case Termination::kIterationLimit:
      return "iteration limit";
    case Termination::kTimeLimit:
      return "time limit";
    case Termination::kFailure:
      return "failure";
  }
  return "unknown";
}

bool IsConverged(Termination t) {
  return t == Termination::kGradientTolerance || t == Termination::kFunctionTolerance ||
         t == Termination::kStepTolerance || t == Termination::kDirectSolve ||
         t == Termination::kFixedPoint;
}

SolverType ParseSolverType(const std::string& name) {
  std::string known;
  for (SolverType t : AllSolverTypes()) {
    if (SolverName(t) == name) return t;
    known += (known.empty() ? "" : ", ") + SolverName(t);
  }
  throw Error("solver", "unknown solver '" + name + "' (expected one of " + known + ")");
}

Eigen::MatrixXd ProjectToOrthogonal(const Eigen::MatrixXd& M, int determinant) {
  if (M.rows() != M.cols() || M.rows() < 1) throw Error("M", "must be a non-empty square matrix");
  if (!M.allFinite()) throw Error("M", "has non-finite entries");
  Eigen::BDCSVD<Eigen::MatrixXd> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::MatrixXd U = svd.matrixU();
  const Eigen::MatrixXd& V = svd.matrixV();
  if (determinant != 0) {
    const double det = U.determinant() * V.determinant();
    // Flip the direction of the smallest singular value: the nearest matrix in the
    // other component.
    if (Sign(det) != Sign(determinant)) U.col(U.cols() - 1) *= -1.0;
  }
  return U * V.transpose();
}

double OrthogonalityError(const Eigen::MatrixXd& C) {
  return (C.transpose() * C - Eigen::MatrixXd::Identity(C.cols(), C.cols())).norm();
}

Eigen::MatrixXd SolveLeastSquares(const FunctionalMapProblem& problem, const SolverOptions& options,
                                  int* iterations) {
  RunInfo run = LeastSquares(problem, options);
  if (iterations != nullptr) *iterations = run.iterations;
  return run.C;
}

Eigen::MatrixXd DefaultStart(const FunctionalMapProblem& problem, int determinant,
                             int start_iterations) {
  if (start_iterations > 0 && !problem.IsQuadraticForm() && QuadraticWithHessian(problem))
    return ProjectToOrthogonal(QuadraticLeastSquares(problem, start_iterations, 0.0, nullptr),
                               determinant);
  return ProjectToOrthogonal(RowSolve(problem.quadratic_part()), determinant);
}

Eigen::MatrixXd RefineIcp(const Eigen::MatrixXd& C, const Eigenbasis& basis,
                          const IcpOptions& options, int* iterations) {
  const Eigen::Index k = C.rows();
  if (C.cols() != k || k < 1) throw Error("C", "must be a non-empty square matrix");
  if (basis.eigenvectors.cols() < k) throw Error("basis", "has fewer than k eigenvectors");
  const Sample s = MakeSample(basis, static_cast<int>(k), options.num_samples, options.sample_seed);
  Eigen::MatrixXd current = C;
  std::vector<int> previous;
  int it = 0;
  for (; it < options.iterations; ++it) {
    // T over the sample: indices into s.Phi's rows.
    const std::vector<int> T = FunctionalToPointwise(current, s.Phi, options.search);
    if (T == previous) break;
    // argmax_{C orthogonal} tr(C M), M = sum_y w_y Phi_y^T Phi_T(y): C = Procrustes(M^T),
    // M^T = Phi[T]^T diag(w) Phi.
    Eigen::MatrixXd PhiT(s.Phi.rows(), k);
    for (Eigen::Index y = 0; y < s.Phi.rows(); ++y) PhiT.row(y) = s.w(y) * s.Phi.row(T[y]);
    current = ProjectToOrthogonal(PhiT.transpose() * s.Phi);
    previous = T;
  }
  if (iterations != nullptr) *iterations = it;
  return current;
}

Eigen::MatrixXd ZoomOut(const Eigen::MatrixXd& C0, const Eigenbasis& basis, int k,
                        const ZoomOutOptions& options, int* iterations) {
  const Eigen::Index k0 = C0.rows();
  if (C0.cols() != k0 || k0 < 1) throw Error("C0", "must be a non-empty square matrix");
  if (k < k0) throw Error("k", "must be at least the size of C0");
  if (basis.eigenvectors.cols() < k)
    throw Error("basis", "has " + std::to_string(basis.eigenvectors.cols()) +
                             " eigenvectors, fewer than k = " + std::to_string(k));
  if (options.step < 1) throw Error("zoomout.step", "must be >= 1");
  const Sample s = MakeSample(basis, k, options.num_samples, options.sample_seed);
  // zoomout.h's loop runs on the forward map T with C^T; this solver's convention is the
  // preimage map S with C (pointwise_map.h). For C^T the two are the same iteration.
  ZoomOutLoopOptions lo;
  lo.step = options.step;
  lo.search = options.search;
  ZoomOutRun run = ZoomOutOnSample(C0.transpose(), s.Phi, s.w, k, lo);
  if (iterations != nullptr) *iterations = run.steps;
  return run.C.transpose();
}

SolverResult OptimizeMap(const FunctionalMapProblem& problem, const SolverOptions& options) {
  return Optimize(problem, options, nullptr);
}

SolverResult OptimizeMap(const FunctionalMapProblem& problem, const SolverOptions& options,
                         const Eigen::MatrixXd& start) {
  return Optimize(problem, options, &start);
}

}  // namespace pcofm
