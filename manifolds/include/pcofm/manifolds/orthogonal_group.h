// pcofm/manifolds/orthogonal_group.h - the orthogonal group O(n) as a ceres::Manifold.
//
// Points: n x n matrices X with X^T X = I, stored row-major (ambient size n^2).
// Tangent space at X: {X S : S^T = -S}, dimension n(n-1)/2. A tangent vector
// d (n(n-1)/2 entries) names the skew matrix
//
//   skew(d):  S(i, j) = d_m / sqrt(2),  S(j, i) = -d_m / sqrt(2),  i < j,
//             m = index of (i, j) in the row-major strict upper triangle
//             (m runs (0,1), (0,2), ..., (0,n-1), (1,2), ...),
//
// so that ||skew(d)||_F = ||d||_2: the tangent coordinates are an orthonormal
// frame of the Frobenius (bi-invariant) metric, and gradients and step lengths
// mean the same thing in the tangent space as in the ambient one.
//
//   Plus(X, d)  = X * Retract(skew(d))
//   Minus(Y, X) = skew^{-1}( skewpart( Retract^{-1}(X^T Y) ) )
//
// with one of two retractions, chosen at construction:
//   kCayley       Retract(S) = (I - S/2)^{-1} (I + S/2),  Retract^{-1}(Q) = 2 (Q - I)(Q + I)^{-1}
//                 one LU of an n x n matrix; the default;
//   kExponential  Retract(S) = exp(S),  Retract^{-1}(Q) = log(Q)
//                 exp from the Hermitian eigen-decomposition of iS plus one Newton-Schulz
//                 polish; log(Q) = 2 atan(K/2) with K = skewpart(2 (Q - I)(Q + I)^{-1}),
//                 also through a Hermitian eigen-decomposition (for an orthogonal Q
//                 this is the principal logarithm; off the manifold it is a smooth
//                 extension, which is what MinusJacobian differentiates). About 5x
//                 slower than Cayley. Plus along t*d is the geodesic, and
//                 ||Minus(Y, X)|| the geodesic distance.
//
// Derivatives at d = 0 (both retractions: dRetract(0) = identity):
//   PlusJacobian   J (n^2 x n(n-1)/2, row-major): column m is vec(X E_m),
//                  E_m = (e_i e_j^T - e_j e_i^T) / sqrt(2);
//   MinusJacobian  J^T: (Minus(Y, X))_m = ((X^T Y)_ij - (X^T Y)_ji) / sqrt(2) to first order;
//   RightMultiplyByPlusJacobian: for an ambient gradient G (a row of the ambient
//                  matrix, read as a row-major n x n matrix) the tangent gradient is
//                  t_m = (M_ij - M_ji) / sqrt(2), M = X^T G: the skew part of X^T G,
//                  O(n^3) per row; the n^2 x n(n-1)/2 matrix is never formed. This is
//                  what ceres::GradientProblemSolver calls.
//
// Scaled chart (a metric for first-order solvers). With a scale vector s (TangentSize(),
// positive), the tangent coordinates are d = s^{-1} .* d_orthonormal:
//   Plus(X, d) = X * Retract(skew(s .* d)),   Minus(Y, X) = skew^{-1}(...) ./ s,
//   PlusJacobian columns and the RightMultiplyByPlusJacobian output scaled by s.
// A gradient method in these coordinates is the method preconditioned by diag(s^2):
// with s_m = 1 / sqrt(h_m), h the diagonal of the Hessian in the skew basis, L-BFGS sees
// a better conditioned problem (solvers.h, SolverOptions::lbfgs_chart). Step lengths and
// gradient norms are then measured in that metric, not the Frobenius one.
//
// Invariants:
//  - Plus(X, d) is orthogonal whenever X is (both retractions map so(n) into SO(n));
//    rounding drift is O(eps) per step, and chaining steps does not accumulate it
//    beyond O(sqrt(steps) eps) in practice (tested: 1000 steps stay within 1e-12).
//  - det(Plus(X, d)) = det(X): a retraction never leaves the connected component
//    (det = +1 or det = -1) it starts in. The start point fixes the component: to
//    find a map of determinant -1 (a reflection's functional map often has one),
//    start from a point with det = -1.
//  - Plus(X, 0) = X, Minus(X, X) = 0, Minus(Plus(X, d), X) = d for ||skew(d)||_2 < pi
//    (exponential) or for every d (Cayley), Plus(X, Minus(Y, X)) = Y for Y in the
//    component of X with X^T Y not having the eigenvalue -1. Minus returns false when
//    Y cannot be reached (X^T Y has the eigenvalue -1, e.g. det(X) != det(Y)).
//  - The behaviour for X not orthogonal is unspecified (Plus still returns X * Q).
//
// The member functions are compiled once, in the pcofm::manifolds library
// (manifolds/src/orthogonal_group.cpp); this header includes only ceres/manifold.h and
// Eigen/Core (the inline LU and eigensolver cost every including file ~12 s of compile).
#pragma once

#include <ceres/manifold.h>
#include <Eigen/Core>

namespace pcofm {

class OrthogonalGroupManifold : public ceres::Manifold {
 public:
  enum class Retraction { kCayley, kExponential };

  using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

  explicit OrthogonalGroupManifold(int n, Retraction retraction = Retraction::kCayley);
  // The scaled chart; `scale` has TangentSize() positive finite entries.
  OrthogonalGroupManifold(int n, Retraction retraction, const Eigen::VectorXd& scale);
  // Empty for the orthonormal chart.
  const Eigen::VectorXd& scale() const { return scale_; }

  int n() const { return n_; }
  Retraction retraction() const { return retraction_; }
  int AmbientSize() const override { return n_ * n_; }
  int TangentSize() const override { return n_ * (n_ - 1) / 2; }

  // S = skew(d) (n x n) from d (TangentSize()).
  RowMatrix Skew(const double* d) const;

  // d = skew^{-1}(skewpart(M)): d_m = (M_ij - M_ji) / sqrt(2).
  template <typename Derived>
  void SkewCoordinates(const Eigen::MatrixBase<Derived>& M, double* d) const {
    int m = 0;
    for (int i = 0; i < n_; ++i)
      for (int j = i + 1; j < n_; ++j, ++m) d[m] = (M(i, j) - M(j, i)) * kInvSqrt2;
  }

  // Retract(S) for a skew S: an orthogonal matrix with det = +1.
  RowMatrix Retract(const RowMatrix& S) const;

  bool Plus(const double* x, const double* delta, double* x_plus_delta) const override;
  bool PlusJacobian(const double* x, double* jacobian) const override;
  bool RightMultiplyByPlusJacobian(const double* x, int num_rows, const double* ambient_matrix,
                                   double* tangent_matrix) const override;
  bool Minus(const double* y, const double* x, double* y_minus_x) const override;
  bool MinusJacobian(const double* x, double* jacobian) const override;

 private:
  Eigen::VectorXd Scaled(const double* d) const;

  static constexpr double kInvSqrt2 = 0.70710678118654752440;
  int n_;
  Retraction retraction_;
  Eigen::VectorXd scale_;  // empty: orthonormal chart
};

}  // namespace pcofm
