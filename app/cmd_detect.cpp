// pcofm detect MESH: the whole pipeline, with its outputs; several meshes with --out-dir.
#include <algorithm>
#include <atomic>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "args.h"
#include "command.h"
#include "pcofm/error.h"
#include "pcofm/fmap/problem_io.h"
#include "pcofm/mesh/atomic_file.h"
#include "pcofm/mesh/mesh_io.h"
#include "pcofm/mesh/npy.h"
#include "pcofm/parallel.h"
#include "pcofm/symmetry/constraints.h"
#include "pcofm/symmetry/options.h"
#include "pcofm/symmetry/pipeline.h"
#include "pcofm/tools/evaluation.h"
#include "pcofm/tools/report.h"
#include "pcofm/tools/visualization.h"

namespace pcofm::cli {
namespace {

const char kUsage[] =
    R"(usage: pcofm detect MESH [--out-map FILE] [--out-ply FILE] [--out-pairs FILE]
                    [--out-fmap FILE] [--out-fmap-c1 FILE] [--report FILE.json]
                    [--max-symmetries N] [--out-map-all DIR]
                    [--save-problems DIR] [--solver NAME] [--no-voting] [--k N]
                    [--options FILE] [--set NAME=VALUE]... [--quiet]
       pcofm detect MESH|DIR... [--list FILE] --out-dir DIR [--jobs N] [--ply]
                    [--force] [options as above]

Finds the global intrinsic reflectional symmetry of MESH (.off, .obj, .ply,
.stl, optionally .xz-compressed; "-" reads standard input with --format).

outputs (each written atomically; none is written if the run fails):
  --out-map FILE     one line per vertex: the 0-based index of its mirror vertex
  --out-map-all DIR  every symmetry found (--max-symmetries), most confident
                     first: DIR/symmetry_0.map (= --out-map), DIR/symmetry_1.map, ...
  --out-ply FILE     the mesh coloured by the map: a vertex and its image share a
                     hue, the two halves differ in lightness (MeshLab shows it).
                     A .ply also gets per-vertex float properties: quality and
                     pair_distance = |x_v - x_T(v)| (MeshLab: Render > Color > Per
                     Vertex Quality), and region (the reliable region pair of
                     step 1.3 a vertex lies in, -1 outside; only when clean-up
                     changed nothing)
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
                     gradient_norm, iterations, seconds); with --max-symmetries,
                     "symmetries": per map its rank, source, confidence, reliable,
                     involution_rate, distortion, worst_distortion,
                     orientation_reversal, pairs_p1
  --save-problems DIR  every Eq. 6 instance the run solved, as DIR/c1, DIR/c2
                     (problem_io.h; re-solve with pcofm compare-solvers DIR/c1)
batch (several meshes, a directory of meshes, or --list; needs --out-dir):
  --out-dir DIR      writes DIR/<stem>.map and DIR/<stem>.json (the report) per
                     mesh, DIR/<stem>.ply with --ply, and DIR/summary.csv: one
                     row per mesh (mesh, status, exit, confidence, seconds, error),
                     in input order. A mesh that fails gets its error in the
                     summary and no outputs; the others still run
  --list FILE        more inputs, one path per line (blank lines and # comments
                     skipped; relative paths are relative to FILE's directory)
  --jobs N           meshes processed at once (default 1; each uses --threads)
  --force            redo meshes whose .map and .json are already in DIR
                     (without it they are skipped, "skipped" in the summary)
  --ply              also the coloured mesh, DIR/<stem>.ply
  exit status: 0 all found; 3 none failed but some have no reliable symmetry;
  1 some failed (their errors are in the summary and on stderr)
options:
  --max-symmetries N up to N distinct intrinsic reflections (a table has two, a
                     vase infinitely many), most confident first; the first is
                     the one --out-map, --out-ply etc. write and the exit status
                     follows. Costs one run of steps 1.3-3.1 per candidate
                     (default 1: the one answer)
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
  --quiet            no progress on stderr (what clean-up repaired and what the
                     input lacked are still printed, one line each: "pcofm: MESH:
                     repaired: ...", "pcofm: MESH: warning: ..."), and no
                     warning when a solve stops at its iteration or time limit

exit status: 0 symmetry found; 3 no reliable symmetry found (confidence below
min_confidence, 0.7 unless --set min_confidence=X; the outputs are still
written, but do not trust the map); 1 bad input or option (one line on stderr,
no output written); 2 usage.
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

// For a .ply output: per-vertex "quality" and "pair_distance" (|x_v - x_T(v)|, input
// units: 0 on the symmetry's fixed set, largest at the extremities) and "region": the
// index of the reliable region pair a vertex lies in (step 1.3), -1 outside all.
SaveOptions PlyScalars(const std::string& path, const Mesh& mesh, const SymmetryResult& r) {
  SaveOptions o;
  if (FormatFromPath(path) != MeshFormat::kPly) return o;
  const int n = mesh.num_vertices();
  Eigen::VectorXd pair = Eigen::VectorXd::Zero(n);
  for (int v = 0; v < n && v < static_cast<int>(r.vertex_map.size()); ++v) {
    const int t = r.vertex_map[static_cast<size_t>(v)];
    if (t >= 0 && t < n) pair(v) = (mesh.V.row(v) - mesh.V.row(t)).norm();
  }
  o.vertex_scalars = {{"quality", pair}, {"pair_distance", pair}};
  if (static_cast<int>(r.region_of_vertex.size()) == n) {
    Eigen::VectorXd region(n);
    for (int v = 0; v < n; ++v) region(v) = r.region_of_vertex[static_cast<size_t>(v)];
    o.vertex_scalars.emplace_back("region", region);
  }
  return o;
}

// Where one run writes; an empty path is not written.
struct Outputs {
  std::string map, ply, pairs, fmap, fmap_c1, report, save_problems, map_all;
};

// --out-map-all DIR must be a writable directory, or one that can be made (made when the
// maps are written, so a failed run leaves nothing behind).
void CheckOutputDirectory(const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::path p(dir);
  while (!p.empty() && !fs::exists(p, ec)) p = p.parent_path();
  if (p.empty()) p = ".";
  if (!fs::is_directory(p, ec)) throw Error(dir, "'" + p.string() + "' is not a directory");
  CheckOutputPath((p / "symmetry_0.map").string());
}

struct OneResult {
  int exit = kExitOk;
  double confidence = 0;
  double seconds = 0;
};

// One mesh: load, detect, write the outputs. Each file is written atomically; if one
// fails, those already written are removed, so a failed run leaves no output behind.
// progress: stage lines on stderr; quiet: no closing lines (repairs are still printed).
OneResult DetectOne(const std::string& path, const LoadOptions& load, DetectOptions options,
                    const Outputs& out, bool progress, bool quiet) {
  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  const Mesh mesh = LoadMesh(path, load);
  const double t_load = elapsed();
  if (progress)
    std::fprintf(stderr, "pcofm: %s: %d vertices, %d faces (load %.2f s)\n", path.c_str(),
                 mesh.num_vertices(), mesh.num_faces(), t_load);
  if (progress)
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
  options.progress = nullptr;
  result.timings.insert(result.timings.begin(), {"load", t_load});
  // What clean-up changed is printed even with --quiet: it is about the input.
  for (const std::string& r : result.repairs)
    std::fprintf(stderr, "pcofm: %s: repaired: %s\n", path.c_str(), r.c_str());
  for (const std::string& w : result.warnings)
    std::fprintf(stderr, "pcofm: %s: warning: %s\n", path.c_str(), w.c_str());

  ReportInput input{path, mesh.num_vertices(), mesh.num_faces()};
  std::vector<std::string> written;
  try {
    if (!out.map.empty()) {
      SaveVertexMap(out.map, result.vertex_map);
      written.push_back(out.map);
    }
    if (!out.map_all.empty()) {
      std::error_code ec;
      std::filesystem::create_directories(out.map_all, ec);
      if (ec) throw Error(out.map_all, "cannot create the directory: " + ec.message());
      std::vector<const std::vector<int>*> maps;
      for (const FoundSymmetry& f : result.symmetries) maps.push_back(&f.vertex_map);
      if (maps.empty()) maps.push_back(&result.vertex_map);
      for (size_t i = 0; i < maps.size(); ++i) {
        const std::string file = out.map_all + "/symmetry_" + std::to_string(i) + ".map";
        SaveVertexMap(file, *maps[i]);
        written.push_back(file);
      }
    }
    if (!out.ply.empty()) {
      SaveMesh(out.ply, mesh, SymmetryColors(mesh.V, mesh.F, result.vertex_map),
               PlyScalars(out.ply, mesh, result));
      written.push_back(out.ply);
    }
    if (!out.pairs.empty()) {
      WriteFileAtomically(out.pairs, [&](std::ostream& os) {
        os << "# pcofm symmetric pairs: set source target (0-based vertex indices)\n";
        for (const auto& [a, b] : result.pairs.pairs) os << "P1 " << a << ' ' << b << '\n';
        for (int v : result.pairs.stationary) os << "P1 " << v << ' ' << v << '\n';
        for (const auto& q : result.voted_pairs) os << "P2 " << q.source << ' ' << q.target << '\n';
      });
      written.push_back(out.pairs);
    }
    for (const auto& [file, C] : {std::pair{&out.fmap, &result.C2}, {&out.fmap_c1, &result.C1}}) {
      if (file->empty()) continue;
      SaveFunctionalMap(*file, *C);
      written.push_back(*file);
    }
    // The total includes loading and writing.
    for (auto& s : result.timings)
      if (s.name == "total") s.seconds = elapsed();
    if (!out.report.empty()) {
      WriteFileAtomically(out.report, [&](std::ostream& os) {
        os << SymmetryReportJson(result, options, input) << '\n';
      });
      written.push_back(out.report);
    }
    if (!out.save_problems.empty())
      for (const SolveRecord& s : result.solves)
        SaveProblem(*s.problem, out.save_problems + "/" + s.name,
                    s.start.size() ? &s.start : nullptr);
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
  if (progress)
    std::fprintf(
        stderr, "pcofm: %s: path %s, |V| %zu, |P1| %zu, |P2| %zu, confidence %.2f, %.2f s total\n",
        path.c_str(), result.path.c_str(), result.invariant_set.points.size(),
        result.pairs.pairs.size(), result.voted_pairs.size(), result.confidence, elapsed());
  OneResult one;
  one.confidence = result.confidence;
  one.seconds = elapsed();
  one.exit = result.reliable ? kExitOk : kExitNoSymmetry;
  return one;
}

// ---- batch mode ------------------------------------------------------------------

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool EndsWith(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// The file name without directories, ".xz" and the mesh extension.
std::string Stem(const std::string& path) {
  std::string name = std::filesystem::path(path).filename().string();
  if (EndsWith(Lower(name), ".xz")) name.resize(name.size() - 3);
  const auto dot = name.rfind('.');
  return dot == std::string::npos || dot == 0 ? name : name.substr(0, dot);
}

bool IsMeshName(const std::string& path) {
  std::string name = Lower(std::filesystem::path(path).filename().string());
  if (EndsWith(name, ".xz")) name.resize(name.size() - 3);
  for (const char* ext : {".off", ".obj", ".ply", ".stl"})
    if (EndsWith(name, ext)) return true;
  return false;
}

// Positional inputs (files, or directories: their mesh files, sorted) and the lines
// of --list, in order.
std::vector<std::string> ExpandInputs(const std::vector<std::string>& positional,
                                      const std::string& list_file) {
  namespace fs = std::filesystem;
  std::vector<std::string> inputs;
  for (const std::string& p : positional) {
    std::error_code ec;
    if (p != "-" && fs::is_directory(p, ec)) {
      std::vector<std::string> found;
      std::error_code entry;  // an entry that cannot be stat'ed is not a mesh
      for (const auto& e : fs::directory_iterator(p, ec))
        if (e.is_regular_file(entry) && IsMeshName(e.path().string()))
          found.push_back(e.path().string());
      if (ec) throw Error(p, "cannot list the directory: " + ec.message());
      if (found.empty()) throw Error(p, "no mesh files (.off, .obj, .ply, .stl, optionally .xz)");
      std::sort(found.begin(), found.end());
      inputs.insert(inputs.end(), found.begin(), found.end());
    } else {
      inputs.push_back(p);
    }
  }
  if (!list_file.empty()) {
    std::ifstream in(list_file);
    if (!in) throw Error(list_file, "cannot open the list");
    const fs::path base = fs::path(list_file).parent_path();
    for (std::string line; std::getline(in, line);) {
      const auto first = line.find_first_not_of(" \t\r");
      if (first == std::string::npos || line[first] == '#') continue;
      const auto last = line.find_last_not_of(" \t\r");
      const std::string entry = line.substr(first, last - first + 1);
      inputs.push_back(fs::path(entry).is_absolute() || base.empty() ? entry
                                                                     : (base / entry).string());
    }
  }
  return inputs;
}

std::string CsvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) {
    if (c == '"') q += '"';
    q += c == '\n' ? ' ' : c;
  }
  return q + "\"";
}

struct BatchRow {
  std::string mesh, status = "error", error;
  int exit = kExitBadInput;
  double confidence = std::numeric_limits<double>::quiet_NaN(), seconds = 0;
};

// A finished earlier run: its .map and a report that parses (confidence, reliable).
bool ReadFinished(const std::string& map, const std::string& report, BatchRow* row) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(map, ec) || !std::filesystem::is_regular_file(report, ec))
    return false;
  try {
    std::ifstream in(report);
    const nlohmann::json j = nlohmann::json::parse(in);
    row->confidence = j.at("confidence").get<double>();
    row->exit = j.at("reliable").get<bool>() ? kExitOk : kExitNoSymmetry;
    return true;
  } catch (const std::exception&) {
    return false;  // unreadable: run it again
  }
}

int RunBatch(const std::vector<std::string>& inputs, const LoadOptions& load,
             const DetectOptions& options, const std::string& out_dir, int jobs, bool force,
             bool ply, bool quiet) {
  namespace fs = std::filesystem;
  if (inputs.empty()) throw Error("detect", "no meshes to process");
  std::map<std::string, std::string> by_stem;
  for (const std::string& in : inputs) {
    if (in == "-") throw Error("-", "standard input cannot be one of several meshes");
    const auto [it, fresh] = by_stem.emplace(Stem(in), in);
    if (!fresh)
      throw Error(in, "has the same name as " + it->second + " (outputs " + out_dir + "/" +
                          it->first + ".* would collide)");
  }
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec || !fs::is_directory(out_dir)) throw Error(out_dir, "cannot create the directory");
  const std::string summary = (fs::path(out_dir) / "summary.csv").string();
  CheckOutputPath(summary);

