#include "geometry/sparse_cholesky.h"

#include <cholmod.h>

#include <Eigen/SparseCholesky>
#include <cstring>

#include "pcofm/error.h"

namespace pcofm::internal {

namespace {

// A cholmod_common for one call; cholmod_finish releases its workspace.
struct CholmodCommon {
  cholmod_common c;
  CholmodCommon() {
    cholmod_start(&c);
    c.print = 0;
    c.error_handler = nullptr;
  }
  ~CholmodCommon() { cholmod_finish(&c); }
};

}  // namespace

struct SparseCholesky::Impl {
  CholeskyBackend backend;
  // CHOLMOD
  cholmod_factor* factor = nullptr;
  // Eigen
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower> ldlt;

  ~Impl() {
    if (factor != nullptr) {
      CholmodCommon common;
      cholmod_free_factor(&factor, &common.c);
    }
  }
};

SparseCholesky::SparseCholesky(const Eigen::SparseMatrix<double>& A, CholeskyBackend backend,
                               const std::string& subject)
    : impl_(std::make_unique<Impl>()), n_(static_cast<int>(A.rows())) {
  impl_->backend = backend;
  if (backend == CholeskyBackend::kEigenSimplicialLDLT) {
    impl_->ldlt.compute(A);
    if (impl_->ldlt.info() != Eigen::Success)
      throw Error(subject, "matrix is not positive definite");
    if ((impl_->ldlt.vectorD().array() <= 0).any())
      throw Error(subject, "matrix is not positive definite");
    return;
  }
  Eigen::SparseMatrix<double> lower = A.triangularView<Eigen::Lower>();
  lower.makeCompressed();
  cholmod_sparse S;
  std::memset(&S, 0, sizeof(S));
  S.nrow = S.ncol = static_cast<size_t>(lower.rows());
  S.nzmax = static_cast<size_t>(lower.nonZeros());
  S.p = lower.outerIndexPtr();
  S.i = lower.innerIndexPtr();
  S.x = lower.valuePtr();
  S.stype = -1;  // lower triangle stored
  S.itype = CHOLMOD_INT;
  S.xtype = CHOLMOD_REAL;
  S.dtype = CHOLMOD_DOUBLE;
  S.sorted = 1;
  S.packed = 1;
  CholmodCommon common;
  common.c.supernodal = CHOLMOD_SUPERNODAL;
  impl_->factor = cholmod_analyze(&S, &common.c);
  if (impl_->factor == nullptr) throw Error(subject, "cholmod analysis failed");
  cholmod_factorize(&S, impl_->factor, &common.c);
  if (common.c.status != CHOLMOD_OK || impl_->factor->minor < impl_->factor->n)
    throw Error(subject, "matrix is not positive definite");
}

SparseCholesky::~SparseCholesky() = default;

Eigen::MatrixXd SparseCholesky::Solve(const Eigen::MatrixXd& B) const {
  if (impl_->backend == CholeskyBackend::kEigenSimplicialLDLT) return impl_->ldlt.solve(B);
  Eigen::MatrixXd X(B.rows(), B.cols());
  if (B.cols() == 0) return X;
  CholmodCommon common;
  cholmod_dense b;
  std::memset(&b, 0, sizeof(b));
  b.nrow = static_cast<size_t>(B.rows());
  b.ncol = static_cast<size_t>(B.cols());
  b.nzmax = b.nrow * b.ncol;
  b.d = b.nrow;
  b.x = const_cast<double*>(B.data());
  b.xtype = CHOLMOD_REAL;
  b.dtype = CHOLMOD_DOUBLE;
  cholmod_dense* x = cholmod_solve(CHOLMOD_A, impl_->factor, &b, &common.c);
  if (x == nullptr) throw Error("cholmod", "solve failed (out of memory?)");
  std::memcpy(X.data(), x->x, sizeof(double) * b.nzmax);
  cholmod_free_dense(&x, &common.c);
  return X;
}

void SparseCholesky::Solve(const double* b, double* x) const {
  Eigen::Map<const Eigen::VectorXd> bv(b, n_);
  Eigen::Map<Eigen::VectorXd> xv(x, n_);
  if (impl_->backend == CholeskyBackend::kEigenSimplicialLDLT) {
    xv = impl_->ldlt.solve(bv);
    return;
  }
  xv = Solve(Eigen::MatrixXd(bv)).col(0);
}

}  // namespace pcofm::internal
