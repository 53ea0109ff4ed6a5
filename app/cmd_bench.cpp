// pcofm bench: the TOSCA / SCAPE symmetry benchmarks with Kim et al.'s protocol.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "args.h"
#include "command.h"
#include "pcofm/error.h"
#include "pcofm/geometry/laplacian.h"
#include "pcofm/mesh/atomic_file.h"
#include "pcofm/mesh/mesh_io.h"
#include "pcofm/parallel.h"
#include "pcofm/symmetry/options.h"
#include "pcofm/symmetry/pipeline.h"
#include "pcofm/tools/benchmark.h"
#include "pcofm/tools/evaluation.h"

namespace pcofm::cli {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

const char kUsage[] =
    R"(usage: pcofm bench (--dataset tosca|scape --gt u|kim [--data-dir DIR] | --manifest FILE.csv)
                   [--methods LIST] [--jobs N] [--out DIR] [--shard I/N]
                   [--only NAMES] [--classes NAMES] [--resume]
                   [--gt-numbering auto|input|component]
                   [--options FILE] [--set NAME=VALUE]... [--quiet]
       pcofm bench --merge DIR... --out DIR

Runs the symmetry detector on every benchmark shape and scores the maps with
Kim et al.'s protocol: the geodesic error of a ground-truth point u is
d(T(u), u'); a shape's correspondence rate is the fraction of points with error
< eps = sqrt(area / (20 pi)); a shape passes with a rate above 0.75 (mesh rate).

  --data-dir DIR    benchmark data (default $PCOFM_DATA_DIR, else ../shared/data)
  --dataset NAME    tosca or scape
  --manifest FILE   any data set instead: a CSV with a header naming the columns
                    mesh, pairs and (optionally) class, one row per shape (its mesh,
                    its ground-truth pairs "u u'" per line, its class); paths
                    relative to FILE's directory. Shape names are the mesh stems.
                    (pairs numbered as --gt-numbering says)
  --gt NAME         u (the augmented benchmark, TOSCA without gorilla) or kim
  --methods LIST    comma-separated, default ours,ours-novote,paper,ls,ir:
                      ours         the default pipeline (docs/pipeline.md)
                      ours-novote  ours without the voting stage
                      paper        Algorithm 1 as published (union of the
                                   ambiguous maps, no per-pair WKS check, plain
                                   nearest-neighbour conversion, no ZoomOut,
                                   no orientation terms)
                      paper-novote paper without voting (Table 2, left)
                      ls, ir       paper with the LS / IR solvers (Table 1)
                      wen-yin      paper with the Wen-Yin solver
                    METHOD+NAME=VALUE+... adds option overrides, e.g.
                      ours+lambda=0.01+num_hypotheses=1
                    methods share each shape's basis and descriptors (a
                    method whose basis.*, hks.*, wks.*, agd.* or sdf.* differ
                    from the first method's prepares the shape again, timed
                    as own_prepare_seconds)
  --jobs N          shapes processed in parallel (default 1)
  --out DIR         results directory (default bench-<dataset>-<gt>)
  --shard I/N       only shapes i with i % N == I (0-based), for job arrays
  --only NAMES      comma-separated shape names; --classes: class names
  --resume          skip shapes whose result file exists in DIR/shapes
  --gt-numbering M  which vertex numbering the pairs files use: input (the
                    mesh file's), component (the largest connected component's
                    vertices, in file order, as in meshes cleaned of extra
                    pieces) or auto (default): component when the input reading
                    puts a ground-truth point on a vertex no face uses (TOSCA
                    Kim gorilla) and the file fits the component; else input
  --merge DIR...    join the shapes/ of several result directories into --out

Writes DIR/shapes/<name>.json per shape as it finishes, then DIR/results.json,
DIR/results.csv and DIR/summary.md. Draw the error curves with
  /usr/bin/python3 scripts/plot_bench.py DIR
)";

struct Method {
  std::string name;
  std::function<void(DetectOptions*)> apply;
};

