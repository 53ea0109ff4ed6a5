#include "pcofm/tools/evaluation.h"

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "pcofm/error.h"
#include "pcofm/geometry/geodesics.h"
#include "pcofm/geometry/laplacian.h"
#include "pcofm/mesh/atomic_file.h"

namespace pcofm {
namespace {

// Reads whitespace-separated non-negative integers, `per_line` per line.
std::vector<long long> ReadIndexLines(const std::string& path, int per_line) {
  const std::string text = ReadFileToString(path);
  std::istringstream in(text);
  std::vector<long long> out;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::istringstream ls(line);
    for (int j = 0; j < per_line; ++j) {
      long long x;
      if (!(ls >> x) || x < 0)
        throw Error(path, "line " + std::to_string(line_no) + ": expected " +
                              std::to_string(per_line) + " non-negative integer(s)");
      out.push_back(x);
    }
    std::string rest;
    if (ls >> rest)
      throw Error(path, "line " + std::to_string(line_no) + ": unexpected '" + rest + "'");
  }
  if (out.empty()) throw Error(path, "no entries");
  return out;
}

}  // namespace

std::vector<std::pair<int, int>> LoadVertexPairs(const std::string& path) {
  const auto v = ReadIndexLines(path, 2);
  std::vector<std::pair<int, int>> pairs;
  for (size_t i = 0; i < v.size(); i += 2) {
    if (v[i] > 2147483647LL || v[i + 1] > 2147483647LL) throw Error(path, "index too large");
    pairs.emplace_back(static_cast<int>(v[i]), static_cast<int>(v[i + 1]));
  }
  return pairs;
}

std::vector<int> LoadVertexMap(const std::string& path) {
  const auto v = ReadIndexLines(path, 1);
  std::vector<int> map;
  map.reserve(v.size());
  for (long long x : v) {
    if (x >= static_cast<long long>(v.size()))
      throw Error(path, "index " + std::to_string(x) + " out of range for " +
                            std::to_string(v.size()) + " vertices");
    map.push_back(static_cast<int>(x));
  }
  return map;
}

void SaveVertexMap(const std::string& path, const std::vector<int>& map) {
  WriteFileAtomically(path, [&](std::ostream& os) {
    for (int x : map) os << x << '\n';
  });
}

namespace {

// The ground-truth points u' of the pairs, checked against a mesh of n vertices.
std::vector<int> PairTargets(const std::vector<std::pair<int, int>>& pairs, int n) {
  std::vector<int> targets;
  for (const auto& [u, v] : pairs) {
    if (u < 0 || u >= n || v < 0 || v >= n)
      throw Error("pairs",
                  "vertex index out of range for a mesh of " + std::to_string(n) + " vertices");
    targets.push_back(v);
  }
  return targets;
}

}  // namespace

MapEvaluator::MapEvaluator(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                           const std::vector<std::pair<int, int>>& pairs,
                           const EvaluationOptions& options, double area)
    : pairs_(pairs) {
  const std::vector<int> targets = PairTargets(pairs, static_cast<int>(V.rows()));
  eps_ = std::sqrt((area > 0 ? area : SurfaceArea(V, F)) / (20.0 * M_PI));
  HeatGeodesicsOptions hopt;
  hopt.intrinsic_delaunay = options.intrinsic_delaunay;
  distance_ = HeatGeodesics(V, F, hopt).DistanceMatrix(targets);
}

MapEvaluator::MapEvaluator(const HeatGeodesics& heat, double unit,
                           const std::vector<std::pair<int, int>>& pairs, double area)
    : pairs_(pairs) {
  if (!(unit > 0) || !std::isfinite(unit)) throw Error("unit", "must be positive and finite");
  if (!(area > 0) || !std::isfinite(area)) throw Error("area", "must be positive and finite");
  const std::vector<int> targets = PairTargets(pairs, heat.num_vertices());
  eps_ = std::sqrt(area / (20.0 * M_PI));
  distance_ = heat.DistanceMatrix(targets) / unit;
}

MapEvaluation MapEvaluator::Evaluate(const std::vector<int>& map) const {
  const int n = static_cast<int>(distance_.rows());
  if (static_cast<int>(map.size()) != n)
    throw Error("map", "has " + std::to_string(map.size()) + " entries for a mesh of " +
                           std::to_string(n) + " vertices");
  for (int x : map)
    if (x < 0 || x >= n) throw Error("map", "vertex index " + std::to_string(x) + " out of range");
  MapEvaluation ev;
  ev.eps = eps_;
  ev.errors.resize(static_cast<Eigen::Index>(pairs_.size()));
  int good = 0;
  for (size_t i = 0; i < pairs_.size(); ++i) {
    double e = distance_(map[pairs_[i].first], static_cast<Eigen::Index>(i));
    if (!std::isfinite(e)) e = std::numeric_limits<double>::infinity();
    ev.errors(static_cast<Eigen::Index>(i)) = e;
    if (e < eps_) ++good;
  }
  if (!pairs_.empty()) {
    ev.correspondence_rate = static_cast<double>(good) / static_cast<double>(pairs_.size());
    ev.mean_error = ev.errors.mean() / eps_;
    ev.max_error = ev.errors.maxCoeff() / eps_;
  }
  return ev;
}

MapEvaluation EvaluateSymmetryMap(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                                  const std::vector<int>& map,
                                  const std::vector<std::pair<int, int>>& pairs,
                                  const EvaluationOptions& options) {
  return MapEvaluator(V, F, pairs, options).Evaluate(map);
}

}  // namespace pcofm
