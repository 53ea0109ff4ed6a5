#include "pcofm/symmetry/establish_pairs.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>
#include <string>

#include "pcofm/error.h"

namespace pcofm {
namespace {

TEST(AutomaticThreshold, FindsTheJumpAfterTheFewSmallValues) {
  // Three near-zero values (the ambiguous maps), then a slowly rising bulk.
  std::vector<double> v = {0.0, 0.004, 0.006};
  for (int i = 0; i < 500; ++i) v.push_back(0.1 + 0.0005 * i);
  std::shuffle(v.begin(), v.end(), std::mt19937(3));
  const double t = AutomaticThreshold(v);
  EXPECT_GE(t, 0.006);
  EXPECT_LT(t, 0.1);
}

// The curve's order does not matter (values are sorted inside, by a radix sort for
// large non-negative curves, std::sort otherwise): shuffled, sorted and reversed input
// give the same threshold, on curves of both kinds.
TEST(AutomaticThreshold, OrderOfTheValuesDoesNotMatter) {
  std::mt19937 rng(11);
  std::exponential_distribution<double> e(20.0);
  for (const bool negative : {false, true}) {
    std::vector<double> v;
    for (int i = 0; i < 50000; ++i) v.push_back(e(rng) - (negative ? 0.01 : 0.0));
    v.push_back(0.0);
    v.push_back(0.0);  // ties
    std::vector<double> sorted = v;
    std::sort(sorted.begin(), sorted.end());
    std::vector<double> reversed(sorted.rbegin(), sorted.rend());
    const double t = AutomaticThreshold(sorted);
    EXPECT_EQ(AutomaticThreshold(v), t);
    EXPECT_EQ(AutomaticThreshold(reversed), t);
    EXPECT_GT(t, sorted.front());
  }
}

TEST(AutomaticThreshold, SingleSmallValue) {
  std::vector<double> v = {0.0};
  for (int i = 0; i < 100; ++i) v.push_back(0.2 + 0.001 * i);
  const double t = AutomaticThreshold(v);
  EXPECT_GE(t, 0.0);
  EXPECT_LT(t, 0.2);
}

// Points of a planar "body" symmetric under x -> -x: a stationary head, two
// hands and two feet. Euclidean distances stand in for geodesics.
struct Figure {
  std::vector<int> ids = {10, 11, 12, 13, 14};  // vertex ids
  Eigen::MatrixXd G;
  Eigen::VectorXd agd;
  Eigen::MatrixXd hks, wks;
};

Figure MakeFigure(double noise,
                  // head, left hand, right hand, left foot, right foot
                  const Eigen::MatrixXd& P = (Eigen::MatrixXd(5, 2) << 0, 1.0, -0.8, 0.3, 0.8, 0.3,
                                              -0.25, -1.0, 0.25, -1.0)
                                                 .finished()) {
  std::mt19937 rng(7);
  std::normal_distribution<double> g(0.0, noise);
  Figure f;
  f.G.resize(5, 5);
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j) f.G(i, j) = (P.row(i) - P.row(j)).norm();
  for (int i = 0; i < 5; ++i)
    for (int j = i + 1; j < 5; ++j) {
      f.G(i, j) += g(rng);
      f.G(j, i) = f.G(i, j);
    }
  f.G /= f.G.maxCoeff();
  f.agd = (Eigen::VectorXd(5) << 0.8, 0.9, 0.9, 1.0, 1.0).finished();
  f.hks = Eigen::MatrixXd(5, 3);
  f.wks = Eigen::MatrixXd(5, 3);
  // Symmetric descriptors: left and right equal, parts distinct.
  f.hks << 1, 2, 3, 2, 1, 1, 2, 1, 1, 3, 3, 1, 3, 3, 1;
  f.wks = f.hks.array() + 1.0;
  return f;
}

TEST(EstablishPairs, FindsHandAndFootPairsAndTheStationaryHead) {
  const Figure f = MakeFigure(0.002);
  const SymmetricPairs p = EstablishPairs(f.ids, f.G, f.agd, f.hks, f.wks);
  EXPECT_EQ(p.maps_scored, 120);  // 5!
  std::vector<std::pair<int, int>> pairs = p.pairs;
  std::sort(pairs.begin(), pairs.end());
  ASSERT_EQ(pairs.size(), 2u);
  EXPECT_EQ(pairs[0], std::make_pair(11, 12));
  EXPECT_EQ(pairs[1], std::make_pair(13, 14));
  ASSERT_EQ(p.stationary.size(), 1u);
  EXPECT_EQ(p.stationary[0], 10);
  // The union as one map over V is the reflection.
  EXPECT_EQ(p.involution, (std::vector<int>{0, 2, 1, 4, 3}));
  // The best non-identity involution is the reflection too.
  ASSERT_FALSE(p.best_involutions.empty());
  EXPECT_EQ(p.best_involutions[0].image, (std::vector<int>{0, 2, 1, 4, 3}));
}

TEST(EstablishPairs, InvolutionsOnlyScoresFewerMapsWithTheSameAnswer) {
  const Figure f = MakeFigure(0.002);
  EstablishPairsOptions o;
  o.involutions_only = true;
  const SymmetricPairs p = EstablishPairs(f.ids, f.G, f.agd, f.hks, f.wks, o);
  EXPECT_EQ(p.maps_scored, 26);  // involutions of 5 elements
  EXPECT_EQ(p.involution, (std::vector<int>{0, 2, 1, 4, 3}));
}

// A posed figure (cf. TOSCA cat3): swapping the hands alone or the feet alone stays
// below the D_iso bound, swapping both (the true reflection) does not.
TEST(EstablishPairs, UnionDistortionFactorJoinsThePartialSymmetries) {
  const Eigen::MatrixXd P =
      (Eigen::MatrixXd(5, 2) << 0, 1.0, -0.77, 0.34, 0.89, 0.34, -0.06, -1.06, 0.08, -1.17)
          .finished();
  const Figure f = MakeFigure(0.0, P);
  const double hands = ScorePointMap({0, 2, 1, 3, 4}, f.G, f.agd, f.hks, f.wks).mean_distortion;
  const double feet = ScorePointMap({0, 1, 2, 4, 3}, f.G, f.agd, f.hks, f.wks).mean_distortion;
  const double both = ScorePointMap({0, 2, 1, 4, 3}, f.G, f.agd, f.hks, f.wks).mean_distortion;
  EstablishPairsOptions o;
  o.max_mean_distortion = 0.03;
  ASSERT_LT(std::max(hands, feet), o.max_mean_distortion);
  ASSERT_GT(both, o.max_mean_distortion);
  ASSERT_LT(both, 1.5 * o.max_mean_distortion);

  o.union_distortion_factor = 0;  // the largest bounded involution only: one pair
  SymmetricPairs p = EstablishPairs(f.ids, f.G, f.agd, f.hks, f.wks, o);
  ASSERT_EQ(p.pairs.size(), 1u);
  EXPECT_EQ(p.pairs[0], std::make_pair(11, 12));  // the less distorted of the two

  o.union_distortion_factor = 1.5;  // the feet join: the full reflection
  p = EstablishPairs(f.ids, f.G, f.agd, f.hks, f.wks, o);
  std::vector<std::pair<int, int>> pairs = p.pairs;
  std::sort(pairs.begin(), pairs.end());
  ASSERT_EQ(pairs.size(), 2u);
  EXPECT_EQ(pairs[0], std::make_pair(11, 12));
  EXPECT_EQ(pairs[1], std::make_pair(13, 14));

  o.union_distortion_factor = 1.1;  // the combined map exceeds 1.1 x the bound
  ASSERT_GT(both, 1.1 * o.max_mean_distortion);
  EXPECT_EQ(EstablishPairs(f.ids, f.G, f.agd, f.hks, f.wks, o).pairs.size(), 1u);
}

// A random near-symmetric invariant set: `pairs` mirrored point pairs and `plane` points
// on the mirror plane (3D, Euclidean distances for geodesics, plus noise), with
// descriptors equal on mirrored points up to noise. Points are shuffled.
struct RandomSet {
  std::vector<int> ids;
  Eigen::MatrixXd G, hks, wks;
  Eigen::VectorXd agd;
  std::vector<int> truth;  // the mirror as indices into the set
};

RandomSet MakeRandomSet(int pairs, int plane, double noise, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::normal_distribution<double> e(0.0, 1.0);
  const int n = 2 * pairs + plane;
  Eigen::MatrixXd P(n, 3), D(n, 4);
  std::vector<int> mirror(n);
  for (int p = 0; p < pairs; ++p) {
    const Eigen::Vector3d x(0.2 + 0.8 * std::abs(u(rng)), u(rng), u(rng));
    const Eigen::Vector4d d(1 + u(rng), 1 + u(rng), 1 + u(rng), 1 + u(rng));
    P.row(2 * p) = x;
    P.row(2 * p + 1) = Eigen::Vector3d(-x.x(), x.y(), x.z());
    D.row(2 * p) = d;
    D.row(2 * p + 1) = d;
    mirror[2 * p] = 2 * p + 1;
    mirror[2 * p + 1] = 2 * p;
  }
  for (int q = 2 * pairs; q < n; ++q) {
    P.row(q) = Eigen::Vector3d(0, u(rng), u(rng));
    D.row(q) = Eigen::Vector4d(1 + u(rng), 1 + u(rng), 1 + u(rng), 1 + u(rng));
    mirror[q] = q;
  }
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), rng);  // order[new] = old
  std::vector<int> where(n);
  for (int i = 0; i < n; ++i) where[order[i]] = i;
  RandomSet s;
  s.G.resize(n, n);
  s.hks.resize(n, 4);
  s.agd.resize(n);
  s.truth.resize(n);
  for (int i = 0; i < n; ++i) {
    s.ids.push_back(100 + i);
    s.truth[i] = where[mirror[order[i]]];
    s.hks.row(i) = D.row(order[i]).array() + noise * e(rng);
    s.agd(i) = 1.0 + 0.1 * P.row(order[i]).norm() + noise * e(rng);
    for (int j = 0; j < n; ++j) s.G(i, j) = (P.row(order[i]) - P.row(order[j])).norm();
  }
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      s.G(i, j) = std::max(0.0, s.G(i, j) + noise * e(rng));
      s.G(j, i) = s.G(i, j);
    }
  s.G /= s.G.maxCoeff();
  s.wks = s.hks.array().square() + 0.5;
  return s;
}