// DetectOptions::Paper() on top of the user's options: the fields where the paper's
// configuration differs from the default are set, the others keep --options / --set.
void Paper(DetectOptions* o) {
  static const std::vector<std::pair<std::string, std::string>> differences = [] {
    std::vector<std::pair<std::string, std::string>> out;
    const DetectOptions ours, paper = DetectOptions::Paper();
    for (const auto& info : ListDetectOptions()) {
      const std::string v = GetDetectOption(paper, info.name);
      if (v != GetDetectOption(ours, info.name)) out.emplace_back(info.name, v);
    }
    return out;
  }();
  for (const auto& [name, value] : differences) SetDetectOption(o, name, value);
}

std::vector<Method> AllMethods() {
  return {
      {"ours", [](DetectOptions*) {}},
      {"ours-novote", [](DetectOptions* o) { o->use_voting = false; }},
      {"paper", Paper},
      {"paper-novote",
       [](DetectOptions* o) {
         Paper(o);
         o->use_voting = false;
       }},
      {"ls",
       [](DetectOptions* o) {
         Paper(o);
         o->solver.solver = SolverType::kLeastSquares;
       }},
      {"ir",
       [](DetectOptions* o) {
         Paper(o);
         o->solver.solver = SolverType::kIterativeRefinement;
       }},
      {"wen-yin",
       [](DetectOptions* o) {
         Paper(o);
         o->solver.solver = SolverType::kWenYin;
       }},
  };
}

