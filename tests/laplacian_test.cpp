#include "pcofm/geometry/laplacian.h"

#include <gtest/gtest.h>

#include <cmath>

#include "pcofm/error.h"
#include "pcofm/tools/shapes.h"
#include "support/test_shapes.h"

namespace pcofm {
namespace {

using testing::PlanarGrid;

TEST(CotangentStiffness, RightTriangleAnalytic) {
  Eigen::MatrixXd V(3, 3);
  V << 0, 0, 0, 1, 0, 0, 0, 1, 0;
  Eigen::MatrixXi F(1, 3);
  F << 0, 1, 2;
  const Eigen::MatrixXd W = CotangentStiffness(V, F);
  // Angles: 90 deg at 0, 45 deg at 1 and 2. W_ij = -cot(opposite) / 2.
  Eigen::MatrixXd expected(3, 3);
  expected << 1, -0.5, -0.5, -0.5, 0.5, 0, -0.5, 0, 0.5;
  EXPECT_LT((W - expected).cwiseAbs().maxCoeff(), 1e-14);
  const Eigen::VectorXd M = LumpedMass(V, F);
  EXPECT_NEAR(M.sum(), 0.5, 1e-15);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(M(i), 1.0 / 6.0, 1e-15);
}

TEST(CotangentStiffness, SymmetricRowSumsZeroAndPsdOnIcosphere) {
  const Mesh m = MakeIcosphere(3, 1.7);
  const Eigen::SparseMatrix<double> W = CotangentStiffness(m.V, m.F);
  const Eigen::SparseMatrix<double> Wt = W.transpose();
  EXPECT_LT((W - Wt).norm(), 1e-14 * W.norm());
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(m.num_vertices());
  EXPECT_LT((W * ones).cwiseAbs().maxCoeff(), 1e-12);
  // Dirichlet energy of random functions is non-negative.
  for (int r = 0; r < 5; ++r) {
    const Eigen::VectorXd f = Eigen::VectorXd::Random(m.num_vertices());
    EXPECT_GE(f.dot(W * f), 0.0);
  }
}

TEST(LumpedMass, SumsToSurfaceArea) {
  const Mesh m = MakeIcosphere(3, 2.5);
  const Eigen::VectorXd M = LumpedMass(m.V, m.F);
  EXPECT_TRUE((M.array() > 0).all());
  EXPECT_NEAR(M.sum(), SurfaceArea(m.V, m.F), 1e-10 * M.sum());
  // Inscribed polyhedron: area slightly below the sphere's.
  EXPECT_LT(M.sum(), 4 * M_PI * 2.5 * 2.5);
  EXPECT_GT(M.sum(), 0.98 * 4 * M_PI * 2.5 * 2.5);
}

TEST(CotangentStiffness, LinearPrecisionAndDirichletEnergyOnPlane) {
  // The cotangent Laplacian of a linear function vanishes at interior vertices,
  // and f^T W f is the exact Dirichlet energy |grad f|^2 * area.
  Mesh m = PlanarGrid(9);
  // Perturb interior vertices so triangles are irregular.
  for (int v = 0; v < m.num_vertices(); ++v) {
    const double x = m.V(v, 0), y = m.V(v, 1);
    if (x > 0 && x < 1 && y > 0 && y < 1) {
      m.V(v, 0) += 0.03 * std::sin(17.0 * v);
      m.V(v, 1) += 0.03 * std::cos(11.0 * v);
    }
  }
  const Eigen::SparseMatrix<double> W = CotangentStiffness(m.V, m.F);
  const Eigen::VectorXd f = 2.0 * m.V.col(0) - 3.0 * m.V.col(1);
  const Eigen::VectorXd Wf = W * f;
  for (int v = 0; v < m.num_vertices(); ++v) {
    const double x = m.V(v, 0), y = m.V(v, 1);
    if (x > 1e-9 && x < 1 - 1e-9 && y > 1e-9 && y < 1 - 1e-9) {
      EXPECT_NEAR(Wf(v), 0.0, 1e-12);
    }
  }
  EXPECT_NEAR(f.dot(W * f), 13.0 * SurfaceArea(m.V, m.F), 1e-11);
}

TEST(CotangentStiffness, DegenerateFaceContributesNothing) {
  Eigen::MatrixXd V(4, 3);
  V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 2, 0, 0;  // vertex 3 collinear with 0 and 1
  Eigen::MatrixXi F(2, 3);
  F << 0, 1, 2, 0, 1, 3;
  const Eigen::MatrixXd W = CotangentStiffness(V, F);
  EXPECT_TRUE(W.allFinite());
  EXPECT_EQ(W.row(3).cwiseAbs().sum(), 0.0);
  EXPECT_EQ(LumpedMass(V, F)(3), 0.0);
}

TEST(CotangentStiffness, RejectsBadArrays) {
  const Mesh m = MakeIcosphere(1);
  Eigen::MatrixXi bad = m.F;
  bad(0, 0) = m.num_vertices();
  EXPECT_THROW(CotangentStiffness(m.V, bad), Error);
  EXPECT_THROW(LumpedMass(m.V.leftCols(2), m.F), Error);
  Eigen::MatrixXd nan = m.V;
  nan(0, 0) = std::nan("");
  EXPECT_THROW(CotangentStiffness(nan, m.F), Error);
}

}  // namespace
}  // namespace pcofm
