#include "pcofm/symmetry/establish_pairs.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <numeric>

#include "pcofm/error.h"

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

}  // namespace

bool SimilarPair(const Eigen::MatrixXd& d, int i, int j, const EstablishPairsOptions& options) {
  if (options.pair_wks_threshold <= 0) return true;
  if (d(i, j) < options.pair_wks_threshold) return true;
  if (d(i, j) >= options.pair_wks_max) return false;
  for (Eigen::Index x = 0; x < d.rows(); ++x) {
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

double AutomaticThreshold(std::vector<double> values, const ThresholdOptions& options) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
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
  PointMapScore s;
  s.image = image;
  double sum = 0;
  int count = 0;
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      const double d = std::abs(geodesic(i, j) - geodesic(image[i], image[j]));
      s.max_distortion = std::max(s.max_distortion, d);
      sum += d;
      ++count;
    }
    const double a = std::max(std::abs(agd(i)), std::abs(agd(image[i])));
    s.agd_difference += a > 0 ? std::abs(agd(i) - agd(image[i])) / a : 0.0;
    s.hks_difference += DescriptorDifference(hks.row(i).transpose(), hks.row(image[i]).transpose());
    s.wks_difference += DescriptorDifference(wks.row(i).transpose(), wks.row(image[i]).transpose());
  }
  s.mean_distortion = count ? sum / count : 0.0;
  if (n > 0) {
    s.agd_difference /= n;
    s.hks_difference /= n;
    s.wks_difference /= n;
  }
  return s;
}