std::vector<std::string> SplitList(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

std::string FormatTime(double s) {
  char buf[32];
  const int m = static_cast<int>(s) / 60;
  std::snprintf(buf, sizeof(buf), "%d:%02d", m, static_cast<int>(s) - 60 * m);
  return buf;
}

// The options PrepareShape reads (clean-up, basis, descriptors), as one string:
// methods that agree on it share the prepared shape.
std::string PreparationKey(const DetectOptions& o) {
  const json j = json::parse(DetectOptionsToJson(o, -1));
  json key = json::object();
  for (const char* group : {"clean", "basis", "hks", "wks", "agd", "sdf"}) key[group] = j.at(group);
  return key.dump();
}

// One shape: prepare once per distinct preparation (a method whose basis or
// descriptor options differ from the first method's gets its own), run every method,
// evaluate every map.
json RunShape(const BenchmarkShape& shape, const std::vector<Method>& methods,
              const DetectOptions& base, const std::string& numbering) {
  using Clock = std::chrono::steady_clock;
  json j;
  j["name"] = shape.name;
  j["class"] = shape.shape_class;
  const auto t0 = Clock::now();
  const Mesh mesh = LoadMesh(shape.mesh_path);
  const auto pairs = LoadVertexPairs(shape.pairs_path);
  const double load = std::chrono::duration<double>(Clock::now() - t0).count();
  j["vertices"] = mesh.num_vertices();
  j["faces"] = mesh.num_faces();
  j["load_seconds"] = load;
  auto t1 = Clock::now();
  // The shared preparation is the first method's (the others that agree with it on
  // the preparation options use it too).
  DetectOptions first = base;
  if (!methods.empty()) methods.front().apply(&first);
  PreparedShape prepared = PrepareShape(mesh, first);
  j["prepare_seconds"] = std::chrono::duration<double>(Clock::now() - t1).count();
  json prep = json::object();
  for (const auto& s : prepared.timings) prep[s.name] = s.seconds;
  j["prepare_stages"] = prep;

  // Errors are measured on the cleaned mesh (largest component). In the input
  // numbering eps comes from the whole input area and a ground-truth point outside
  // the component counts as a miss. In the component numbering (the ground truth
  // was made on the mesh without its extra pieces: Kim et al.'s gorilla, whose
  // points read in the input numbering include 4 vertices no face uses and 22 teeth
  // vertices of 36) index i is the component's i-th vertex in file order, and eps
  // comes from the component's area.
  const auto& c = prepared.cleaned;
  std::vector<char> has_face(static_cast<size_t>(mesh.num_vertices()), 0);
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) has_face[static_cast<size_t>(mesh.F(f, k))] = 1;
  bool any_faceless = false;
  int max_index = -1;
  for (const auto& [u, v] : pairs) {
    if (u < 0 || v < 0 || u >= mesh.num_vertices() || v >= mesh.num_vertices())
      throw Error(shape.pairs_path, "vertex index out of range for " + shape.mesh_path);
    any_faceless =
        any_faceless || !has_face[static_cast<size_t>(u)] || !has_face[static_cast<size_t>(v)];
    max_index = std::max({max_index, u, v});
  }
  // Kept input vertices, in file order (split copies of non-manifold vertices,
  // appended by CleanMesh after them, are not part of that numbering).
  std::vector<int> component_vertices;
  for (int v = 0; v < mesh.num_vertices(); ++v)
    if (c.old_to_new[static_cast<size_t>(v)] >= 0) component_vertices.push_back(v);
  const bool fits = max_index < static_cast<int>(component_vertices.size());
  const bool component = numbering == "component" || (numbering == "auto" && any_faceless && fits);
  if (component && !fits)
    throw Error(shape.pairs_path,
                "vertex index out of range for the largest component of " + shape.mesh_path);
  j["gt_numbering"] = component ? "component" : "input";
  std::vector<std::pair<int, int>> gt;
  std::vector<int> gt_index;
  for (size_t i = 0; i < pairs.size(); ++i) {
    int u = pairs[i].first, v = pairs[i].second;
    if (component)
      u = component_vertices[static_cast<size_t>(u)],
      v = component_vertices[static_cast<size_t>(v)];
    if (c.old_to_new[u] < 0 || c.old_to_new[v] < 0) continue;
    gt.emplace_back(c.old_to_new[u], c.old_to_new[v]);
    gt_index.push_back(static_cast<int>(i));
  }
  t1 = Clock::now();
  const double area = component ? SurfaceArea(c.mesh.V, c.mesh.F) : SurfaceArea(mesh.V, mesh.F);
  // The preparation's heat solver is built on the same mesh (moved and scaled to unit
  // area): the evaluator reuses its factorisation.
  const MapEvaluator evaluator = prepared.heat
                                     ? MapEvaluator(*prepared.heat, prepared.scale, gt, area)
                                     : MapEvaluator(c.mesh.V, c.mesh.F, gt, {}, area);
  j["evaluation_setup_seconds"] = std::chrono::duration<double>(Clock::now() - t1).count();
  j["eps"] = evaluator.eps();
  j["num_pairs"] = pairs.size();

  json results = json::object();
  const std::string base_key = PreparationKey(first);
  std::map<std::string, PreparedShape> other_preparations;
  for (const auto& m : methods) {
    json r;
    DetectOptions o = base;
    m.apply(&o);
    try {
      const PreparedShape* shape_prep = &prepared;
      const std::string key = PreparationKey(o);
      if (key != base_key) {
        if (json::parse(key).at("clean") != json::parse(base_key).at("clean"))
          throw Error(m.name,
                      "clean.* options must be the same for every method (the maps are "
                      "scored on one cleaned mesh)");
        auto it = other_preparations.find(key);
        if (it == other_preparations.end()) {
          const auto tp = Clock::now();
          it = other_preparations.emplace(key, PrepareShape(mesh, o)).first;
          json own = json::object();
          for (const auto& s : it->second.timings) own[s.name] = s.seconds;
          r["own_prepare_seconds"] = std::chrono::duration<double>(Clock::now() - tp).count();
          r["own_prepare_stages"] = own;
        }
        shape_prep = &it->second;
      }
      const auto tm = Clock::now();
      const SymmetryResult res = DetectSymmetry(*shape_prep, o);
      r["seconds"] = std::chrono::duration<double>(Clock::now() - tm).count();
      std::vector<int> T(c.mesh.V.rows());
      for (size_t v = 0; v < T.size(); ++v) {
        const int image = res.vertex_map[c.new_to_old[v]];
        T[v] = c.old_to_new[image] >= 0 ? c.old_to_new[image] : static_cast<int>(v);
      }
      const MapEvaluation ev = evaluator.Evaluate(T);
      std::vector<double> errors(pairs.size(), std::numeric_limits<double>::infinity());
      int good = 0;
      for (size_t i = 0; i < gt_index.size(); ++i) {
        errors[gt_index[i]] = ev.errors(static_cast<Eigen::Index>(i)) / ev.eps;
        if (errors[gt_index[i]] < 1.0) ++good;
      }
      double sum = 0, mx = 0;
      for (double e : errors) {
        sum += std::isfinite(e) ? e : 1e3;
        mx = std::max(mx, std::isfinite(e) ? e : 1e3);
      }
      r["rate"] = static_cast<double>(good) / static_cast<double>(pairs.size());
      r["mean_error"] = sum / static_cast<double>(pairs.size());
      r["max_error"] = mx;
      json e = json::array();
      for (double x : errors) e.push_back(std::isfinite(x) ? x : 1e3);
      r["errors"] = e;  // in units of eps
      json st = json::object();
      for (const auto& s : res.timings) st[s.name] = s.seconds;
      r["stages"] = st;
      r["confidence"] = res.confidence;
      // Its factors (map_verification.h), to calibrate the confidence on a data set.
      r["verification"] = {{"involution_rate", res.involution_rate},
                           {"distortion", res.distortion},
                           {"worst_distortion", res.worst_distortion},
                           {"orientation_reversal", res.orientation_reversal}};
      r["reliable"] = res.reliable;
      r["path"] = res.path;
      r["basis"] = {{"method", res.basis_method},
                    {"coarse_size", res.basis_coarse_size},
                    {"max_residual", res.basis_residual}};
      r["retried"] = res.retried;
      r["retry_kept"] = res.retry_kept;
      r["hypothesis"] = res.hypothesis;
      r["pairs_p1"] = res.pairs.pairs.size();
      r["voted_p2"] = res.voted_pairs.size();
      r["invariant_set"] = res.invariant_set.points.size();
      // How each Eq. 6 solve ended (a solve stopped at a limit shows here).
      json solves = json::object();
      for (const auto& s : res.solves) {
        const auto g = s.result.gradient_norm;
        solves[s.name] = {{"solver", s.result.solver},
                          {"converged", s.result.converged},
                          {"termination", s.result.termination},
                          {"gradient_norm", std::isfinite(g) ? json(g) : json()},
                          {"iterations", s.result.iterations},
                          {"seconds", s.result.seconds}};
      }
      r["solves"] = solves;
      r["failed"] = false;
    } catch (const std::exception& ex) {
      r["failed"] = true;
      r["error"] = ex.what();
      r["rate"] = 0.0;
      r["mean_error"] = 1e3;
      r["max_error"] = 1e3;
      r["errors"] = json::array();
    }
    results[m.name] = r;
  }
  j["methods"] = results;
  j["total_seconds"] = std::chrono::duration<double>(Clock::now() - t0).count();
  return j;
}

