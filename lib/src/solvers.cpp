#include "pcofm/solvers.h"

#include <glog/logging.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <limits>
#include <memory>
#include <numeric>
#include <random>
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

#include "pcofm/error.h"

namespace pcofm {
namespace {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// f and df/dC as a solver sees them: EvaluateOrthogonal on the manifold (when allowed),
// Evaluate otherwise.
struct Objective {
  const FunctionalMapProblem* problem;
  bool orthogonal;
  double operator()(const Eigen::MatrixXd& C, Eigen::MatrixXd* G) const {
    return orthogonal ? problem->EvaluateOrthogonal(C, G) : problem->Evaluate(C, G);
  }
};

class CeresObjective : public ceres::FirstOrderFunction {
 public:
  explicit CeresObjective(Objective f) : f_(f), k_(f.problem->k()) {}
  bool Evaluate(const double* x, double* cost, double* gradient) const override {
    const Eigen::MatrixXd C = Eigen::Map<const RowMatrix>(x, k_, k_);
    Eigen::MatrixXd G;
    *cost = f_(C, gradient != nullptr ? &G : nullptr);
    if (gradient != nullptr) Eigen::Map<RowMatrix>(gradient, k_, k_) = G;
    return std::isfinite(*cost);
  }
  int NumParameters() const override { return k_ * k_; }

 private:
  Objective f_;
  int k_;
};

// Stops Ceres when the gradient norm has dropped by the relative tolerance.
class RelativeGradientStop : public ceres::IterationCallback {
 public:
  RelativeGradientStop(double tolerance, bool verbose) : tolerance_(tolerance), verbose_(verbose) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    if (s.iteration == 0) initial_ = s.gradient_norm;
    if (verbose_)
      LOG(INFO) << "iteration " << s.iteration << " cost " << s.cost << " |grad| "
                << s.gradient_norm;
    if (s.gradient_norm <= tolerance_ * initial_) {
      reached_ = true;
      return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
    }
    return ceres::SOLVER_CONTINUE;
  }
  bool reached() const { return reached_; }

