#include "pcofm/symmetry/establish_pairs.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <limits>
#include <numeric>
#include <random>
#include <string>

#include <glog/logging.h>

#include "pcofm/error.h"
#include "pcofm/parallel.h"

namespace pcofm {
namespace {

// One pass of a centred box filter of half-width r (clamped at the ends).
std::vector<double> BoxFilter(const std::vector<double>& x, int r) {
  const int n = static_cast<int>(x.size());
  std::vector<double> prefix(n + 1, 0.0), out(n);
  for (int i = 0; i < n; ++i) prefix[i + 1] = prefix[i] + x[i];
  for (int i = 0; i < n; ++i) {
    const int a = std::max(0, i - r), b = std::min(n - 1, i + r);
    out[i] = (prefix[b + 1] - prefix[a]) / (b - a + 1);
  }
  return out;
}

// Enumerates maps over n points: all permutations, or involutions only.
void ForEachMap(int n, bool involutions_only,
                const std::function<void(const std::vector<int>&)>& f) {
  std::vector<int> image(n);
  if (!involutions_only) {
    std::iota(image.begin(), image.end(), 0);
    do {
      f(image);
    } while (std::next_permutation(image.begin(), image.end()));
    return;
  }
  std::vector<bool> used(n, false);
  std::function<void(int)> rec = [&](int i) {
    while (i < n && used[i]) ++i;
    if (i == n) {
      f(image);
      return;
    }
    used[i] = true;
    image[i] = i;  // fixed point
    rec(i + 1);
    for (int j = i + 1; j < n; ++j) {
      if (used[j]) continue;
      used[j] = true;
      image[i] = j;
      image[j] = i;
      rec(i + 1);
      used[j] = false;
    }
    used[i] = false;
  };
  rec(0);
}

// The pairwise tables of one invariant set: scoring a map is table look-ups.
struct Tables {
  int n = 0;
  int pairs_count = 0;
  const Eigen::MatrixXd* g = nullptr;  // n x n normalised geodesics
  Eigen::MatrixXd agd, hks, wks;       // n x n descriptor differences
};

Tables MakeTables(const Eigen::MatrixXd& geodesic, const Eigen::VectorXd& agd,
                  const Eigen::MatrixXd& hks, const Eigen::MatrixXd& wks) {
  Tables t;
  t.n = static_cast<int>(geodesic.rows());
  t.pairs_count = t.n * (t.n - 1) / 2;
  t.g = &geodesic;
  t.agd.resize(t.n, t.n);
  t.hks.resize(t.n, t.n);
  t.wks.resize(t.n, t.n);
  for (int i = 0; i < t.n; ++i)
    for (int j = 0; j < t.n; ++j) {
      const double a = std::max(std::abs(agd(i)), std::abs(agd(j)));
      t.agd(i, j) = a > 0 ? std::abs(agd(i) - agd(j)) / a : 0.0;
      t.hks(i, j) = DescriptorDifference(hks.row(i).transpose(), hks.row(j).transpose());
      t.wks(i, j) = DescriptorDifference(wks.row(i).transpose(), wks.row(j).transpose());
    }
  return t;
}

struct Measures {
  double dmax = 0, dmean = 0, agd = 0, hks = 0, wks = 0;
};

// The five measures of one map. Every path sums in this order, so one map gets the
// same bits whether it was enumerated, searched or sampled.
template <class Image>
Measures Score(const Tables& t, const Image& image) {
  const Eigen::MatrixXd& g = *t.g;
  Measures m;
  double sum = 0;
  for (int i = 0; i < t.n; ++i) {
    const int ti = image[i];
    for (int j = i + 1; j < t.n; ++j) {
      const double d = std::abs(g(i, j) - g(ti, image[j]));
      m.dmax = std::max(m.dmax, d);
      sum += d;
    }
    m.agd += t.agd(i, ti);
    m.hks += t.hks(i, ti);
    m.wks += t.wks(i, ti);
  }
  m.dmean = t.pairs_count ? sum / t.pairs_count : 0.0;
  m.agd /= t.n;
  m.hks /= t.n;
  m.wks /= t.n;
  return m;
}

template <class Image>
PointMapScore ToScore(int n, const Image& image, const Measures& m) {
  PointMapScore s;
  s.image.assign(image.begin(), image.begin() + n);
  s.max_distortion = m.dmax;
  s.mean_distortion = m.dmean;
  s.agd_difference = m.agd;
  s.hks_difference = m.hks;
  s.wks_difference = m.wks;
  return s;
}

bool Bad(const Measures& m, const PairThresholds& t) {
  return m.dmax > t.max_distortion || m.dmean > t.mean_distortion ||
         (m.agd > t.agd && m.hks > t.hks && m.wks > t.wks);
}

bool ByDistortion(const PointMapScore& a, const PointMapScore& b) {
  if (a.mean_distortion != b.mean_distortion) return a.mean_distortion < b.mean_distortion;
  return a.image < b.image;
}

// n! or the number of involutions of n points (a(n) = a(n-1) + (n-1) a(n-2)).
double MapCount(int n, bool involutions_only) {
  double a = 1, b = 1;  // a(i-1), a(i)
  for (int i = 2; i <= n; ++i) {
    const double c = involutions_only ? b + (i - 1) * a : b * i;
    a = b;
    b = c;
  }
  return b;
}

// Depth-first branch and bound over the maps of the invariant set (all permutations, or
// involutions only). A map's distortion sum, sum_{i<j} |g_ij - g_T(i)T(j)|, only grows
// as points are assigned (every term is >= 0). At a node, cost(u, w) is the sum of the
// terms between an unassigned point u and the assigned ones if T(u) = w; the terms of
// different u are disjoint, so partial + sum_u min_w cost(u, w) bounds every completion
// from below, and the branch is cut when that exceeds the budget (or when some u has no
// image left whose every term is within max_term). Children are tried cheapest first
// and the budget is re-read at every node, so a caller collecting the best maps can
// tighten it as it goes.
class MapSearch {
 public:
  MapSearch(const Eigen::MatrixXd& g, bool involutions_only, long long node_limit)
      : g_(g), n_(static_cast<int>(g.rows())), involutions_(involutions_only), limit_(node_limit) {}

