#include "pcofm/manifolds/orthogonal_group.h"

#include <ceres/manifold_test_utils.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <random>

#include <Eigen/LU>
#include <Eigen/QR>

namespace pcofm {
namespace {

using Retraction = OrthogonalGroupManifold::Retraction;
using RowMatrix = OrthogonalGroupManifold::RowMatrix;

// A Haar-ish random orthogonal matrix with the requested determinant.
RowMatrix RandomOrthogonal(int n, int det, std::mt19937& rng) {
  std::normal_distribution<double> normal;
  Eigen::MatrixXd G(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) G(i, j) = normal(rng);
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(G);
  Eigen::MatrixXd Q = qr.householderQ();
  if ((Q.determinant() > 0) != (det > 0)) Q.col(0) *= -1.0;
  return Q;
}

ceres::Vector RandomTangent(int size, double norm, std::mt19937& rng) {
  std::normal_distribution<double> normal;
  ceres::Vector d(size);
  for (int i = 0; i < size; ++i) d(i) = normal(rng);
  if (size > 0) d *= norm / d.norm();
  return d;
}

ceres::Vector Flat(const RowMatrix& M) {
  return Eigen::Map<const ceres::Vector>(M.data(), M.size());
}

double OrthogonalityError(const double* x, int n) {
  Eigen::Map<const RowMatrix> X(x, n, n);
  return (X.transpose() * X - RowMatrix::Identity(n, n)).norm();
}

struct Case {
  int n;
  Retraction retraction;
};

class OrthogonalGroupInvariants : public ::testing::TestWithParam<Case> {};

TEST_P(OrthogonalGroupInvariants, CeresManifoldInvariantsHold) {
  const auto [n, retraction] = GetParam();
  const OrthogonalGroupManifold manifold(n, retraction);
  EXPECT_EQ(manifold.AmbientSize(), n * n);
  EXPECT_EQ(manifold.TangentSize(), n * (n - 1) / 2);
  std::mt19937 rng(1234 + n);
  // Numeric differentiation of the exponential's Minus at n = 50 takes ~10 s per point:
  // there only the det = -1 component (where reflections live) is checked.
  const bool slow = n >= 50 && retraction == Retraction::kExponential;
  for (int det : {-1, +1}) {
    if (slow && det > 0) continue;
    SCOPED_TRACE(::testing::Message() << "n = " << n << ", det = " << det);
    const ceres::Vector x = Flat(RandomOrthogonal(n, det, rng));
    const ceres::Vector delta = RandomTangent(manifold.TangentSize(), 0.7, rng);
    ceres::Vector y(n * n);
    const ceres::Vector step = RandomTangent(manifold.TangentSize(), 1.3, rng);
    ASSERT_TRUE(manifold.Plus(x.data(), step.data(), y.data()));
    using namespace ceres;  // the macro names Ceres's matchers unqualified
    EXPECT_THAT_MANIFOLD_INVARIANTS_HOLD(manifold, x, delta, y, 1e-8);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Sizes, OrthogonalGroupInvariants,
    ::testing::Values(Case{3, Retraction::kCayley}, Case{10, Retraction::kCayley},
                      Case{50, Retraction::kCayley}, Case{3, Retraction::kExponential},
                      Case{10, Retraction::kExponential}, Case{50, Retraction::kExponential}),
    [](const auto& info) {
      return std::string(info.param.retraction == Retraction::kCayley ? "Cayley" : "Exponential") +
             std::to_string(info.param.n);
    });

// The scaled chart (a metric for L-BFGS) is a manifold too, with the same points.
TEST(OrthogonalGroupScaledChart, CeresManifoldInvariantsHoldAndPointsAgree) {
  std::mt19937 rng(99);
  for (int n : {4, 12}) {
    std::uniform_real_distribution<double> uniform(0.2, 5.0);
    const int t = n * (n - 1) / 2;
    Eigen::VectorXd scale(t);
    for (int m = 0; m < t; ++m) scale(m) = uniform(rng);
    const OrthogonalGroupManifold scaled(n, Retraction::kCayley, scale), plain(n);
    const ceres::Vector x = Flat(RandomOrthogonal(n, -1, rng));
    const ceres::Vector delta = RandomTangent(t, 0.4, rng);
    ceres::Vector y(n * n), y_plain(n * n);
    ASSERT_TRUE(scaled.Plus(x.data(), delta.data(), y.data()));
    // Plus in scaled coordinates d is Plus in orthonormal coordinates s .* d.
    const ceres::Vector sd = scale.cwiseProduct(delta);
    ASSERT_TRUE(plain.Plus(x.data(), sd.data(), y_plain.data()));
    EXPECT_LT((y - y_plain).norm(), 1e-13);
    using namespace ceres;
    EXPECT_THAT_MANIFOLD_INVARIANTS_HOLD(scaled, x, delta, y, 1e-8);
    // The tangent gradient is the orthonormal one times the scales.
    const ceres::Vector G = RandomTangent(n * n, 1.0, rng);
    ceres::Vector ts(t), tp(t);
    scaled.RightMultiplyByPlusJacobian(x.data(), 1, G.data(), ts.data());
    plain.RightMultiplyByPlusJacobian(x.data(), 1, G.data(), tp.data());
    EXPECT_LT((ts - scale.cwiseProduct(tp)).norm(), 1e-13);
  }
}

class OrthogonalGroupRetraction : public ::testing::TestWithParam<Retraction> {};

TEST_P(OrthogonalGroupRetraction, ThousandChainedStepsStayOrthogonalAndKeepDet) {
  const int n = 30;
  const OrthogonalGroupManifold manifold(n, GetParam());
  std::mt19937 rng(7);
  for (int det : {+1, -1}) {
    RowMatrix X = RandomOrthogonal(n, det, rng);
    RowMatrix Y(n, n);
    for (int step = 0; step < 1000; ++step) {
      const ceres::Vector d = RandomTangent(manifold.TangentSize(), 0.5, rng);
      ASSERT_TRUE(manifold.Plus(X.data(), d.data(), Y.data()));
      X = Y;
    }
    EXPECT_LT(OrthogonalityError(X.data(), n), 1e-12) << "det " << det;
    EXPECT_NEAR(X.determinant(), det, 1e-10);
  }
}

TEST_P(OrthogonalGroupRetraction, PlusIsFirstOrderXTimesSkew) {
  // Plus(X, t d) = X (I + t S) + O(t^2): the retraction's derivative is the identity.
  const int n = 6;
  const OrthogonalGroupManifold manifold(n, GetParam());
  std::mt19937 rng(3);
  const RowMatrix X = RandomOrthogonal(n, -1, rng);
  const ceres::Vector d = RandomTangent(manifold.TangentSize(), 1.0, rng);
  const RowMatrix S = manifold.Skew(d.data());
  EXPECT_NEAR((S + S.transpose()).norm(), 0.0, 1e-15);
  EXPECT_NEAR(S.norm(), d.norm(), 1e-12);  // skew() is an isometry
  const double t = 1e-5;
  const ceres::Vector td = t * d;
  RowMatrix Y(n, n);
  ASSERT_TRUE(manifold.Plus(X.data(), td.data(), Y.data()));
  EXPECT_LT((Y - X * (RowMatrix::Identity(n, n) + t * S)).norm(), 1e-9);
}

TEST_P(OrthogonalGroupRetraction, MinusRefusesTheOtherComponent) {
  const int n = 5;
  const OrthogonalGroupManifold manifold(n, GetParam());
  std::mt19937 rng(11);
  const RowMatrix X = RandomOrthogonal(n, +1, rng);
  const RowMatrix Y = RandomOrthogonal(n, -1, rng);
  ceres::Vector d(manifold.TangentSize());
  EXPECT_FALSE(manifold.Minus(Y.data(), X.data(), d.data()));
}

INSTANTIATE_TEST_SUITE_P(Retractions, OrthogonalGroupRetraction,
                         ::testing::Values(Retraction::kCayley, Retraction::kExponential),
                         [](const auto& info) {
                           return std::string(info.param == Retraction::kCayley ? "Cayley"
                                                                                : "Exponential");
                         });

TEST(OrthogonalGroup, RightMultiplyByPlusJacobianEqualsTheDenseProduct) {
  for (int n : {2, 7, 40}) {
    const OrthogonalGroupManifold manifold(n);
    std::mt19937 rng(n);
    const RowMatrix X = RandomOrthogonal(n, n % 2 ? -1 : 1, rng);
    RowMatrix J(manifold.AmbientSize(), manifold.TangentSize());
    ASSERT_TRUE(manifold.PlusJacobian(X.data(), J.data()));
    for (int rows : {1, 4}) {
      const RowMatrix G = RowMatrix::Random(rows, manifold.AmbientSize());
      RowMatrix actual(rows, manifold.TangentSize());
      ASSERT_TRUE(manifold.RightMultiplyByPlusJacobian(X.data(), rows, G.data(), actual.data()));
      const RowMatrix expected = G * J;
      EXPECT_LT((actual - expected).norm(), 1e-12 * (1.0 + expected.norm())) << n;
    }
  }
}

TEST(OrthogonalGroup, PlusJacobianColumnsAreOrthonormal) {
  // The tangent frame is orthonormal in the Frobenius metric: J^T J = I.
  const int n = 8;
  const OrthogonalGroupManifold manifold(n);
  std::mt19937 rng(5);
  const RowMatrix X = RandomOrthogonal(n, -1, rng);
  RowMatrix J(manifold.AmbientSize(), manifold.TangentSize());
  ASSERT_TRUE(manifold.PlusJacobian(X.data(), J.data()));
  const RowMatrix JtJ = J.transpose() * J;
  EXPECT_LT((JtJ - RowMatrix::Identity(JtJ.rows(), JtJ.cols())).norm(), 1e-12);
}

TEST(OrthogonalGroup, OneByOneHasNoTangent) {
  const OrthogonalGroupManifold manifold(1);
  EXPECT_EQ(manifold.TangentSize(), 0);
  const double x = -1.0;
  double y = 0.0;
  EXPECT_TRUE(manifold.Plus(&x, nullptr, &y));
  EXPECT_EQ(y, -1.0);
}

}  // namespace
}  // namespace pcofm
