#include "pcofm/symmetry/establish_pairs.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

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

TEST(DescriptorDifference, RelativeAndSymmetric) {
  const Eigen::Vector3d a(1, 2, 3), b(1, 2, 4);
  EXPECT_DOUBLE_EQ(DescriptorDifference(a, b), DescriptorDifference(b, a));
  EXPECT_NEAR(DescriptorDifference(a, b), 1.0 / b.norm(), 1e-15);
  EXPECT_DOUBLE_EQ(DescriptorDifference(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()), 0.0);
}

}  // namespace
}  // namespace pcofm
