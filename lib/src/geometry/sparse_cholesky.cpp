#include "geometry/sparse_cholesky.h"

#include <cholmod.h>

#include <Eigen/SparseCholesky>
#include <algorithm>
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

Eigen::SparseMatrix<double> LowerTriangle(const Eigen::SparseMatrix<double>& A) {
  Eigen::SparseMatrix<double> lower = A.triangularView<Eigen::Lower>();
  lower.makeCompressed();
  return lower;
}

// CHOLMOD's view of a compressed lower triangle (no copy).
cholmod_sparse View(const Eigen::SparseMatrix<double>& lower) {
  cholmod_sparse S;
  std::memset(&S, 0, sizeof(S));
  S.nrow = S.ncol = static_cast<size_t>(lower.rows());
  S.nzmax = static_cast<size_t>(lower.nonZeros());
  S.p = const_cast<int*>(lower.outerIndexPtr());
  S.i = const_cast<int*>(lower.innerIndexPtr());
  S.x = const_cast<double*>(lower.valuePtr());
  S.stype = -1;  // lower triangle stored
  S.itype = CHOLMOD_INT;
  S.xtype = CHOLMOD_REAL;
  S.dtype = CHOLMOD_DOUBLE;
  S.sorted = 1;
  S.packed = 1;
  return S;
}

}  // namespace

struct SparseCholesky::Impl {
  CholeskyBackend backend;
  // CHOLMOD
  cholmod_factor* factor = nullptr;
  // Eigen
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower> ldlt;

  void Factorize(cholmod_sparse* S, CholmodCommon* common, const std::string& subject) {
    cholmod_factorize(S, factor, &common->c);
    if (common->c.status != CHOLMOD_OK || factor->minor < factor->n)
      throw Error(subject, "matrix is not positive definite");
  }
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
  const Eigen::SparseMatrix<double> lower = LowerTriangle(A);
  cholmod_sparse S = View(lower);
  CholmodCommon common;
  common.c.supernodal = CHOLMOD_SUPERNODAL;
  impl_->factor = cholmod_analyze(&S, &common.c);
  if (impl_->factor == nullptr) throw Error(subject, "cholmod analysis failed");
  impl_->Factorize(&S, &common, subject);
}

SparseCholesky::SparseCholesky() : impl_(std::make_unique<Impl>()) {}

std::vector<std::unique_ptr<SparseCholesky>> SparseCholesky::SamePattern(
    std::vector<Eigen::SparseMatrix<double>> As, const std::string& subject) {
  std::vector<std::unique_ptr<SparseCholesky>> out;
  if (As.empty()) return out;
  for (auto& A : As) A = LowerTriangle(A);  // in place: no second copy held
  const std::vector<Eigen::SparseMatrix<double>>& lower = As;
  for (const auto& L : lower)
    if (L.rows() != lower[0].rows() || L.nonZeros() != lower[0].nonZeros() ||
        !std::equal(L.outerIndexPtr(), L.outerIndexPtr() + L.outerSize() + 1,
                    lower[0].outerIndexPtr()) ||
        !std::equal(L.innerIndexPtr(), L.innerIndexPtr() + L.nonZeros(), lower[0].innerIndexPtr()))
      throw Error(subject, "SamePattern: the matrices' patterns differ");
  CholmodCommon common;
  common.c.supernodal = CHOLMOD_SUPERNODAL;
  cholmod_sparse S0 = View(lower[0]);
  cholmod_factor* symbolic = cholmod_analyze(&S0, &common.c);
  if (symbolic == nullptr) throw Error(subject, "cholmod analysis failed");
  for (size_t i = 0; i < As.size(); ++i) {
    std::unique_ptr<SparseCholesky> f(new SparseCholesky());
    f->impl_->backend = CholeskyBackend::kCholmodSupernodal;
    f->n_ = static_cast<int>(As[i].rows());
    f->impl_->factor = i + 1 < As.size() ? cholmod_copy_factor(symbolic, &common.c) : symbolic;
    if (f->impl_->factor == nullptr) {
      cholmod_free_factor(&symbolic, &common.c);
      throw Error(subject, "cholmod: out of memory");
    }
    if (i + 1 == As.size()) symbolic = nullptr;  // owned by the last factor now
    cholmod_sparse S = View(lower[i]);
    try {
      f->impl_->Factorize(&S, &common, subject);
    } catch (...) {
      if (symbolic != nullptr) cholmod_free_factor(&symbolic, &common.c);
      throw;
    }
    out.push_back(std::move(f));
  }
  return out;
}

SparseCholesky::~SparseCholesky() = default;

Eigen::MatrixXd SparseCholesky::Solve(const Eigen::MatrixXd& B) const {
  if (B.rows() != n_) throw Error("cholmod", "the right-hand side has the wrong row count");
  Eigen::MatrixXd X = B;
  SolveInPlace(X.data(), static_cast<int>(X.cols()));
  return X;
}

void SparseCholesky::SolveInPlace(double* B, int m) const {
  if (m <= 0) return;
  Eigen::Map<Eigen::MatrixXd> Bm(B, n_, m);
  if (impl_->backend == CholeskyBackend::kEigenSimplicialLDLT) {
    Bm = impl_->ldlt.solve(Bm).eval();
    return;
  }
  CholmodCommon common;
  cholmod_dense b;
  std::memset(&b, 0, sizeof(b));
  b.nrow = static_cast<size_t>(n_);
  b.ncol = static_cast<size_t>(m);
  b.nzmax = b.nrow * b.ncol;
  b.d = b.nrow;
  b.x = B;
  b.xtype = CHOLMOD_REAL;
  b.dtype = CHOLMOD_DOUBLE;
  cholmod_dense* x = cholmod_solve(CHOLMOD_A, impl_->factor, &b, &common.c);
  if (x == nullptr) throw Error("cholmod", "solve failed (out of memory?)");
  std::memcpy(B, x->x, sizeof(double) * b.nzmax);
  cholmod_free_dense(&x, &common.c);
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