void ExpectSameScores(const std::vector<PointMapScore>& a, const std::vector<PointMapScore>& b,
                      const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].image, b[i].image) << what << " " << i;
    EXPECT_EQ(a[i].mean_distortion, b[i].mean_distortion) << what << " " << i;
    EXPECT_EQ(a[i].max_distortion, b[i].max_distortion) << what << " " << i;
    EXPECT_EQ(a[i].wks_difference, b[i].wks_difference) << what << " " << i;
  }
}

// The branch and bound returns what scoring every map returns, field for field, on
// every set small enough to enumerate: both selections, both map families, bounds
// that admit few or many maps, exact and noisy symmetries.
TEST(EstablishPairs, BranchAndBoundEqualsTheEnumeration) {
  int compared = 0, with_pairs = 0;
  for (int n = 2; n <= 9; ++n) {
    for (unsigned seed = 1; seed <= (n == 9 ? 1u : 3u); ++seed) {
      const int plane = static_cast<int>(seed % 3) % (n % 2 == 1 ? 2 : 3);
      const int pairs = (n - plane) / 2;
      const RandomSet s =
          MakeRandomSet(pairs, n - 2 * pairs, seed == 2 ? 0.0 : 0.01, seed * 31 + n);
      for (const bool involutions : {false, true}) {
        for (const auto selection :
             {PairSelection::kLargestInvolution, PairSelection::kUnionOfAmbiguous}) {
          for (const double bound : {0.04, 0.15}) {
            EstablishPairsOptions o;
            o.involutions_only = involutions;
            o.selection = selection;
            o.max_mean_distortion = bound;
            o.search = MapSearchMethod::kEnumerate;
            const SymmetricPairs e = EstablishPairs(s.ids, s.G, s.agd, s.hks, s.wks, o);
            o.search = MapSearchMethod::kBranchAndBound;
            const SymmetricPairs b = EstablishPairs(s.ids, s.G, s.agd, s.hks, s.wks, o);
            const std::string what = "n " + std::to_string(n) + " seed " + std::to_string(seed) +
                                     (involutions ? " involutions" : " permutations") + " bound " +
                                     std::to_string(bound);
            EXPECT_EQ(b.pairs, e.pairs) << what;
            EXPECT_EQ(b.stationary, e.stationary) << what;
            EXPECT_EQ(b.involution, e.involution) << what;
            EXPECT_EQ(b.selected.image, e.selected.image) << what;
            EXPECT_EQ(b.selected.mean_distortion, e.selected.mean_distortion) << what;
            EXPECT_EQ(b.maps_scored, e.maps_scored) << what;
            EXPECT_EQ(b.thresholds.max_distortion, e.thresholds.max_distortion) << what;
            EXPECT_EQ(b.thresholds.wks, e.thresholds.wks) << what;
            ExpectSameScores(b.best_involutions, e.best_involutions, what + " best");
            ExpectSameScores(b.ambiguous, e.ambiguous, what + " ambiguous");
            EXPECT_FALSE(b.search_truncated);
            EXPECT_GT(b.search_nodes, 0);
            ++compared;
            with_pairs += e.pairs.empty() ? 0 : 1;
          }
        }
      }
    }
  }
  EXPECT_EQ(compared, 8 * (3 * 7 + 1));
  EXPECT_GT(with_pairs, compared / 2);  // the comparisons are about real answers
}

