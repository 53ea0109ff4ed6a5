#include "pcofm/geometry/eigenbasis.h"

#include <glog/logging.h>

#include <Spectra/MatOp/SparseSymMatProd.h>
#include <Spectra/MatOp/SparseSymShiftSolve.h>
#include <Spectra/MatOp/SymShiftInvert.h>
#include <Spectra/SymEigsShiftSolver.h>
#include <Spectra/SymEigsSolver.h>
#include <Spectra/SymGEigsShiftSolver.h>
#include <Eigen/QR>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

#include "geometry/eigenbasis_internal.h"
#include "geometry/sparse_cholesky.h"
#include "mesh/mesh_checks.h"
#include "pcofm/error.h"
#include "pcofm/geometry/laplacian.h"

namespace pcofm {

namespace {

using SpMat = Eigen::SparseMatrix<double>;

// y = D (W - sigma B)^{-1} D x with D = B^{1/2}: the shift-inverted operator of the
// standard symmetric problem (D^{-1} W D^{-1}) z = lambda z, z = D phi, whose
// eigenvalues are nu = 1 / (lambda - sigma). Lanczos on it uses the Euclidean inner
// product, and phi = D^{-1} z is then B-orthonormal.
class ScaledShiftInvertOp {
 public:
  using Scalar = double;
  ScaledShiftInvertOp(const internal::SparseCholesky& chol, const Eigen::VectorXd& sqrt_b)
      : chol_(chol), d_(sqrt_b), tmp_(sqrt_b.size()) {}
  Eigen::Index rows() const { return d_.size(); }
  Eigen::Index cols() const { return d_.size(); }
  void perform_op(const double* x_in, double* y_out) const {
    Eigen::Map<const Eigen::VectorXd> x(x_in, d_.size());
    Eigen::Map<Eigen::VectorXd> y(y_out, d_.size());
    tmp_ = d_.cwiseProduct(x);
    chol_.Solve(tmp_.data(), y_out);
    y.array() *= d_.array();
  }

 private:
  const internal::SparseCholesky& chol_;
  const Eigen::VectorXd& d_;
  mutable Eigen::VectorXd tmp_;
};

// P op with P = I - Z Z^T: the shift-inverted operator restricted to the
// orthogonal complement of the invariant subspace spanned by Z's columns (the
// eigenvectors found so far). Its largest eigenvalues are the ones Lanczos missed.
class DeflatedOp {
 public:
  using Scalar = double;
  DeflatedOp(const ScaledShiftInvertOp& op, const Eigen::MatrixXd& Z)
      : op_(op), Z_(Z), h_(Z.cols()) {}
  Eigen::Index rows() const { return op_.rows(); }
  Eigen::Index cols() const { return op_.cols(); }
  void perform_op(const double* x_in, double* y_out) const {
    op_.perform_op(x_in, y_out);
    Eigen::Map<Eigen::VectorXd> y(y_out, rows());
    h_.noalias() = Z_.transpose() * y;
    y.noalias() -= Z_ * h_;
  }

 private:
  const ScaledShiftInvertOp& op_;
  const Eigen::MatrixXd& Z_;
  mutable Eigen::VectorXd h_;
};

// Number of eigenvalues of W x = lambda B x below `shift` (Sylvester's law of
// inertia: the negative pivots of LDL^T of W - shift B, which has the same inertia
// as B^{-1/2} W B^{-1/2} - shift). -1 if the factorisation meets a zero pivot.
int CountEigenvaluesBelow(const SpMat& W, const SpMat& B, double shift) {
  const SpMat A = W - shift * B;
  Eigen::SimplicialLDLT<SpMat, Eigen::Lower> ldlt(A);
  if (ldlt.info() != Eigen::Success) return -1;
  return static_cast<int>((ldlt.vectorD().array() < 0).count());
}

template <typename Solver>
void RunSolver(Solver& eigs, const EigenbasisOptions& options, Eigenbasis* out) {
  eigs.init();
  eigs.compute(Spectra::SortRule::LargestMagn, options.max_iterations, options.tolerance,
               Spectra::SortRule::LargestAlge);
  out->iterations = static_cast<int>(eigs.num_iterations());
  out->operations = static_cast<int>(eigs.num_operations());
  if (eigs.info() != Spectra::CompInfo::Successful)
    throw Error("eigenbasis",
                "eigensolver did not converge (" + std::to_string(out->iterations) + " restarts)");
}

}  // namespace

Eigen::MatrixXd Eigenbasis::Project(const Eigen::MatrixXd& f, int k_use) const {
  if (k_use < 0) k_use = k();
  if (k_use > k()) throw Error("k", "more basis functions requested than the basis holds");
  if (f.rows() != eigenvectors.rows()) throw Error("f", "function must have one row per vertex");
  return eigenvectors.leftCols(k_use).transpose() * (weights.asDiagonal() * f);
}

namespace internal {

void CanonicalizeEigenbasis(Eigenbasis* b) {
  const int k = b->k();
  std::vector<int> order(k);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int i, int j) { return b->eigenvalues(i) < b->eigenvalues(j); });
  Eigen::VectorXd values(k);
  Eigen::MatrixXd vectors(b->eigenvectors.rows(), k);
  for (int i = 0; i < k; ++i) {
    values(i) = b->eigenvalues(order[i]);
    vectors.col(i) = b->eigenvectors.col(order[i]);
    const double top = vectors.col(i).cwiseAbs().maxCoeff();
    Eigen::Index arg = 0;
    while (std::abs(vectors(arg, i)) < top * (1 - 1e-6)) ++arg;
    if (vectors(arg, i) < 0) vectors.col(i) *= -1.0;
  }
  b->eigenvalues = std::move(values);
  b->eigenvectors = std::move(vectors);
}

