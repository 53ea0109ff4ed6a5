#include "pcofm/tools/report.h"

#include <cmath>
#include <nlohmann/json.hpp>

#include "pcofm/symmetry/options.h"

namespace pcofm {
namespace {

nlohmann::ordered_json Number(double x) {
  return std::isfinite(x) ? nlohmann::ordered_json(x) : nlohmann::ordered_json();
}

nlohmann::ordered_json SolverJson(const SolverResult& r, bool trace) {
  nlohmann::ordered_json j;
  j["solver"] = r.solver;
  j["converged"] = r.converged;
  j["termination"] = r.termination;
  j["gradient_norm"] = Number(r.gradient_norm);
  j["initial_gradient_norm"] = Number(r.initial_gradient_norm);
  j["iterations"] = r.iterations;
  j["inner_iterations"] = r.inner_iterations;
  j["hessian_products"] = r.hessian_products;
  j["seconds"] = r.seconds;
  j["objective"] = r.objective;
  j["orthogonality_error"] = r.orthogonality_error;
  j["determinant"] = r.determinant;
  nlohmann::ordered_json terms = nlohmann::ordered_json::array();
  for (const auto& t : r.breakdown)
    terms.push_back({{"name", t.name}, {"kind", t.kind}, {"weight", t.weight}, {"value", t.value}});
  j["terms"] = terms;
  if (trace && !r.trace.empty()) {
    nlohmann::ordered_json s = nlohmann::ordered_json::array(), f = s, g = s;
    for (const auto& p : r.trace) {
      s.push_back(p.seconds);
      f.push_back(p.objective);
      g.push_back(Number(p.gradient_norm));
    }
    j["trace"] = {{"seconds", s}, {"objective", f}, {"gradient_norm", g}};
  }
  return j;
}

}  // namespace

std::string SolverResultJson(const SolverResult& result, bool trace, int indent) {
  return SolverJson(result, trace).dump(indent);
}

std::string SymmetryReportJson(const SymmetryResult& r, const DetectOptions& options,
                               const ReportInput& input, int indent) {
  using json = nlohmann::json;
  json j;
  j["input"] = {{"path", input.path}, {"vertices", input.num_vertices}, {"faces", input.num_faces}};
  j["mesh"] = {{"vertices", r.num_vertices},
               {"faces", r.num_faces},
               {"repairs", r.repairs},
               {"warnings", r.warnings},
               {"separate_vertices", r.separate_vertices},
               {"separate_clusters", r.separate_clusters},
               {"max_geodesic_distance", r.max_geodesic_distance}};
  j["options"] = json::parse(DetectOptionsToJson(options, -1));
  json stages = json::array();
  double total = 0;
  for (const auto& s : r.timings) {
    if (s.name == "total") {
      total = s.seconds;
      continue;
    }
    stages.push_back({{"name", s.name}, {"seconds", s.seconds}});
  }
  j["stages"] = stages;
  j["seconds_total"] = total;
  int electors = 0;
  for (const auto& g : r.electors) electors += static_cast<int>(g.electors.size());
  j["counts"] = {{"invariant_set", r.invariant_set.points.size()},
                 {"pairs_p1", r.pairs.pairs.size()},
                 {"stationary", r.pairs.stationary.size()},
                 {"elector_groups", r.electors.size()},
                 {"electors", electors},
                 {"voted_pairs_p2", r.voted_pairs.size()},
                 {"maps_scored", r.pairs.maps_scored},
                 {"search_nodes", r.pairs.search_nodes},
                 {"ambiguous_maps", r.pairs.ambiguous.size()}};
  j["pairs_search_truncated"] = r.pairs.search_truncated;
  const auto& t = r.pairs.thresholds;
  j["thresholds"] = {{"max_distortion", t.max_distortion},
                     {"mean_distortion", t.mean_distortion},
                     {"agd", t.agd},
                     {"hks", t.hks},
                     {"wks", t.wks},
                     {"eps_sdf", r.eps_sdf}};
  if (!r.symmetries.empty()) {
    nlohmann::ordered_json list = nlohmann::ordered_json::array();
    for (size_t i = 0; i < r.symmetries.size(); ++i) {
      const FoundSymmetry& f = r.symmetries[i];
      nlohmann::ordered_json pairs = nlohmann::ordered_json::array();
      for (const auto& [a, b] : f.pairs) pairs.push_back({a, b});
      list.push_back({{"rank", i},
                      {"source", f.source},
                      {"confidence", f.confidence},
                      {"reliable", f.reliable},
                      {"involution_rate", f.involution_rate},
                      {"distortion", f.distortion},
                      {"worst_distortion", f.worst_distortion},
                      {"orientation_reversal", f.orientation_reversal},
                      {"pairs_p1", pairs}});
    }
    j["symmetries"] = list;
  }
  if (r.candidates_tried > 0) {
    j["candidates_tried"] = r.candidates_tried;
    j["candidates_pruned"] = r.candidates_pruned;
    j["winner"] = r.winner;
  }
  j["basis"] = {{"method", r.basis_method},
                {"coarse_size", r.basis_coarse_size},
                {"max_residual", r.basis_residual}};
  j["objective"] = r.objective;
  j["orthogonality_error"] = r.orthogonality_error;
  j["confidence"] = r.confidence;
  j["involution_rate"] = r.involution_rate;
  j["orientation_reversal"] = r.orientation_reversal;
  j["distortion"] = r.distortion;
  j["worst_distortion"] = r.worst_distortion;
  j["reliable"] = r.reliable;
  j["path"] = r.path;
  j["refined"] = r.refined;
  j["retry"] = {{"ran", r.retried}, {"kept", r.retry_kept}};
  j["fallback_used"] = r.path == "fallback";
  j["hypothesis"] = r.hypothesis;
  j["hypothesis_scores"] = r.hypothesis_scores;
  json solves = json::object();
  for (const auto& s : r.solves) solves[s.name] = json::parse(SolverJson(s.result, false).dump());
  j["solves"] = solves;
  j["invariant_set"] = r.invariant_set.points;
  json pairs = json::array();
  for (const auto& [a, b] : r.pairs.pairs) pairs.push_back({a, b});
  j["pairs"] = pairs;
  j["stationary"] = r.pairs.stationary;
  json voted = json::array();
  for (const auto& p : r.voted_pairs)
    voted.push_back({{"source", p.source},
                     {"target", p.target},
                     {"votes", p.votes},
                     {"group_size", p.group_size}});
  j["voted_pairs"] = voted;
  auto maps = [](const std::vector<PointMapScore>& v) {
    json a = json::array();
    for (const auto& m : v)
      a.push_back({{"image", m.image},
                   {"max_distortion", m.max_distortion},
                   {"mean_distortion", m.mean_distortion},
                   {"agd", m.agd_difference},
                   {"hks", m.hks_difference},
                   {"wks", m.wks_difference}});
    return a;
  };
  j["ambiguous_maps"] = maps(r.pairs.ambiguous);
  j["best_involutions"] = maps(r.pairs.best_involutions);
  auto matrix = [](const Eigen::MatrixXd& m) {
    json a = json::array();
    for (Eigen::Index i = 0; i < m.rows(); ++i) {
      json row = json::array();
      for (Eigen::Index k = 0; k < m.cols(); ++k) row.push_back(m(i, k));
      a.push_back(row);
    }
    return a;
  };
  j["invariant_set_differences"] = {{"hks", matrix(r.pairs.hks_difference)},
                                    {"wks", matrix(r.pairs.wks_difference)},
                                    {"geodesic", matrix(r.pairs.geodesic)}};
  return j.dump(indent);
}

}  // namespace pcofm