// 24 extremities (11 mirrored pairs, 2 on the plane) are beyond any enumeration
// (3.2e12 involutions); the search finds the whole mirror in a few thousand nodes,
// and the threshold curve is sampled.
TEST(EstablishPairs, TwentyFourPointsAreSearched) {
  const RandomSet s = MakeRandomSet(11, 2, 0.003, 5);
  const SymmetricPairs p = EstablishPairs(s.ids, s.G, s.agd, s.hks, s.wks);
  EXPECT_FALSE(p.search_truncated);
  EXPECT_LT(p.search_nodes, 1000000);
  const int samples = EstablishPairsOptions().curve_samples;
  EXPECT_GT(p.maps_scored, samples / 2);  // the sample (less identities) and the low end
  EXPECT_EQ(p.selected.image, s.truth);
  EXPECT_EQ(p.involution, s.truth);
  EXPECT_EQ(p.pairs.size(), 11u);
  std::vector<int> stationary = p.stationary, plane;
  for (int i = 0; i < 24; ++i)
    if (s.truth[i] == i) plane.push_back(s.ids[i]);
  std::sort(stationary.begin(), stationary.end());
  EXPECT_EQ(stationary, plane);
  ASSERT_FALSE(p.best_involutions.empty());
  EXPECT_EQ(p.best_involutions[0].image, s.truth);
  // The ambiguous maps, searched below the sampled thresholds, hold the mirror.
  EXPECT_TRUE(std::any_of(p.ambiguous.begin(), p.ambiguous.end(),
                          [&](const PointMapScore& m) { return m.image == s.truth; }));
  EXPECT_GT(p.thresholds.mean_distortion, 0.0);
}

