#include "pcofm/geometry/coarse_to_fine_eigenbasis.h"

#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <cmath>

#include "pcofm/error.h"
#include "pcofm/geometry/laplacian.h"
#include "pcofm/parallel.h"
#include "pcofm/tools/shapes.h"

namespace pcofm {
namespace {

// Icosphere level 5 (10,242 vertices): big enough for a coarse problem at k = 36
// (p = 46 pairs, at most 641 coarse unknowns), with the sphere's repeated
// eigenvalues (multiplicity 2l + 1), which a block method must keep together.
struct Sphere {
  Mesh mesh = MakeIcosphere(5, 1.0);
  Eigen::SparseMatrix<double> W = CotangentStiffness(mesh.V, mesh.F);
  Eigen::VectorXd M = LumpedMass(mesh.V, mesh.F);
};
const Sphere& GetSphere() {
  static const Sphere s;
  return s;
}

EigenbasisOptions Options(EigenbasisMethod method, double tolerance = 1e-4) {
  EigenbasisOptions o;
  o.k = 36;
  o.method = method;
  o.coarse_to_fine.tolerance = tolerance;
  o.coarse_to_fine.max_iterations = 50;  // the tolerance decides
  return o;
}

const Eigenbasis& Exact() {
  static const Eigenbasis b =
      ComputeEigenbasis(GetSphere().W, GetSphere().M, Options(EigenbasisMethod::kExact));
  return b;
}

// Largest principal angle (radians) between the spans of the first j functions.
double LargestAngle(const Eigenbasis& a, const Eigenbasis& b, int j) {
  const Eigen::MatrixXd S = a.eigenvectors.leftCols(j).transpose() *
                            (a.weights.asDiagonal() * b.eigenvectors.leftCols(j));
  return std::acos(std::min(1.0, Eigen::JacobiSVD<Eigen::MatrixXd>(S).singularValues().minCoeff()));
}

TEST(CoarseToFineEigenbasis, RitzPairsOfTheSphere) {
  const Sphere& s = GetSphere();
  const Eigenbasis b = ComputeEigenbasis(s.W, s.M, Options(EigenbasisMethod::kCoarseToFine, 1e-4));
  ASSERT_EQ(b.k(), 36);
  EXPECT_GT(b.coarse_size, 4 * 46);
  EXPECT_LE(b.coarse_size, 641);
  EXPECT_GE(b.iterations, 1);
  EXPECT_LT(b.iterations, 50);
  EXPECT_EQ(b.operations, 46 * b.iterations);
  // Exact Ritz pairs: B-orthonormal, and W diagonal in the basis.
  const Eigen::MatrixXd G = b.eigenvectors.transpose() * s.M.asDiagonal() * b.eigenvectors;
  EXPECT_LT((G - Eigen::MatrixXd::Identity(36, 36)).cwiseAbs().maxCoeff(), 1e-9);
  const Eigen::MatrixXd H = b.eigenvectors.transpose() * s.W * b.eigenvectors;
  const Eigen::MatrixXd D = b.eigenvalues.asDiagonal();
  EXPECT_LT((H - D).cwiseAbs().maxCoeff(), 1e-9 * b.eigenvalues.maxCoeff());
  // Every pair meets the tolerance, and the reported residual is the real one.
  double largest = 0;
  for (int i = 0; i < 36; ++i) {
    const Eigen::VectorXd r =
        s.W * b.eigenvectors.col(i) - b.eigenvalues(i) * s.M.cwiseProduct(b.eigenvectors.col(i));
    const double rel =
        std::sqrt(r.cwiseAbs2().cwiseQuotient(s.M).sum()) / (b.eigenvalues(i) - b.sigma);
    EXPECT_LE(rel, 1e-4) << i;
    largest = std::max(largest, rel);
  }
  EXPECT_NEAR(b.max_residual, largest, 1e-6 * largest + 1e-15);
  // Courant-Fischer: Ritz values bound the eigenvalues from above; with residuals of
  // 1e-4 the error is second order.
  const Eigenbasis& e = Exact();
  for (int i = 1; i < 36; ++i) {
    EXPECT_GE(b.eigenvalues(i), e.eigenvalues(i) * (1 - 1e-10)) << i;
    EXPECT_LT((b.eigenvalues(i) - e.eigenvalues(i)) / e.eigenvalues(i), 1e-6) << i;
  }
  EXPECT_NEAR(b.eigenvalues(0), 0.0, 1e-9);
  // The eigenspaces l <= 1, 2, 3, 4 (the first 4, 9, 16, 25 functions) are found whole.
  for (int j : {4, 9, 16, 25}) EXPECT_LT(LargestAngle(e, b, j), 1e-3) << j;
}

TEST(CoarseToFineEigenbasis, LooseToleranceStopsEarlier) {
  const Sphere& s = GetSphere();
  const Eigenbasis tight =
      ComputeEigenbasis(s.W, s.M, Options(EigenbasisMethod::kCoarseToFine, 1e-4));
  const Eigenbasis loose =
      ComputeEigenbasis(s.W, s.M, Options(EigenbasisMethod::kCoarseToFine, 0.2));
  EXPECT_LE(loose.max_residual, 0.2);
  EXPECT_LT(loose.iterations, tight.iterations);
  EXPECT_GT(loose.max_residual, tight.max_residual);
}

TEST(CoarseToFineEigenbasis, IndependentOfTheThreadCount) {
  const Sphere& s = GetSphere();
  Eigenbasis one, two;
  {
    const ScopedThreads t(1);
    one = ComputeEigenbasis(s.W, s.M, Options(EigenbasisMethod::kCoarseToFine));
  }
  {
    const ScopedThreads t(2);
    two = ComputeEigenbasis(s.W, s.M, Options(EigenbasisMethod::kCoarseToFine));
  }
  EXPECT_EQ(one.eigenvalues, two.eigenvalues);
  EXPECT_EQ(one.eigenvectors, two.eigenvectors);
}

TEST(CoarseToFineEigenbasis, SmallMeshesGetTheExactBasis) {
  // Level 3: 642 vertices, too few for a coarse problem of 4 p unknowns.
  const Mesh m = MakeIcosphere(3, 1.0);
  const auto W = CotangentStiffness(m.V, m.F);
  const auto M = LumpedMass(m.V, m.F);
  const Eigenbasis c = ComputeEigenbasis(W, M, Options(EigenbasisMethod::kCoarseToFine));
  const Eigenbasis e = ComputeEigenbasis(W, M, Options(EigenbasisMethod::kExact));
  EXPECT_EQ(c.coarse_size, 0);
  EXPECT_EQ(c.eigenvalues, e.eigenvalues);
}

TEST(CoarseToFineEigenbasis, AutoChoosesBySize) {
  const Sphere& s = GetSphere();
  EigenbasisOptions o = Options(EigenbasisMethod::kAuto);
  o.approximate_above = s.mesh.num_vertices();
  EXPECT_GT(ComputeEigenbasis(s.W, s.M, o).coarse_size, 0);
  o.approximate_above = s.mesh.num_vertices() + 1;
  EXPECT_EQ(ComputeEigenbasis(s.W, s.M, o).coarse_size, 0);
}

TEST(CoarseToFineEigenbasis, RejectsBadOptions) {
  const Sphere& s = GetSphere();
  EigenbasisOptions o = Options(EigenbasisMethod::kCoarseToFine);
  o.coarse_to_fine.ratio = 1.5;
  try {
    ComputeCoarseToFineEigenbasis(s.W, s.M, o);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("coarse_to_fine.ratio"), std::string::npos) << e.what();
  }
  o = Options(EigenbasisMethod::kCoarseToFine);
  o.k = 0;
  EXPECT_THROW(ComputeCoarseToFineEigenbasis(s.W, s.M, o), Error);
}

}  // namespace
}  // namespace pcofm
