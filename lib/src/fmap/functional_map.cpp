#include "pcofm/fmap/functional_map.h"

#include <cmath>
#include <utility>

#include <Eigen/QR>

#include "pcofm/error.h"
#include "pcofm/fmap/residuals.h"

namespace pcofm {
namespace {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

std::string Shape(const Eigen::MatrixXd& M) {
  return std::to_string(M.rows()) + " x " + std::to_string(M.cols());
}

void CheckFinite(const Eigen::MatrixXd& M, const std::string& subject) {
  if (!M.allFinite()) throw Error(subject, "has non-finite entries");
}

void CheckC(const Eigen::MatrixXd& C, int k) {
  if (C.rows() != k || C.cols() != k)
    throw Error("C", "expected a " + std::to_string(k) + " x " + std::to_string(k) +
                         " matrix, got " + Shape(C));
}

}  // namespace

// ---------------------------------------------------------------------------
QuadraticForm::QuadraticForm(int k)
    : Q(Eigen::MatrixXd::Zero(k, k)),
      L(Eigen::MatrixXd::Zero(k, k)),
      W(Eigen::MatrixXd::Zero(k, k)) {}

double QuadraticForm::Evaluate(const Eigen::MatrixXd& C, Eigen::MatrixXd* gradient) const {
  const Eigen::MatrixXd CQ = C * Q;
  const double value = (CQ.cwiseProduct(C)).sum() - 2.0 * L.cwiseProduct(C).sum() +
                       (W.cwiseProduct(C).cwiseProduct(C)).sum() + c;
  if (gradient != nullptr) *gradient = 2.0 * (CQ - L + W.cwiseProduct(C));
  return value;
}

// ---------------------------------------------------------------------------
double FunctionalMapTerm::EvaluateOrthogonal(const Eigen::MatrixXd& C,
                                             Eigen::MatrixXd* gradient) const {
  return Evaluate(C, gradient);
}

bool FunctionalMapTerm::HessianProduct(const Eigen::MatrixXd&, const Eigen::MatrixXd&,
                                       Eigen::MatrixXd*) const {
  return false;
}

bool FunctionalMapTerm::HessianProductOrthogonal(const Eigen::MatrixXd& C, const Eigen::MatrixXd& E,
                                                 Eigen::MatrixXd* product) const {
  return HessianProduct(C, E, product);
}

bool FunctionalMapTerm::AddToQuadraticForm(double, QuadraticForm*) const { return false; }

std::shared_ptr<ceres::CostFunction> FunctionalMapTerm::MakeCostFunction(double*) const {
  return nullptr;
}

std::shared_ptr<const FunctionalMapTerm> FunctionalMapTerm::Truncated(int) const { return nullptr; }

// ---------------------------------------------------------------------------
LinearTerm::LinearTerm(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, std::string kind,
                       const LinearTermOptions& options)
    : kind_(std::move(kind)), original_columns_(static_cast<int>(A.cols())) {
  if (A.rows() < 1 || A.cols() < 1) throw Error("A", "must be a non-empty k x q matrix");
  if (B.rows() != A.rows() || B.cols() != A.cols())
    throw Error("B", "is " + Shape(B) + " but A is " + Shape(A));
  CheckFinite(A, "A");
  CheckFinite(B, "B");
  const Eigen::Index k = A.rows(), q = A.cols();
  if (options.compress && q > 2 * k) {
    // [A^T B^T] = Q [R1 R2]: A = R1^T Q^T, B = R2^T Q^T, ||C A - B|| = ||C R1^T - R2^T||.
    Eigen::MatrixXd M(q, 2 * k);
    M << A.transpose(), B.transpose();
    Eigen::HouseholderQR<Eigen::MatrixXd> qr(M);
    const Eigen::MatrixXd R = qr.matrixQR().topRows(2 * k).triangularView<Eigen::Upper>();
    A_ = R.leftCols(k).transpose();
    B_ = R.rightCols(k).transpose();
  } else {
    A_ = A;
    B_ = B;
  }
}

double LinearTerm::Evaluate(const Eigen::MatrixXd& C, Eigen::MatrixXd* gradient) const {
  CheckC(C, size());
  const Eigen::MatrixXd E = C * A_ - B_;
  if (gradient != nullptr) *gradient = 2.0 * E * A_.transpose();
  return E.squaredNorm();
}

bool LinearTerm::HessianProduct(const Eigen::MatrixXd& C, const Eigen::MatrixXd& E,
                                Eigen::MatrixXd* product) const {
  CheckC(C, size());
  CheckC(E, size());
  *product = 2.0 * (E * A_) * A_.transpose();
  return true;
}

bool LinearTerm::AddToQuadraticForm(double weight, QuadraticForm* form) const {
  // ||C A - B||^2 = <C A A^T, C> - 2 <B A^T, C> + ||B||^2.
  form->Q.noalias() += weight * (A_ * A_.transpose());
  form->L.noalias() += weight * (B_ * A_.transpose());
  form->c += weight * B_.squaredNorm();
  return true;
}

std::shared_ptr<ceres::CostFunction> LinearTerm::MakeCostFunction(double* offset) const {
  if (offset != nullptr) *offset = 0.0;
  return std::make_shared<LinearConstraintResidual>(A_, B_);
}

std::shared_ptr<const FunctionalMapTerm> LinearTerm::Truncated(int k0) const {
  if (k0 < 1 || k0 > size()) return nullptr;
  // Row truncation commutes with the QR compression: A[:k0] = A_[:k0] Q^T.
  return std::make_shared<LinearTerm>(A_.topRows(k0), B_.topRows(k0), kind_);
}

// ---------------------------------------------------------------------------
LaplacianCommutativityTerm::LaplacianCommutativityTerm(const Eigen::VectorXd& eigenvalues)
    : eigenvalues_(eigenvalues) {
  if (eigenvalues.size() < 1) throw Error("eigenvalues", "must not be empty");
  if (!eigenvalues.allFinite()) throw Error("eigenvalues", "has non-finite entries");
  const Eigen::Index k = eigenvalues.size();
  D_.resize(k, k);
  for (Eigen::Index j = 0; j < k; ++j)
    for (Eigen::Index i = 0; i < k; ++i) D_(i, j) = std::pow(eigenvalues(i) - eigenvalues(j), 2);
}

double LaplacianCommutativityTerm::Evaluate(const Eigen::MatrixXd& C,
                                            Eigen::MatrixXd* gradient) const {
  CheckC(C, size());
  if (gradient != nullptr) *gradient = 2.0 * D_.cwiseProduct(C);
  return D_.cwiseProduct(C).cwiseProduct(C).sum();
}

bool LaplacianCommutativityTerm::HessianProduct(const Eigen::MatrixXd& C, const Eigen::MatrixXd& E,
                                                Eigen::MatrixXd* product) const {
  CheckC(C, size());
  CheckC(E, size());
  *product = 2.0 * D_.cwiseProduct(E);
  return true;
}

bool LaplacianCommutativityTerm::AddToQuadraticForm(double weight, QuadraticForm* form) const {
  form->W += weight * D_;
  return true;
}

std::shared_ptr<ceres::CostFunction> LaplacianCommutativityTerm::MakeCostFunction(
    double* offset) const {
  if (offset != nullptr) *offset = 0.0;
  return std::make_shared<LaplacianCommutativityResidual>(eigenvalues_);
}

std::shared_ptr<const FunctionalMapTerm> LaplacianCommutativityTerm::Truncated(int k0) const {
  if (k0 < 1 || k0 > size()) return nullptr;
  return std::make_shared<LaplacianCommutativityTerm>(eigenvalues_.head(k0));
}

// ---------------------------------------------------------------------------
OperatorCommutativityTerm::OperatorCommutativityTerm(const Eigen::MatrixXd& X,
                                                     const Eigen::MatrixXd& Y)
    : X_(X), Y_(Y) {
  if (X.rows() < 1 || X.rows() != X.cols())
    throw Error("X", "must be a square k x k matrix, got " + Shape(X));
  if (Y.rows() != X.rows() || Y.cols() != X.cols())
    throw Error("Y", "is " + Shape(Y) + " but X is " + Shape(X));
  CheckFinite(X, "X");
  CheckFinite(Y, "Y");
  // The smallest m with X, Y exactly zero outside their leading m x m blocks
  // (any() is true for a non-zero entry).
  m_ = static_cast<int>(X.rows());
  while (m_ > 1) {
    const int j = m_ - 1;
    if (X.row(j).any() || X.col(j).any() || Y.row(j).any() || Y.col(j).any()) break;
    --m_;
  }
  norms_ = X.squaredNorm() + Y.squaredNorm();
}

double OperatorCommutativityTerm::EvaluateOrthogonal(const Eigen::MatrixXd& C,
                                                     Eigen::MatrixXd* gradient) const {
  CheckC(C, size());
  const int m = m_;
  const auto Xm = X_.topLeftCorner(m, m);
  const auto Ym = Y_.topLeftCorner(m, m);
  const auto C11 = C.topLeftCorner(m, m);
  const Eigen::MatrixXd CX = C11 * Xm, YC = Ym * C11;
  if (gradient != nullptr) {
    gradient->setZero(size(), size());
    gradient->topLeftCorner(m, m) = -2.0 * (YC * Xm.transpose() + Ym.transpose() * CX);
  }
  return norms_ - 2.0 * CX.cwiseProduct(YC).sum();
}

double OperatorCommutativityTerm::Evaluate(const Eigen::MatrixXd& C,
                                           Eigen::MatrixXd* gradient) const {
  CheckC(C, size());
  const int k = size(), m = m_;
  if (m == k) {
    const Eigen::MatrixXd E = C * X_ - Y_ * C;
    if (gradient != nullptr) *gradient = 2.0 * (E * X_.transpose() - Y_.transpose() * E);
    return E.squaredNorm();
  }
  // X = [Xm 0; 0 0], Y = [Ym 0; 0 0]:  E = C X - Y C = [C11 Xm - Ym C11, -Ym C12; C21 Xm, 0],
  // gradient 2 (E X^T - Y^T E) = 2 [E11 Xm^T - Ym^T E11, -Ym^T E12; E21 Xm^T, 0].
  const auto Xm = X_.topLeftCorner(m, m);
  const auto Ym = Y_.topLeftCorner(m, m);
  const Eigen::MatrixXd E11 = C.topLeftCorner(m, m) * Xm - Ym * C.topLeftCorner(m, m);
  const Eigen::MatrixXd E12 = -Ym * C.topRightCorner(m, k - m);
  const Eigen::MatrixXd E21 = C.bottomLeftCorner(k - m, m) * Xm;
  if (gradient != nullptr) {
    gradient->setZero(k, k);
    gradient->topLeftCorner(m, m) = 2.0 * (E11 * Xm.transpose() - Ym.transpose() * E11);
    gradient->topRightCorner(m, k - m) = -2.0 * (Ym.transpose() * E12);
    gradient->bottomLeftCorner(k - m, m) = 2.0 * (E21 * Xm.transpose());
  }
  return E11.squaredNorm() + E12.squaredNorm() + E21.squaredNorm();
}

bool OperatorCommutativityTerm::HessianProduct(const Eigen::MatrixXd& C, const Eigen::MatrixXd& E,
                                               Eigen::MatrixXd* product) const {
  CheckC(C, size());
  CheckC(E, size());
  // f is quadratic: the Hessian is the gradient's linear part, at E (see Evaluate for
  // the blocks when X, Y are confined to the leading m x m block).
  const int k = size(), m = m_;
  if (m == k) {
    const Eigen::MatrixXd R = E * X_ - Y_ * E;
    *product = 2.0 * (R * X_.transpose() - Y_.transpose() * R);
    return true;
  }
  const auto Xm = X_.topLeftCorner(m, m);
  const auto Ym = Y_.topLeftCorner(m, m);
  const Eigen::MatrixXd R11 = E.topLeftCorner(m, m) * Xm - Ym * E.topLeftCorner(m, m);
  const Eigen::MatrixXd R12 = -Ym * E.topRightCorner(m, k - m);
  const Eigen::MatrixXd R21 = E.bottomLeftCorner(k - m, m) * Xm;
  product->setZero(k, k);
  product->topLeftCorner(m, m) = 2.0 * (R11 * Xm.transpose() - Ym.transpose() * R11);
  product->topRightCorner(m, k - m) = -2.0 * (Ym.transpose() * R12);
  product->bottomLeftCorner(k - m, m) = 2.0 * (R21 * Xm.transpose());
  return true;
}

bool OperatorCommutativityTerm::HessianProductOrthogonal(const Eigen::MatrixXd& C,
                                                         const Eigen::MatrixXd& E,
                                                         Eigen::MatrixXd* product) const {
  CheckC(C, size());
  CheckC(E, size());
  const int m = m_;
  const auto Xm = X_.topLeftCorner(m, m);
  const auto Ym = Y_.topLeftCorner(m, m);
  const auto E11 = E.topLeftCorner(m, m);
  product->setZero(size(), size());
  product->topLeftCorner(m, m) = -2.0 * (Ym * E11 * Xm.transpose() + Ym.transpose() * E11 * Xm);
  return true;
}

std::shared_ptr<ceres::CostFunction> OperatorCommutativityTerm::MakeCostFunction(
    double* offset) const {
  if (offset != nullptr) *offset = 0.0;
  return std::make_shared<OperatorCommutativityResidual>(X_, Y_);
}

std::shared_ptr<const FunctionalMapTerm> OperatorCommutativityTerm::Truncated(int k0) const {
  if (k0 < 1 || k0 > size()) return nullptr;
  return std::make_shared<OperatorCommutativityTerm>(X_.topLeftCorner(k0, k0),
                                                     Y_.topLeftCorner(k0, k0));
}

// ---------------------------------------------------------------------------
CostFunctionTerm::CostFunctionTerm(int k, std::shared_ptr<ceres::CostFunction> cost_function,
                                   std::string kind)
    : k_(k), cost_function_(std::move(cost_function)), kind_(std::move(kind)) {
  if (!cost_function_) throw Error("cost_function", "is null");
  const auto& blocks = cost_function_->parameter_block_sizes();
  if (blocks.size() != 1 || blocks[0] != k * k)
    throw Error("cost_function", "must have one parameter block of k^2 = " + std::to_string(k * k) +
                                     " doubles (C row-major)");
  if (cost_function_->num_residuals() < 1)
    throw Error("cost_function", "must have at least one residual");
}

double CostFunctionTerm::Evaluate(const Eigen::MatrixXd& C, Eigen::MatrixXd* gradient) const {
  CheckC(C, k_);
  const RowMatrix Crm = C;
  const double* params[] = {Crm.data()};
  const int m = cost_function_->num_residuals();
  Eigen::VectorXd r(m);
  RowMatrix J;
  double* jacobians[] = {nullptr};
  if (gradient != nullptr) {
    J.resize(m, k_ * k_);
    jacobians[0] = J.data();
  }
  if (!cost_function_->Evaluate(params, r.data(), gradient != nullptr ? jacobians : nullptr))
    throw Error(kind_, "the cost function failed to evaluate");
  if (gradient != nullptr) {
    const Eigen::VectorXd g = 2.0 * J.transpose() * r;
    *gradient = Eigen::Map<const RowMatrix>(g.data(), k_, k_);
  }
  return r.squaredNorm();
}

std::shared_ptr<ceres::CostFunction> CostFunctionTerm::MakeCostFunction(double* offset) const {
  if (offset != nullptr) *offset = 0.0;
  return cost_function_;
}

// ---------------------------------------------------------------------------
FunctionalMapProblem::FunctionalMapProblem(int k) : k_(k) {
  if (k < 1) throw Error("k", "must be at least 1, got " + std::to_string(k));
  Rebuild();
}

int FunctionalMapProblem::Find(const std::string& name) const {
  for (size_t i = 0; i < terms_.size(); ++i)
    if (terms_[i].name == name) return static_cast<int>(i);
  return -1;
}

void FunctionalMapProblem::CheckNewName(const std::string& name, double weight) const {
  if (name.empty()) throw Error("name", "a term needs a non-empty name");
  if (Find(name) >= 0) throw Error(name, "a term with this name already exists");
  if (!std::isfinite(weight) || weight < 0.0)
    throw Error(name, "weight must be finite and >= 0, got " + std::to_string(weight));
}

void FunctionalMapProblem::AddTerm(const std::string& name,
                                   std::shared_ptr<const FunctionalMapTerm> term, double weight) {
  CheckNewName(name, weight);
  if (!term) throw Error(name, "the term is null");
  if (term->size() != k_)
    throw Error(name, "the term is for k = " + std::to_string(term->size()) +
                          " but the problem has k = " + std::to_string(k_));
  terms_.push_back({name, std::move(term), weight});
  Rebuild();
}

namespace {

// Re-throws a constructor's Error with the term name as subject.
template <typename F>
auto Named(const std::string& name, F make) {
  try {
    return make();
  } catch (const Error& e) {
    throw Error(name, e.subject() + " " + e.problem());
  }
}

}  // namespace

void FunctionalMapProblem::AddDescriptorTerm(const std::string& name, const Eigen::MatrixXd& A,
                                             const Eigen::MatrixXd& B, double weight,
                                             const LinearTermOptions& options) {
  CheckNewName(name, weight);
  if (A.rows() != k_)
    throw Error(name, "A is " + Shape(A) + " but the problem has k = " + std::to_string(k_));
  AddTerm(name,
          Named(name, [&] { return std::make_shared<LinearTerm>(A, B, "descriptor", options); }),
          weight);
}

void FunctionalMapProblem::AddRegionTerm(const std::string& name, const Eigen::MatrixXd& A,
                                         const Eigen::MatrixXd& B, double weight,
                                         const LinearTermOptions& options) {
  CheckNewName(name, weight);
  if (A.rows() != k_)
    throw Error(name, "A is " + Shape(A) + " but the problem has k = " + std::to_string(k_));
  AddTerm(name, Named(name, [&] { return std::make_shared<LinearTerm>(A, B, "region", options); }),
          weight);
}

void FunctionalMapProblem::AddLaplacianCommutativity(const std::string& name,
                                                     const Eigen::VectorXd& eigenvalues,
                                                     double weight) {
  CheckNewName(name, weight);
  if (eigenvalues.size() != k_)
    throw Error(name, "expected " + std::to_string(k_) + " eigenvalues, got " +
                          std::to_string(eigenvalues.size()));
  AddTerm(name,
          Named(name, [&] { return std::make_shared<LaplacianCommutativityTerm>(eigenvalues); }),
          weight);
}

void FunctionalMapProblem::AddOperatorCommutativity(const std::string& name,
                                                    const Eigen::MatrixXd& X,
                                                    const Eigen::MatrixXd& Y, double weight) {
  CheckNewName(name, weight);
  if (X.rows() != k_ || X.cols() != k_)
    throw Error(name, "X is " + Shape(X) + " but the problem has k = " + std::to_string(k_));
  AddTerm(name, Named(name, [&] { return std::make_shared<OperatorCommutativityTerm>(X, Y); }),
          weight);
}

void FunctionalMapProblem::AddCostFunction(const std::string& name,
                                           std::shared_ptr<ceres::CostFunction> cost,
                                           double weight) {
  CheckNewName(name, weight);
  AddTerm(name, Named(name, [&] { return std::make_shared<CostFunctionTerm>(k_, cost); }), weight);
}

void FunctionalMapProblem::RemoveTerm(const std::string& name) {
  const int i = Find(name);
  if (i < 0) throw Error(name, "no such term");
  terms_.erase(terms_.begin() + i);
  Rebuild();
}

void FunctionalMapProblem::SetWeight(const std::string& name, double weight) {
  const int i = Find(name);
  if (i < 0) throw Error(name, "no such term");
  if (!std::isfinite(weight) || weight < 0.0)
    throw Error(name, "weight must be finite and >= 0, got " + std::to_string(weight));
  terms_[i].weight = weight;
  Rebuild();
}

double FunctionalMapProblem::Weight(const std::string& name) const {
  const int i = Find(name);
  if (i < 0) throw Error(name, "no such term");
  return terms_[i].weight;
}

const FunctionalMapTerm& FunctionalMapProblem::Term(const std::string& name) const {
  const int i = Find(name);
  if (i < 0) throw Error(name, "no such term");
  return *terms_[i].term;
}

bool FunctionalMapProblem::HasTerm(const std::string& name) const { return Find(name) >= 0; }

std::vector<std::string> FunctionalMapProblem::TermNames() const {
  std::vector<std::string> names;
  for (const auto& t : terms_) names.push_back(t.name);
  return names;
}

void FunctionalMapProblem::Rebuild() {
  quadratic_ = QuadraticForm(k_);
  unfolded_.clear();
  for (size_t i = 0; i < terms_.size(); ++i) {
    if (terms_[i].weight == 0.0) continue;
    if (!terms_[i].term->AddToQuadraticForm(terms_[i].weight, &quadratic_))
      unfolded_.push_back(static_cast<int>(i));
  }
  // Keep Q exactly symmetric (sums of A A^T are, up to rounding).
  quadratic_.Q = 0.5 * (quadratic_.Q + quadratic_.Q.transpose()).eval();
}

double FunctionalMapProblem::Evaluate(const Eigen::MatrixXd& C, Eigen::MatrixXd* gradient) const {
  CheckC(C, k_);
  double value = quadratic_.Evaluate(C, gradient);
  Eigen::MatrixXd g;
  for (int i : unfolded_) {
    const auto& t = terms_[i];
    value += t.weight * t.term->Evaluate(C, gradient != nullptr ? &g : nullptr);
    if (gradient != nullptr) *gradient += t.weight * g;
  }
  return value;
}

double FunctionalMapProblem::EvaluateOrthogonal(const Eigen::MatrixXd& C,
                                                Eigen::MatrixXd* gradient) const {
  CheckC(C, k_);
  const QuadraticForm& q = quadratic_;
  const Eigen::MatrixXd WC = q.W.cwiseProduct(C);
  double value = q.Q.trace() - 2.0 * q.L.cwiseProduct(C).sum() + WC.cwiseProduct(C).sum() + q.c;
  if (gradient != nullptr) *gradient = 2.0 * (WC - q.L);
  Eigen::MatrixXd g;
  for (int i : unfolded_) {
    const auto& t = terms_[i];
    value += t.weight * t.term->EvaluateOrthogonal(C, gradient != nullptr ? &g : nullptr);
    if (gradient != nullptr) *gradient += t.weight * g;
  }
  return value;
}

std::vector<TermValue> FunctionalMapProblem::Breakdown(const Eigen::MatrixXd& C) const {
  CheckC(C, k_);
  std::vector<TermValue> out;
  for (const auto& t : terms_) {
    TermValue v;
    v.name = t.name;
    v.kind = t.term->kind();
    v.weight = t.weight;
    v.value = t.term->Evaluate(C, nullptr);
    v.weighted = t.weight * v.value;
    out.push_back(v);
  }
  return out;
}

FunctionalMapProblem FunctionalMapProblem::Truncated(int k0) const {
  if (k0 < 1 || k0 > k_)
    throw Error("k0", "must be in [1, " + std::to_string(k_) + "], got " + std::to_string(k0));
  FunctionalMapProblem out(k0);
  for (const auto& t : terms_) {
    auto truncated = (k0 == k_) ? t.term : t.term->Truncated(k0);
    if (!truncated) throw Error(t.name, "cannot be truncated");
    out.terms_.push_back({t.name, std::move(truncated), t.weight});
  }
  out.Rebuild();
  return out;
}

}  // namespace pcofm
