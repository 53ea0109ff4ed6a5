// pcofm compare-solvers INPUT: every Eq. 6 solver on one instance.
//
// The instance is one the detection pipeline solves: step 1.4's C1 problem (HKS/WKS
// columns, the regional columns of the reliable parts, Laplacian and orientation
// terms) or step 2.3's C2 problem (plus the voted regions), built from a mesh, or a
// problem directory saved by `pcofm detect --save-problems`. The constrained solvers
// (and ZoomOut's leading block) all start from the same matrix: the pipeline's own
// start (the projected least-squares solution for C1, C1 for C2); ls and ir start
// from the least-squares solution itself (that is what they are).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "args.h"
#include "command.h"
#include "pcofm/error.h"
#include "pcofm/fmap/functional_map.h"
#include "pcofm/fmap/problem_io.h"
#include "pcofm/fmap/solvers.h"
#include "pcofm/mesh/atomic_file.h"
#include "pcofm/mesh/mesh_io.h"
#include "pcofm/symmetry/options.h"
#include "pcofm/symmetry/pipeline.h"
#include "pcofm/tools/report.h"

namespace pcofm::cli {
namespace {

// Above this k ceres-trust-region is skipped unless --force: its dense Jacobian has
// (k q + k^2) x k^2 entries (q: stored constraint columns, at most 2k) and its time
// grows like k^6. Measured on the 2-core development machine (docs/solvers.md): on
// the solvers benchmark (q = 3k) 1.1 s at k = 25, 2.2 s at 26, 5.4 s at 30 (wall
// clock, medians of 3).
constexpr int kTrustRegionMaxK = 25;

const char kUsage[] =
    R"(usage: pcofm compare-solvers INPUT [--instance c1|c2] [--k N] [--solvers LIST]
                             [--report FILE.json] [--trace] [--repeat N]
                             [--samples N] [--force] [--options FILE]
                             [--set NAME=VALUE]... [--quiet]

Runs every Eq. 6 solver on one instance and prints a table (objective, relative
gap to the best converged objective, ||C^T C - I||_F, iterations, relative
Riemannian gradient, seconds, converged) on stdout. Rows that did not converge
(iteration or time limit) are marked with '*'.

INPUT is a mesh (.off, .obj, .ply, .stl, optionally .xz): the detection pipeline
runs on it and builds the instance --instance names (c1, the default: step 1.4;
c2: step 2.3, started from C1). Or INPUT is a problem directory written by
`pcofm detect --save-problems DIR` (DIR/c1, DIR/c2): the saved instance and
start. ir and zoomout need the mesh's eigenbasis and are skipped for a problem
directory.

Every objective is Eq. 6 evaluated on the k x k matrix the solver returns,
also for ls and ir (not orthogonal) and zoomout (which solves a leading block
and grows it to k by ZoomOut): the numbers are comparable.

options:
  --instance NAME    c1 (default) or c2, for a mesh INPUT
  --k N              number of eigenfunctions (default 100), for a mesh INPUT;
                     the instance is N x N (detect's solve_k does not apply)
  --solvers LIST     comma-separated subset, e.g. riemannian-trust-region,wen-yin
                     (default: all seven)
  --report FILE      JSON {"input", "instance", "k", "start_seconds",
                     "solvers": [{"name", "converged", "termination",
                     "gradient_norm", "iterations", "seconds", "objective",
                     "orthogonality_error", ...}]}, written atomically, and only
                     if every solver ran
  --trace            add each solver's "trace" (seconds, objective, relative
                     gradient norm per iteration) to the report
  --repeat N         run each solver N times; "seconds" is the median
                     (default 1)
  --samples N        vertices ICP (ir) and ZoomOut work on (default: the
                     pipeline's zoomout_samples, 2000; 0 = all vertices)
  --force            also run ceres-trust-region above k = 25
  --options FILE     pipeline options file (as pcofm detect)
  --set NAME=VALUE   one option (as pcofm detect; repeatable); solver.* options
                     apply to every solver, also for a problem directory
  --quiet            no progress on stderr

exit status: 0 success; 1 bad input or option (one line on stderr, no report
written); 2 usage.
)";

struct Row {
  std::string name;
  std::optional<SolverResult> result;  // empty if skipped
  std::vector<double> seconds;         // every repetition
  std::string note;                    // why skipped, or how to read the row
};

std::vector<SolverType> ParseSolverList(const std::string& list) {
  if (list.empty()) return AllSolverTypes();
  std::vector<SolverType> out;
  std::stringstream ss(list);
  std::string name;
  while (std::getline(ss, name, ',')) {
    if (name.empty()) continue;
    try {
      out.push_back(ParseSolverType(name));
    } catch (const Error& e) {
      throw Error("--solvers", e.problem());
    }
  }
  if (out.empty()) throw Error("--solvers", "names no solver");
  return out;
}

// Why ceres-trust-region is not run at this size, with the numbers.
std::string TrustRegionSkipReason(const FunctionalMapProblem& problem) {
  const long long k = problem.k();
  long long q = 0, square = 0;  // linear columns, k x k residual blocks
  for (const auto& t : problem.terms()) {
    if (t.weight == 0.0) continue;
    if (const auto* lin = dynamic_cast<const LinearTerm*>(t.term.get()))
      q += lin->num_stored_columns();
    else
      ++square;
  }
  const long long rows = k * q + k * k * square;
  const double gigabytes = 8.0 * static_cast<double>(rows) * static_cast<double>(k * k) / 1e9;
  char buffer[320];
  std::snprintf(buffer, sizeof buffer,
                "k = %lld > %d: its dense Jacobian would have %lld x %lld entries (%.1f GB) and "
                "a dense QR per iteration (time ~k^6); riemannian-trust-region solves the same "
                "problem matrix-free (--force runs it)",
                k, kTrustRegionMaxK, rows, k * k, gigabytes);
  return buffer;
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

int RunCompareSolvers(const std::vector<std::string>& args) {
  ArgParser p("compare-solvers", args);
  const bool quiet = p.Flag("--quiet");
  const bool force = p.Flag("--force");
  const bool trace = p.Flag("--trace");
  const std::string report = p.Value("--report", "");
  const std::string options_file = p.Value("--options", "");
  const std::vector<std::string> sets = p.Values("--set");
  const std::string instance = p.Value("--instance", "c1");
  const std::vector<SolverType> solvers = ParseSolverList(p.Value("--solvers", ""));
  const int repeat = p.Int("--repeat", 1);
  const bool has_k = p.Has("--k");
  const int k_flag = p.Int("--k", 100);
  const bool has_samples = p.Has("--samples");
  const int samples_flag = p.Int("--samples", 0);
  const std::string path = p.Positional(1, 1, "INPUT")[0];
  p.Finish();

  if (instance != "c1" && instance != "c2")
    throw Error("--instance", "expected c1 or c2, got '" + instance + "'");
  if (repeat < 1) throw Error("--repeat", "must be at least 1");
  DetectOptions options = ReadDetectOptions(options_file, sets);
  if (has_k) {
    if (k_flag < 2) throw Error("--k", "must be at least 2");
    options.basis.k = k_flag;
  }
  const int samples = has_samples ? samples_flag : options.zoomout_samples;
  if (samples < 0) throw Error("--samples", "must be >= 0");
  if (!report.empty()) CheckOutputPath(report);

  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - t0).count(); };
  auto seconds_since = [](Clock::time_point t) {
    return std::chrono::duration<double>(Clock::now() - t).count();
  };

