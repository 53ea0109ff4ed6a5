#include "pcofm/fmap/zoomout.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <Eigen/QR>

#include "pcofm/error.h"
#include "pcofm/fmap/solvers.h"
#include "support/random_matrices.h"

namespace pcofm {
namespace {

using testing::Gaussian;
using testing::RandomOrthogonal;

// n = 2m rows with an exact involution T(x) = x + m mod n; column j of the basis is
// even or odd under T, so the true functional map is C = diag(+-1).
struct Involution {
  Eigen::MatrixXd phi;
  Eigen::MatrixXd C;
};

Involution MakeInvolution(int m, int k, std::mt19937& rng) {
  Involution s;
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(Gaussian(m, k, rng));
  const Eigen::MatrixXd U = qr.householderQ() * Eigen::MatrixXd::Identity(m, k);
  s.phi.resize(2 * m, k);
  s.C = Eigen::MatrixXd::Zero(k, k);
  for (int j = 0; j < k; ++j) {
    const double sign = j % 3 == 1 ? -1.0 : 1.0;
    s.phi.col(j).head(m) = U.col(j);
    s.phi.col(j).tail(m) = sign * U.col(j);
    s.C(j, j) = sign;
  }
  return s;
}

TEST(SampleVertices, SortedDistinctAndReproducible) {
  const std::vector<int> a = SampleVertices(1000, 50, 7);
  ASSERT_EQ(a.size(), 50u);
  EXPECT_TRUE(std::is_sorted(a.begin(), a.end()));
  EXPECT_EQ(std::adjacent_find(a.begin(), a.end()), a.end());
  EXPECT_GE(a.front(), 0);
  EXPECT_LT(a.back(), 1000);
  EXPECT_EQ(a, SampleVertices(1000, 50, 7));
  EXPECT_NE(a, SampleVertices(1000, 50, 8));
  // Spread over the range, not a block of it.
  EXPECT_LT(a.front(), 200);
  EXPECT_GT(a.back(), 800);
  std::vector<int> all(20);
  for (int i = 0; i < 20; ++i) all[i] = i;
  EXPECT_EQ(SampleVertices(20, 20, 3), all);
  EXPECT_EQ(SampleVertices(20, 500, 3), all);
  EXPECT_THROW(SampleVertices(0, 5, 1), Error);
  EXPECT_THROW(SampleVertices(10, 0, 1), Error);
}

TEST(ZoomOut, RecoversAnExactInvolutionFromItsLeadingBlock) {
  std::mt19937 rng(3);
  const int k = 15;
  const Involution s = MakeInvolution(80, k, rng);
  for (int step : {1, 4}) {
    ZoomOutLoopOptions o;
    o.step = step;
    const ZoomOutRun run = ZoomOutOnSample(s.C.topLeftCorner(3, 3), s.phi, {}, k, o);
    EXPECT_LT((run.C - s.C).norm(), 1e-10) << "step " << step;
    EXPECT_EQ(run.steps, (k - 3 + step - 1) / step);
    ASSERT_EQ(run.map.size(), s.phi.rows());
    for (int x = 0; x < 160; ++x) EXPECT_EQ(run.map[x], (x + 80) % 160);
  }
}

TEST(ZoomOut, AWeightIsARepeatedRow) {
  // The least squares of the loop weigh row i by w_i: weight 2 on a row is the same
  // problem as the row written twice. A random basis has no exact map, so the fits
  // have residuals and the weights change them.
  std::mt19937 rng(5);
  const int k = 8;
  const Eigen::MatrixXd phi = Gaussian(80, k, rng);
  const Eigen::MatrixXd C0 = RandomOrthogonal(4, 1, rng);
  Eigen::VectorXd w = Eigen::VectorXd::Ones(80);
  Eigen::MatrixXd twice(80 + 10, k);
  twice.topRows(80) = phi;
  for (int i = 0; i < 10; ++i) {
    w(3 * i) = 2.0;
    twice.row(80 + i) = phi.row(3 * i);
  }
  ZoomOutLoopOptions o;
  o.search.method = NearestNeighborMethod::kBruteForce;  // ties go to the first copy
  const ZoomOutRun weighted = ZoomOutOnSample(C0, phi, w, k, o);
  const ZoomOutRun repeated = ZoomOutOnSample(C0, twice, {}, k, o);
  const ZoomOutRun plain = ZoomOutOnSample(C0, phi, {}, k, o);
  EXPECT_LT((weighted.C - repeated.C).norm(), 1e-10);
  EXPECT_GT((weighted.C - plain.C).norm(), 1e-6);  // the weights are used
}

TEST(ZoomOut, OrthogonalStepsAndStartIterations) {
  std::mt19937 rng(9);
  const int k = 10;
  const Involution s = MakeInvolution(60, k, rng);
  const Eigen::MatrixXd noisy = s.C.topLeftCorner(6, 6) + 0.002 * Gaussian(6, 6, rng);
  // No growth and no start iteration: C0 comes back as it is.
  const ZoomOutRun same = ZoomOutOnSample(noisy, s.phi, {}, 6);
  EXPECT_EQ(same.steps, 0);
  EXPECT_EQ((same.C - noisy).norm(), 0.0);
  EXPECT_TRUE(same.map.empty());
  // One ICP step at size 6 fits the true map, which the noisy C0 already finds.
  ZoomOutLoopOptions icp;
  icp.iterations_at_start = 1;
  const ZoomOutRun one = ZoomOutOnSample(noisy, s.phi, {}, 6, icp);
  EXPECT_EQ(one.steps, 1);
  for (int x = 0; x < 120; ++x) ASSERT_EQ(one.map[x], (x + 60) % 120);
  EXPECT_LT((one.C - s.C.topLeftCorner(6, 6)).norm(), 1e-10);
  // Orthogonal steps: every C is projected, also away from the truth.
  ZoomOutLoopOptions orth;
  orth.orthogonal = true;
  const Eigen::MatrixXd far = RandomOrthogonal(4, 1, rng);
  const ZoomOutRun projected = ZoomOutOnSample(far, s.phi, {}, k, orth);
  EXPECT_LT((projected.C.transpose() * projected.C - Eigen::MatrixXd::Identity(k, k)).norm(),
            1e-12);
}

TEST(ZoomOut, SymmetricStepsAreTheSymmetricPartOfThePlainFit) {
  // A noisy basis of an exact involution: the nearest-neighbour map of one step from the
  // true leading block is the same with and without `symmetric`, so the symmetric fit is
  // the symmetric part of the plain one, and (the true C being symmetric, and the
  // symmetric part an orthogonal projection) no farther from the truth.
  std::mt19937 rng(11);
  const int k = 12;
  Involution s = MakeInvolution(90, k, rng);
  s.phi += 0.01 * Gaussian(180, k, rng);
  ZoomOutLoopOptions plain;
  plain.iterations_at_start = 1;
  ZoomOutLoopOptions sym = plain;
  sym.symmetric = true;
  const ZoomOutRun p = ZoomOutOnSample(s.C, s.phi, {}, k, plain);
  const ZoomOutRun q = ZoomOutOnSample(s.C, s.phi, {}, k, sym);
  ASSERT_EQ(p.map, q.map);
  EXPECT_GT((p.C - p.C.transpose()).norm(), 1e-4);  // the plain fit is not symmetric
  EXPECT_EQ((q.C - q.C.transpose()).norm(), 0.0);
  EXPECT_LT((q.C - 0.5 * (p.C + p.C.transpose())).norm(), 1e-12);
  EXPECT_LT((q.C - s.C).norm(), (p.C - s.C).norm());
  // Grown from a 3 x 3 block, every step's C is symmetric; the exact involution is still
  // recovered from its clean basis.
  const Involution clean = MakeInvolution(80, k, rng);
  sym.iterations_at_start = 0;
  sym.step = 3;
  const ZoomOutRun grown = ZoomOutOnSample(clean.C.topLeftCorner(3, 3), clean.phi, {}, k, sym);
  EXPECT_LT((grown.C - clean.C).norm(), 1e-10);
}

TEST(ZoomOut, RejectsInconsistentSizes) {
  std::mt19937 rng(1);
  const Involution s = MakeInvolution(10, 6, rng);
  const Eigen::MatrixXd C0 = Eigen::MatrixXd::Identity(3, 3);
  EXPECT_THROW(ZoomOutOnSample(C0, s.phi, {}, 2), Error);                        // k_end < k0
  EXPECT_THROW(ZoomOutOnSample(C0, s.phi, {}, 7), Error);                        // > basis columns
  EXPECT_THROW(ZoomOutOnSample(C0, s.phi.topRows(4), {}, 6), Error);             // rows < k_end
  EXPECT_THROW(ZoomOutOnSample(C0, s.phi, Eigen::VectorXd::Ones(5), 6), Error);  // weights
  EXPECT_THROW(ZoomOutOnSample(Eigen::MatrixXd(3, 2), s.phi, {}, 6), Error);     // not square
  ZoomOutLoopOptions o;
  o.step = 0;
  EXPECT_THROW(ZoomOutOnSample(C0, s.phi, {}, 6, o), Error);
}

}  // namespace
}  // namespace pcofm