// Per class and overall: average rate and mesh rate, per method.
void WriteSummary(const fs::path& out, const std::vector<json>& shapes,
                  const std::vector<std::string>& method_names, const std::string& title) {
  std::map<std::string, std::map<std::string, std::vector<double>>> rates;  // method -> class
  std::map<std::string, std::vector<double>> seconds;
  std::vector<std::string> classes;
  for (const auto& s : shapes) {
    const std::string cls = s["class"];
    if (std::find(classes.begin(), classes.end(), cls) == classes.end()) classes.push_back(cls);
    for (const auto& m : method_names) {
      if (!s["methods"].contains(m)) continue;
      rates[m][cls].push_back(s["methods"][m]["rate"].get<double>());
      if (s["methods"][m].contains("seconds"))
        seconds[m].push_back(s["methods"][m]["seconds"].get<double>() +
                             s["prepare_seconds"].get<double>());
    }
  }
  std::ostringstream md;
  md << "# " << title << "\n\n";
  md << "Average correspondence rate (%) and mesh rate (shapes with rate > 75%), per class.\n\n";
  md << "| class |";
  for (const auto& m : method_names) md << " " << m << " |";
  md << "\n|---|";
  for (size_t i = 0; i < method_names.size(); ++i) md << "---|";
  md << "\n";
  auto cell = [](const std::vector<double>& r) {
    if (r.empty()) return std::string("-");
    double sum = 0;
    int pass = 0;
    for (double x : r) {
      sum += x;
      if (x > 0.75) ++pass;
    }
    char buf[64];
    std::snprintf(buf, sizeof(buf), "%.1f (%d/%zu)", 100.0 * sum / r.size(), pass, r.size());
    return std::string(buf);
  };
  for (const auto& cls : classes) {
    md << "| " << cls << " |";
    for (const auto& m : method_names) md << " " << cell(rates[m][cls]) << " |";
    md << "\n";
  }
  md << "| **all** |";
  for (const auto& m : method_names) {
    std::vector<double> all;
    for (const auto& [cls, r] : rates[m]) all.insert(all.end(), r.begin(), r.end());
    md << " **" << cell(all) << "** |";
  }
  md << "\n\nSeconds per shape (preparation + method), median / total:\n\n";
  for (const auto& m : method_names) {
    auto v = seconds[m];
    if (v.empty()) continue;
    std::sort(v.begin(), v.end());
    double total = 0;
    for (double x : v) total += x;
    char buf[128];
    std::snprintf(buf, sizeof(buf), "- %s: %.2f s median, %.1f s total over %zu shapes\n",
                  m.c_str(), v[v.size() / 2], total, v.size());
    md << buf;
  }
  WriteFileAtomically((out / "summary.md").string(), [&](std::ostream& os) { os << md.str(); });

  std::ostringstream csv;
  csv << "shape,class,vertices,method,rate,mean_error,max_error,seconds,prepare_seconds,confidence,"
         "path,failed\n";
  for (const auto& s : shapes)
    for (const auto& m : method_names) {
      if (!s["methods"].contains(m)) continue;
      const auto& r = s["methods"][m];
      csv << s["name"].get<std::string>() << ',' << s["class"].get<std::string>() << ','
          << s["vertices"] << ',' << m << ',' << r["rate"] << ',' << r["mean_error"] << ','
          << r["max_error"] << ',' << r.value("seconds", 0.0) << ',' << s["prepare_seconds"] << ','
          << r.value("confidence", 0.0) << ',' << r.value("path", std::string()) << ','
          << (r["failed"].get<bool>() ? 1 : 0) << '\n';
    }
  WriteFileAtomically((out / "results.csv").string(), [&](std::ostream& os) { os << csv.str(); });
  json all;
  all["title"] = title;
  all["methods"] = method_names;
  all["shapes"] = shapes;
  WriteFileAtomically((out / "results.json").string(),
                      [&](std::ostream& os) { os << all.dump(1); });
}

