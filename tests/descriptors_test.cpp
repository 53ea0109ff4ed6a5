#include "pcofm/geometry/descriptors.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include <Eigen/Geometry>

#include "pcofm/error.h"
#include "support/test_shapes.h"

namespace pcofm {
namespace {

constexpr int kK = 40;

Eigenbasis Basis(const Mesh& m, LaplacianNormalization norm) {
  EigenbasisOptions o;
  o.k = kK;
  o.normalization = norm;
  return ComputeEigenbasis(m.V, m.F, o);
}

double MaxRelativeDifference(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / a.cwiseAbs().maxCoeff();
}

class Descriptors : public ::testing::TestWithParam<LaplacianNormalization> {};

TEST_P(Descriptors, InvariantUnderRigidMotionAndUniformScale) {
  const Mesh m = testing::MirrorSymmetricBlob(3);
  Mesh moved = m;
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  moved.V = ((2.5 * m.V * R.transpose()).rowwise() + Eigen::RowVector3d(4, -1, 7)).eval();
  const Eigenbasis a = Basis(m, GetParam()), b = Basis(moved, GetParam());
  const Eigen::MatrixXd ha = HeatKernelSignature(a), hb = HeatKernelSignature(b);
  const Eigen::MatrixXd wa = WaveKernelSignature(a), wb = WaveKernelSignature(b);
  ASSERT_EQ(ha.cols(), 10);
  ASSERT_EQ(wa.cols(), 100);
  EXPECT_LT(MaxRelativeDifference(ha, hb), 1e-7);
  EXPECT_LT(MaxRelativeDifference(wa, wb), 1e-7);
}

TEST_P(Descriptors, EqualOnMirrorPairs) {
  std::vector<int> mirror;
  const Mesh m = testing::MirrorSymmetricBlob(3, &mirror);
  const Eigenbasis b = Basis(m, GetParam());
  const Eigen::MatrixXd h = HeatKernelSignature(b), w = WaveKernelSignature(b);
  Eigen::MatrixXd hm(h.rows(), h.cols()), wm(w.rows(), w.cols());
  for (int i = 0; i < m.num_vertices(); ++i) {
    hm.row(i) = h.row(mirror[i]);
    wm.row(i) = w.row(mirror[i]);
  }
  EXPECT_LT(MaxRelativeDifference(h, hm), 1e-7);
  EXPECT_LT(MaxRelativeDifference(w, wm), 1e-7);
  // Not trivial: the descriptors vary over the surface (by 10% and more, against
  // the 1e-7 asserted above) and the mirror moves most vertices.
  EXPECT_GT(h.col(0).maxCoeff() / h.col(0).minCoeff(), 1.1);
  EXPECT_GT(w.col(50).maxCoeff() / w.col(50).minCoeff(), 1.1);
  int moved = 0;
  for (int i = 0; i < m.num_vertices(); ++i) moved += mirror[i] != i;
  EXPECT_GT(moved, m.num_vertices() * 9 / 10);
}

TEST_P(Descriptors, NormalisedColumnsHaveWeightedMeanOne) {
  const Mesh m = testing::MirrorSymmetricBlob(3);
  const Eigenbasis b = Basis(m, GetParam());
  const Eigen::MatrixXd h = HeatKernelSignature(b), w = WaveKernelSignature(b);
  const double total = b.weights.sum();
  const Eigen::RowVectorXd hmean = b.weights.transpose() * h / total;
  const Eigen::RowVectorXd wmean = b.weights.transpose() * w / total;
  EXPECT_LT((hmean.array() - 1).abs().maxCoeff(), 1e-8);
  EXPECT_LT((wmean.array() - 1).abs().maxCoeff(), 1e-8);
  EXPECT_TRUE((h.array() > 0).all());
  EXPECT_TRUE((w.array() > 0).all());
}

INSTANTIATE_TEST_SUITE_P(BothNormalizations, Descriptors,
                         ::testing::Values(LaplacianNormalization::kLumpedMass,
                                           LaplacianNormalization::kNone));

// A hand-made basis with known eigenvalues: checks the documented time scales,
// energies and normalisations directly.
Eigenbasis ToyBasis() {
  Eigenbasis b;
  b.eigenvalues.resize(4);
  b.eigenvalues << 0.0, 1.0, 4.0, 16.0;
  b.eigenvectors.resize(3, 4);
  b.eigenvectors << 0.5, 0.1, 0.2, 0.3,  //
      0.5, -0.4, 0.5, 0.6,               //
      0.5, 0.7, -0.8, 0.9;
  b.weights = Eigen::Vector3d(1.0, 2.0, 1.0);
  return b;
}

TEST(HeatKernelSignature, MatchesFormulaAtEndScales) {
  const Eigenbasis b = ToyBasis();
  HksOptions o;
  o.num_scales = 3;
  o.normalize = false;
  const Eigen::MatrixXd h = HeatKernelSignature(b, o);
  ASSERT_EQ(h.cols(), 3);
  const double ln10 = std::log(10.0);
  const double times[3] = {4 * ln10 / 16.0, 4 * ln10 / 4.0, 4 * ln10 / 1.0};  // log-spaced
  for (int s = 0; s < 3; ++s)
    for (int x = 0; x < 3; ++x) {
      double expected = 0;  // lambda_0 = 0 skipped
      for (int i = 1; i < 4; ++i)
        expected += std::exp(-b.eigenvalues(i) * times[s]) * std::pow(b.eigenvectors(x, i), 2);
      EXPECT_NEAR(h(x, s), expected, 1e-14) << s << " " << x;
    }
  o.normalize = true;
  const Eigen::MatrixXd hn = HeatKernelSignature(b, o);
  for (int s = 0; s < 3; ++s) {
    double trace = 0;
    for (int i = 1; i < 4; ++i) trace += std::exp(-b.eigenvalues(i) * times[s]);
    EXPECT_NEAR(hn(1, s), h(1, s) / trace * 4.0, 1e-13);  // trace(B) = 4
  }
}

TEST(WaveKernelSignature, MatchesFormula) {
  const Eigenbasis b = ToyBasis();
  WksOptions o;
  o.num_energies = 5;
  o.variance = 0.5;
  const Eigen::MatrixXd w = WaveKernelSignature(b, o);
  // delta = (log 16 - log 1) / (5 - 1 + 4 * 0.5), s = 0.5 delta, e_j = 2 s + j delta.
  const double delta = std::log(16.0) / 6.0, s = 0.5 * delta;
  for (int j = 0; j < 5; ++j) {
    const double e = 2 * s + j * delta;
    double norm = 0;
    Eigen::Vector3d expected = Eigen::Vector3d::Zero();
    for (int i = 1; i < 4; ++i) {
      const double g = std::exp(-std::pow(e - std::log(b.eigenvalues(i)), 2) / (2 * s * s));
      norm += g;
      for (int x = 0; x < 3; ++x) expected(x) += g * std::pow(b.eigenvectors(x, i), 2);
    }
    for (int x = 0; x < 3; ++x) EXPECT_NEAR(w(x, j), 4.0 * expected(x) / norm, 1e-12);
  }
}

TEST(Descriptors, RejectBadInput) {
  Eigenbasis b = ToyBasis();
  HksOptions h;
  h.num_scales = 0;
  EXPECT_THROW(HeatKernelSignature(b, h), Error);
  WksOptions w;
  w.variance = 0;
  EXPECT_THROW(WaveKernelSignature(b, w), Error);
  Eigenbasis flat = b;
  flat.eigenvalues.setZero();
  EXPECT_THROW(HeatKernelSignature(flat), Error);
  Eigenbasis one = b;
  one.eigenvalues << 0, 1, 1, 1;
  EXPECT_THROW(WaveKernelSignature(one), Error);
}

}  // namespace
}  // namespace pcofm
