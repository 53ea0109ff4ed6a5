// The orthogonal group O(n) as a ceres::Manifold: the member functions of
// pcofm/manifolds/orthogonal_group.h (the maths is documented there).
#include "pcofm/manifolds/orthogonal_group.h"

#include <cmath>
#include <complex>
#include <cstddef>

#include <glog/logging.h>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>

namespace pcofm {
namespace {

using RowMatrix = OrthogonalGroupManifold::RowMatrix;

// f(S) for a real skew S and f with f(conj z) = conj f(z), through the eigenvalues -i mu
// of S: V diag(f(mu)) V^H with iS = V diag(mu) V^H.
template <typename F>
RowMatrix HermitianFunction(const RowMatrix& S, F f) {
  using Complex = std::complex<double>;
  const Eigen::MatrixXcd H = Complex(0.0, 1.0) * S.cast<Complex>();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXcd> eig(H);
  const Eigen::MatrixXcd& V = eig.eigenvectors();
  Eigen::VectorXcd values(S.rows());
  for (Eigen::Index i = 0; i < S.rows(); ++i) values(i) = f(eig.eigenvalues()(i));
  return (V * values.asDiagonal() * V.adjoint()).real();
}

}  // namespace

OrthogonalGroupManifold::OrthogonalGroupManifold(int n, Retraction retraction)
    : n_(n), retraction_(retraction) {
  CHECK_GE(n, 1) << "OrthogonalGroupManifold needs n >= 1";
}

OrthogonalGroupManifold::OrthogonalGroupManifold(int n, Retraction retraction,
                                                 const Eigen::VectorXd& scale)
    : OrthogonalGroupManifold(n, retraction) {
  CHECK_EQ(scale.size(), TangentSize()) << "one scale per tangent coordinate";
  CHECK(scale.allFinite() && (scale.array() > 0).all()) << "scales must be positive";
  scale_ = scale;
}

RowMatrix OrthogonalGroupManifold::Skew(const double* d) const {
  RowMatrix S = RowMatrix::Zero(n_, n_);
  int m = 0;
  for (int i = 0; i < n_; ++i) {
    for (int j = i + 1; j < n_; ++j, ++m) {
      S(i, j) = d[m] * kInvSqrt2;
      S(j, i) = -d[m] * kInvSqrt2;
    }
  }
  return S;
}

RowMatrix OrthogonalGroupManifold::Retract(const RowMatrix& S) const {
  if (retraction_ == Retraction::kCayley) {
    const RowMatrix I = RowMatrix::Identity(n_, n_);
    const RowMatrix minus = I - 0.5 * S;
    return minus.partialPivLu().solve(I + 0.5 * S);
  }
  // exp(S) = V diag(exp(-i mu)) V^H with iS = V diag(mu) V^H Hermitian, then one
  // Newton-Schulz step Q (3I - Q^T Q) / 2, which takes the O(n eps) orthogonality
  // error of the computed eigenvectors down to O(eps).
  RowMatrix Q =
      HermitianFunction(S, [](double mu) { return std::exp(std::complex<double>(0.0, -mu)); });
  const RowMatrix QtQ = Q.transpose() * Q;
  return 0.5 * Q * (3.0 * RowMatrix::Identity(n_, n_) - QtQ);
}

bool OrthogonalGroupManifold::Plus(const double* x, const double* delta,
                                   double* x_plus_delta) const {
  Eigen::Map<const RowMatrix> X(x, n_, n_);
  Eigen::Map<RowMatrix> Y(x_plus_delta, n_, n_);
  const RowMatrix S = scale_.size() ? Skew(Scaled(delta).data()) : Skew(delta);
  if (retraction_ == Retraction::kCayley) {
    // X (I - S/2)^{-1} (I + S/2) = 2 X (I - S/2)^{-1} - X, and Z = X (I - S/2)^{-1}
    // solves (I - S/2)^T Z^T = X^T, i.e. (I + S/2) Z^T = X^T: one LU, one solve.
    const RowMatrix plus = RowMatrix::Identity(n_, n_) + 0.5 * S;
    const RowMatrix Zt = plus.partialPivLu().solve(X.transpose());
    Y = 2.0 * Zt.transpose() - X;
  } else {
    Y = X * Retract(S);
  }
  return Y.allFinite();
}

bool OrthogonalGroupManifold::PlusJacobian(const double* x, double* jacobian) const {
  Eigen::Map<const RowMatrix> X(x, n_, n_);
  Eigen::Map<RowMatrix> J(jacobian, AmbientSize(), TangentSize());
  J.setZero();
  int m = 0;
  for (int i = 0; i < n_; ++i) {
    for (int j = i + 1; j < n_; ++j, ++m) {
      // d(X S)(a, b) / d d_m = (X(a, i) [b == j] - X(a, j) [b == i]) / sqrt(2)
      const double c = kInvSqrt2 * (scale_.size() ? scale_(m) : 1.0);
      for (int a = 0; a < n_; ++a) {
        J(a * n_ + j, m) += X(a, i) * c;
        J(a * n_ + i, m) -= X(a, j) * c;
      }
    }
  }
  return true;
}

bool OrthogonalGroupManifold::RightMultiplyByPlusJacobian(const double* x, const int num_rows,
                                                          const double* ambient_matrix,
                                                          double* tangent_matrix) const {
  Eigen::Map<const RowMatrix> X(x, n_, n_);
  const int ambient = AmbientSize(), tangent = TangentSize();
  RowMatrix M(n_, n_);
  for (int r = 0; r < num_rows; ++r) {
    Eigen::Map<const RowMatrix> G(ambient_matrix + static_cast<std::ptrdiff_t>(r) * ambient, n_,
                                  n_);
    M.noalias() = X.transpose() * G;
    double* t = tangent_matrix + static_cast<std::ptrdiff_t>(r) * tangent;
    SkewCoordinates(M, t);
    if (scale_.size()) Eigen::Map<Eigen::VectorXd>(t, tangent).array() *= scale_.array();
  }
  return true;
}

bool OrthogonalGroupManifold::Minus(const double* y, const double* x, double* y_minus_x) const {
  Eigen::Map<const RowMatrix> X(x, n_, n_);
  Eigen::Map<const RowMatrix> Y(y, n_, n_);
  const RowMatrix Q = X.transpose() * Y;
  // K = 2 (Q - I)(Q + I)^{-1}, i.e. K^T solves (Q + I)^T K^T = 2 (Q - I)^T.
  const RowMatrix I = RowMatrix::Identity(n_, n_);
  Eigen::PartialPivLU<RowMatrix> lu((Q + I).transpose());
  if (!(lu.rcond() > 1e-12)) return false;  // Q has (nearly) the eigenvalue -1
  RowMatrix S = (2.0 * lu.solve((Q - I).transpose())).transpose();
  if (retraction_ == Retraction::kExponential) {
    // log(Q) = 2 atan(K / 2): an eigenvalue -i k of K belongs to the eigenvalue
    // (1 - ik/2) / (1 + ik/2) = exp(-2i atan(k/2)) of Q.
    const RowMatrix K = 0.5 * (S - S.transpose());
    S = HermitianFunction(
        K, [](double k) { return std::complex<double>(0.0, -2.0 * std::atan(0.5 * k)); });
  }
  if (!S.allFinite()) return false;
  SkewCoordinates(S, y_minus_x);
  if (scale_.size())
    Eigen::Map<Eigen::VectorXd>(y_minus_x, TangentSize()).array() /= scale_.array();
  return true;
}

bool OrthogonalGroupManifold::MinusJacobian(const double* x, double* jacobian) const {
  // The orthonormal frame's J^T, rows divided by the scales: MinusJacobian * PlusJacobian = I.
  const int ambient = AmbientSize(), tangent = TangentSize();
  RowMatrix J(ambient, tangent);
  OrthogonalGroupManifold(n_, retraction_).PlusJacobian(x, J.data());
  Eigen::Map<RowMatrix> out(jacobian, tangent, ambient);
  out = J.transpose();
  if (scale_.size()) out = scale_.cwiseInverse().asDiagonal() * out;
  return true;
}

Eigen::VectorXd OrthogonalGroupManifold::Scaled(const double* d) const {
  return Eigen::Map<const Eigen::VectorXd>(d, TangentSize()).cwiseProduct(scale_);
}

}  // namespace pcofm
