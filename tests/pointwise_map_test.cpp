#include "pcofm/fmap/pointwise_map.h"
#include "support/random_matrices.h"

#include <gtest/gtest.h>
#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <Eigen/QR>

#include <algorithm>
#include <numeric>
#include <random>

#include "pcofm/error.h"

namespace pcofm {
namespace {

using testing::Gaussian;

std::vector<int> BruteForceNearest(const Eigen::MatrixXd& P, const Eigen::MatrixXd& Q) {
  std::vector<int> out(Q.rows());
  for (Eigen::Index q = 0; q < Q.rows(); ++q) {
    Eigen::Index best = 0;
    (P.rowwise() - Q.row(q)).rowwise().squaredNorm().minCoeff(&best);
    out[q] = static_cast<int>(best);
  }
  return out;
}

PointwiseMapOptions Method(NearestNeighborMethod m, int threads = 1) {
  PointwiseMapOptions o;
  o.method = m;
  o.num_threads = threads;
  o.kdtree_dims = 3;  // force many fallbacks to the radius search
  o.rerank_candidates = 4;
  return o;
}

TEST(NearestRows, EveryMethodIsExact) {
  std::mt19937 rng(20);
  for (int d : {1, 3, 20}) {
    const Eigen::MatrixXd P = Gaussian(2000, d, rng);
    // Queries near data points and far from them.
    Eigen::MatrixXd Q(3000, d);
    Q.topRows(1500) = P.topRows(1500) + 0.05 * Gaussian(1500, d, rng);
    Q.bottomRows(1500) = 2.0 * Gaussian(1500, d, rng);
    const std::vector<int> expected = BruteForceNearest(P, Q);
    for (auto m : {NearestNeighborMethod::kBruteForce, NearestNeighborMethod::kKdTree,
                   NearestNeighborMethod::kKdTreeReranked}) {
      for (int threads : {1, 2}) {
        Eigen::VectorXd dist;
        const auto got = NearestRows(P, Q, Method(m, threads), &dist);
        EXPECT_EQ(got, expected) << "d " << d << " method " << static_cast<int>(m);
        ASSERT_EQ(dist.size(), Q.rows());
        EXPECT_NEAR(dist(7), (P.row(expected[7]) - Q.row(7)).norm(), 1e-12);
      }
    }
  }
}

// Brute force filters with single-precision products and decides in double: points
// closer to each other than float can tell apart (1e-9 at norm ~10, far below float's
// resolution of ~1e-6 there) are still ranked exactly, and exact ties go to the smaller
// index.
TEST(NearestRows, BruteForceRanksNearTiesInDouble) {
  std::mt19937 rng(21);
  const int d = 60;
  const Eigen::MatrixXd base = 10.0 * Gaussian(300, d, rng);
  Eigen::MatrixXd P(900, d);
  P.topRows(300) = base;
  P.middleRows(300, 300) = base + 1e-9 * Gaussian(300, d, rng);  // near twins
  P.bottomRows(300) = base;                                      // exact twins
  // Queries near each base point, displaced a little towards or away from its twin.
  Eigen::MatrixXd Q = base + 1e-3 * Gaussian(300, d, rng);
  for (Eigen::Index i = 0; i < 300; i += 2)
    Q.row(i) = base.row(i) + 1e-7 * (P.row(300 + i) - base.row(i)).normalized();
  const std::vector<int> expected = BruteForceNearest(P, Q);  // ties: first index
  for (int threads : {1, 2}) {
    Eigen::VectorXd dist;
    const auto got = NearestRows(P, Q, Method(NearestNeighborMethod::kBruteForce, threads), &dist);
    ASSERT_EQ(got.size(), expected.size());
    int twins_won = 0;
    for (size_t q = 0; q < got.size(); ++q) {
      const double want = (P.row(expected[q]) - Q.row(q)).squaredNorm();
      const double have = (P.row(got[q]) - Q.row(q)).squaredNorm();
      EXPECT_EQ(got[q], expected[q]) << "query " << q << ": " << have << " vs " << want;
      EXPECT_LT(got[q], 600) << "an exact twin beat its first copy";
      twins_won += got[q] >= 300 ? 1 : 0;
    }
    EXPECT_GT(twins_won, 100);  // the near twins are often the nearest: ranked, not guessed
  }
}

TEST(NearestRows, RejectsBadShapes) {
  EXPECT_THROW(NearestRows(Eigen::MatrixXd(0, 3), Eigen::MatrixXd::Zero(2, 3)), Error);
  EXPECT_THROW(NearestRows(Eigen::MatrixXd::Zero(4, 3), Eigen::MatrixXd::Zero(2, 2)), Error);
}

std::vector<int> RandomPermutation(int n, std::mt19937& rng) {
  std::vector<int> p(n);
  std::iota(p.begin(), p.end(), 0);
  std::shuffle(p.begin(), p.end(), rng);
  return p;
}

TEST(PointwiseMap, RecoversAPermutationFromItsFunctionalMap) {
  // A complete orthonormal basis (k = n): C = Phi^T P Phi is exact and orthogonal.
  std::mt19937 rng(21);
  const int n = 80;
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(Gaussian(n, n, rng));
  const Eigen::MatrixXd Phi = qr.householderQ();
  const Eigen::VectorXd w = Eigen::VectorXd::Ones(n);
  const std::vector<int> T = RandomPermutation(n, rng);
  std::vector<int> Tinv(n);
  for (int y = 0; y < n; ++y) Tinv[T[y]] = y;
  const Eigen::MatrixXd C = PointwiseToFunctional(Tinv, Phi, w);  // P(x, T^{-1}(x)) = 1
  EXPECT_LT((C.transpose() * C - Eigen::MatrixXd::Identity(n, n)).norm(), 1e-12);
  // C maps the coefficients of f to those of f o T^{-1}.
  const Eigen::VectorXd f = Gaussian(n, 1, rng);
  Eigen::VectorXd g(n);
  for (int y = 0; y < n; ++y) g(T[y]) = f(y);
  EXPECT_LT((C * (Phi.transpose() * f) - Phi.transpose() * g).norm(), 1e-12);
  for (auto m : {NearestNeighborMethod::kBruteForce, NearestNeighborMethod::kKdTree,
                 NearestNeighborMethod::kKdTreeReranked}) {
    EXPECT_EQ(FunctionalToPointwise(C, Phi, Method(m)), T);
    EXPECT_EQ(FunctionalToPointwise(C.transpose(), Phi, Method(m)), Tinv);  // the preimages
  }
}

TEST(PointwiseMap, RecoversAnInvolutionInATruncatedInvariantBasis) {
  // n = 2m points, T(x) = x + m mod n; k < n columns, each even or odd under T, with
  // non-uniform weights: Phi^T diag(w) Phi = I, w(T(x)) = w(x).
  std::mt19937 rng(22);
  const int m = 400, n = 2 * m, k = 10;
  Eigen::VectorXd wm = 0.5 + Eigen::ArrayXd::Random(m) * 0.25 + 0.25;
  Eigen::VectorXd w(n);
  w << wm, wm;
  Eigen::MatrixXd Phi(n, k);
  const Eigen::MatrixXd U = Gaussian(m, k, rng);
  int odd = 0;
  for (int j = 0; j < k; ++j) {
    const double s = (j % 4 == 3) ? -1.0 : 1.0;
    odd += s < 0;
    Phi.col(j) << U.col(j), s * U.col(j);
  }
  // Orthonormalise in diag(w) within the even and odd blocks (they are already
  // w-orthogonal to each other): Cholesky of the Gram matrix.
  const Eigen::MatrixXd G = Phi.transpose() * w.asDiagonal() * Phi;
  Eigen::MatrixXd Gm = G;
  for (int i = 0; i < k; ++i)
    for (int j = 0; j < k; ++j)
      if (((i % 4 == 3) != (j % 4 == 3))) Gm(i, j) = 0.0;
  Eigen::LLT<Eigen::MatrixXd> llt(Gm);
  Phi = Phi * Eigen::MatrixXd(llt.matrixU()).inverse();
  ASSERT_LT((Phi.transpose() * w.asDiagonal() * Phi - Eigen::MatrixXd::Identity(k, k)).norm(),
            1e-10);
  std::vector<int> T(n);
  for (int x = 0; x < n; ++x) T[x] = (x + m) % n;
  const Eigen::MatrixXd C = PointwiseToFunctional(T, Phi, w);
  EXPECT_LT((C.transpose() * C - Eigen::MatrixXd::Identity(k, k)).norm(), 1e-10);
  EXPECT_NEAR(C.determinant(), odd % 2 ? -1.0 : 1.0, 1e-10);  // (-1)^(number of odd)
  EXPECT_EQ(FunctionalToPointwise(C, Phi), T);
  // Fewer basis columns than the given C: an error naming the basis.
  EXPECT_THROW(FunctionalToPointwise(C, Phi.leftCols(k - 1)), Error);

  // Restricted search: the first half may only map into [m, m + 100); everything else free.
  SearchGroup g;
  for (int x = 0; x < m; ++x) g.sources.push_back(x);
  for (int x = m; x < m + 100; ++x) g.targets.push_back(x);
  const auto R = FunctionalToPointwise(C, Phi, {g});
  const Eigen::MatrixXd queries = Phi * C.transpose();
  for (int x = 0; x < m; ++x) {
    ASSERT_GE(R[x], m);
    ASSERT_LT(R[x], m + 100);
    // ... and is the nearest among those candidates.
    const Eigen::MatrixXd cand = Phi.middleRows(m, 100);
    Eigen::Index best = 0;
    (cand.rowwise() - queries.row(x)).rowwise().squaredNorm().minCoeff(&best);
    ASSERT_EQ(R[x], m + best);
  }
  for (int x = m; x < n; ++x) EXPECT_EQ(R[x], T[x]);
  const auto without_rest = FunctionalToPointwise(C, Phi, {g}, /*unrestricted_rest=*/false);
  EXPECT_EQ(without_rest[n - 1], -1);
  SearchGroup bad = g;
  bad.targets.push_back(n);
  EXPECT_THROW(FunctionalToPointwise(C, Phi, {bad}), Error);
}

TEST(PointwiseMap, PointwiseToFunctionalBetweenTwoShapesAndErrors) {
  std::mt19937 rng(23);
  const Eigen::MatrixXd PhiM = Gaussian(30, 5, rng), PhiN = Gaussian(20, 5, rng);
  const Eigen::VectorXd wN = Eigen::VectorXd::LinSpaced(20, 0.5, 2.0);
  std::vector<int> S(20);  // preimages on the 30-vertex source, not a bijection
  for (int x = 0; x < 20; ++x) S[x] = (7 * x) % 30;
  const Eigen::MatrixXd C = PointwiseToFunctional(S, PhiM, PhiN, wN, 4);
  ASSERT_EQ(C.rows(), 4);
  double c21 = 0;  // C(2, 1) = sum_x w(x) PhiN(x, 2) PhiM(S(x), 1)
  for (int x = 0; x < 20; ++x) c21 += wN(x) * PhiN(x, 2) * PhiM(S[x], 1);
  EXPECT_NEAR(C(2, 1), c21, 1e-12);
  S[3] = 30;
  EXPECT_THROW(PointwiseToFunctional(S, PhiM, PhiN, wN), Error);
  S.pop_back();
  EXPECT_THROW(PointwiseToFunctional(S, PhiM, PhiN, wN), Error);
}

}  // namespace
}  // namespace pcofm