  void Run(double max_term, std::function<double()> budget,
           std::function<void(const std::vector<int>&)> visit) {
    max_term_ = max_term * (1 + 1e-9) + 1e-12;  // partial sums round differently
    budget_ = std::move(budget);
    visit_ = std::move(visit);
    image_.assign(n_, -1);
    used_.assign(n_, false);
    cost_.assign(n_ + 1, Eigen::MatrixXd::Zero(n_, n_));
    children_.resize(n_ + 1);
    shares_.resize(n_ + 1);
    Descend(0, 0, 0.0);
  }
  long long nodes() const { return nodes_; }
  bool truncated() const { return truncated_; }

 private:
  struct Child {
    int v;
    double cost;
  };
  static constexpr double kInf = std::numeric_limits<double>::infinity();

  bool Exceeds(double value) const { return value > budget_() * (1 + 1e-9) + 1e-12; }
  // May u (unassigned) take the image w?
  bool Available(int u, int w) const {
    return involutions_ ? (w == u || image_[w] < 0) : !used_[w];
  }

  // cost_[depth + 1] from cost_[depth] after T(i) = v (and T(v) = i for a pair).
  void Update(int depth, int i, int v) {
    const Eigen::MatrixXd& c = cost_[depth];
    Eigen::MatrixXd& next = cost_[depth + 1];
    const bool pair = involutions_ && v != i;
    for (int u = 0; u < n_; ++u) {
      if (image_[u] >= 0) continue;
      for (int w = 0; w < n_; ++w) {
        double x = c(u, w);
        if (x < kInf) {
          const double d = std::abs(g_(u, i) - g_(w, v));
          const double e = pair ? std::abs(g_(u, v) - g_(w, i)) : 0.0;
          x = d > max_term_ || e > max_term_ ? kInf : x + d + e;
        }
        next(u, w) = x;
      }
    }
  }