  std::vector<BatchRow> rows(inputs.size());
  std::mutex print;
  size_t finished = 0;
  auto work = [&](int item) {
    const size_t i = static_cast<size_t>(item);
    BatchRow& row = rows[i];
    row.mesh = inputs[i];
    const std::string base = (fs::path(out_dir) / Stem(inputs[i])).string();
    Outputs out;
    out.map = base + ".map";
    out.report = base + ".json";
    if (ply) out.ply = base + ".ply";
    const auto t0 = std::chrono::steady_clock::now();
    std::error_code own;  // per thread: the shared ec is not
    if (!force && ReadFinished(out.map, out.report, &row) &&
        (!ply || fs::is_regular_file(out.ply, own))) {
      row.status = "skipped";
    } else {
      try {
        const OneResult r = DetectOne(inputs[i], load, options, out, false, quiet);
        row.exit = r.exit;
        row.confidence = r.confidence;
        row.status = r.exit == kExitOk ? "ok" : "no_symmetry";
      } catch (const Error& e) {
        row.error = e.what();
      } catch (const std::bad_alloc&) {
        row.error = inputs[i] + ": out of memory";
      } catch (const std::exception& e) {
        row.error = inputs[i] + ": " + e.what();
      }
    }
    row.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::lock_guard<std::mutex> lock(print);
    ++finished;
    if (!row.error.empty()) {
      std::fprintf(stderr, "pcofm: %s\n", row.error.c_str());
    } else if (!quiet) {
      std::fprintf(stderr, "pcofm: [%zu/%zu] %s: %s, confidence %.2f, %.2f s\n", finished,
                   inputs.size(), inputs[i].c_str(), row.status.c_str(), row.confidence,
                   row.seconds);
    }
  };
  const int n_threads = std::max(1, std::min<int>(jobs, static_cast<int>(inputs.size())));
  ParallelFor(static_cast<int>(inputs.size()), work, n_threads);

