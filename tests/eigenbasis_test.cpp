#include "pcofm/geometry/eigenbasis.h"

#include <gtest/gtest.h>

#include <cmath>

#include "pcofm/error.h"
#include "pcofm/geometry/laplacian.h"
#include "pcofm/tools/shapes.h"
#include "support/test_shapes.h"

namespace pcofm {
namespace {

constexpr double kRadius = 1.5;

// Icosphere level 4 (2562 vertices) and its operators, built once.
struct Sphere {
  Mesh mesh = MakeIcosphere(4, kRadius);
  Eigen::SparseMatrix<double> W = CotangentStiffness(mesh.V, mesh.F);
  Eigen::VectorXd M = LumpedMass(mesh.V, mesh.F);
};
const Sphere& GetSphere() {
  static const Sphere s;
  return s;
}

Eigenbasis Solve(LaplacianNormalization norm, ShiftInvertSolver solver, int k = 36) {
  EigenbasisOptions o;
  o.k = k;
  o.normalization = norm;
  o.solver = solver;
  return ComputeEigenbasis(GetSphere().W, GetSphere().M, o);
}

// Largest entry of |Phi^T B Phi - I|.
double OrthonormalityError(const Eigenbasis& b) {
  const Eigen::MatrixXd G = b.eigenvectors.transpose() * b.weights.asDiagonal() * b.eigenvectors;
  return (G - Eigen::MatrixXd::Identity(b.k(), b.k())).cwiseAbs().maxCoeff();
}

TEST(Eigenbasis, SphereSpectrumLumpedMass) {
  // Continuous sphere: lambda = l(l+1)/r^2 with multiplicity 2l+1. On the level-4
  // icosphere the first 36 eigenvalues (l <= 5) are within a relative
  // 0.05% x l(l+1) of it (0.1% for l = 1 ... 1.5% for l = 5; measured 0.00%,
  // 0.14%, 0.36%, 0.67%, 1.19%), and each cluster's spread is below 0.5% of
  // its value. The multiplicities need check_multiplicity: plain Lanczos
  // finds only 4 of the 5 copies of the lowest l = 5 eigenvalue here.
  const Eigenbasis b = Solve(LaplacianNormalization::kLumpedMass, ShiftInvertSolver::kCholmod);
  ASSERT_EQ(b.k(), 36);
  EXPECT_NEAR(b.eigenvalues(0), 0.0, 1e-9);
  int i = 1;
  for (int l = 1; l <= 5; ++l) {
    const double exact = l * (l + 1) / (kRadius * kRadius);
    double lo = 1e300, hi = -1e300;
    for (int m = 0; m < 2 * l + 1; ++m, ++i) {
      EXPECT_NEAR(b.eigenvalues(i), exact, 5e-4 * l * (l + 1) * exact) << "l=" << l << " i=" << i;
      lo = std::min(lo, b.eigenvalues(i));
      hi = std::max(hi, b.eigenvalues(i));
    }
    EXPECT_LT(hi - lo, 0.005 * exact) << "l=" << l;
  }
  EXPECT_LT(OrthonormalityError(b), 1e-8);
  EXPECT_TRUE(b.weights.isApprox(GetSphere().M));
  // Ascending, and each vector solves W phi = lambda M phi.
  for (int j = 1; j < b.k(); ++j) EXPECT_LE(b.eigenvalues(j - 1), b.eigenvalues(j));
  for (int j = 0; j < b.k(); ++j) {
    const Eigen::VectorXd r = GetSphere().W * b.eigenvectors.col(j) -
                              b.eigenvalues(j) * GetSphere().M.cwiseProduct(b.eigenvectors.col(j));
    EXPECT_LT(r.norm(), 1e-7 * (1 + b.eigenvalues(j))) << j;
  }
  // The constant function: phi_0 = 1 / sqrt(area).
  const double area = GetSphere().M.sum();
  EXPECT_NEAR(b.eigenvectors.col(0).mean(), 1.0 / std::sqrt(area), 1e-9);
}

TEST(Eigenbasis, SphereSpectrumNoNormalization) {
  // W phi = lambda phi: eigenvalues are those of the lumped problem times the
  // (nearly uniform) vertex area, so the l-clusters keep their multiplicity.
  const Eigenbasis b = Solve(LaplacianNormalization::kNone, ShiftInvertSolver::kCholmod);
  EXPECT_NEAR(b.eigenvalues(0), 0.0, 1e-10);
  EXPECT_LT(OrthonormalityError(b), 1e-8);
  EXPECT_EQ(b.weights, Eigen::VectorXd::Ones(GetSphere().mesh.num_vertices()));
  const double mean_area = GetSphere().M.mean();
  int i = 1;
  for (int l = 1; l <= 5; ++l) {
    const double approx = l * (l + 1) / (kRadius * kRadius) * mean_area;
    for (int m = 0; m < 2 * l + 1; ++m, ++i)
      EXPECT_NEAR(b.eigenvalues(i), approx, 0.05 * approx) << "l=" << l;
  }
  for (int j = 0; j < b.k(); ++j) {
    const Eigen::VectorXd r =
        GetSphere().W * b.eigenvectors.col(j) - b.eigenvalues(j) * b.eigenvectors.col(j);
    EXPECT_LT(r.norm(), 1e-8) << j;
  }
}

TEST(Eigenbasis, SolversAgree) {
  // On a shape with simple eigenvalues every solver finds the same eigenpairs,
  // and the deterministic signs make the eigenvectors equal too.
  const Mesh m = testing::MirrorSymmetricBlob(3);
  const auto W = CotangentStiffness(m.V, m.F);
  const auto M = LumpedMass(m.V, m.F);
  for (auto norm : {LaplacianNormalization::kLumpedMass, LaplacianNormalization::kNone}) {
    EigenbasisOptions o;
    o.k = 20;
    o.normalization = norm;
    o.solver = ShiftInvertSolver::kCholmod;
    const Eigenbasis a = ComputeEigenbasis(W, M, o);
    o.solver = ShiftInvertSolver::kSimplicialLDLT;
    const Eigenbasis b = ComputeEigenbasis(W, M, o);
    o.solver = ShiftInvertSolver::kSparseLU;
    const Eigenbasis c = ComputeEigenbasis(W, M, o);
    EXPECT_EQ(a.merged, 0);
    for (const Eigenbasis* x : {&b, &c}) {
      EXPECT_LT((a.eigenvalues - x->eigenvalues).cwiseAbs().maxCoeff(), 1e-9 * a.eigenvalues(19));
      EXPECT_LT((a.eigenvectors - x->eigenvectors).cwiseAbs().maxCoeff(), 1e-6);
      EXPECT_LT(OrthonormalityError(*x), 1e-8);
    }
  }
}

TEST(Eigenbasis, DeterministicSigns) {
  const Eigenbasis b = Solve(LaplacianNormalization::kLumpedMass, ShiftInvertSolver::kCholmod, 10);
  // The first entry whose magnitude is within 1e-6 of the largest is positive.
  for (int j = 0; j < b.k(); ++j) {
    const double top = b.eigenvectors.col(j).cwiseAbs().maxCoeff();
    int arg = 0;
    while (std::abs(b.eigenvectors(arg, j)) < top * (1 - 1e-6)) ++arg;
    EXPECT_GT(b.eigenvectors(arg, j), 0) << j;
  }
  const Eigenbasis again =
      Solve(LaplacianNormalization::kLumpedMass, ShiftInvertSolver::kCholmod, 10);
  EXPECT_EQ(b.eigenvalues, again.eigenvalues);
  EXPECT_EQ(b.eigenvectors, again.eigenvectors);
}

TEST(Eigenbasis, ScalingTheShape) {
  // Scaling by s divides lumped eigenvalues by s^2 and leaves W's eigenvalues
  // unchanged (cotangents are scale-invariant).
  const Mesh m = MakeIcosphere(3, 1.0);
  Mesh big = m;
  big.V *= 3.0;
  EigenbasisOptions o;
  o.k = 16;  // whole clusters l <= 3
  const Eigenbasis a = ComputeEigenbasis(m.V, m.F, o), b = ComputeEigenbasis(big.V, big.F, o);
  EXPECT_LT((a.eigenvalues - 9.0 * b.eigenvalues).cwiseAbs().maxCoeff(), 1e-8 * a.eigenvalues(15));
  o.normalization = LaplacianNormalization::kNone;
  const Eigenbasis c = ComputeEigenbasis(m.V, m.F, o), d = ComputeEigenbasis(big.V, big.F, o);
  EXPECT_LT((c.eigenvalues - d.eigenvalues).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(Eigenbasis, ProjectIsTheBasisInverse) {
  const Eigenbasis b = Solve(LaplacianNormalization::kLumpedMass, ShiftInvertSolver::kCholmod, 16);
  const Eigen::MatrixXd I = b.Project(b.eigenvectors);
  EXPECT_LT((I - Eigen::MatrixXd::Identity(16, 16)).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_EQ(b.Project(b.eigenvectors, 5).rows(), 5);
  EXPECT_THROW(b.Project(b.eigenvectors, 17), Error);
  EXPECT_THROW(b.Project(Eigen::MatrixXd::Ones(3, 1)), Error);
}

TEST(Eigenbasis, ExplicitSubspaceSizeAndShift) {
  EigenbasisOptions o;
  o.k = 10;
  o.ncv = 40;
  o.sigma = -0.05;
  const Eigenbasis b = ComputeEigenbasis(GetSphere().W, GetSphere().M, o);
  EXPECT_EQ(b.ncv, 40);
  EXPECT_EQ(b.sigma, -0.05);
  const Eigenbasis ref =
      Solve(LaplacianNormalization::kLumpedMass, ShiftInvertSolver::kCholmod, 10);
  EXPECT_LT((b.eigenvalues - ref.eigenvalues).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(Eigenbasis, RejectsBadOptions) {
  const Mesh m = MakeIcosphere(1);
  const auto W = CotangentStiffness(m.V, m.F);
  const auto M = LumpedMass(m.V, m.F);
  EigenbasisOptions o;
  o.k = m.num_vertices();
  EXPECT_THROW(ComputeEigenbasis(W, M, o), Error);
  o.k = 0;
  EXPECT_THROW(ComputeEigenbasis(W, M, o), Error);
  o.k = 5;
  o.ncv = 5;
  EXPECT_THROW(ComputeEigenbasis(W, M, o), Error);
  o.ncv = 0;
  o.sigma = 1.0;
  EXPECT_THROW(ComputeEigenbasis(W, M, o), Error);
  o.sigma = 0;
  Eigen::VectorXd zero_mass = M;
  zero_mass(3) = 0;
  EXPECT_THROW(ComputeEigenbasis(W, zero_mass, o), Error);
  EXPECT_THROW(ComputeEigenbasis(W, M.head(5), o), Error);
  try {
    ComputeEigenbasis(W, zero_mass, o);
  } catch (const Error& e) {
    EXPECT_EQ(e.subject(), "mass");
  }
  Eigen::SparseMatrix<double> skew = W;
  skew.coeffRef(0, 1) += 0.5;
  EXPECT_THROW(ComputeEigenbasis(skew, M, o), Error);
  // kNone does not need the mass.
  o.normalization = LaplacianNormalization::kNone;
  EXPECT_NO_THROW(ComputeEigenbasis(W, Eigen::VectorXd(), o));
}

}  // namespace
}  // namespace pcofm
