#include "pcofm/symmetry/invariant_set.h"

#include <algorithm>
#include <limits>
#include <numeric>

#include "geometry/geodesic_ball.h"
#include "pcofm/error.h"

namespace pcofm {

InvariantSet ExtractInvariantSet(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                                 const Eigen::VectorXd& agd, double max_geodesic_distance,
                                 const InvariantSetOptions& options) {
  const int n = static_cast<int>(V.rows());
  if (agd.size() != n) throw Error("agd", "must have one value per vertex");
  if (options.num_samples < 1) throw Error("num_samples", "must be at least 1");
  if (!(max_geodesic_distance > 0)) throw Error("max_geodesic_distance", "must be positive");
  const internal::BallSearch graph(V, F);
  const int count = std::min(options.num_samples, n);

  // 1. Farthest-point samples from the AGD maximum.
  InvariantSet out;
  Eigen::Index first;
  agd.maxCoeff(&first);
  std::vector<double> nearest(static_cast<size_t>(n), std::numeric_limits<double>::infinity());
  int next = static_cast<int>(first);
  for (int s = 0; s < count; ++s) {
    out.samples.push_back(next);
    // nearest = min(nearest, distance from next), by a Dijkstra that expands only the
    // vertices whose distance drops.
    internal::DijkstraLowerBound(graph.graph(), next, nearest.data());
    next = static_cast<int>(std::max_element(nearest.begin(), nearest.end()) - nearest.begin());
    if (nearest[next] == 0) break;  // fewer distinct vertices than samples
  }

  // 2-3. Climb to the AGD maximum of the surrounding ball; prune duplicates.
  const double radius = options.radius_factor * max_geodesic_distance;
  const int m = static_cast<int>(out.samples.size());
  std::vector<int> pos = out.samples;
  std::vector<bool> stable(m, false);
  out.pruned.assign(m, false);
  out.paths.resize(m);
  for (int i = 0; i < m; ++i) out.paths[i].push_back(pos[i]);
  // A sample beats another when its AGD is larger (ties: lower sample index).
  auto beats = [&](int j, int i) {
    return agd(pos[j]) > agd(pos[i]) || (agd(pos[j]) == agd(pos[i]) && j < i);
  };
  for (int iter = 0; iter < options.max_iterations; ++iter) {
    bool changed = false;
    for (int i = 0; i < m; ++i) {
      if (out.pruned[i] || stable[i]) continue;
      const auto& ball = graph.Ball(pos[i], radius);
      bool prune = false;
      for (int j = 0; j < m && !prune; ++j) {
        if (j == i || out.pruned[j] || !beats(j, i)) continue;
        for (const auto& [v, d] : ball)
          if (v == pos[j]) {
            prune = true;
            break;
          }
      }
      if (prune) {
        out.pruned[i] = true;
        changed = true;
        continue;
      }
      int best = pos[i];
      for (const auto& [v, d] : ball)
        if (agd(v) > agd(best) || (agd(v) == agd(best) && v < best)) best = v;
      if (best == pos[i]) {
        stable[i] = true;
      } else {
        pos[i] = best;
        out.paths[i].push_back(best);
        changed = true;
        // Its neighbourhood changed: let the others re-check against it.
        for (int j = 0; j < m; ++j) stable[j] = false;
      }
    }
    if (!changed) break;
  }
  // A stable sample may still sit inside the ball of a better one that arrived
  // later; the loop above re-checks all samples after every move, so the
  // survivors are pairwise "not dominated within the ball".
  for (int i = 0; i < m; ++i)
    if (!out.pruned[i]) out.points.push_back(pos[i]);
  std::sort(out.points.begin(), out.points.end(),
            [&](int a, int b) { return agd(a) > agd(b) || (agd(a) == agd(b) && a < b); });
  out.points.erase(std::unique(out.points.begin(), out.points.end()), out.points.end());
  return out;
}

}  // namespace pcofm