void CheckEigenbasisInput(const SpMat& W, const Eigen::VectorXd& mass,
                          const EigenbasisOptions& options) {
  const Eigen::Index n = W.rows();
  if (W.cols() != n) throw Error("W", "stiffness matrix must be square");
  {
    const SpMat asym = W - SpMat(W.transpose());
    const double scale = W.coeffs().size() > 0 ? W.coeffs().cwiseAbs().maxCoeff() : 0.0;
    if (!std::isfinite(scale)) throw Error("W", "stiffness matrix must be finite");
    if (asym.nonZeros() > 0 && asym.coeffs().cwiseAbs().maxCoeff() > 1e-10 * scale)
      throw Error("W", "stiffness matrix must be symmetric");
  }
  const bool lumped = options.normalization == LaplacianNormalization::kLumpedMass;
  if (lumped && mass.size() != n) throw Error("mass", "mass must have one entry per vertex");
  if (lumped && !(mass.array() > 0).all())
    throw Error("mass", "every vertex needs a positive mass (remove isolated vertices)");
  if (lumped && !mass.allFinite()) throw Error("mass", "mass must be finite");
  if (options.k < 1) throw Error("k", "at least one eigenpair must be requested");
  if (options.k >= n) throw Error("k", "k must be smaller than the number of vertices");
  if (options.ncv != 0 && (options.ncv <= options.k || options.ncv > n))
    throw Error("ncv", "subspace size must satisfy k < ncv <= number of vertices");
  if (options.sigma > 0) throw Error("sigma", "shift must be negative (or 0 for automatic)");
  if (!(options.tolerance > 0)) throw Error("tolerance", "tolerance must be positive");
  if (options.max_iterations < 1) throw Error("max_iterations", "must be at least 1");
}

double EigenbasisShift(const Eigen::VectorXd& weights, const EigenbasisOptions& options) {
  return options.sigma != 0 ? options.sigma : -1e-3 / weights.sum();
}