  // The instance: from a problem directory, or from the pipeline on a mesh.
  const bool from_problem = std::filesystem::is_directory(path);
  std::optional<FunctionalMapProblem> problem;
  Eigen::MatrixXd start;
  std::optional<PreparedShape> shape;
  std::string description;
  double start_seconds = 0;
  if (from_problem) {
    LoadedProblem loaded = LoadProblem(path);
    problem = std::move(loaded.problem);
    start = std::move(loaded.start);
    description = "problem directory";
  } else {
    // Only the stages up to the instance are needed; the instance is basis.k = --k
    // square (solve_k, which makes the pipeline's solves smaller, does not apply).
    options.refine_zoomout = false;
    options.solve_k = 0;
    if (instance == "c1") options.use_voting = false;
    const Mesh mesh = LoadMesh(path);
    if (!quiet) {
      std::fprintf(stderr, "pcofm: %s: %d vertices, %d faces\n", path.c_str(), mesh.num_vertices(),
                   mesh.num_faces());
      options.progress = [&](const std::string& stage, double seconds) {
        std::fprintf(stderr, "pcofm: [%6.2f s] %-22s %7.3f s\n", elapsed(), stage.c_str(), seconds);
      };
    }
    shape = PrepareShape(mesh, options);
    const SymmetryResult detected = DetectSymmetry(*shape, options);
    const SolveRecord* record = nullptr;
    for (const auto& s : detected.solves)
      if (s.name == instance) record = &s;
    if (record == nullptr)
      throw Error(path, "the pipeline solved no " + instance + " instance on this mesh (path " +
                            detected.path + ")");
    problem = *record->problem;
    start = record->start;
    description = std::to_string(detected.num_vertices) + " vertices after clean-up, " +
                  std::to_string(detected.regions.size()) + " region pairs (path " + detected.path +
                  ")";
  }
  const int k = problem->k();
  if (!quiet) {
    std::fprintf(stderr, "pcofm: %s instance, k = %d; terms:", instance.c_str(), k);
    for (const auto& t : problem->terms()) {
      const auto* linear = dynamic_cast<const LinearTerm*>(t.term.get());
      if (linear != nullptr)
        std::fprintf(stderr, " %s (%d columns, %d stored, weight %g)", t.name.c_str(),
                     linear->num_columns(), linear->num_stored_columns(), t.weight);
      else
        std::fprintf(stderr, " %s (weight %g)", t.name.c_str(), t.weight);
    }
    std::fprintf(stderr, "\n");
  }