 private:
  double tolerance_;
  bool verbose_;
  double initial_ = 0.0;
  bool reached_ = false;
};

std::string Termination(ceres::TerminationType type, const std::string& message, bool gradient,
                        bool* converged) {
  *converged = false;
  if (gradient || type == ceres::USER_SUCCESS) {
    *converged = true;
    return "gradient tolerance";
  }
  auto starts = [&](const char* p) { return message.rfind(p, 0) == 0; };
  if (type == ceres::CONVERGENCE) {
    *converged = true;
    if (starts("Function tolerance")) return "function tolerance";
    if (starts("Parameter tolerance")) return "parameter tolerance";
    if (starts("Gradient tolerance")) return "gradient tolerance";
    return "converged: " + message;
  }
  if (type == ceres::NO_CONVERGENCE) {
    if (message.find("time") != std::string::npos) return "time limit";
    return "max iterations";
  }
  return "failure: " + message;
}

struct RunInfo {
  Eigen::MatrixXd C;
  int iterations = 0;
  std::string termination;
  bool converged = false;
};

// L-BFGS with Ceres, on the orthogonal group (manifold != nullptr) or unconstrained.
RunInfo CeresLbfgs(Objective f, const Eigen::MatrixXd& start, const SolverOptions& o,
                   bool on_manifold) {
  const int k = f.problem->k();
  RowMatrix x = start;
  std::unique_ptr<ceres::GradientProblem> gp;
  if (on_manifold) {
    gp = std::make_unique<ceres::GradientProblem>(new CeresObjective(f),
                                                  new OrthogonalGroupManifold(k, o.retraction));
  } else {
    gp = std::make_unique<ceres::GradientProblem>(new CeresObjective(f));
  }
  ceres::GradientProblemSolver::Options opts;
  opts.line_search_direction_type = ceres::LBFGS;
  opts.max_lbfgs_rank = o.lbfgs_rank;
  opts.use_approximate_eigenvalue_bfgs_scaling = o.lbfgs_eigenvalue_scaling;
  opts.max_num_iterations = o.max_iterations;
  opts.max_solver_time_in_seconds = o.max_seconds;
  opts.function_tolerance = o.function_tolerance;
  opts.gradient_tolerance = 0.0;  // the relative test below replaces Ceres's absolute one
  opts.parameter_tolerance = o.parameter_tolerance;
  opts.logging_type = ceres::SILENT;
  RelativeGradientStop stop(o.gradient_tolerance, o.verbose);
  opts.callbacks.push_back(&stop);
  ceres::GradientProblemSolver::Summary summary;
  ceres::Solve(opts, *gp, x.data(), &summary);
  RunInfo out;
  out.C = x;
  out.iterations = std::max(0, static_cast<int>(summary.iterations.size()) - 1);
  out.termination =
      Termination(summary.termination_type, summary.message, stop.reached(), &out.converged);
  if (o.verbose) LOG(INFO) << summary.BriefReport();
  return out;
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
    out.termination = "no terms";
    out.converged = true;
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
  RelativeGradientStop stop(o.gradient_tolerance, o.verbose);
  opts.callbacks.push_back(&stop);
  ceres::Solver::Summary summary;
  ceres::Solve(opts, &p, &summary);
  out.C = x;
  out.iterations = std::max(0, static_cast<int>(summary.iterations.size()) - 1);
  out.termination =
      Termination(summary.termination_type, summary.message, stop.reached(), &out.converged);
  if (o.verbose) LOG(INFO) << summary.BriefReport();
  return out;
}

// Wen & Yin (2013), Algorithm 2 (curvilinear search with BB steps, non-monotone
// Zhang-Hager reference value) for square X, written with right multiplication:
//   X(tau) = X (I + tau K)^{-1} (I - tau K),  K = skewpart(X^T G),
// i.e. Plus(X, -2 tau K) of the Cayley manifold; X'(0) = -2 X K, f'(0) = -2 ||K||^2.
RunInfo WenYin(Objective f, const Eigen::MatrixXd& start, const SolverOptions& o,
               Clock::time_point t0) {
  const int k = f.problem->k();
  const WenYinOptions& w = o.wen_yin;
  const OrthogonalGroupManifold manifold(k, o.retraction);
  RowMatrix X = start, XP(k, k);
  Eigen::MatrixXd G;
  double F = f(X, &G);
  auto skew_part = [&](const RowMatrix& Xm, const Eigen::MatrixXd& Gm) {
    const Eigen::MatrixXd M = Xm.transpose() * Gm;
    return Eigen::MatrixXd(0.5 * (M - M.transpose()));
  };
  Eigen::MatrixXd K = skew_part(X, G);
  double gnorm = K.norm();
  const double g0 = gnorm;
  Eigen::MatrixXd dtX = 2.0 * X * K, dtXP;
  double tau = w.initial_step;
  double Qref = 1.0, Cval = F;
  std::deque<std::pair<double, double>> recent;  // (parameter change, function change)
  Eigen::VectorXd d(manifold.TangentSize());
  RunInfo out;
  out.termination = "max iterations";
  if (!(gnorm > o.gradient_tolerance * g0) || g0 == 0.0) {
    out.termination = "gradient tolerance";
    out.converged = true;
  }
  int it = 0;
  while (!out.converged && it < o.max_iterations) {
    if (SecondsSince(t0) > o.max_seconds) {
      out.termination = "time limit";
      break;
    }
    ++it;
    XP = X;
    const double FP = F;
    dtXP = dtX;
    const double deriv = 2.0 * gnorm * gnorm;  // -f'(0)
    for (int nls = 0;; ++nls) {
      const Eigen::MatrixXd step = -2.0 * tau * K;
      manifold.SkewCoordinates(step, d.data());
      manifold.Plus(XP.data(), d.data(), X.data());
      F = f(X, &G);
      if (F <= Cval - w.armijo * tau * deriv || nls >= w.max_backtracks) break;
      tau *= w.backtrack;
    }
    if (!std::isfinite(F)) {
      X = XP;
      F = FP;
      out.termination = "failure: non-finite objective";
      break;
    }
    K = skew_part(X, G);
    gnorm = K.norm();
    dtX = 2.0 * X * K;
    const Eigen::MatrixXd S = X - XP;
    const Eigen::MatrixXd Y = dtX - dtXP;
    const double SS = S.squaredNorm(), SY = std::abs(S.cwiseProduct(Y).sum()), YY = Y.squaredNorm();
    if (SY > 0.0) {
      tau = (it % 2 == 0) ? SS / SY : SY / YY;
    } else {
      tau = w.initial_step;
    }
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
    if (gnorm <= o.gradient_tolerance * g0) {
      out.termination = "gradient tolerance";
      out.converged = true;
    } else if (recent.size() == 5 && mf <= o.function_tolerance) {
      out.termination = "function tolerance";
      out.converged = true;
    } else if (recent.size() == 5 && mx <= o.parameter_tolerance) {
      out.termination = "parameter tolerance";
      out.converged = true;
    }
    const double Qnew = w.memory * Qref + 1.0;
    Cval = (w.memory * Qref * Cval + F) / Qnew;
    Qref = Qnew;
  }
  out.C = X;
  out.iterations = it;
  return out;
}

// Row-separable least squares of the folded quadratic form.
Eigen::MatrixXd RowSolve(const QuadraticForm& q) {
  const int k = q.k();
  Eigen::MatrixXd C(k, k);
  Eigen::MatrixXd H(k, k);
  for (int i = 0; i < k; ++i) {
    H = q.Q;
    H.diagonal() += q.W.row(i).transpose();
    // A tiny ridge keeps rows with fewer constraints than unknowns at their
    // minimum-norm solution (the right-hand side lies in the range of H).
    const double ridge = 1e-12 * std::max(H.trace() / k, std::numeric_limits<double>::min());
    H.diagonal().array() += ridge;
    Eigen::LLT<Eigen::MatrixXd> llt(H);
    if (llt.info() == Eigen::Success) {
      C.row(i) = llt.solve(q.L.row(i).transpose()).transpose();
    } else {
      C.row(i) = H.ldlt().solve(q.L.row(i).transpose()).transpose();
    }
  }
  return C;
}

RunInfo LeastSquares(const FunctionalMapProblem& problem, const SolverOptions& options) {
  RunInfo run;
  run.C = RowSolve(problem.quadratic_part());
  if (problem.IsQuadraticForm()) {
    run.termination = "direct solve";
    run.converged = true;
    return run;
  }
  run = CeresLbfgs(Objective{&problem, false}, run.C, options, /*on_manifold=*/false);
  run.termination = "l-bfgs: " + run.termination;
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

// The vertices ICP / ZoomOut work on: all, or a fixed pseudo-random subset.
struct Sample {
  Eigen::MatrixXd Phi;  // |S| x k (first k eigenvectors at the sampled vertices)
  Eigen::VectorXd w;    // |S|
  bool sampled = false;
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
  std::vector<int> all(static_cast<size_t>(n));
  std::iota(all.begin(), all.end(), 0);
  std::mt19937 rng(seed);
  for (int i = 0; i < num_samples; ++i) {  // partial Fisher-Yates
    std::uniform_int_distribution<Eigen::Index> pick(i, n - 1);
    std::swap(all[i], all[pick(rng)]);
  }
  std::sort(all.begin(), all.begin() + num_samples);
  s.Phi.resize(num_samples, k);
  s.w.resize(num_samples);
  for (int i = 0; i < num_samples; ++i) {
    s.Phi.row(i) = basis.eigenvectors.row(all[i]).head(k);
    s.w(i) = w(all[i]);
  }
  s.sampled = true;
  return s;
}

SolverResult Finish(const FunctionalMapProblem& problem, SolverType type, RunInfo run,
                    Clock::time_point t0) {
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
  r.termination = std::move(run.termination);
  r.converged = run.converged;
  r.seconds = SecondsSince(t0);
  return r;
}

SolverResult Optimize(const FunctionalMapProblem& problem, const SolverOptions& o,
                      const Eigen::MatrixXd* start) {
  const auto t0 = Clock::now();
  CheckOptions(o);
  const int k = problem.k();
  if (start != nullptr) {
    if (start->rows() != k || start->cols() != k)
      throw Error("start", "expected a " + std::to_string(k) + " x " + std::to_string(k) +
                               " matrix, got " + std::to_string(start->rows()) + " x " +
                               std::to_string(start->cols()));
    if (!start->allFinite()) throw Error("start", "has non-finite entries");
  }
  const bool constrained = o.solver == SolverType::kCeresLbfgs ||
                           o.solver == SolverType::kCeresTrustRegion ||
                           o.solver == SolverType::kWenYin;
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
      C0 = DefaultStart(problem, o.determinant);
    }
  }
  const Objective f{&problem, o.use_orthogonality_identity};
  RunInfo run;
  switch (o.solver) {
    case SolverType::kCeresLbfgs:
      run = CeresLbfgs(f, C0, o, /*on_manifold=*/true);
      break;
    case SolverType::kCeresTrustRegion:
      run = CeresTrustRegion(problem, C0, o);
      break;
    case SolverType::kWenYin:
      run = WenYin(f, C0, o, t0);
      break;
    case SolverType::kLeastSquares:
      run = LeastSquares(problem, o);
      break;
    case SolverType::kIterativeRefinement: {
      const Eigenbasis& basis = NeedBasis(o, k, "ir");
      const Eigen::MatrixXd C = start != nullptr ? *start : SolveLeastSquares(problem, o);
      run.C = RefineIcp(C, basis, o.icp, &run.iterations);
      run.termination = run.iterations < o.icp.iterations ? "map unchanged" : "max iterations";
      run.converged = true;
      break;
    }
    case SolverType::kZoomOut: {
      const Eigenbasis& basis = NeedBasis(o, k, "zoomout");
      const int k0 = std::min(o.zoomout.start_k, k);
      const FunctionalMapProblem small = problem.Truncated(k0);
      SolverOptions inner = o;
      inner.solver = SolverType::kCeresLbfgs;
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
      run.termination = first.termination + " at k = " + std::to_string(k0) + ", then " +
                        std::to_string(steps) + " zoomout steps";
      run.converged = first.converged;
      break;
    }
  }
  return Finish(problem, o.solver, std::move(run), t0);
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
  }
  return "unknown";
}