SymmetricPairs EstablishPairs(const std::vector<int>& points, const Eigen::MatrixXd& geodesic,
                              const Eigen::VectorXd& agd, const Eigen::MatrixXd& hks,
                              const Eigen::MatrixXd& wks, const EstablishPairsOptions& options) {
  const int n = static_cast<int>(points.size());
  if (geodesic.rows() != n || geodesic.cols() != n)
    throw Error("geodesic", "must be n x n for n invariant points");
  if (agd.size() != n || hks.rows() != n || wks.rows() != n)
    throw Error("descriptors", "must have one row per invariant point");
  SymmetricPairs out;
  out.involution.resize(n);
  std::iota(out.involution.begin(), out.involution.end(), 0);
  if (n < 2) {
    out.stationary = points;
    return out;
  }

  // Pairwise descriptor differences, so that scoring a map is table look-ups.
  Eigen::MatrixXd dagd(n, n), dhks(n, n), dwks(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double a = std::max(std::abs(agd(i)), std::abs(agd(j)));
      dagd(i, j) = a > 0 ? std::abs(agd(i) - agd(j)) / a : 0.0;
      dhks(i, j) = DescriptorDifference(hks.row(i).transpose(), hks.row(j).transpose());
      dwks(i, j) = DescriptorDifference(wks.row(i).transpose(), wks.row(j).transpose());
    }

  out.hks_difference = dhks;
  out.wks_difference = dwks;
  out.geodesic = geodesic;
  struct Row {
    std::array<signed char, 16> image;
    double dmax, dmean, agd, hks, wks;
  };
  std::vector<Row> rows;
  const bool invol = options.involutions_only || n > options.max_points;
  if (n > 16) throw Error("invariant set", "more than 16 points");
  const int pairs_count = n * (n - 1) / 2;
  ForEachMap(n, invol, [&](const std::vector<int>& image) {
    Row r{};
    for (int i = 0; i < n; ++i) r.image[i] = static_cast<signed char>(image[i]);
    double mx = 0, sum = 0;
    for (int i = 0; i < n; ++i) {
      const int ti = image[i];
      for (int j = i + 1; j < n; ++j) {
        const double d = std::abs(geodesic(i, j) - geodesic(ti, image[j]));
        mx = std::max(mx, d);
        sum += d;
      }
      r.agd += dagd(i, ti);
      r.hks += dhks(i, ti);
      r.wks += dwks(i, ti);
    }
    r.dmax = mx;
    r.dmean = sum / pairs_count;
    r.agd /= n;
    r.hks /= n;
    r.wks /= n;
    rows.push_back(r);
  });
  out.maps_scored = static_cast<long long>(rows.size());

  // The identity scores exactly zero on every measure; left in, its gap to the
  // next map would be "the first jump" and nothing else would ever pass. The
  // curve is made of the other maps.
  auto is_identity = [n](const Row& r) {
    for (int i = 0; i < n; ++i)
      if (r.image[i] != i) return false;
    return true;
  };
  auto column = [&](double Row::*field) {
    std::vector<double> v;
    v.reserve(rows.size());
    for (const auto& r : rows)
      if (!is_identity(r)) v.push_back(r.*field);
    return AutomaticThreshold(std::move(v), options.threshold);
  };
  PairThresholds& t = out.thresholds;
  t.max_distortion = column(&Row::dmax);
  t.mean_distortion = column(&Row::dmean);
  t.agd = column(&Row::agd);
  t.hks = column(&Row::hks);
  t.wks = column(&Row::wks);

  auto to_score = [&](const Row& r) {
    PointMapScore s;
    s.image.assign(r.image.begin(), r.image.begin() + n);
    s.max_distortion = r.dmax;
    s.mean_distortion = r.dmean;
    s.agd_difference = r.agd;
    s.hks_difference = r.hks;
    s.wks_difference = r.wks;
    return s;
  };
  for (const auto& r : rows) {
    const bool bad = r.dmax > t.max_distortion || r.dmean > t.mean_distortion ||
                     (r.agd > t.agd && r.hks > t.hks && r.wks > t.wks);
    if (!bad) out.ambiguous.push_back(to_score(r));
  }
  auto by_distortion = [](const PointMapScore& a, const PointMapScore& b) {
    if (a.mean_distortion != b.mean_distortion) return a.mean_distortion < b.mean_distortion;
    return a.image < b.image;
  };
  std::sort(out.ambiguous.begin(), out.ambiguous.end(), by_distortion);

  // Hypotheses for later verification: the best non-identity involutions.
  {
    std::vector<PointMapScore> inv;
    for (const auto& r : rows) {
      PointMapScore s = to_score(r);
      if (!s.is_identity() && s.is_involution()) inv.push_back(std::move(s));
    }
    std::sort(inv.begin(), inv.end(), by_distortion);
    if (inv.size() > 8) inv.resize(8);
    out.best_involutions = std::move(inv);
  }

  std::vector<int>& inv = out.involution;
  std::vector<bool> claimed(n, false);
  if (options.selection == PairSelection::kLargestInvolution) {
    // The involution with the most pairs among those whose every pair is
    // descriptor-similar and whose mean distortion is bounded; fewest
    // distortion breaks ties. Partial symmetries (one leg pair swapped) are
    // near-isometries of the extremities too, often with less distortion than
    // the full symmetry under deformation, so distortion alone cannot choose.
    bool found = false;
    int best_pairs = 0;
    for (const auto& r : rows) {
      if (r.dmean > options.max_mean_distortion) continue;
      int pairs = 0;
      bool ok = true;
      for (int i = 0; i < n && ok; ++i) {
        const int j = r.image[i];
        if (r.image[j] != i) ok = false;  // not an involution
        if (j > i) {
          ++pairs;
          if (!SimilarPair(dwks, i, j, options)) ok = false;
        }
      }
      if (!ok || pairs == 0) continue;
      if (!found || pairs > best_pairs ||
          (pairs == best_pairs && r.dmean < out.selected.mean_distortion)) {
        out.selected = to_score(r);
        found = true;
        best_pairs = pairs;
      }
    }
    if (found) {
      for (int i = 0; i < n; ++i) {
        const int j = out.selected.image[i];
        if (j <= i) continue;
        claimed[i] = claimed[j] = true;
        inv[i] = j;
        inv[j] = i;
        out.pairs.emplace_back(points[i], points[j]);
      }
      // Extension: under deformation the full symmetry can exceed the bound while
      // each of its partial symmetries stays below it (TOSCA cat3: swapping the
      // front legs 0.032, the hind legs 0.032, both 0.045). Pairs of the other
      // bounded, similar involutions, best first, join the selection while the
      // combined map's D_iso stays within union_distortion_factor x the bound.
      auto mean_distortion = [&](const std::vector<int>& image) {
        double sum = 0;
        for (int i = 0; i < n; ++i)
          for (int j = i + 1; j < n; ++j)
            sum += std::abs(geodesic(i, j) - geodesic(image[i], image[j]));
        return sum / pairs_count;
      };
      std::vector<const Row*> order;
      if (options.union_distortion_factor > 0)
        for (const auto& r : rows)
          if (r.dmean <= options.max_mean_distortion) order.push_back(&r);
      std::sort(order.begin(), order.end(), [](const Row* a, const Row* b) {
        if (a->dmean != b->dmean) return a->dmean < b->dmean;
        return a->image < b->image;
      });
      for (const Row* r : order) {
        for (int i = 0; i < n; ++i) {
          const int j = r->image[i];
          if (j <= i || r->image[j] != i || claimed[i] || claimed[j]) continue;
          if (!SimilarPair(dwks, i, j, options)) continue;
          std::vector<int> trial = inv;
          trial[i] = j;
          trial[j] = i;
          if (mean_distortion(trial) >
              options.union_distortion_factor * options.max_mean_distortion)
            continue;
          claimed[i] = claimed[j] = true;
          inv = trial;
          out.pairs.emplace_back(points[i], points[j]);
        }
      }
    }
  }
  // The paper: union of the ambiguous maps' pairs, best map first; conflicts
  // keep the first claim.
  for (const auto& m : out.ambiguous) {
    if (options.selection != PairSelection::kUnionOfAmbiguous) break;
    for (int i = 0; i < n; ++i) {
      const int j = m.image[i];
      if (j == i || claimed[i] || claimed[j]) continue;
      // Only mutual pairs are reflection pairs, and only similar points pair.
      if (m.image[j] != i) continue;
      if (!SimilarPair(dwks, i, j, options)) continue;
      claimed[i] = claimed[j] = true;
      inv[i] = j;
      inv[j] = i;
      out.pairs.emplace_back(points[std::min(i, j)], points[std::max(i, j)]);
    }
  }
  // A point with no partner is stationary if it is equidistant from the two
  // points of every pair (an isometry fixing it must preserve those distances).
  const double tolerance = std::max(t.max_distortion, out.selected.max_distortion);
  for (int i = 0; i < n; ++i) {
    if (claimed[i]) continue;
    bool ok = true;
    for (int a = 0; a < n && ok; ++a) {
      if (inv[a] <= a) continue;
      if (std::abs(geodesic(i, a) - geodesic(i, inv[a])) > tolerance) ok = false;
    }
    if (ok) out.stationary.push_back(points[i]);
  }
  return out;
}

SymmetricPairs PairsOfInvolution(const std::vector<int>& points, std::vector<int> inv,
                                 const Eigen::MatrixXd& geodesic, double tolerance,
                                 const Eigen::MatrixXd& wks_difference,
                                 const EstablishPairsOptions& options) {
  SymmetricPairs out;
  const int n = static_cast<int>(points.size());
  for (int i = 0; i < n; ++i) {
    const int j = inv[i];
    if (j <= i) continue;
    if (!SimilarPair(wks_difference, i, j, options)) {
      inv[i] = inv[j] = -1;  // dissimilar: neither paired nor stationary
      continue;
    }
    out.pairs.emplace_back(points[i], points[j]);
  }
  for (int i = 0; i < n; ++i) {
    if (inv[i] != i) continue;
    bool ok = true;
    for (int a = 0; a < n && ok; ++a)
      if (inv[a] > a && std::abs(geodesic(i, a) - geodesic(i, inv[a])) > tolerance) ok = false;
    if (ok) out.stationary.push_back(points[i]);
  }
  return out;
}

}  // namespace pcofm