  int status = kExitOk, failed = 0, unreliable = 0;
  for (const BatchRow& r : rows) {
    if (r.exit == kExitBadInput) ++failed;
    if (r.exit == kExitNoSymmetry) ++unreliable;
  }
  if (failed) {
    status = kExitBadInput;
  } else if (unreliable) {
    status = kExitNoSymmetry;
  }
  WriteFileAtomically(summary, [&](std::ostream& os) {
    os << "mesh,status,exit,confidence,seconds,error\n";
    for (const BatchRow& r : rows) {
      char conf[32] = "", secs[32];
      if (!std::isnan(r.confidence)) std::snprintf(conf, sizeof conf, "%.4f", r.confidence);
      std::snprintf(secs, sizeof secs, "%.3f", r.seconds);
      os << CsvField(r.mesh) << ',' << r.status << ',' << r.exit << ',' << conf << ',' << secs;
      os << ',' << CsvField(r.error) << '\n';
    }
  });
  if (!quiet)
    std::fprintf(stderr,
                 "pcofm: %zu meshes: %zu ok or skipped, %d without a reliable symmetry, "
                 "%d failed; %s\n",
                 inputs.size(), inputs.size() - failed - unreliable, unreliable, failed,
                 summary.c_str());
  return status;
}

int RunDetect(const std::vector<std::string>& args) {
  ArgParser p("detect", args);
  const bool quiet = p.Flag("--quiet");
  const bool list = p.Flag("--list-options");
  const bool print = p.Flag("--print-options");
  Outputs out;
  out.map = p.Value("--out-map", "");
  out.ply = p.Value("--out-ply", "");
  out.pairs = p.Value("--out-pairs", "");
  out.fmap = p.Value("--out-fmap", "");
  out.fmap_c1 = p.Value("--out-fmap-c1", "");
  out.report = p.Value("--report", "");
  out.save_problems = p.Value("--save-problems", "");
  out.map_all = p.Value("--out-map-all", "");
  const bool has_max_symmetries = p.Has("--max-symmetries");
  const int max_symmetries = p.Int("--max-symmetries", 1);
  const std::string out_dir = p.Value("--out-dir", "");
  const std::string list_file = p.Value("--list", "");
  const bool has_jobs = p.Has("--jobs");
  const int jobs = p.Int("--jobs", 1);
  const bool force = p.Flag("--force");
  const bool ply = p.Flag("--ply");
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
    for (const auto& o : ListDetectOptions()) {
      const std::string range = o.range.empty() || o.range == "any" ? "" : " (" + o.range + ")";
      std::printf("%-36s %-10s %-12s %s%s\n", o.name.c_str(), o.type.c_str(),
                  o.default_value.c_str(), o.description.c_str(), range.c_str());
    }
    return kExitOk;
  }
  const bool batch_inputs = !list_file.empty();
  std::vector<std::string> pos =
      p.Positional(print || batch_inputs ? 0 : 1, std::numeric_limits<size_t>::max(), "MESH");
  p.Finish();
  const bool batch = !out_dir.empty() || batch_inputs || pos.size() > 1;

  DetectOptions options = ReadDetectOptions(options_file, sets);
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
  if (has_max_symmetries) {
    if (max_symmetries < 1 || max_symmetries > 16)
      throw Error("--max-symmetries", "must be in [1, 16], got " + std::to_string(max_symmetries));
    options.max_symmetries = max_symmetries;
  }
  CheckDetectOptions(options);  // one line naming the bad field, before any work
  if (print) {
    std::cout << DetectOptionsToJson(options) << "\n";
    return kExitOk;
  }
  LoadOptions load;
  if (!format.empty()) {
    load.format = FormatFromName(format);
    if (load.format == MeshFormat::kAuto)
      throw Error("--format", "expected off, obj, ply or stl, got '" + format + "'");
  }

  if (batch) {
    if (out_dir.empty()) throw UsageError("detect: several meshes need --out-dir DIR");
    for (const auto& [flag, value] : {std::pair{"--out-map", &out.map},
                                      {"--out-ply", &out.ply},
                                      {"--out-pairs", &out.pairs},
                                      {"--out-fmap", &out.fmap},
                                      {"--out-fmap-c1", &out.fmap_c1},
                                      {"--report", &out.report},
                                      {"--save-problems", &out.save_problems},
                                      {"--out-map-all", &out.map_all}})
      if (!value->empty())
        throw UsageError(std::string("detect: ") + flag +
                         " names one file; with --out-dir every mesh gets DIR/<stem>.*");
    if (has_jobs && jobs < 1) throw Error("--jobs", "must be at least 1");
    return RunBatch(ExpandInputs(pos, list_file), load, options, out_dir, jobs, force, ply, quiet);
  }
  for (const auto& [flag, given] :
       {std::pair{"--jobs", has_jobs}, {"--force", force}, {"--ply", ply}})
    if (given) throw UsageError(std::string("detect: ") + flag + " needs --out-dir DIR");

  // A bad output path fails now, not after the work.
  for (const std::string* o :
       {&out.map, &out.ply, &out.pairs, &out.fmap, &out.fmap_c1, &out.report})
    if (!o->empty()) CheckOutputPath(*o);
  if (!out.map_all.empty()) CheckOutputDirectory(out.map_all);
  const std::string& path = pos[0];
  const OneResult r = DetectOne(path, load, options, out, !quiet, quiet);
  if (r.exit == kExitNoSymmetry)
    std::fprintf(stderr, "pcofm: %s: no reliable symmetry found (confidence %.2f)\n", path.c_str(),
                 r.confidence);
  return r.exit;
}

PCOFM_REGISTER_COMMAND("detect", "find the intrinsic reflectional symmetry of a mesh", kUsage,
                       RunDetect);

}  // namespace
}  // namespace pcofm::cli