Eigenbasis ComputeExactEigenbasis(const SpMat& W, const Eigen::VectorXd& mass,
                                  const EigenbasisOptions& options) {
  const Eigen::Index n = W.rows();
  const bool lumped = options.normalization == LaplacianNormalization::kLumpedMass;
  Eigenbasis out;
  out.weights = lumped ? mass : Eigen::VectorXd::Ones(n);
  const double sigma = EigenbasisShift(out.weights, options);
  const int k = options.k;
  const int ncv = options.ncv != 0
                      ? options.ncv
                      : static_cast<int>(std::min<Eigen::Index>(n, std::max((5 * k + 1) / 2, 20)));
  out.sigma = sigma;
  out.ncv = ncv;
  internal::CheckAllocation(n, 2LL * ncv, sizeof(double), "k");

  SpMat B(n, n);
  B.reserve(Eigen::VectorXi::Constant(n, 1));
  for (Eigen::Index i = 0; i < n; ++i) B.insert(i, i) = out.weights(i);
  B.makeCompressed();

  try {
    if (options.solver == ShiftInvertSolver::kSparseLU) {
      // The reference: Spectra's own shift-invert operators (Eigen::SparseLU).
      if (lumped) {
        using OpType = Spectra::SymShiftInvert<double, Eigen::Sparse, Eigen::Sparse>;
        using BOpType = Spectra::SparseSymMatProd<double>;
        OpType op(W, B);
        BOpType bop(B);
        Spectra::SymGEigsShiftSolver<OpType, BOpType, Spectra::GEigsMode::ShiftInvert> eigs(
            op, bop, k, ncv, sigma);
        RunSolver(eigs, options, &out);
        out.eigenvalues = eigs.eigenvalues();
        out.eigenvectors = eigs.eigenvectors();
      } else {
        using OpType = Spectra::SparseSymShiftSolve<double>;
        OpType op(W);
        Spectra::SymEigsShiftSolver<OpType> eigs(op, k, ncv, sigma);
        RunSolver(eigs, options, &out);
        out.eigenvalues = eigs.eigenvalues();
        out.eigenvectors = eigs.eigenvectors();
      }
    } else {
      const auto backend = options.solver == ShiftInvertSolver::kCholmod
                               ? internal::CholeskyBackend::kCholmodSupernodal
                               : internal::CholeskyBackend::kEigenSimplicialLDLT;
      const SpMat A = W - sigma * B;
      const internal::SparseCholesky chol(A, backend, "eigenbasis");
      const Eigen::VectorXd d = out.weights.cwiseSqrt();
      ScaledShiftInvertOp op(chol, d);
      Spectra::SymEigsSolver<ScaledShiftInvertOp> eigs(op, k, ncv);
      RunSolver(eigs, options, &out);
      Eigen::VectorXd nu = eigs.eigenvalues();  // descending
      Eigen::MatrixXd Z = eigs.eigenvectors();
      // Single-vector Lanczos can miss copies of a repeated eigenvalue (on the
      // icosphere it finds 4 of the 5 eigenvectors at l(l+1) = 30 with k = 36).
      // Sylvester's law of inertia counts the eigenvalues below a shift s just
      // under the largest one found (the negative pivots of LDL^T of W - s B);
      // only if that count exceeds what was found, search the complement of the
      // found eigenvectors with a small deflated Lanczos run, merge, and repeat.
      for (int round = 0; options.check_multiplicity && round < 16; ++round) {
        const Eigen::VectorXd lambda = (1.0 / nu.array() + sigma).matrix();
        const double top = lambda.maxCoeff();
        const double shift = top - 1e-6 * std::abs(top);
        const int expected = static_cast<int>((lambda.array() < shift).count());
        const int below = CountEigenvaluesBelow(W, B, shift);
        out.inertia_checks += 1;
        VLOG(1) << "multiplicity check: " << below << " eigenvalues below " << shift << ", "
                << expected << " found";
        if (below >= 0 && below <= expected) break;
        const int missing = below < 0 ? 1 : below - expected;
        const int p = static_cast<int>(std::min<Eigen::Index>(std::max(3, missing + 1), n - k - 1));
        const int q = static_cast<int>(std::min<Eigen::Index>(n - k, std::max(15, 3 * p + 6)));
        if (p < 1 || q <= p) break;
        DeflatedOp dop(op, Z);
        Spectra::SymEigsSolver<DeflatedOp> extra(dop, p, q);
        Eigenbasis tmp;
        RunSolver(extra, options, &tmp);
        out.operations += tmp.operations;
        const Eigen::VectorXd nu_extra = extra.eigenvalues();
        const double nu_min = nu.minCoeff();
        int found = 0;
        for (int j = 0; j < p; ++j) found += nu_extra(j) > nu_min * (1 + 1e-12);
        VLOG(1) << "multiplicity check round " << round << ": " << tmp.operations << " ops, "
                << found << " eigenpairs recovered";
        if (found == 0) break;
        // Merge, keep the k largest nu (smallest lambda), re-orthonormalise.
        Eigen::VectorXd all_nu(k + found);
        Eigen::MatrixXd all_z(n, k + found);
        all_nu << nu, nu_extra.head(found);
        all_z << Z, extra.eigenvectors().leftCols(found);
        std::vector<int> order(k + found);
        std::iota(order.begin(), order.end(), 0);
        std::stable_sort(order.begin(), order.end(),
                         [&](int a, int b) { return all_nu(a) > all_nu(b); });
        for (int j = 0; j < k; ++j) {
          nu(j) = all_nu(order[j]);
          Z.col(j) = all_z.col(order[j]);
        }
        Eigen::HouseholderQR<Eigen::MatrixXd> qr(Z);
        const Eigen::MatrixXd Q = qr.householderQ() * Eigen::MatrixXd::Identity(n, k);
        const Eigen::VectorXd signs = qr.matrixQR().diagonal().head(k).array().sign();
        Z = Q * signs.asDiagonal();
        out.merged += found;
      }
      out.eigenvalues = (1.0 / nu.array() + sigma).matrix();
      out.eigenvectors = d.cwiseInverse().asDiagonal() * Z;
    }
  } catch (const std::invalid_argument& e) {
    throw Error("eigenbasis", std::string("spectra: ") + e.what());
  }
  if (out.eigenvalues.size() != k || !out.eigenvalues.allFinite() || !out.eigenvectors.allFinite())
    throw Error("eigenbasis", "eigensolver returned invalid values");
  CanonicalizeEigenbasis(&out);
  VLOG(1) << "eigenbasis: n=" << n << " k=" << k << " ncv=" << ncv << " sigma=" << sigma
          << " restarts=" << out.iterations << " ops=" << out.operations;
  return out;
}

}  // namespace internal

Eigenbasis ComputeEigenbasis(const SpMat& W, const Eigen::VectorXd& mass,
                             const EigenbasisOptions& options) {
  internal::CheckEigenbasisInput(W, mass, options);
  const bool approximate =
      options.method == EigenbasisMethod::kCoarseToFine ||
      (options.method == EigenbasisMethod::kAuto && W.rows() >= options.approximate_above);
  if (approximate) return internal::ComputeCheckedCoarseToFineEigenbasis(W, mass, options);
  return internal::ComputeExactEigenbasis(W, mass, options);
}

Eigenbasis ComputeEigenbasis(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                             const EigenbasisOptions& options) {
  return ComputeEigenbasis(CotangentStiffness(V, F), LumpedMass(V, F), options);
}

}  // namespace pcofm