  void Descend(int from, int depth, double partial) {
    if (truncated_) return;
    if (++nodes_ > limit_) {
      truncated_ = true;
      return;
    }
    int i = from;
    while (i < n_ && image_[i] >= 0) ++i;
    if (i == n_) {
      visit_(image_);
      return;
    }
    const Eigen::MatrixXd& c = cost_[depth];
    // Each unassigned u's share of the cost still to come, at least: its cheapest
    // image; for an involution a pair (u, w) costs c(u, w) + c(w, u), half each.
    std::vector<double>& share = shares_[depth];
    share.assign(n_, 0.0);
    double rest = 0;
    for (int u = i; u < n_; ++u) {
      if (image_[u] >= 0) continue;
      double best = kInf;
      for (int w = 0; w < n_; ++w) {
        if (!Available(u, w)) continue;
        const double x = involutions_ && w != u ? 0.5 * (c(u, w) + c(w, u)) : c(u, w);
        best = std::min(best, x);
      }
      if (best == kInf) return;
      share[u] = best;
      rest += best;
    }
    if (Exceeds(partial + rest)) return;
    std::vector<Child>& children = children_[depth];
    children.clear();
    for (int v = 0; v < n_; ++v) {
      if (!Available(i, v) || (involutions_ && v < i)) continue;
      double cost = c(i, v);
      if (involutions_ && v != i) {
        const double d = std::abs(g_(i, v) - g_(v, i));
        cost = d > max_term_ ? kInf : cost + c(v, i) + d;
      }
      // What the others still cost at least, after this child.
      const double others = rest - share[i] - (involutions_ && v != i ? share[v] : 0.0);
      if (cost < kInf && !Exceeds(partial + cost + std::max(0.0, others)))
        children.push_back({v, cost});
    }
    std::sort(children.begin(), children.end(), [](const Child& a, const Child& b) {
      return a.cost < b.cost || (a.cost == b.cost && a.v < b.v);
    });
    for (const auto& [v, cost] : children) {
      if (Exceeds(partial + cost)) break;
      const bool pair = involutions_ && v != i;
      image_[i] = v;
      used_[v] = true;
      if (pair) {
        image_[v] = i;
        used_[i] = true;
      }
      Update(depth, i, v);
      Descend(i + 1, depth + 1, partial + cost);
      if (pair) {
        image_[v] = -1;
        used_[i] = false;
      }
      image_[i] = -1;
      used_[v] = false;
      if (truncated_) return;
    }
  }