std::vector<SolverType> AllSolverTypes() {
  return {SolverType::kCeresLbfgs,   SolverType::kCeresTrustRegion,    SolverType::kWenYin,
          SolverType::kLeastSquares, SolverType::kIterativeRefinement, SolverType::kZoomOut};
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
  Eigen::MatrixXd C = RowSolve(problem.quadratic_part());
  if (iterations != nullptr) *iterations = 0;
  if (problem.IsQuadraticForm()) return C;
  const RunInfo run = CeresLbfgs(Objective{&problem, false}, C, options, /*on_manifold=*/false);
  if (iterations != nullptr) *iterations = run.iterations;
  return run.C;
}

Eigen::MatrixXd DefaultStart(const FunctionalMapProblem& problem, int determinant) {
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
  Eigen::MatrixXd C = C0;
  int steps = 0;
  for (int kc = static_cast<int>(k0); kc < k;) {
    // The preimage map S = T^{-1}: rows of Phi C against rows of Phi (pointwise_map.h);
    // FunctionalToPointwise uses the first kc = C.rows() columns.
    const std::vector<int> S = FunctionalToPointwise(C.transpose(), s.Phi, options.search);
    kc = std::min(kc + options.step, k);
    C = PointwiseToFunctional(S, s.Phi, s.w, kc);
    if (s.sampled) {
      // On a sample the basis is not orthonormal: least squares with the sample's own
      // Gram matrix, C = (Phi_S^T W_S Phi_S)^{-1} Phi_S^T W_S P Phi_S.
      const Eigen::MatrixXd Ps = s.Phi.leftCols(kc);
      const Eigen::MatrixXd G = Ps.transpose() * s.w.asDiagonal() * Ps;
      C = G.ldlt().solve(C);
    }
    ++steps;
  }
  if (iterations != nullptr) *iterations = steps;
  return C;
}

SolverResult OptimizeMap(const FunctionalMapProblem& problem, const SolverOptions& options) {
  return Optimize(problem, options, nullptr);
}

SolverResult OptimizeMap(const FunctionalMapProblem& problem, const SolverOptions& options,
                         const Eigen::MatrixXd& start) {
  return Optimize(problem, options, &start);
}

}  // namespace pcofm
