#include "pcofm/fmap/riemannian_hessian.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "pcofm/error.h"

namespace pcofm {
namespace {

using RowMatrix = OrthogonalGroupManifold::RowMatrix;

Eigen::MatrixXd Skew(const Eigen::MatrixXd& M) { return 0.5 * (M - M.transpose()); }

// Does the term have an exact Hessian product? Asked once, at a point where every
// built-in term answers cheaply.
bool HasHessian(const FunctionalMapTerm& term, int k) {
  Eigen::MatrixXd product;
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(k, k);
  return term.HessianProductOrthogonal(I, Eigen::MatrixXd::Zero(k, k), &product);
}

}  // namespace

RiemannianDerivatives::RiemannianDerivatives(const FunctionalMapProblem& problem,
                                             OrthogonalGroupManifold::Retraction retraction)
    : problem_(&problem), manifold_(problem.k(), retraction), k_(problem.k()) {
  const QuadraticForm& q = problem.quadratic_part();
  Eigen::MatrixXd W_spectra = Eigen::MatrixXd::Zero(k_, k_);
  a_ = Eigen::VectorXd::Zero(k_);
  for (const auto& t : problem.terms()) {
    if (t.weight == 0.0) continue;
    QuadraticForm probe(k_);
    if (t.term->AddToQuadraticForm(t.weight, &probe)) {
      // Folded: the closed form covers it. Keep track of where W comes from.
      if (const auto* lap = dynamic_cast<const LaplacianCommutativityTerm*>(t.term.get())) {
        const Eigen::VectorXd& l = lap->eigenvalues();
        spectra_.emplace_back(t.weight, l);
        a_ += t.weight * l.cwiseAbs2();
      }
      W_spectra += probe.W;
      continue;
    }
    Term term{t.name, t.term.get(), t.weight,
              dynamic_cast<const OperatorCommutativityTerm*>(t.term.get())};
    if (term.op != nullptr) op_block_ = std::max(op_block_, term.op->active_block());
    if (HasHessian(*t.term, k_))
      exact_.push_back(term);
    else
      numeric_.push_back(term);
  }
  BatchOperatorTerms();
  // Structured when every non-zero of W comes from the Laplacian terms (a user term
  // that folds into W breaks the structure: the general product is used then).
  Eigen::MatrixXd W_lap = Eigen::MatrixXd::Zero(k_, k_);
  for (const auto& [w, l] : spectra_)
    for (int j = 0; j < k_; ++j)
      for (int i = 0; i < k_; ++i) W_lap(i, j) += w * (l(i) - l(j)) * (l(i) - l(j));
  const double scale = std::max(q.W.cwiseAbs().maxCoeff(), 1e-300);
  structured_ = !spectra_.empty() && (W_lap - q.W).cwiseAbs().maxCoeff() <= 1e-12 * scale;
  (void)W_spectra;
}

// Every operator term's D^2 f[E] = -2 w (Y E11 X^T + Y^T E11 X) as pairs c A E11 B on
// the common block m = op_block_ (a term's smaller block is the zero-padded corner).
// When X^T = s_x X and Y = s_y X (the pipeline's orientation terms: X skew, Y = -X) the
// two products are one, -4 w s_x s_y X E11 X, with X replaced by its exact (skew or
// symmetric) part. The pairs are laid side by side, so a product is two matrix
// products however many terms there are.
void RiemannianDerivatives::BatchOperatorTerms() {
  const int m = op_block_;
  std::vector<std::pair<Eigen::MatrixXd, Eigen::MatrixXd>> pairs;  // (A, c B)
  for (const Term& t : exact_) {
    if (t.op == nullptr) continue;
    const Eigen::MatrixXd X = t.op->X().topLeftCorner(m, m), Y = t.op->Y().topLeftCorner(m, m);
    const double tol = 1e-12 * std::max(X.cwiseAbs().maxCoeff(), 1e-300);
    auto same = [tol](const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
      return (a - b).cwiseAbs().maxCoeff() <= tol;
    };
    double sx = 0, sy = 0;
    if (same(X.transpose(), X)) sx = 1;
    if (same(X.transpose(), -X)) sx = -1;
    if (same(Y, X)) sy = 1;
    if (same(Y, -X)) sy = -1;
    if (sx != 0 && sy != 0) {
      const Eigen::MatrixXd Xe = 0.5 * (X + sx * X.transpose());
      pairs.emplace_back(Xe, (-4.0 * t.weight * sx * sy) * Xe);
    } else {
      pairs.emplace_back(Y, (-2.0 * t.weight) * X.transpose());
      pairs.emplace_back(Y.transpose(), (-2.0 * t.weight) * X);
    }
  }
  const int n = static_cast<int>(pairs.size());
  op_left_.resize(m, m * n);
  op_right_.resize(m, m * n);
  for (int p = 0; p < n; ++p) {
    op_left_.middleCols(p * m, m) = pairs[p].first;
    op_right_.middleCols(p * m, m) = pairs[p].second;
  }
  op_constant_ = 0;
  for (const Term& t : exact_)
    if (t.op != nullptr)
      op_constant_ += t.weight * (t.op->X().squaredNorm() + t.op->Y().squaredNorm());
}

// *out = sum_p A_p E11 B_p (m x m): [E11 B_1, ...] side by side, restacked below each
// other, times [A_1 ... A_P]: two matrix products however many pairs there are.
void RiemannianDerivatives::ApplyOperatorPairs(const Eigen::MatrixXd& E11,
                                               Eigen::MatrixXd* out) const {
  const int m = op_block_;
  const int pairs = static_cast<int>(op_left_.cols()) / m;
  work_A_.noalias() = E11 * op_right_;
  work_Op_.resize(m * pairs, m);
  for (int p = 0; p < pairs; ++p) work_Op_.middleRows(p * m, m) = work_A_.middleCols(p * m, m);
  out->noalias() = op_left_ * work_Op_;
}

// Each operator term is its constant w (||X||^2 + ||Y||^2) on O(k) plus a quadratic form
// q of C whose gradient is its Hessian applied to C, so q(C) = <C, grad q(C)> / 2: the sum
// and its gradient (the leading m x m block, *G11) come from one ApplyOperatorPairs. A
// non-finite result is traced to the term that gives it.
double RiemannianDerivatives::OperatorTerms(const Eigen::MatrixXd& C, Eigen::MatrixXd* G11) const {
  const int m = op_block_;
  work_C11_ = C.topLeftCorner(m, m);
  ApplyOperatorPairs(work_C11_, G11);
  const double value = op_constant_ + 0.5 * work_C11_.cwiseProduct(*G11).sum();
  if (!std::isfinite(value) || !G11->allFinite()) {
    Eigen::MatrixXd g;
    for (const Term& t : exact_)
      if (t.op != nullptr) CheckTerm(t, t.term->EvaluateOrthogonal(C, &g), &g);
    throw Error("operator terms",
                "the terms' sum is not finite at an orthogonal C; the solve stops");
  }
  return value;
}

void RiemannianDerivatives::CheckTerm(const Term& t, double value,
                                      const Eigen::MatrixXd* gradient) const {
  if (!std::isfinite(value))
    throw Error(t.name, "the term's value is not finite (" + std::to_string(value) +
                            ") at an orthogonal C; the solve stops");
  if (gradient != nullptr && !gradient->allFinite())
    throw Error(t.name,
                "the term's gradient has non-finite entries at an orthogonal C; the "
                "solve stops");
}

double RiemannianDerivatives::FoldedValue(const Eigen::MatrixXd& C) const {
  const QuadraticForm& q = problem_->quadratic_part();
  // On O(k), <C Q, C> = tr Q.
  return q.Q.trace() + q.c - 2.0 * q.L.cwiseProduct(C).sum() +
         q.W.cwiseProduct(C).cwiseProduct(C).sum();
}

double RiemannianDerivatives::Value(const Eigen::MatrixXd& C) const {
  if (C.rows() != k_ || C.cols() != k_) throw Error("C", "must be k x k");
  double value = FoldedValue(C);
  if (!std::isfinite(value)) throw Error("C", "the quadratic terms are not finite at C");
  for (const auto* list : {&exact_, &numeric_}) {
    for (const Term& t : *list) {
      const double v = t.term->EvaluateOrthogonal(C, nullptr);
      CheckTerm(t, v, nullptr);
      value += t.weight * v;
    }
  }
  return value;
}

Eigen::MatrixXd RiemannianDerivatives::NumericGradient(const Eigen::MatrixXd& C) const {
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(k_, k_), g;
  for (const Term& t : numeric_) {
    const double v = t.term->EvaluateOrthogonal(C, &g);
    CheckTerm(t, v, &g);
    G += t.weight * g;
  }
  return Skew(C.transpose() * G);
}

double RiemannianDerivatives::SetPoint(const Eigen::MatrixXd& C) {
  if (C.rows() != k_ || C.cols() != k_)
    throw Error("C", "expected a " + std::to_string(k_) + " x " + std::to_string(k_) + " matrix");
  if (!C.allFinite()) throw Error("C", "has non-finite entries");
  C_ = C;
  const QuadraticForm& q = problem_->quadratic_part();
  value_ = FoldedValue(C);
  Eigen::MatrixXd G = 2.0 * (q.W.cwiseProduct(C) - q.L), g;
  if (op_block_ > 0) {
    value_ += OperatorTerms(C, &work_G11_);
    G.topLeftCorner(op_block_, op_block_) += work_G11_;
  }
  for (const Term& t : exact_) {
    if (t.op != nullptr) continue;  // above
    const double v = t.term->EvaluateOrthogonal(C, &g);
    CheckTerm(t, v, &g);
    value_ += t.weight * v;
    G += t.weight * g;
  }
  const Eigen::MatrixXd M = C.transpose() * G;
  S_ = 0.5 * (M + M.transpose());
  grad_ = Skew(M);
  if (!numeric_.empty()) {
    for (const Term& t : numeric_) value_ += t.weight * t.term->EvaluateOrthogonal(C, nullptr);
    numeric_grad_ = NumericGradient(C);
    grad_ += numeric_grad_;
  }
  if (!std::isfinite(value_) || !grad_.allFinite())
    throw Error("C", "the objective is not finite at C (the quadratic terms overflow)");
  gradient_norm_ = grad_.norm();
  if (structured_) {
    N_.resize(spectra_.size());
    for (size_t t = 0; t < spectra_.size(); ++t)
      N_[t].noalias() = C.transpose() * (spectra_[t].second.asDiagonal() * C);
    P_.noalias() = 2.0 * C.transpose() * (a_.asDiagonal() * C);
    P_ -= S_;
  }
  return value_;
}

Eigen::MatrixXd RiemannianDerivatives::HessianProduct(const Eigen::MatrixXd& Omega) const {
  ++products_;
  const Eigen::MatrixXd& C = C_;
  const QuadraticForm& q = problem_->quadratic_part();
  Eigen::MatrixXd& M = work_M_;  // H = skew(M)
  M.resize(k_, k_);
  // Full E = C Omega is needed by the general folded product and by exact terms other
  // than the block-confined operators.
  bool dense_terms = false;
  for (const Term& t : exact_) dense_terms = dense_terms || t.op == nullptr;
  const bool need_E = !structured_ || dense_terms;
  Eigen::MatrixXd& E = work_E_;
  if (need_E) E.noalias() = C * Omega;
  if (structured_) {
    // 2 C^T (W .* E) - S Omega = P Omega + 2 Omega diag(a) - 4 sum_t w_t N_t Omega diag(l_t).
    M.noalias() = P_ * Omega;
    M += 2.0 * Omega * a_.asDiagonal();
    for (size_t t = 0; t < spectra_.size(); ++t) {
      work_T_.noalias() = N_[t] * Omega;
      M.noalias() -= (4.0 * spectra_[t].first) * work_T_ * spectra_[t].second.asDiagonal();
    }
  } else {
    work_T_ = 2.0 * q.W.cwiseProduct(E);
    M.noalias() = C.transpose() * work_T_;
    M.noalias() -= S_ * Omega;
  }
  if (op_block_ > 0) {
    // Operator terms in closed form on the leading m x m block:
    // D^2 f[E] = -2 (Y E11 X^T + Y^T E11 X), and C^T of it fills columns 0..m-1.
    const int m = op_block_;
    work_Em_.noalias() = C.topRows(m) * Omega.leftCols(m);
    ApplyOperatorPairs(work_Em_, &work_Hm_);
    if (!work_Hm_.allFinite())
      throw Error("operator terms", "the Hessian product has non-finite entries; the solve stops");
    M.leftCols(m).noalias() += C.topRows(m).transpose() * work_Hm_;
  }
  if (dense_terms) {
    Eigen::MatrixXd Z = Eigen::MatrixXd::Zero(k_, k_), product;
    for (const Term& t : exact_) {
      if (t.op != nullptr) continue;
      t.term->HessianProductOrthogonal(C, E, &product);
      if (!product.allFinite())
        throw Error(t.name, "the term's Hessian product has non-finite entries; the solve stops");
      Z += t.weight * product;
    }
    M.noalias() += C.transpose() * Z;
  }
  Eigen::MatrixXd H = Skew(M);
  if (!numeric_.empty()) {
    const double norm = Omega.norm();
    if (norm > 0) {
      const double h = std::ldexp(1.0, -14) / norm;
      const RowMatrix Q = manifold_.Retract(RowMatrix(h * Omega));
      const Eigen::MatrixXd Ch = C * Q;
      const Eigen::MatrixXd transported = Skew(Q * NumericGradient(Ch));
      const Eigen::MatrixXd fd = (transported - numeric_grad_) / h;
      if (!fd.allFinite())
        throw Error(numeric_.front().name,
                    "the finite-difference Hessian product is not finite; the solve stops");
      H += fd;
    }
  }
  if (!H.allFinite()) throw Error("C", "the Hessian product is not finite");
  return H;
}

Eigen::MatrixXd RiemannianDerivatives::HessianDiagonal() const {
  Eigen::MatrixXd d;
  HessianDiagonal(Eigen::MatrixXd::Identity(k_, k_), &d);
  return d;
}

bool RiemannianDerivatives::HessianDiagonal(const Eigen::MatrixXd& V, Eigen::MatrixXd* out) const {
  const Eigen::MatrixXd& C = C_;
  const QuadraticForm& q = problem_->quadratic_part();
  const bool identity = V.isIdentity(0.0);
  if (!structured_ && !identity) return false;
  // Basis vectors Omega_ab = V E_ab V^T, C Omega_ab = (u_a v_b^T - u_b v_a^T) / sqrt 2, U = C V.
  const Eigen::MatrixXd U = identity ? C : Eigen::MatrixXd(C * V);
  Eigen::MatrixXd d(k_, k_);
  if (structured_) {
    // <C Om, 2 W .* C Om> = T_ab + T_ba - 2 X_ab, T = (U.^2)^T W (V.^2),
    // X_ab = sum_ij W_ij u_ia u_ib v_ja v_jb; with W = a 1^T + 1 a^T - 2 sum_t w_t l_t l_t^T
    // and unit columns: T = x 1^T + 1 y^T - 2 sum_t w_t z_t y_t^T, x = U2^T a, y = V2^T a,
    // and for a != b X_ab = -2 sum_t w_t (U^T L_t U)_ab (V^T L_t V)_ab, U^T L_t U = V^T N_t V.
    const Eigen::MatrixXd U2 = U.cwiseAbs2(), V2 = V.cwiseAbs2();
    const Eigen::VectorXd x = U2.transpose() * a_, y = V2.transpose() * a_;
    Eigen::MatrixXd T = x.replicate(1, k_) + Eigen::VectorXd::Ones(k_) * y.transpose();
    Eigen::MatrixXd X = Eigen::MatrixXd::Zero(k_, k_);
    for (size_t t = 0; t < spectra_.size(); ++t) {
      const double w = spectra_[t].first;
      const Eigen::VectorXd& l = spectra_[t].second;
      T -= (2.0 * w) * (U2.transpose() * l) * (V2.transpose() * l).transpose();
      const Eigen::MatrixXd NU = identity ? N_[t] : Eigen::MatrixXd(V.transpose() * N_[t] * V);
      const Eigen::MatrixXd LV = identity ? Eigen::MatrixXd(l.asDiagonal())
                                          : Eigen::MatrixXd(V.transpose() * l.asDiagonal() * V);
      X -= (2.0 * w) * NU.cwiseProduct(LV);
    }
    d = T + T.transpose() - 2.0 * X;
  } else {
    const Eigen::MatrixXd T = C.cwiseAbs2().transpose() * q.W;
    d = T + T.transpose();
  }
  // -<Om, skew(Om S)> = -(S'_aa + S'_bb) / 2, S' = V^T S V.
  const Eigen::VectorXd s = identity ? Eigen::VectorXd(S_.diagonal())
                                     : Eigen::VectorXd((V.transpose() * S_ * V).diagonal());
  d -= 0.5 * (s.replicate(1, k_) + s.transpose().replicate(k_, 1));
  for (const Term& t : exact_) {
    if (t.op == nullptr) continue;
    // <C Om, D^2 f[C Om]> = -4 tr((C Om)^T Y (C Om) X^T)
    //   = -2 (PY_aa PX_bb + PY_bb PX_aa - PY_ab PX_ba - PY_ba PX_ab),
    // PY = U^T Y U, PX = V^T X V (rows of U and V in the operator's block).
    const int m = t.op->active_block();
    const auto Xm = t.op->X().topLeftCorner(m, m);
    const auto Ym = t.op->Y().topLeftCorner(m, m);
    const auto Um = U.topRows(m);
    const Eigen::MatrixXd PY = Um.transpose() * (Ym * Um);
    Eigen::MatrixXd PX;
    if (identity) {
      PX = Eigen::MatrixXd::Zero(k_, k_);
      PX.topLeftCorner(m, m) = Xm;
    } else {
      PX = V.topRows(m).transpose() * (Xm * V.topRows(m));
    }
    const Eigen::VectorXd py = PY.diagonal(), px = PX.diagonal();
    const Eigen::MatrixXd part = py * px.transpose() + px * py.transpose() -
                                 PY.cwiseProduct(PX.transpose()) - PY.transpose().cwiseProduct(PX);
    d += (-2.0 * t.weight) * part;
  }
  d.diagonal().setZero();
  *out = d;
  return true;
}

bool RiemannianDerivatives::HessianBlock(const Eigen::MatrixXd& V, const std::vector<int>& idx,
                                         Eigen::MatrixXd* B) const {
  if (V.rows() != k_ || V.cols() != k_)
    throw Error("V", "expected a " + std::to_string(k_) + " x " + std::to_string(k_) + " matrix");
  std::vector<bool> used(static_cast<size_t>(k_), false);
  for (int i : idx) {
    if (i < 0 || i >= k_ || used[static_cast<size_t>(i)])
      throw Error("idx", "the block's columns must be distinct and in [0, " + std::to_string(k_) +
                             "), got " + std::to_string(i));
    used[static_cast<size_t>(i)] = true;
  }
  if (!structured_ || !numeric_.empty()) return false;
  for (const Term& t : exact_)
    if (t.op == nullptr) return false;
  const int n = static_cast<int>(idx.size());
  Eigen::MatrixXd VN(k_, n);
  for (int i = 0; i < n; ++i) VN.col(i) = V.col(idx[i]);
  // On Omega = VN X VN^T the block of M (H = skew(M)) is sum_p L_p X R_p:
  //   P Omega                      -> (VN^T P VN) X
  //   2 Omega diag(a)              -> X (2 VN^T diag(a) VN)
  //   -4 w N_t Omega diag(l_t)     -> (-4 w VN^T N_t VN) X (VN^T diag(l_t) VN)
  //   operators, c A E11 B on the leading m x m block, E11 = B1 X B2^T with
  //   B1 = (C VN)(1:m, :), B2 = VN(1:m, :)  -> (B1^T A B1) X (B2^T c B B2).
  std::vector<std::pair<Eigen::MatrixXd, Eigen::MatrixXd>> LR;
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  LR.emplace_back(VN.transpose() * P_ * VN, I);
  LR.emplace_back(I, 2.0 * VN.transpose() * a_.asDiagonal() * VN);
  for (size_t t = 0; t < spectra_.size(); ++t)
    LR.emplace_back((-4.0 * spectra_[t].first) * VN.transpose() * N_[t] * VN,
                    VN.transpose() * spectra_[t].second.asDiagonal() * VN);
  if (op_block_ > 0) {
    const int m = op_block_;
    const Eigen::MatrixXd B1 = C_.topRows(m) * VN, B2 = VN.topRows(m);
    for (Eigen::Index p = 0; p < op_left_.cols() / m; ++p)
      LR.emplace_back(B1.transpose() * op_left_.middleCols(p * m, m) * B1,
                      B2.transpose() * op_right_.middleCols(p * m, m) * B2);
  }
  // G_ab = sum_p L_p(:, a) R_p(b, :) (n x n). <e_cd, sum_p L_p e_ab R_p> with
  // e_ab = (E_ab - E_ba) / sqrt 2 is (D(c, d) - D(d, c)) / 2 for D = G_ab - G_ba.
  // Panel b holds G_xb for every x below each other: (L_p(:, x) stacked) (R_p(b, :)).
  const int n2 = n * n, P = static_cast<int>(LR.size());
  Eigen::MatrixXd Lv(n2, P), Rv(P, n2);
  for (int p = 0; p < P; ++p) {
    Lv.col(p) = Eigen::Map<const Eigen::VectorXd>(LR[p].first.data(), n2);
    const Eigen::MatrixXd Rt = LR[p].second.transpose();
    Rv.row(p) = Eigen::Map<const Eigen::RowVectorXd>(Rt.data(), n2);
  }
  const int size = n * (n - 1) / 2;
  B->setZero(size, size);
  auto pair_index = [n](int a, int b) { return a * n - a * (a + 1) / 2 + (b - a - 1); };
  // Adds sign * skew part of G (upper entries c < d) to column j, on and below the diagonal.
  auto add = [&](const Eigen::Block<const Eigen::MatrixXd>& G, int j, double sign) {
    int i = 0;
    for (int c = 0; c < n; ++c)
      for (int d = c + 1; d < n; ++d, ++i)
        if (i >= j) (*B)(i, j) += sign * 0.5 * (G(c, d) - G(d, c));
  };
  Eigen::MatrixXd panel(n2, n);
  for (int b = 0; b < n; ++b) {
    panel.noalias() = Lv * Rv.middleCols(n * b, n);
    const Eigen::MatrixXd& Kb = panel;
    for (int x = 0; x < n; ++x) {
      if (x < b) add(Kb.block(n * x, 0, n, n), pair_index(x, b), 1.0);   // G_ab, (a, b) = (x, b)
      if (x > b) add(Kb.block(n * x, 0, n, n), pair_index(b, x), -1.0);  // -G_ba, (a, b) = (b, x)
    }
  }
  B->triangularView<Eigen::StrictlyUpper>() = B->transpose();
  return true;
}

}  // namespace pcofm