  const Eigen::MatrixXd& g_;
  const int n_;
  const bool involutions_;
  const long long limit_;
  double max_term_ = 0;
  std::function<double()> budget_;
  std::function<void(const std::vector<int>&)> visit_;
  std::vector<int> image_;
  std::vector<bool> used_;
  std::vector<Eigen::MatrixXd> cost_;  // per depth, n x n
  std::vector<std::vector<Child>> children_;
  std::vector<std::vector<double>> shares_;
  long long nodes_ = 0;
  bool truncated_ = false;
};

// A random map for the sampled threshold curve: a permutation, or an involution that
// pairs consecutive points of a random order with probability 1/2.
std::vector<int> RandomMap(int n, bool involutions_only, std::mt19937& rng) {
  std::vector<int> order(n), image(n);
  std::iota(order.begin(), order.end(), 0);
  for (int i = n - 1; i > 0; --i) std::swap(order[i], order[rng() % (i + 1)]);
  if (!involutions_only) {
    for (int i = 0; i < n; ++i) image[i] = order[i];
    return image;
  }
  for (int i = 0; i < n; ++i) {
    if (i + 1 < n && (rng() & 1u)) {
      image[order[i]] = order[i + 1];
      image[order[i + 1]] = order[i];
      ++i;
    } else {
      image[order[i]] = order[i];
    }
  }
  return image;
}

}  // namespace

bool SimilarPair(const Eigen::MatrixXd& d, int i, int j, const EstablishPairsOptions& options,
                 const Eigen::MatrixXd& hks) {
  if (options.pair_wks_threshold <= 0) return true;
  if (d(i, j) < options.pair_wks_threshold) return true;
  if (d(i, j) >= options.pair_wks_max &&
      !(options.pair_hks_max > 0 && hks.size() != 0 && hks(i, j) < options.pair_hks_max))
    return false;
  for (Eigen::Index x = 0; x < d.rows(); ++x) {  // mutual best matches
    if (x != i && x != j && d(i, x) < d(i, j)) return false;
    if (x != i && x != j && d(j, x) < d(i, j)) return false;
  }
  return true;
}

double DescriptorDifference(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  const double s = std::max(a.norm(), b.norm());
  return s > 0 ? (a - b).norm() / s : 0.0;
}

bool PointMapScore::is_identity() const {
  for (size_t i = 0; i < image.size(); ++i)
    if (image[i] != static_cast<int>(i)) return false;
  return true;
}

bool PointMapScore::is_involution() const {
  for (size_t i = 0; i < image.size(); ++i)
    if (image[image[i]] != static_cast<int>(i)) return false;
  return true;
}

namespace {

// Sorts finite doubles without a sign bit (their bit patterns order as unsigned integers) by
// an LSD radix sort on bytes, skipping bytes all values share: the same order as
// std::sort, several times faster on the 9! values of a threshold curve. Anything
// else goes to std::sort.
void SortValues(std::vector<double>* values) {
  std::vector<double>& v = *values;
  bool plain = v.size() >= 4096;
  for (size_t i = 0; plain && i < v.size(); ++i) plain = !std::signbit(v[i]) && std::isfinite(v[i]);
  if (!plain) {
    std::sort(v.begin(), v.end());
    return;
  }
  std::vector<std::uint64_t> keys(v.size()), scratch(v.size());
  for (size_t i = 0; i < v.size(); ++i) std::memcpy(&keys[i], &v[i], sizeof(double));
  for (int shift = 0; shift < 64; shift += 8) {
    std::array<size_t, 257> start{};
    for (std::uint64_t k : keys) ++start[((k >> shift) & 0xffu) + 1];
    if (std::any_of(start.begin() + 1, start.end(), [&](size_t c) { return c == keys.size(); }))
      continue;  // every value has this byte
    for (int b = 0; b < 256; ++b) start[b + 1] += start[b];
    for (std::uint64_t k : keys) scratch[start[(k >> shift) & 0xffu]++] = k;
    keys.swap(scratch);
  }
  for (size_t i = 0; i < v.size(); ++i) std::memcpy(&v[i], &keys[i], sizeof(double));
}

}  // namespace

double AutomaticThreshold(std::vector<double> values, const ThresholdOptions& options) {
  if (values.empty()) return 0.0;
  SortValues(&values);
  const int n = static_cast<int>(values.size());
  if (n < 3) return values.front();
  // Gaussian of sigma s ~ three box passes of half-width r, s^2 = 3 * r(r+1)/3.
  const int r = std::max(0, static_cast<int>(std::lround(options.smoothing)));
  std::vector<double> y = values;
  if (r > 0)
    for (int pass = 0; pass < 3; ++pass) y = BoxFilter(y, r);
  std::vector<double> g(n - 1);
  for (int i = 0; i + 1 < n; ++i) g[i] = y[i + 1] - y[i];
  const double gmax = *std::max_element(g.begin(), g.end());
  if (!(gmax > 0)) return values.back();  // flat: every map is alike
  int peak = static_cast<int>(std::max_element(g.begin(), g.end()) - g.begin());
  for (int i = 0; i + 1 < n - 1; ++i) {
    const bool rising = i == 0 || g[i] >= g[i - 1];
    if (rising && g[i] > g[i + 1] && g[i] >= options.min_peak_fraction * gmax) {
      peak = i;
      break;
    }
  }
  // Smoothing decides which jump; the raw curve says where it is: the largest
  // raw gap within the smoothing window around the peak.
  const int lo = std::max(0, peak - 3 * r), hi = std::min(n - 2, peak + 3 * r);
  int jump = lo;
  for (int i = lo; i <= hi; ++i)
    if (values[i + 1] - values[i] > values[jump + 1] - values[jump]) jump = i;
  return values[jump];
}

PointMapScore ScorePointMap(const std::vector<int>& image, const Eigen::MatrixXd& geodesic,
                            const Eigen::VectorXd& agd, const Eigen::MatrixXd& hks,
                            const Eigen::MatrixXd& wks) {
  const int n = static_cast<int>(image.size());
  if (geodesic.rows() != n || agd.size() != n || hks.rows() != n || wks.rows() != n)
    throw Error("ScorePointMap", "the map and the tables must have one entry per point");
  if (n == 0) return PointMapScore{};
  // The one scoring path (EstablishPairs scores every map with it too).
  return ToScore(n, image, Score(MakeTables(geodesic, agd, hks, wks), image));
}

namespace {

constexpr int kMaxEnumerated = 16;
constexpr size_t kBestInvolutions = 8;

template <class Image>
bool IsIdentity(int n, const Image& image) {
  for (int i = 0; i < n; ++i)
    if (image[i] != i) return false;
  return true;
}

// Fig. 6 on one curve of measures: the five thresholds (five independent sorts of up to
// 9! values, one per thread).
PairThresholds ThresholdsOf(const std::vector<Measures>& curve, const ThresholdOptions& options) {
  PairThresholds t;
  const std::array<double Measures::*, 5> fields = {&Measures::dmax, &Measures::dmean,
                                                    &Measures::agd, &Measures::hks, &Measures::wks};
  const std::array<double*, 5> targets = {&t.max_distortion, &t.mean_distortion, &t.agd, &t.hks,
                                          &t.wks};
  ParallelFor(5, [&](int c) {
    std::vector<double> v;
    v.reserve(curve.size());
    for (const auto& m : curve) v.push_back(m.*fields[c]);
    *targets[c] = AutomaticThreshold(std::move(v), options);
  });
  return t;
}

// Every map, scored (the paper; at most kMaxEnumerated points).
struct Row {
  std::array<signed char, kMaxEnumerated> image;
  Measures m;
};

std::vector<Row> EnumerateMaps(const Tables& tab, bool involutions_only) {
  std::vector<Row> rows;
  rows.reserve(static_cast<size_t>(MapCount(tab.n, involutions_only)));
  ForEachMap(tab.n, involutions_only, [&](const std::vector<int>& image) {
    Row r{};
    for (int i = 0; i < tab.n; ++i) r.image[i] = static_cast<signed char>(image[i]);
    r.m = Score(tab, r.image);
    rows.push_back(r);
  });
  return rows;
}

// The eight least distorted non-identity involutions, by (D_iso, image).
class BestInvolutions {
 public:
  void Offer(PointMapScore s) {
    if (best_.size() == kBestInvolutions && !ByDistortion(s, best_.back())) return;
    best_.insert(std::upper_bound(best_.begin(), best_.end(), s, ByDistortion), std::move(s));
    if (best_.size() > kBestInvolutions) best_.pop_back();
  }
  // The distortion sum a candidate must not exceed to enter (infinite until full).
  double Budget(int pairs_count) const {
    return best_.size() < kBestInvolutions ? std::numeric_limits<double>::infinity()
                                           : best_.back().mean_distortion * pairs_count;
  }
  std::vector<PointMapScore> Take() { return std::move(best_); }

