// pcofm detect MESH: the whole pipeline, with its outputs.
#include <cctype>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "args.h"
#include "command.h"
#include "pcofm/atomic_file.h"
#include "pcofm/error.h"
#include "pcofm/evaluation.h"
#include "pcofm/mesh_io.h"
#include "pcofm/npy.h"
#include "pcofm/options.h"
#include "pcofm/pipeline.h"
#include "pcofm/problem_io.h"
#include "pcofm/report.h"
#include "pcofm/visualization.h"

namespace pcofm::cli {
namespace {

const char kUsage[] =
    R"(usage: pcofm detect MESH [--out-map FILE] [--out-ply FILE] [--out-pairs FILE]
                    [--out-fmap FILE] [--out-fmap-c1 FILE] [--report FILE.json] [--save-problems DIR] [--solver NAME]
                    [--no-voting] [--k N]
                    [--options FILE] [--set NAME=VALUE]... [--quiet]

Finds the global intrinsic reflectional symmetry of MESH (.off, .obj, .ply,
.stl, optionally .xz-compressed; "-" reads standard input with --format).

outputs (each written atomically; none is written if the run fails):
  --out-map FILE     one line per vertex: the 0-based index of its mirror vertex
  --out-ply FILE     the mesh coloured by the map: a vertex and its image share a
                     hue, the two halves differ in lightness (MeshLab shows it)
  --out-pairs FILE   the symmetric point pairs: lines "P1 a b" (a == b for a
                     stationary point) and "P2 a b" (the voted pairs)
  --out-fmap FILE    the functional map C2 (k x k; after ZoomOut if it ran): .npy
                     (float64, numpy.load reads it), otherwise text, one row per
                     line, 17 significant digits. C takes the coefficients of f in
                     the mass-normalised Laplacian eigenbasis of the cleaned mesh
                     (pcofm spectrum) to those of f o T^-1
  --out-fmap-c1 FILE the same for C1 (step 1.4)
  --report FILE      JSON: input, options, every stage's seconds, counts,
                     thresholds, objective, orthogonality error, confidence, path,
                     "solves" (per Eq. 6 solve: converged, termination,
                     gradient_norm, iterations, seconds)
  --save-problems DIR  every Eq. 6 instance the run solved, as DIR/c1, DIR/c2
                     (problem_io.h; re-solve with pcofm compare-solvers --problem)
options:
  --solver NAME      riemannian-trust-region (default), ceres-lbfgs,
                     ceres-trust-region, wen-yin, ls, ir, zoomout
  --no-voting        skip the electors' vote (steps 2.1-2.3 of Algorithm 1)
  --no-zoomout       skip the ZoomOut refinement of C2
  --k N              number of eigenfunctions (default 100)
  --threads N        threads for independent stages (default 2)
  --options FILE     options file (JSON, or YAML subset for .yaml/.yml)
  --set NAME=VALUE   one option, e.g. --set voting.asym_factor=0.05 (repeatable;
                     applied after --options)
  --list-options     print every option with its default and exit
  --print-options    print the options that would be used, as JSON, and exit
  --format FMT       input format (off, obj, ply, stl) whatever the extension
  --quiet            no progress on stderr (what clean-up repaired is still
                     printed, one line each: "pcofm: MESH: repaired: ..."), and no
                     warning when a solve stops at its iteration or time limit

exit status: 0 symmetry found; 3 no reliable symmetry found (confidence < 0.5;
the outputs are still written, but do not trust the map); 1 bad input or option
(one line on stderr, no output written); 2 usage.
)";

// C as .npy (by extension, case-insensitive) or as text rows.
void SaveFunctionalMap(const std::string& path, const Eigen::MatrixXd& C) {
  std::string lower = path;
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (lower.size() >= 4 && lower.compare(lower.size() - 4, 4, ".npy") == 0) {
    SaveNpy(path, C);
    return;
  }
  WriteFileAtomically(path, [&](std::ostream& os) {
    os.precision(17);
    for (int i = 0; i < C.rows(); ++i) {
      for (int j = 0; j < C.cols(); ++j) os << (j ? " " : "") << C(i, j);
      os << '\n';
    }
  });
}

int RunDetect(const std::vector<std::string>& args) {
  ArgParser p("detect", args);
  const bool quiet = p.Flag("--quiet");
  const bool list = p.Flag("--list-options");
  const bool print = p.Flag("--print-options");
  const std::string out_map = p.Value("--out-map", "");
  const std::string out_ply = p.Value("--out-ply", "");
  const std::string out_pairs = p.Value("--out-pairs", "");
  const std::string out_fmap = p.Value("--out-fmap", "");
  const std::string out_fmap_c1 = p.Value("--out-fmap-c1", "");
  const std::string report = p.Value("--report", "");
  const std::string save_problems = p.Value("--save-problems", "");
  const std::string options_file = p.Value("--options", "");
  const std::vector<std::string> sets = p.Values("--set");
  const std::string solver = p.Value("--solver", "");
  const bool no_voting = p.Flag("--no-voting");
  const bool no_zoomout = p.Flag("--no-zoomout");
  const bool has_k = p.Has("--k");
  const int k = p.Int("--k", 100);
  const bool has_threads = p.Has("--threads");
  const int threads = p.Int("--threads", 2);
  const std::string format = p.Value("--format", "");
  if (list) {
    p.Finish();
    for (const auto& o : ListDetectOptions())
      std::printf("%-36s %-10s %-12s %s\n", o.name.c_str(), o.type.c_str(), o.default_value.c_str(),
                  o.description.c_str());
    return kExitOk;
  }
  std::vector<std::string> pos = p.Positional(print ? 0 : 1, 1, "MESH");
  p.Finish();

  DetectOptions options;
  if (!options_file.empty()) LoadDetectOptions(options_file, &options);
  for (const auto& s : sets) {
    const auto eq = s.find('=');
    if (eq == std::string::npos) throw Error("--set", "expected NAME=VALUE, got '" + s + "'");
    SetDetectOption(&options, s.substr(0, eq), s.substr(eq + 1));
  }
  if (!solver.empty()) SetDetectOption(&options, "solver.name", solver);
  if (no_voting) options.use_voting = false;
  if (no_zoomout) options.refine_zoomout = false;
  if (has_k) {
    if (k < 2) throw Error("--k", "must be at least 2");
    options.basis.k = k;
  }
  if (has_threads) {
    if (threads < 1) throw Error("--threads", "must be at least 1");
    options.num_threads = threads;
  }
  if (print) {
    std::cout << DetectOptionsToJson(options) << "\n";
    return kExitOk;
  }

  const std::string path = pos[0];
  // A bad output path fails now, not after the work.
  for (const std::string* out : {&out_map, &out_ply, &out_pairs, &report})
    if (!out->empty()) CheckOutputPath(*out);
  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  LoadOptions load;
  if (!format.empty()) {
    load.format = FormatFromName(format);
    if (load.format == MeshFormat::kAuto)
      throw Error("--format", "expected off, obj, ply or stl, got '" + format + "'");
  }
  const Mesh mesh = LoadMesh(path, load);
  const double t_load = elapsed();
  if (!quiet)
    std::fprintf(stderr, "pcofm: %s: %d vertices, %d faces (load %.2f s)\n", path.c_str(),
                 mesh.num_vertices(), mesh.num_faces(), t_load);
  if (!quiet)
    options.progress = [&](const std::string& stage, double seconds) {
      std::fprintf(stderr, "pcofm: [%6.2f s] %-22s %7.3f s\n", elapsed(), stage.c_str(), seconds);
    };
  SymmetryResult result;
  try {
    result = DetectSymmetry(mesh, options);
  } catch (const Error& e) {
    // Name the file: "m.off: 3 non-manifold edges", "m.off: k: must be ...".
    throw Error(path, e.subject() == "mesh" ? e.problem() : e.what());
  }
  result.timings.insert(result.timings.begin(), {"load", t_load});
  // What clean-up changed is printed even with --quiet: it is about the input.
  for (const std::string& r : result.repairs)
    std::fprintf(stderr, "pcofm: %s: repaired: %s\n", path.c_str(), r.c_str());

  const bool ok = result.reliable;
  ReportInput input{path, mesh.num_vertices(), mesh.num_faces()};
  // Each file is written atomically; if one fails, those already written are
  // removed, so a failed run leaves no output behind.
  std::vector<std::string> written;
  try {
    if (!out_map.empty()) {
      SaveVertexMap(out_map, result.vertex_map);
      written.push_back(out_map);
    }
    if (!out_ply.empty()) {
      SaveMesh(out_ply, mesh, SymmetryColors(mesh.V, mesh.F, result.vertex_map));
      written.push_back(out_ply);
    }
    if (!out_pairs.empty()) {
      WriteFileAtomically(out_pairs, [&](std::ostream& os) {
        os << "# pcofm symmetric pairs: set source target (0-based vertex indices)\n";
        for (const auto& [a, b] : result.pairs.pairs) os << "P1 " << a << ' ' << b << '\n';
        for (int v : result.pairs.stationary) os << "P1 " << v << ' ' << v << '\n';
        for (const auto& q : result.voted_pairs) os << "P2 " << q.source << ' ' << q.target << '\n';
      });
      written.push_back(out_pairs);
    }
    for (const auto& [file, C] : {std::pair{&out_fmap, &result.C2}, {&out_fmap_c1, &result.C1}}) {
      if (file->empty()) continue;
      SaveFunctionalMap(*file, *C);
      written.push_back(*file);
    }
    // The total includes loading and writing.
    for (auto& s : result.timings)
      if (s.name == "total") s.seconds = elapsed();
    if (!report.empty())
      WriteFileAtomically(report, [&](std::ostream& os) {
        os << SymmetryReportJson(result, options, input) << '\n';
      });
    if (!save_problems.empty())
      for (const SolveRecord& s : result.solves)
        SaveProblem(*s.problem, save_problems + "/" + s.name, s.start.size() ? &s.start : nullptr);
  } catch (...) {
    for (const std::string& w : written) std::remove(w.c_str());
    throw;
  }
  if (!quiet) {
    for (const SolveRecord& s : result.solves) {
      const SolverResult& r = s.result;
      if (r.converged) continue;
      std::fprintf(stderr,
                   "pcofm: %s: warning: the %s solve (%s) did not converge: %s after %d "
                   "iterations, relative gradient %.1e; the map depends on that limit\n",
                   path.c_str(), s.name.c_str(), r.solver.c_str(), r.termination.c_str(),
                   r.iterations, r.gradient_norm);
    }
  }
  if (!quiet)
    std::fprintf(
        stderr, "pcofm: %s: path %s, |V| %zu, |P1| %zu, |P2| %zu, confidence %.2f, %.2f s total\n",
        path.c_str(), result.path.c_str(), result.invariant_set.points.size(),
        result.pairs.pairs.size(), result.voted_pairs.size(), result.confidence, elapsed());
  if (!ok) {
    std::fprintf(stderr, "pcofm: %s: no reliable symmetry found (confidence %.2f)\n", path.c_str(),
                 result.confidence);
    return kExitNoSymmetry;
  }
  return kExitOk;
}

PCOFM_REGISTER_COMMAND("detect", "find the intrinsic reflectional symmetry of a mesh", kUsage,
                       RunDetect);

}  // namespace
}  // namespace pcofm::cli