TEST(EstablishPairs, ASearchCutShortSaysSo) {
  const RandomSet s = MakeRandomSet(11, 2, 0.003, 5);
  EstablishPairsOptions o;
  o.search_node_limit = 50;
  const SymmetricPairs p = EstablishPairs(s.ids, s.G, s.agd, s.hks, s.wks, o);
  EXPECT_TRUE(p.search_truncated);
  EXPECT_LE(p.search_nodes, 3 * 51);
  o.search = MapSearchMethod::kEnumerate;  // 24 points cannot be enumerated: an error, not a hang
  EXPECT_THROW(EstablishPairs(s.ids, s.G, s.agd, s.hks, s.wks, o), Error);
}

TEST(ScorePointMap, IdentityHasZeroDistortionAndAWrongMapDoesNot) {
  const Figure f = MakeFigure(0.0);
  const PointMapScore id = ScorePointMap({0, 1, 2, 3, 4}, f.G, f.agd, f.hks, f.wks);
  EXPECT_TRUE(id.is_identity());
  EXPECT_DOUBLE_EQ(id.max_distortion, 0.0);
  const PointMapScore sym = ScorePointMap({0, 2, 1, 4, 3}, f.G, f.agd, f.hks, f.wks);
  EXPECT_NEAR(sym.max_distortion, 0.0, 1e-12);
  EXPECT_TRUE(sym.is_involution());
  const PointMapScore bad =
      ScorePointMap({0, 3, 2, 1, 4}, f.G, f.agd, f.hks, f.wks);  // hand <-> foot
  EXPECT_GT(bad.mean_distortion, 0.05);
  EXPECT_GT(bad.hks_difference, 0.1);
}