 private:
  std::vector<PointMapScore> best_;
};

// Searches the maps within the D_iso bound (*bounded, by distortion) and the best
// involutions (out->best_involutions) by branch and bound.
void SearchBoundedMaps(const Tables& tab, bool involutions_only,
                       const EstablishPairsOptions& options, std::vector<PointMapScore>* bounded,
                       SymmetricPairs* out) {
  const int n = tab.n;
  const double inf = std::numeric_limits<double>::infinity();
  MapSearch within(*tab.g, involutions_only, options.search_node_limit);
  within.Run(
      inf, [&] { return options.max_mean_distortion * tab.pairs_count; },
      [&](const std::vector<int>& image) {
        const Measures m = Score(tab, image);
        if (m.dmean <= options.max_mean_distortion) bounded->push_back(ToScore(n, image, m));
      });
  BestInvolutions best;
  MapSearch involutions(*tab.g, true, options.search_node_limit);
  involutions.Run(
      inf, [&] { return best.Budget(tab.pairs_count); },
      [&](const std::vector<int>& image) {
        if (!IsIdentity(n, image)) best.Offer(ToScore(n, image, Score(tab, image)));
      });
  out->best_involutions = best.Take();
  out->search_nodes += within.nodes() + involutions.nodes();
  out->search_truncated = out->search_truncated || within.truncated() || involutions.truncated();
  std::sort(bounded->begin(), bounded->end(), ByDistortion);
}

// The same from the enumerated rows (MapSearchMethod::kEnumerate).
void BoundedMapsOfRows(const Tables& tab, const std::vector<Row>& rows,
                       const EstablishPairsOptions& options, std::vector<PointMapScore>* bounded,
                       SymmetricPairs* out) {
  BestInvolutions best;
  for (const auto& r : rows) {
    if (r.m.dmean <= options.max_mean_distortion) bounded->push_back(ToScore(tab.n, r.image, r.m));
    bool involution = !IsIdentity(tab.n, r.image);
    for (int i = 0; i < tab.n && involution; ++i) involution = r.image[r.image[i]] == i;
    if (involution) best.Offer(ToScore(tab.n, r.image, r.m));
  }
  out->best_involutions = best.Take();
  std::sort(bounded->begin(), bounded->end(), ByDistortion);
}

// Too many maps to enumerate: the curve is a fixed random sample of maps plus the low
// end the sample would miss (the bounded maps and the best involutions); the ambiguous
// maps are searched below the thresholds it gives.
void SampledThresholdsAndAmbiguous(const Tables& tab, bool involutions_only,
                                   const std::vector<PointMapScore>& bounded,
                                   const EstablishPairsOptions& options, SymmetricPairs* out) {
  const int n = tab.n;
  std::mt19937 rng(1);
  std::vector<Measures> curve;
  for (int s = 0; s < options.curve_samples; ++s) {
    const std::vector<int> image = RandomMap(n, involutions_only, rng);
    if (!IsIdentity(n, image)) curve.push_back(Score(tab, image));
  }
  const std::array<const std::vector<PointMapScore>*, 2> low_end = {&bounded,
                                                                    &out->best_involutions};
  for (const auto* list : low_end)
    for (const auto& s : *list)
      if (!s.is_identity()) curve.push_back(Score(tab, s.image));
  out->maps_scored = static_cast<long long>(curve.size());
  const PairThresholds t = out->thresholds = ThresholdsOf(curve, options.threshold);
  MapSearch ambiguous(*tab.g, involutions_only, options.search_node_limit);
  ambiguous.Run(
      t.max_distortion, [&] { return t.mean_distortion * tab.pairs_count; },
      [&](const std::vector<int>& image) {
        const Measures m = Score(tab, image);
        if (!Bad(m, t)) out->ambiguous.push_back(ToScore(n, image, m));
      });
  out->search_nodes += ambiguous.nodes();
  out->search_truncated = out->search_truncated || ambiguous.truncated();
}

// Adds the pair (i, j) to P1 (as vertex ids, smaller index first) and to the involution.
void Claim(const std::vector<int>& points, int i, int j, std::vector<bool>* claimed,
           SymmetricPairs* out) {
  (*claimed)[i] = (*claimed)[j] = true;
  out->involution[i] = j;
  out->involution[j] = i;
  out->pairs.emplace_back(points[std::min(i, j)], points[std::max(i, j)]);
}

// PairSelection::kLargestInvolution. The involution with the most pairs among those
// whose every pair is descriptor-similar and whose mean distortion is bounded; fewest
// distortion breaks ties. Partial symmetries (one leg pair swapped) are
// near-isometries of the extremities too, often with less distortion than the full
// symmetry under deformation, so distortion alone cannot choose.
void SelectLargestInvolution(const std::vector<int>& points, const Tables& tab,
                             const std::vector<PointMapScore>& bounded,
                             const EstablishPairsOptions& options, std::vector<bool>* claimed,
                             SymmetricPairs* out) {
  const int n = tab.n;
  int best_pairs = 0;
  for (const auto& s : bounded) {  // by distortion: the first of a size wins
    if (!s.is_involution()) continue;
    int pairs = 0;
    bool ok = true;
    for (int i = 0; i < n && ok; ++i) {
      const int j = s.image[i];
      if (j > i) {
        ++pairs;
        if (!SimilarPair(tab.wks, i, j, options, tab.hks)) ok = false;
      }
    }
    if (ok && pairs > best_pairs) {
      out->selected = s;
      best_pairs = pairs;
    }
  }
  if (best_pairs == 0) return;
  for (int i = 0; i < n; ++i)
    if (out->selected.image[i] > i) Claim(points, i, out->selected.image[i], claimed, out);
  // Extension: under deformation the full symmetry can exceed the bound while each of
  // its partial symmetries stays below it (TOSCA cat3: swapping the front legs 0.032,
  // the hind legs 0.032, both 0.045). Pairs of the other bounded maps, best first, join
  // the selection while they are similar and the combined map's D_iso stays within
  // union_distortion_factor x the bound.
  if (options.union_distortion_factor <= 0) return;
  const Eigen::MatrixXd& g = *tab.g;
  auto mean_distortion = [&](const std::vector<int>& image) {
    double sum = 0;
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j) sum += std::abs(g(i, j) - g(image[i], image[j]));
    return sum / tab.pairs_count;
  };
  for (const auto& s : bounded) {
    for (int i = 0; i < n; ++i) {
      const int j = s.image[i];
      if (j <= i || s.image[j] != i || (*claimed)[i] || (*claimed)[j]) continue;
      if (!SimilarPair(tab.wks, i, j, options, tab.hks)) continue;
      std::vector<int> trial = out->involution;
      trial[i] = j;
      trial[j] = i;
      if (mean_distortion(trial) > options.union_distortion_factor * options.max_mean_distortion)
        continue;
      Claim(points, i, j, claimed, out);
    }
  }
}

// PairSelection::kUnionOfAmbiguous (the paper): the union of the ambiguous maps' pairs,
// best map first; conflicts keep the first claim. Only mutual pairs are reflection
// pairs, and only similar points pair.
void UnionOfAmbiguous(const std::vector<int>& points, const Tables& tab,
                      const EstablishPairsOptions& options, std::vector<bool>* claimed,
                      SymmetricPairs* out) {
  for (const auto& m : out->ambiguous) {
    for (int i = 0; i < tab.n; ++i) {
      const int j = m.image[i];
      if (j == i || (*claimed)[i] || (*claimed)[j] || m.image[j] != i) continue;
      if (SimilarPair(tab.wks, i, j, options, tab.hks)) Claim(points, i, j, claimed, out);
    }
  }
}

// The stationary points of an involution inv of the invariant set (inv[i] = i: fixed;
// -1: dropped): a fixed point is stationary if it is equidistant (within tolerance,
// in the units of the n x n geodesic table) from the two points of every pair (an
// isometry fixing it must preserve those distances). With free_look_alikes, two such
// points that pass the pair test (SimilarPair) are left out: they may be each other's
// mirror images (a pair whose swap exceeds the distortion bound), and a stationary
// point is a constraint that maps its region onto itself.
std::vector<int> StationaryPoints(const std::vector<int>& points, const std::vector<int>& inv,
                                  const Eigen::MatrixXd& g, double tolerance,
                                  const Eigen::MatrixXd& wks, const Eigen::MatrixXd& hks,
                                  const EstablishPairsOptions& options) {
  const int n = static_cast<int>(points.size());
  std::vector<int> fixed;
  for (int i = 0; i < n; ++i) {
    if (inv[i] != i) continue;
    bool ok = true;
    for (int a = 0; a < n && ok; ++a)
      if (inv[a] > a && std::abs(g(i, a) - g(i, inv[a])) > tolerance) ok = false;
    if (ok) fixed.push_back(i);
  }
  const bool check = options.free_look_alikes && options.pair_wks_threshold > 0;
  std::vector<int> out;
  for (int i : fixed) {
    bool look_alike = false;
    for (int j : fixed)
      look_alike = look_alike || (check && j != i && SimilarPair(wks, i, j, options, hks));
    if (!look_alike) out.push_back(points[i]);
  }
  return out;
}

void AddStationaryPoints(const std::vector<int>& points, const Tables& tab,
                         const EstablishPairsOptions& options, SymmetricPairs* out) {
  const double tolerance = std::max(out->thresholds.max_distortion, out->selected.max_distortion);
  out->stationary =
      StationaryPoints(points, out->involution, *tab.g, tolerance, tab.wks, tab.hks, options);
}

}  // namespace