std::vector<json> ReadShapeResults(const fs::path& dir) {
  std::vector<json> out;
  std::error_code ec;
  if (!fs::is_directory(dir / "shapes", ec)) throw Error(dir.string(), "has no shapes/ directory");
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir / "shapes", ec))
    if (e.path().extension() == ".json") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  for (const auto& f : files) {
    try {
      out.push_back(json::parse(ReadFileToString(f.string())));
    } catch (const json::exception& e) {
      throw Error(f.string(), std::string("invalid JSON: ") + e.what());
    }
  }
  return out;
}

int RunBench(const std::vector<std::string>& args) {
  ArgParser p("bench", args);
  const bool quiet = p.Flag("--quiet");
  const bool resume = p.Flag("--resume");
  const auto merge = p.Values("--merge");
  const char* env = std::getenv("PCOFM_DATA_DIR");
  const std::string data_dir = p.Value("--data-dir", env ? env : "../shared/data");
  const std::string manifest = p.Value("--manifest", "");
  const std::string dataset = p.Value("--dataset", "");
  const std::string gt = p.Value("--gt", "");
  const std::string methods_arg = p.Value("--methods", "ours,ours-novote,paper,ls,ir");
  const int jobs = p.Int("--jobs", 1);
  std::string out = p.Value("--out", "");
  const std::string shard = p.Value("--shard", "");
  const auto only = SplitList(p.Value("--only", ""));
  const auto classes = SplitList(p.Value("--classes", ""));
  const std::string options_file = p.Value("--options", "");
  const std::string numbering = p.Value("--gt-numbering", "auto");
  if (numbering != "auto" && numbering != "input" && numbering != "component")
    throw Error("--gt-numbering", "expected auto, input or component, got '" + numbering + "'");
  const auto sets = p.Values("--set");
  std::vector<std::string> extra_merge = p.Positional(0, 1000, "");
  p.Finish();

  std::vector<Method> methods;
  for (const auto& spec : SplitList(methods_arg)) {
    // "base+name=value+...": a method with option overrides.
    std::vector<std::string> parts;
    std::stringstream ss(spec);
    for (std::string part; std::getline(ss, part, '+');) parts.push_back(part);
    static const std::vector<Method> all_methods = AllMethods();
    const Method* base_method = nullptr;
    for (const auto& m : all_methods)
      if (m.name == parts[0]) base_method = &m;
    if (base_method == nullptr) throw Error("--methods", "unknown method '" + parts[0] + "'");
    std::vector<std::pair<std::string, std::string>> overrides;
    for (size_t i = 1; i < parts.size(); ++i) {
      const auto eq = parts[i].find('=');
      if (eq == std::string::npos)
        throw Error("--methods", "expected NAME=VALUE in '" + spec + "', got '" + parts[i] + "'");
      overrides.emplace_back(parts[i].substr(0, eq), parts[i].substr(eq + 1));
      DetectOptions check;
      SetDetectOption(&check, overrides.back().first, overrides.back().second);
    }
    auto apply = base_method->apply;
    methods.push_back({spec, [apply, overrides](DetectOptions* o) {
                         apply(o);
                         for (const auto& [k, v] : overrides) SetDetectOption(o, k, v);
                       }});
  }
  if (methods.empty()) throw Error("--methods", "no method given");
  std::vector<std::string> method_names;
  for (const auto& m : methods) method_names.push_back(m.name);

  if (!merge.empty()) {
    if (out.empty()) throw Error("--out", "is required with --merge");
    std::vector<std::string> dirs = merge;
    dirs.insert(dirs.end(), extra_merge.begin(), extra_merge.end());
    std::vector<json> shapes;
    std::vector<std::string> names;
    for (const auto& d : dirs)
      for (auto& s : ReadShapeResults(d)) {
        const std::string name = s["name"];
        if (std::find(names.begin(), names.end(), name) != names.end()) continue;
        names.push_back(name);
        shapes.push_back(std::move(s));
      }
    fs::create_directories(fs::path(out) / "shapes");
    for (const auto& s : shapes)
      WriteFileAtomically(
          (fs::path(out) / "shapes" / (s["name"].get<std::string>() + ".json")).string(),
          [&](std::ostream& os) { os << s.dump(1); });
    // Methods present in the merged results, in the order first seen.
    std::vector<std::string> present;
    for (const auto& s : shapes)
      for (auto it = s["methods"].begin(); it != s["methods"].end(); ++it)
        if (std::find(present.begin(), present.end(), it.key()) == present.end())
          present.push_back(it.key());
    WriteSummary(out, shapes, present,
                 "pcofm bench (merged from " + std::to_string(dirs.size()) + " runs)");
    std::cout << "merged " << shapes.size() << " shapes into " << out << "\n";
    return kExitOk;
  }
  if (!extra_merge.empty()) throw UsageError("bench: unexpected argument '" + extra_merge[0] + "'");
  if (!manifest.empty() && (!dataset.empty() || !gt.empty()))
    throw UsageError("bench: --manifest replaces --dataset and --gt");
  if (manifest.empty() && (dataset.empty() || gt.empty()))
    throw UsageError("bench: --dataset and --gt (or --manifest FILE) are required");
  if (jobs < 1 || jobs > 64) throw Error("--jobs", "must be between 1 and 64");
  int shard_i = 0, shard_n = 1;
  if (!shard.empty()) {
    if (std::sscanf(shard.c_str(), "%d/%d", &shard_i, &shard_n) != 2 || shard_n < 1 ||
        shard_i < 0 || shard_i >= shard_n)
      throw Error("--shard", "expected I/N with 0 <= I < N, got '" + shard + "'");
  }
  if (out.empty()) out = manifest.empty() ? "bench-" + dataset + "-" + gt : "bench-manifest";

  DetectOptions base = ReadDetectOptions(options_file, sets);
  if (jobs > 1) base.num_threads = 1;  // the jobs use the cores

  std::vector<BenchmarkShape> all = manifest.empty() ? ListBenchmarkShapes(data_dir, dataset, gt)
                                                     : ReadBenchmarkManifest(manifest);
  std::vector<BenchmarkShape> shapes;
  for (size_t i = 0; i < all.size(); ++i) {
    if (static_cast<int>(i % shard_n) != shard_i) continue;
    const auto& s = all[i];
    if (!only.empty() && std::find(only.begin(), only.end(), s.name) == only.end()) continue;
    if (!classes.empty() &&
        std::find(classes.begin(), classes.end(), s.shape_class) == classes.end())
      continue;
    shapes.push_back(s);
  }
  if (shapes.empty()) throw Error("bench", "no shape selected");
  const fs::path outdir(out);
  std::error_code ec;
  fs::create_directories(outdir / "shapes", ec);
  if (ec) throw Error(out, "cannot create directory: " + ec.message());

  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  std::mutex mu;
  size_t done = 0;
  double work_seconds = 0;
  std::vector<json> results(shapes.size());
  std::vector<std::string> failures;
  auto worker = [&](int item) {
    const size_t i = static_cast<size_t>(item);
    const auto& s = shapes[i];
    const fs::path file = outdir / "shapes" / (s.name + ".json");
    json j;
    bool cached = false;
    if (resume && fs::exists(file)) {
      try {
        j = json::parse(ReadFileToString(file.string()));
        cached = true;
      } catch (const std::exception&) {
      }
    }
    if (!cached) {
      try {
        j = RunShape(s, methods, base, numbering);
      } catch (const std::exception& e) {
        std::lock_guard<std::mutex> lock(mu);
        failures.push_back(s.name + ": " + e.what());
        j["name"] = s.name;
        j["class"] = s.shape_class;
        j["vertices"] = 0;
        j["prepare_seconds"] = 0.0;
        j["error"] = e.what();
        json m = json::object();
        for (const auto& name : method_names)
          m[name] = {{"rate", 0.0},
                     {"mean_error", 1e3},
                     {"max_error", 1e3},
                     {"failed", true},
                     {"errors", json::array()}};
        j["methods"] = m;
      }
      WriteFileAtomically(file.string(), [&](std::ostream& os) { os << j.dump(1); });
    }
    std::lock_guard<std::mutex> lock(mu);
    results[i] = j;
    ++done;
    work_seconds += j.value("total_seconds", 0.0);
    if (!quiet) {
      const double el = std::chrono::duration<double>(Clock::now() - t0).count();
      const double eta = el / done * (shapes.size() - done);
      std::fprintf(stderr, "[%3zu/%zu] %-12s", done, shapes.size(), s.name.c_str());
      for (const auto& name : method_names)
        if (j["methods"].contains(name))
          std::fprintf(stderr, " %s %.3f", name.c_str(), j["methods"][name]["rate"].get<double>());
      std::fprintf(stderr, "  (%.1f s)  elapsed %s  eta %s\n", j.value("total_seconds", 0.0),
                   FormatTime(el).c_str(), FormatTime(eta).c_str());
    }
  };
  ParallelFor(static_cast<int>(shapes.size()), worker, jobs);

  // The summary covers every shape result in the directory (earlier shards too).
  std::vector<json> everything = ReadShapeResults(outdir);
  const std::string title = manifest.empty() ? "pcofm bench: " + dataset + ", ground truth " + gt
                                             : "pcofm bench: manifest " + manifest;
  WriteSummary(outdir, everything, method_names, title);
  const double el = std::chrono::duration<double>(Clock::now() - t0).count();
  std::fprintf(stderr, "pcofm: %zu shapes in %s (%d jobs); results in %s\n", shapes.size(),
               FormatTime(el).c_str(), jobs, out.c_str());
  for (const auto& f : failures) std::fprintf(stderr, "pcofm: failed: %s\n", f.c_str());
  std::cout << ReadFileToString((outdir / "summary.md").string());
  return kExitOk;
}

PCOFM_REGISTER_COMMAND("bench", "run the TOSCA/SCAPE symmetry benchmarks", kUsage, RunBench);

}  // namespace
}  // namespace pcofm::cli