// The P1 pair test: similar by WKS (below 0.15), or mutual best matches below
// pair_wks_max, or mutual best matches above it whose HKS still agree.
TEST(SimilarPair, WksThresholdMutualBestAndTheHksRoute) {
  // Points 0 and 1 are each other's best WKS match at 0.6; 2 and 3 at 0.3; 0 and 2 at
  // 0.1. Everything else 0.9.
  Eigen::MatrixXd w = Eigen::MatrixXd::Constant(5, 5, 0.9);
  w.diagonal().setZero();
  auto set = [](Eigen::MatrixXd& m, int i, int j, double v) { m(i, j) = m(j, i) = v; };
  set(w, 0, 1, 0.6);
  set(w, 2, 3, 0.3);
  set(w, 3, 4, 0.35);
  Eigen::MatrixXd h = Eigen::MatrixXd::Constant(5, 5, 0.5);
  h.diagonal().setZero();
  set(h, 0, 1, 0.05);
  const EstablishPairsOptions o;             // 0.15, 0.5, HKS 0.13
  EXPECT_TRUE(SimilarPair(w, 2, 3, o, h));   // mutual best below pair_wks_max
  EXPECT_FALSE(SimilarPair(w, 3, 4, o, h));  // 3's best match is 2
  EXPECT_TRUE(SimilarPair(w, 0, 1, o, h));   // above 0.5, but the HKS agree
  EXPECT_FALSE(SimilarPair(w, 0, 1, o));     // no HKS given: the old rule
  set(h, 0, 1, 0.2);
  EXPECT_FALSE(SimilarPair(w, 0, 1, o, h));  // the HKS disagree too
  set(h, 0, 1, 0.05);
  EstablishPairsOptions off = o;
  off.pair_hks_max = 0;
  EXPECT_FALSE(SimilarPair(w, 0, 1, off, h));
  set(w, 1, 4, 0.55);  // 1's best match is no longer 0: not mutual
  EXPECT_FALSE(SimilarPair(w, 0, 1, o, h));
  set(w, 0, 2, 0.1);
  EXPECT_TRUE(SimilarPair(w, 0, 2, o, h));  // similar: no other test
}

// free_look_alikes: two fixed points on the mirror's side of every pair that look
// alike are not stationary (they may be a mirror pair P1 left out); a fixed point with
// no look-alike is.
TEST(PairsOfInvolution, LookAlikeFixedPointsAreNotStationary) {
  // head (0, 1), hands (-1, 0) and (1, 0), two points below at (0, -1) and (0, -2):
  // every fixed point is equidistant from the two hands.
  const Eigen::MatrixXd P = (Eigen::MatrixXd(5, 2) << 0, 1, -1, 0, 1, 0, 0, -1, 0, -2).finished();
  Eigen::MatrixXd G(5, 5);
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j) G(i, j) = (P.row(i) - P.row(j)).norm();
  Eigen::MatrixXd w = Eigen::MatrixXd::Constant(5, 5, 0.8);
  w.diagonal().setZero();
  w(1, 2) = w(2, 1) = 0.05;  // the hands
  w(3, 4) = w(4, 3) = 0.05;  // the two points below look alike
  const std::vector<int> ids = {10, 11, 12, 13, 14};
  const std::vector<int> inv = {0, 2, 1, 3, 4};
  EstablishPairsOptions o;
  const SymmetricPairs freed = PairsOfInvolution(ids, inv, G, 0.01, w, o);
  ASSERT_EQ(freed.pairs.size(), 1u);
  EXPECT_EQ(freed.stationary, (std::vector<int>{10}));
  o.free_look_alikes = false;
  EXPECT_EQ(PairsOfInvolution(ids, inv, G, 0.01, w, o).stationary, (std::vector<int>{10, 13, 14}));
  o.free_look_alikes = true;
  w(3, 4) = w(4, 3) = 0.6;  // no longer alike (and no HKS given)
  EXPECT_EQ(PairsOfInvolution(ids, inv, G, 0.01, w, o).stationary, (std::vector<int>{10, 13, 14}));
}

TEST(DescriptorDifference, RelativeAndSymmetric) {
  const Eigen::Vector3d a(1, 2, 3), b(1, 2, 4);
  EXPECT_DOUBLE_EQ(DescriptorDifference(a, b), DescriptorDifference(b, a));
  EXPECT_NEAR(DescriptorDifference(a, b), 1.0 / b.norm(), 1e-15);
  EXPECT_DOUBLE_EQ(DescriptorDifference(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()), 0.0);
}

}  // namespace
}  // namespace pcofm
