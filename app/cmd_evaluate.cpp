// pcofm evaluate MESH --map FILE (--pairs FILE | --truth FILE): score a map.
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "args.h"
#include "command.h"
#include "pcofm/error.h"
#include "pcofm/geometry/geodesics.h"
#include "pcofm/mesh/atomic_file.h"
#include "pcofm/mesh/mesh_io.h"
#include "pcofm/tools/evaluation.h"

namespace pcofm::cli {
namespace {

const char kUsage[] = R"(usage: pcofm evaluate MESH --map FILE (--pairs FILE | --truth FILE)
                      [--samples N] [--json] [--out-ply FILE]

Scores a vertex map (one 0-based index per line, as `pcofm detect --out-map`
writes) with Kim et al.'s protocol: the geodesic error of a ground-truth pair
(u, u') is d(T(u), u'); the correspondence rate is the fraction of pairs with
error < eps = sqrt(area / (20 pi)).

  --pairs FILE   ground-truth pairs "u u'" per line
  --truth FILE   a ground-truth map (same format as --map); its pairs are taken
                 at N geodesic farthest-point samples (--samples, default 200)
  --json         print JSON instead of text
  --out-ply FILE the mesh with a per-vertex float property "error" (also as
                 "quality", MeshLab's vertex quality), in units of eps: with
                 --truth, |x_T(v) - x_T*(v)| / eps at every vertex (Euclidean);
                 with --pairs, the geodesic error at each pair's first vertex and
                 -1 elsewhere. Colours: green below 1, red above, grey for -1
)";

int RunEvaluate(const std::vector<std::string>& args) {
  ArgParser p("evaluate", args);
  const std::string map_path = p.Value("--map", "");
  const std::string pairs_path = p.Value("--pairs", "");
  const std::string truth_path = p.Value("--truth", "");
  const int samples = p.Int("--samples", 200);
  const bool json = p.Flag("--json");
  const std::string out_ply = p.Value("--out-ply", "");
  const std::string mesh_path = p.Positional(1, 1, "MESH")[0];
  p.Finish();
  if (map_path.empty()) throw UsageError("evaluate: --map is required");
  if (pairs_path.empty() == truth_path.empty())
    throw UsageError("evaluate: give exactly one of --pairs and --truth");
  if (!out_ply.empty()) {
    if (FormatFromPath(out_ply) != MeshFormat::kPly)
      throw Error(out_ply, "--out-ply needs a .ply file (per-vertex properties)");
    CheckOutputPath(out_ply);
  }
  const Mesh mesh = LoadMesh(mesh_path);
  const std::vector<int> map = LoadVertexMap(map_path);
  if (static_cast<int>(map.size()) != mesh.num_vertices())
    throw Error(map_path, "has " + std::to_string(map.size()) + " entries for a mesh of " +
                              std::to_string(mesh.num_vertices()) + " vertices");
  std::vector<std::pair<int, int>> pairs;
  std::vector<int> truth;
  if (!pairs_path.empty()) {
    pairs = LoadVertexPairs(pairs_path);
  } else {
    truth = LoadVertexMap(truth_path);
    if (truth.size() != map.size()) throw Error(truth_path, "has a different length than the map");
    if (samples < 1) throw Error("--samples", "must be at least 1");
    FarthestPointOptions fo;
    fo.count = std::min(samples, mesh.num_vertices());
    for (int u : FarthestPointSampling(mesh.V, mesh.F, fo)) pairs.emplace_back(u, truth[u]);
  }
  const MapEvaluation ev = EvaluateSymmetryMap(mesh.V, mesh.F, map, pairs);
  if (!out_ply.empty()) {
    const int n = mesh.num_vertices();
    Eigen::VectorXd error = Eigen::VectorXd::Constant(n, -1.0);
    if (!truth.empty()) {
      for (int v = 0; v < n; ++v) {
        const int a = map[static_cast<size_t>(v)], b = truth[static_cast<size_t>(v)];
        if (a >= 0 && a < n && b >= 0 && b < n)
          error(v) = (mesh.V.row(a) - mesh.V.row(b)).norm() / ev.eps;
      }
    } else {
      for (size_t i = 0; i < pairs.size() && i < static_cast<size_t>(ev.errors.size()); ++i)
        error(pairs[i].first) = ev.errors(static_cast<Eigen::Index>(i)) / ev.eps;
    }
    Eigen::MatrixXd colors(n, 3);
    for (int v = 0; v < n; ++v)
      colors.row(v) = error(v) < 0   ? Eigen::RowVector3d(0.8, 0.8, 0.8)
                      : error(v) < 1 ? Eigen::RowVector3d(0.1, 0.65, 0.2)
                                     : Eigen::RowVector3d(0.85, 0.1, 0.1);
    SaveOptions o;
    o.vertex_scalars = {{"quality", error}, {"error", error}};
    SaveMesh(out_ply, mesh, colors, o);
  }
  if (json) {
    nlohmann::json j = {{"mesh", mesh_path},
                        {"map", map_path},
                        {"pairs", pairs.size()},
                        {"eps", ev.eps},
                        {"rate", ev.correspondence_rate},
                        {"mean_error", ev.mean_error},
                        {"max_error", ev.max_error}};
    std::cout << j.dump(2) << "\n";
  } else {
    std::printf(
        "pairs                %zu\neps                  %.6g\ncorrespondence rate  %.4f\n"
        "mean error / eps     %.4f\nmax error / eps      %.4f\n",
        pairs.size(), ev.eps, ev.correspondence_rate, ev.mean_error, ev.max_error);
  }
  return kExitOk;
}

PCOFM_REGISTER_COMMAND("evaluate", "score a vertex map against ground truth", kUsage, RunEvaluate);

}  // namespace
}  // namespace pcofm::cli
