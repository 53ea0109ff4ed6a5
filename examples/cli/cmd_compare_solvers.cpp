// pcofm compare-solvers MESH: every Eq. 6 solver on the pipeline's own instance.
//
// The instance is the one step 1.4 of DetectSymmetry solves for C1
// (BuildSymmetryProblem in pcofm/pipeline.h): HKS/WKS columns, the regional
// columns of the reliable parts the pipeline found, Laplacian commutativity.
// The constrained solvers (and ZoomOut's leading block) all start from the same
// matrix, the orthogonal projection of the least-squares solution; ls and ir
// start from the least-squares solution itself (that is what they are).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "args.h"
#include "command.h"
#include "pcofm/atomic_file.h"
#include "pcofm/error.h"
#include "pcofm/functional_map.h"
#include "pcofm/mesh_io.h"
#include "pcofm/options.h"
#include "pcofm/pipeline.h"
#include "pcofm/solvers.h"

namespace pcofm::cli {
namespace {

// Above this k ceres-trust-region is skipped unless --force: its dense Jacobian has
// (k q + k^2) x k^2 entries (q: stored constraint columns, at most 2k) and its time
// grows like k^6. Measured on the 2-core development machine (docs/solvers.md): on
// the solvers benchmark (q = 3k) 1.1 s at k = 25, 2.2 s at 26, 5.4 s at 30 (wall
// clock, medians of 3).
constexpr int kTrustRegionMaxK = 25;

const char kUsage[] =
    R"(usage: pcofm compare-solvers MESH [--k N] [--report FILE.json] [--samples N]
                             [--force] [--options FILE] [--set NAME=VALUE]...
                             [--quiet]

Builds the Eq. 6 instance the detection pipeline solves for C1 on MESH (HKS and
WKS preservation columns, the regional columns of the reliable parts it finds,
Laplacian commutativity with lambda; see BuildSymmetryProblem in pipeline.h)
and runs every solver on it: ceres-lbfgs, ceres-trust-region, wen-yin, ls, ir,
zoomout. Prints a table (objective, ||C^T C - I||_F, iterations, seconds) on
stdout.

Every objective is Eq. 6 evaluated on the k x k matrix the solver returns,
also for ls and ir (not orthogonal) and zoomout (which solves a leading block
and grows it to k by ZoomOut): the numbers are comparable. The constrained
solvers and zoomout's leading block start from the same matrix, the orthogonal
projection of the least-squares solution (its time is printed separately, not
in the solvers' seconds); ls and ir start from the least-squares solution.

options:
  --k N              number of eigenfunctions (default 100)
  --report FILE      JSON {"mesh", "k", "solvers": [{"name", "objective",
                     "orthogonality_error", "iterations", "seconds"}, ...]},
                     written atomically, and only if every solver ran
  --samples N        vertices ICP (ir) and ZoomOut work on (default: the
                     pipeline's zoomout_samples, 2000; 0 = all vertices, slow
                     on large meshes)
  --force            also run ceres-trust-region above k = 25 (its dense
                     Jacobian makes its time grow like k^6: ~1 s at k = 25,
                     ~5 s at 30, ~40 s at 40)
  --options FILE     pipeline options file (as pcofm detect)
  --set NAME=VALUE   one pipeline option (as pcofm detect; repeatable)
  --quiet            no progress on stderr

exit status: 0 success; 1 bad input or option (one line on stderr, no report
written); 2 usage.
)";

struct Row {
  std::string name;
  std::optional<SolverResult> result;  // empty if skipped
  std::string note;                    // why skipped, or how to read the row
};

int RunCompareSolvers(const std::vector<std::string>& args) {
  ArgParser p("compare-solvers", args);
  const bool quiet = p.Flag("--quiet");
  const bool force = p.Flag("--force");
  const std::string report = p.Value("--report", "");
  const std::string options_file = p.Value("--options", "");
  const std::vector<std::string> sets = p.Values("--set");
  const bool has_k = p.Has("--k");
  const int k_flag = p.Int("--k", 100);
  const bool has_samples = p.Has("--samples");
  const int samples_flag = p.Int("--samples", 0);
  const std::string path = p.Positional(1, 1, "MESH")[0];
  p.Finish();

  DetectOptions options;
  if (!options_file.empty()) LoadDetectOptions(options_file, &options);
  for (const auto& s : sets) {
    const auto eq = s.find('=');
    if (eq == std::string::npos) throw Error("--set", "expected NAME=VALUE, got '" + s + "'");
    SetDetectOption(&options, s.substr(0, eq), s.substr(eq + 1));
  }
  if (has_k) {
    if (k_flag < 2) throw Error("--k", "must be at least 2");
    options.basis.k = k_flag;
  }
  const int samples = has_samples ? samples_flag : options.zoomout_samples;
  if (samples < 0) throw Error("--samples", "must be >= 0");
  // Only C1's problem is needed: the later stages would change nothing in it.
  options.use_voting = false;
  options.refine_zoomout = false;

  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - t0).count(); };
  const Mesh mesh = LoadMesh(path);
  if (!quiet) {
    std::fprintf(stderr, "pcofm: %s: %d vertices, %d faces\n", path.c_str(), mesh.num_vertices(),
                 mesh.num_faces());
    options.progress = [&](const std::string& stage, double seconds) {
      std::fprintf(stderr, "pcofm: [%6.2f s] %-22s %7.3f s\n", elapsed(), stage.c_str(), seconds);
    };
  }
  const PreparedShape shape = PrepareShape(mesh, options);
  const SymmetryResult detected = DetectSymmetry(shape, options);
  const FunctionalMapProblem problem = BuildSymmetryProblem(shape, detected.regions, options);
  const int k = problem.k();
  if (!quiet) {
    std::fprintf(stderr, "pcofm: path %s, %zu region pairs; terms:", detected.path.c_str(),
                 detected.regions.size());
    for (const auto& t : problem.terms()) {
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
  base.basis = &shape.basis;
  base.icp.num_samples = samples;
  base.zoomout.num_samples = samples;
  base.zoomout.start_k = std::min(base.zoomout.start_k, k);

  const auto t_start = Clock::now();
  const Eigen::MatrixXd start = DefaultStart(problem, base.determinant);
  const double start_seconds = std::chrono::duration<double>(Clock::now() - t_start).count();
  const std::string sample_text =
      samples > 0 ? std::to_string(samples) + " samples" : std::string("all vertices");

  std::vector<Row> rows;
  for (SolverType type : AllSolverTypes()) {
    Row row;
    row.name = SolverName(type);
    SolverOptions o = base;
    o.solver = type;
    if (type == SolverType::kCeresTrustRegion && k > kTrustRegionMaxK && !force) {
      row.note = "skipped: k > " + std::to_string(kTrustRegionMaxK) + " (--force runs it)";
      if (!quiet) std::fprintf(stderr, "pcofm: %s %s\n", row.name.c_str(), row.note.c_str());
      rows.push_back(std::move(row));
      continue;
    }
    if (!quiet) std::fprintf(stderr, "pcofm: [%6.2f s] running %s\n", elapsed(), row.name.c_str());
    switch (type) {
      case SolverType::kLeastSquares:
        row.result = OptimizeMap(problem, o);
        row.note = "unconstrained minimum";
        break;
      case SolverType::kIterativeRefinement:
        row.result = OptimizeMap(problem, o);
        row.note = "ls + ICP on " + sample_text;
        break;
      case SolverType::kZoomOut:
        row.result = OptimizeMap(problem, o, start);
        if (o.zoomout.start_k < k)
          row.note = "ceres-lbfgs at k = " + std::to_string(o.zoomout.start_k) +
                     ", ZoomOut to k = " + std::to_string(k) + " (step " +
                     std::to_string(o.zoomout.step) + ", " + sample_text +
                     "); objective at k = " + std::to_string(k);
        else
          row.note = "k <= zoomout start " + std::to_string(o.zoomout.start_k) +
                     ": ceres-lbfgs alone, no ZoomOut step; objective at k = " + std::to_string(k);
        break;
      default:
        row.result = OptimizeMap(problem, o, start);
        row.note = row.result->termination;
        break;
    }
    rows.push_back(std::move(row));
  }

  std::printf("mesh   %s (%d vertices after clean-up)\n", path.c_str(), detected.num_vertices);
  std::printf("k      %d; %zu region pairs (path %s)\n", k, detected.regions.size(),
              detected.path.c_str());
  std::printf("start  projection of the ls solution, %.3f s (not in the seconds below)\n",
              start_seconds);
  std::printf("%-20s %14s %12s %10s %9s  %s\n", "solver", "objective", "||CtC-I||", "iterations",
              "seconds", "note");
  for (const auto& row : rows) {
    if (!row.result) {
      std::printf("%-20s %14s %12s %10s %9s  %s\n", row.name.c_str(), "-", "-", "-", "-",
                  row.note.c_str());
      continue;
    }
    const SolverResult& r = *row.result;
    std::printf("%-20s %14.8g %12.3e %10d %9.3f  %s\n", row.name.c_str(), r.objective,
                r.orthogonality_error, r.iterations, r.seconds, row.note.c_str());
  }
  std::fflush(stdout);

  if (!report.empty()) {
    nlohmann::ordered_json j;
    j["mesh"] = path;
    j["k"] = k;
    j["solvers"] = nlohmann::ordered_json::array();
    for (const auto& row : rows) {
      nlohmann::ordered_json s;
      s["name"] = row.name;
      if (row.result) {
        s["objective"] = row.result->objective;
        s["orthogonality_error"] = row.result->orthogonality_error;
        s["iterations"] = row.result->iterations;
        s["seconds"] = row.result->seconds;
        if (row.name == "zoomout") s["note"] = row.note;
      } else {
        s["objective"] = nullptr;
        s["orthogonality_error"] = nullptr;
        s["iterations"] = nullptr;
        s["seconds"] = nullptr;
        s["skipped"] = "k > " + std::to_string(kTrustRegionMaxK);
      }
      j["solvers"].push_back(std::move(s));
    }
    WriteFileAtomically(report, [&](std::ostream& os) { os << j.dump(2) << '\n'; });
  }
  return kExitOk;
}

PCOFM_REGISTER_COMMAND("compare-solvers",
                       "run every Eq. 6 solver on the pipeline's problem for a mesh", kUsage,
                       RunCompareSolvers);

}  // namespace
}  // namespace pcofm::cli