  SolverOptions base = options.solver;
  base.basis = shape ? &shape->basis : nullptr;
  base.icp.num_samples = samples;
  base.zoomout.num_samples = samples;
  base.zoomout.start_k = std::min(base.zoomout.start_k, k);
  base.trace = trace;
  if (start.size() == 0) {
    const auto t_start = Clock::now();
    start = DefaultStart(*problem, base.determinant, base.start_iterations);
    start_seconds = seconds_since(t_start);
  }
  const std::string sample_text =
      samples > 0 ? std::to_string(samples) + " samples" : std::string("all vertices");

  std::vector<Row> rows;
  for (SolverType type : solvers) {
    Row row;
    row.name = SolverName(type);
    SolverOptions o = base;
    o.solver = type;
    const bool needs_basis =
        type == SolverType::kIterativeRefinement || type == SolverType::kZoomOut;
    if (type == SolverType::kCeresTrustRegion && k > kTrustRegionMaxK && !force)
      row.note = "skipped: " + TrustRegionSkipReason(*problem);
    else if (needs_basis && !shape)
      row.note = "skipped: needs the mesh's eigenbasis (a problem directory has none)";
    if (!row.note.empty()) {
      if (!quiet) std::fprintf(stderr, "pcofm: %s %s\n", row.name.c_str(), row.note.c_str());
      rows.push_back(std::move(row));
      continue;
    }
    if (!quiet) std::fprintf(stderr, "pcofm: [%6.2f s] running %s\n", elapsed(), row.name.c_str());
    for (int r = 0; r < repeat; ++r) {
      switch (type) {
        case SolverType::kLeastSquares:
        case SolverType::kIterativeRefinement:
          row.result = OptimizeMap(*problem, o);
          break;
        default:
          row.result = OptimizeMap(*problem, o, start);
          break;
      }
      row.seconds.push_back(row.result->seconds);
    }
    row.result->seconds = Median(row.seconds);
    switch (type) {
      case SolverType::kLeastSquares:
        row.note = "unconstrained minimum";
        break;
      case SolverType::kIterativeRefinement:
        row.note = "ls + ICP on " + sample_text;
        break;
      case SolverType::kZoomOut:
        row.note = o.zoomout.start_k < k ? "Eq. 6 at k = " + std::to_string(o.zoomout.start_k) +
                                               ", ZoomOut to k = " + std::to_string(k) + " (step " +
                                               std::to_string(o.zoomout.step) + ", " + sample_text +
                                               "); objective at k = " + std::to_string(k)
                                         : "k <= zoomout start: no ZoomOut step";
        break;
      default:
        row.note = row.result->termination;
        break;
    }
    rows.push_back(std::move(row));
  }

