#include "pcofm/symmetry/electors.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "geometry/geodesic_ball.h"
#include "pcofm/error.h"
#include "pcofm/symmetry/establish_pairs.h"

namespace pcofm {
namespace {

// Up to `count` vertices of `pool` spread by Euclidean farthest-point sampling
// in the spectral embedding rows (any embedding works: only spread matters).
std::vector<int> SpreadSamples(const std::vector<int>& pool, const Eigen::MatrixXd& X, int count) {
  if (static_cast<int>(pool.size()) <= count) return pool;
  std::vector<int> out;
  std::vector<double> nearest(pool.size(), std::numeric_limits<double>::infinity());
  size_t next = 0;
  for (int s = 0; s < count; ++s) {
    out.push_back(pool[next]);
    const auto p = X.row(pool[next]);
    size_t best = 0;
    for (size_t i = 0; i < pool.size(); ++i) {
      nearest[i] = std::min(nearest[i], (X.row(pool[i]) - p).squaredNorm());
      if (nearest[i] > nearest[best]) best = i;
    }
    next = best;
  }
  return out;
}

// argmin over `targets` of || Phi_y - q ||.
int NearestIn(const std::vector<int>& targets, const Eigen::MatrixXd& phi,
              const Eigen::VectorXd& q) {
  int best = -1;
  double bd = std::numeric_limits<double>::infinity();
  for (int y : targets) {
    const double d = (phi.row(y).transpose() - q).squaredNorm();
    if (d < bd) {
      bd = d;
      best = y;
    }
  }
  return best;
}

}  // namespace

std::vector<ElectorGroup> SelectElectors(const Eigen::MatrixXd& C, const Eigenbasis& basis,
                                         const std::vector<RegionPair>& regions,
                                         const ElectorOptions& options) {
  const int k = static_cast<int>(C.rows());
  if (C.cols() != k || k > basis.k()) throw Error("C", "must be square and at most the basis size");
  const Eigen::MatrixXd phi = basis.eigenvectors.leftCols(k);
  std::vector<ElectorGroup> groups;
  const int per_side = std::max(1, options.max_electors_per_group / 2);
  for (const auto& p : regions) {
    if (p.source.center == p.target.center) continue;
    ElectorGroup g;
    g.source = p.source.center;
    g.target = p.target.center;
    for (int dir = 0; dir < 2; ++dir) {
      const Region& from = dir == 0 ? p.source : p.target;
      const Region& to = dir == 0 ? p.target : p.source;
      if (to.vertices.empty()) continue;
      for (int x :
           SpreadSamples(from.vertices, basis.eigenvectors.leftCols(std::min(k, 3)), per_side)) {
        const Eigen::VectorXd q = C * phi.row(x).transpose();
        const int y = NearestIn(to.vertices, phi, q);
        if (dir == 0)
          g.electors.emplace_back(x, y);
        else
          g.electors.emplace_back(y, x);
      }
    }
    groups.push_back(std::move(g));
  }
  return groups;
}

std::vector<int> VotingCandidates(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                                  const Eigen::MatrixXd& wks, const std::vector<bool>& excluded,
                                  double max_geodesic_distance, const CandidateOptions& options) {
  const int n = static_cast<int>(V.rows());
  if (wks.rows() != n || static_cast<int>(excluded.size()) != n)
    throw Error("wks", "must have one row per vertex");
  const internal::BallSearch graph(V, F);
  const internal::EdgeGraph& ring = graph.graph();  // one-ring adjacency
  const int e = static_cast<int>(wks.cols());
  const int energies = std::max(1, std::min(options.num_energies, e));
  const double radius = options.nms_radius * max_geodesic_distance;
  std::vector<int> out;
  std::vector<bool> taken(n, false);
  for (int j = 0; j < energies; ++j) {
    const int col =
        energies == 1 ? e / 2 : static_cast<int>(std::lround((e - 1) * (j + 0.5) / energies));
    const auto w = wks.col(col);
    std::vector<std::pair<double, int>> maxima;
    for (int v = 0; v < n; ++v) {
      if (excluded[v]) continue;
      bool is_max = true;
      for (int e = ring.offset[v]; e < ring.offset[v + 1]; ++e) {
        const int u = ring.nbr[e];
        if (w(u) > w(v) || (w(u) == w(v) && u < v)) {
          is_max = false;
          break;
        }
      }
      if (!is_max) continue;
      for (const auto& [u, d] : graph.Ball(v, radius))
        if (w(u) > w(v) || (w(u) == w(v) && u < v)) {
          is_max = false;
          break;
        }
      if (is_max) maxima.emplace_back(-w(v), v);
    }
    std::sort(maxima.begin(), maxima.end());
    for (const auto& [negw, v] : maxima)
      if (!taken[v]) {
        taken[v] = true;
        out.push_back(v);
      }
  }
  if (static_cast<int>(out.size()) > options.max_candidates) out.resize(options.max_candidates);
  return out;
}

std::vector<VotedPair> ElectorsVoting(const std::vector<int>& candidates,
                                      const std::function<const Eigen::VectorXd&(int)>& distance,
                                      const std::vector<ElectorGroup>& groups,
                                      const Eigen::MatrixXd& wks, double max_geodesic_distance,
                                      const VotingOptions& options) {
  const int m = static_cast<int>(candidates.size());
  const double delta = options.asym_factor * max_geodesic_distance;
  struct Scored {
    VotedPair pair;
    double asym_sum;
  };
  std::vector<Scored> kept;
  if (groups.empty()) return {};
  for (int a = 0; a < m; ++a) {
    const Eigen::VectorXd& da = distance(a);
    for (int b = a; b < m; ++b) {
      const int va = candidates[a], vb = candidates[b];
      if (DescriptorDifference(wks.row(va).transpose(), wks.row(vb).transpose()) >=
          options.wks_threshold)
        continue;
      const Eigen::VectorXd& db = distance(b);
      // The nearest group, in the orientation that fits best.
      int best_g = -1;
      bool swap = false;
      double best = std::numeric_limits<double>::infinity();
      for (size_t g = 0; g < groups.size(); ++g) {
        const int s = groups[g].source, t = groups[g].target;
        const double d1 = 0.5 * (da(s) + db(t)), d2 = 0.5 * (da(t) + db(s));
        if (d1 < best) {
          best = d1;
          best_g = static_cast<int>(g);
          swap = false;
        }
        if (d2 < best) {
          best = d2;
          best_g = static_cast<int>(g);
          swap = true;
        }
      }
      const ElectorGroup& grp = groups[best_g];
      if (grp.electors.empty()) continue;
      const Eigen::VectorXd& ds = swap ? db : da;  // distance field of the point matched to s_i
      const Eigen::VectorXd& dt = swap ? da : db;
      int votes = 0;
      double asym_sum = 0;
      for (const auto& [s, t] : grp.electors) {
        const double asym = std::max(std::abs(ds(s) - dt(t)), std::abs(ds(t) - dt(s)));
        asym_sum += asym;
        if (asym < delta) ++votes;
      }
      const int size = static_cast<int>(grp.electors.size());
      if (votes < options.vote_fraction * size) continue;
      Scored sc;
      sc.pair.source = swap ? vb : va;
      sc.pair.target = swap ? va : vb;
      sc.pair.group = best_g;
      sc.pair.votes = votes;
      sc.pair.group_size = size;
      sc.asym_sum = asym_sum / size;
      kept.push_back(sc);
    }
  }
  // Each candidate keeps its best-voted partner.
  std::sort(kept.begin(), kept.end(), [](const Scored& x, const Scored& y) {
    const double fx = static_cast<double>(x.pair.votes) / x.pair.group_size;
    const double fy = static_cast<double>(y.pair.votes) / y.pair.group_size;
    if (fx != fy) return fx > fy;
    if (x.asym_sum != y.asym_sum) return x.asym_sum < y.asym_sum;
    return std::make_pair(x.pair.source, x.pair.target) <
           std::make_pair(y.pair.source, y.pair.target);
  });
  std::vector<VotedPair> out;
  std::vector<int> used;
  auto is_used = [&](int v) { return std::find(used.begin(), used.end(), v) != used.end(); };
  for (const auto& sc : kept) {
    if (is_used(sc.pair.source) || is_used(sc.pair.target)) continue;
    used.push_back(sc.pair.source);
    used.push_back(sc.pair.target);
    out.push_back(sc.pair);
  }
  return out;
}

}  // namespace pcofm
