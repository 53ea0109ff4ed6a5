#include "pcofm/symmetry/constraints.h"

#include <gtest/gtest.h>

#include <random>

namespace pcofm {
namespace {

TEST(SdfThreshold, MinimumOfTheThickestCluster) {
  std::vector<double> values;
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-0.02, 0.02);
  for (double c : {0.1, 0.3, 0.55, 0.9})
    for (int i = 0; i < 200; ++i) values.push_back(c + u(rng));
  Eigen::VectorXd sdf = Eigen::Map<Eigen::VectorXd>(values.data(), values.size());
  const double t = SdfThreshold(sdf);
  double expected = 1;
  for (double v : values)
    if (v > 0.8) expected = std::min(expected, v);
  EXPECT_DOUBLE_EQ(t, expected);
}

TEST(GrowRegionPair, StopsWhereTheSdfReachesTheBodyAndStaysApart) {
  // A line of 200 vertices: distance from vertex 0 is i, from vertex 199 is 199 - i;
  // SDF is thin (0.1) near both ends and thick (1.0) in the middle 100.
  const int n = 200;
  Eigen::VectorXd d0(n), d1(n), sdf(n);
  for (int i = 0; i < n; ++i) {
    d0(i) = i;
    d1(i) = n - 1 - i;
    sdf(i) = (i >= 50 && i < 150) ? 1.0 : 0.1;
  }
  RegionGrowingOptions o;
  o.min_radius = 0.05;
  o.max_radius = 0.5;
  o.radius_step = 0.01;
  const RegionPair p = GrowRegionPair(0, n - 1, d0, d1, sdf, 0.5, n - 1, o);
  // Mean SDF over [0, r) crosses 0.5 when (50*0.1 + (r-50)*1.0)/r = 0.5 -> r = 90.
  EXPECT_GT(p.source.radius, 50);
  EXPECT_LE(p.source.radius, 90);
  EXPECT_DOUBLE_EQ(p.source.radius, p.target.radius);
  for (int v : p.source.vertices) EXPECT_LT(d0(v), p.source.radius);
  for (int v : p.target.vertices) EXPECT_LT(d1(v), p.target.radius);
  // Never half-way: the disks are disjoint.
  EXPECT_LE(p.source.radius, 0.5 * (n - 1));
}

// A 1-D "basis": the first k columns of the identity on k vertices (w = 1).
Eigenbasis IdentityBasis(int n) {
  Eigenbasis b;
  b.eigenvalues = Eigen::VectorXd::LinSpaced(n, 0, 1);
  b.eigenvectors = Eigen::MatrixXd::Identity(n, n);
  b.weights = Eigen::VectorXd::Ones(n);
  return b;
}

TEST(RegionalConstraints, RingsMapToTheirMirrorRings) {
  const int n = 20;
  const Eigenbasis basis = IdentityBasis(n);
  Eigen::VectorXd d0(n), d1(n);
  for (int i = 0; i < n; ++i) {
    d0(i) = i;
    d1(i) = n - 1 - i;
  }
  const RegionPair p = FixedRegionPair(0, n - 1, d0, d1, 4.0);
  const ConstraintColumns c = RegionalConstraints(basis, {p}, 2);
  ASSERT_EQ(c.size(), 4);  // two rings, both directions
  // The mirror permutation (i -> n-1-i) satisfies C A = B exactly.
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i) C(n - 1 - i, i) = 1;
  EXPECT_NEAR((C * c.A - c.B).norm(), 0.0, 1e-12);
  // ... and the identity does not.
  EXPECT_GT((c.A - c.B).norm(), 1.0);
  for (int j = 0; j < c.size(); ++j) EXPECT_NEAR(c.A.col(j).norm(), 1.0, 1e-12);
}

TEST(DescriptorConstraints, UnitColumnsAndAEqualsB) {
  const Eigenbasis basis = IdentityBasis(10);
  const Eigen::MatrixXd f = Eigen::MatrixXd::Random(10, 3);
  const ConstraintColumns c = DescriptorConstraints(basis, f);
  EXPECT_EQ(c.A, c.B);
  for (int j = 0; j < 3; ++j) EXPECT_NEAR(c.A.col(j).norm(), 1.0, 1e-12);
}

}  // namespace
}  // namespace pcofm