SymmetricPairs EstablishPairs(const std::vector<int>& points, const Eigen::MatrixXd& geodesic,
                              const Eigen::VectorXd& agd, const Eigen::MatrixXd& hks,
                              const Eigen::MatrixXd& wks, const EstablishPairsOptions& options) {
  const int n = static_cast<int>(points.size());
  if (geodesic.rows() != n || geodesic.cols() != n)
    throw Error("geodesic", "must be n x n for n invariant points");
  if (agd.size() != n || hks.rows() != n || wks.rows() != n)
    throw Error("descriptors", "must have one row per invariant point");
  if (!geodesic.allFinite()) throw Error("geodesic", "has non-finite entries");
  SymmetricPairs out;
  out.involution.resize(n);
  std::iota(out.involution.begin(), out.involution.end(), 0);
  if (n < 2) {
    out.stationary = points;
    return out;
  }
  const Tables tab = MakeTables(geodesic, agd, hks, wks);
  out.hks_difference = tab.hks;
  out.wks_difference = tab.wks;
  out.geodesic = geodesic;
  const bool invol = options.involutions_only || n > options.max_points;
  const bool search = options.search == MapSearchMethod::kBranchAndBound;
  const bool enumerate = !search || MapCount(n, invol) <= options.curve_enumeration_limit;
  if (enumerate && n > kMaxEnumerated)
    throw Error("invariant set", std::to_string(n) + " points are too many to enumerate (at most " +
                                     std::to_string(kMaxEnumerated) + ")");

  // Fig. 6 over every map when they can be enumerated (the identity is left out of the
  // curves: its exact zeros would be the first jump), and the ambiguous maps.
  std::vector<Row> rows;
  if (enumerate) {
    rows = EnumerateMaps(tab, invol);
    out.maps_scored = static_cast<long long>(rows.size());
    std::vector<Measures> curve;
    curve.reserve(rows.size());
    for (const auto& r : rows)
      if (!IsIdentity(n, r.image)) curve.push_back(r.m);
    out.thresholds = ThresholdsOf(curve, options.threshold);
    for (const auto& r : rows)
      if (!Bad(r.m, out.thresholds)) out.ambiguous.push_back(ToScore(n, r.image, r.m));
  }
  // The maps within the D_iso bound (the selection draws on them) and the best
  // involutions (hypotheses for later verification).
  std::vector<PointMapScore> bounded;
  if (search)
    SearchBoundedMaps(tab, invol, options, &bounded, &out);
  else
    BoundedMapsOfRows(tab, rows, options, &bounded, &out);
  if (!enumerate) SampledThresholdsAndAmbiguous(tab, invol, bounded, options, &out);
  std::sort(out.ambiguous.begin(), out.ambiguous.end(), ByDistortion);
  if (out.search_truncated)
    LOG(WARNING) << "EstablishPairs: the search of " << n << " points stopped at "
                 << options.search_node_limit << " nodes; P1 may miss pairs";

  std::vector<bool> claimed(n, false);
  if (options.selection == PairSelection::kLargestInvolution)
    SelectLargestInvolution(points, tab, bounded, options, &claimed, &out);
  else
    UnionOfAmbiguous(points, tab, options, &claimed, &out);
  AddStationaryPoints(points, tab, options, &out);
  return out;
}

SymmetricPairs PairsOfInvolution(const std::vector<int>& points, std::vector<int> inv,
                                 const Eigen::MatrixXd& geodesic, double tolerance,
                                 const Eigen::MatrixXd& wks_difference,
                                 const EstablishPairsOptions& options,
                                 const Eigen::MatrixXd& hks_difference) {
  SymmetricPairs out;
  const int n = static_cast<int>(points.size());
  for (int i = 0; i < n; ++i) {
    const int j = inv[i];
    if (j <= i) continue;
    if (!SimilarPair(wks_difference, i, j, options, hks_difference)) {
      inv[i] = inv[j] = -1;  // dissimilar: neither paired nor stationary
      continue;
    }
    out.pairs.emplace_back(points[i], points[j]);
  }
  out.stationary =
      StationaryPoints(points, inv, geodesic, tolerance, wks_difference, hks_difference, options);
  return out;
}

}  // namespace pcofm