  // The best objective among the converged constrained solvers: the reference for gaps.
  double best = std::numeric_limits<double>::infinity();
  for (const auto& row : rows)
    if (row.result && row.result->converged && IsConstrained(ParseSolverType(row.name)))
      best = std::min(best, row.result->objective);
  auto gap = [&](const SolverResult& r) {
    return std::isfinite(best) ? (r.objective - best) / std::max(std::abs(best), 1e-300)
                               : std::numeric_limits<double>::quiet_NaN();
  };

  std::printf("input  %s (%s)\n", path.c_str(), description.c_str());
  std::printf("k      %d; instance %s\n", k, instance.c_str());
  std::printf("start  %s\n", start_seconds > 0
                                 ? "projection of the ls solution (not in the seconds below)"
                                 : "the pipeline's start for this instance");
  std::printf("%-24s %14s %9s %10s %6s %9s %9s  %s\n", "solver", "objective", "gap", "||CtC-I||",
              "iter", "gradient", "seconds", "termination / note");
  bool any_unconverged = false;
  for (const auto& row : rows) {
    if (!row.result) {
      std::printf("%-24s %14s %9s %10s %6s %9s %9s  %s\n", row.name.c_str(), "-", "-", "-", "-",
                  "-", "-", row.note.c_str());
      continue;
    }
    const SolverResult& r = *row.result;
    const bool mark = !r.converged && IsConstrained(ParseSolverType(row.name));
    any_unconverged = any_unconverged || mark;
    const std::string name = row.name + (mark ? " *" : "");
    char grad[32] = "-", g[32] = "-";
    if (std::isfinite(r.gradient_norm)) std::snprintf(grad, sizeof grad, "%.1e", r.gradient_norm);
    if (std::isfinite(gap(r))) std::snprintf(g, sizeof g, "%.1e", gap(r));
    std::printf("%-24s %14.10g %9s %10.2e %6d %9s %9.4f  %s\n", name.c_str(), r.objective, g,
                r.orthogonality_error, r.iterations, grad, r.seconds, row.note.c_str());
  }
  if (any_unconverged)
    std::printf(
        "* did not converge (stopped at a limit): its objective is not the solver's "
        "answer to Eq. 6\n");
  std::fflush(stdout);

  if (!report.empty()) {
    nlohmann::ordered_json j;
    j["input"] = path;
    j["instance"] = instance;
    j["k"] = k;
    j["start_seconds"] = start_seconds;
    j["best_objective"] = std::isfinite(best) ? nlohmann::ordered_json(best) : nullptr;
    j["solvers"] = nlohmann::ordered_json::array();
    for (const auto& row : rows) {
      nlohmann::ordered_json s;
      s["name"] = row.name;
      if (row.result) {
        const auto r = nlohmann::ordered_json::parse(SolverResultJson(*row.result, trace));
        for (auto it = r.begin(); it != r.end(); ++it)
          if (it.key() != "solver") s[it.key()] = it.value();
        s["seconds_all"] = row.seconds;
        s["gap"] =
            std::isfinite(gap(*row.result)) ? nlohmann::ordered_json(gap(*row.result)) : nullptr;
        s["note"] = row.note;
      } else {
        for (const char* key : {"converged", "termination", "gradient_norm", "iterations",
                                "seconds", "objective", "orthogonality_error"})
          s[key] = nullptr;
        s["skipped"] = row.note.substr(std::string("skipped: ").size());
      }
      j["solvers"].push_back(std::move(s));
    }
    WriteFileAtomically(report, [&](std::ostream& os) { os << j.dump(2) << '\n'; });
  }
  return kExitOk;
}

PCOFM_REGISTER_COMMAND("compare-solvers", "run every Eq. 6 solver on one instance", kUsage,
                       RunCompareSolvers);

}  // namespace
}  // namespace pcofm::cli
