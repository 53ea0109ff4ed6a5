// pcofm/fmap/riemannian_hessian.h - f, grad f and Hess f of a FunctionalMapProblem on O(k).
//
// The second-order model the Riemannian trust-region solver (solvers.h,
// "riemannian-trust-region") works with; usable on its own, e.g. to check that a
// map is a critical point or to study the conditioning of Eq. 6.
//
// Coordinates. A tangent vector at an orthogonal C is C Omega with Omega skew
// (k x k, Omega^T = -Omega); the metric is the Frobenius one, <C Omega1, C Omega2> =
// <Omega1, Omega2>_F, the metric of OrthogonalGroupManifold's orthonormal tangent
// coordinates. Every tangent quantity here is the skew matrix Omega.
//
//   grad f(C)        = C Omega_g,          Omega_g = skew(C^T G),
//   Hess f(C)[C Om]  = C H(Om),            H(Om)   = skew(C^T D^2 f(C)[C Om]) - skew(Om sym(C^T
//   G)),
//
// with skew(M) = (M - M^T) / 2, sym(M) = (M + M^T) / 2, G the Euclidean gradient of an
// extension of f to all k x k matrices and D^2 f its Euclidean Hessian (both of the
// same extension; the result does not depend on which). H is self-adjoint on the
// skew matrices, and at a critical point it is the Hessian of f o Retract(C, .) at 0
// for every retraction.
//
// Terms. The folded quadratic form (descriptor, region and Laplacian terms, see
// functional_map.h) is handled in closed form: on O(k) it is
// tr Q + c - 2 <L, C> + <W .* C, C>, so D^2 f[E] = 2 W .* E, and when W comes only
// from Laplacian commutativity terms, W = a 1^T + 1 a^T - 2 sum_t w_t l_t l_t^T, a
// product costs two k x k x k products instead of three. Other terms use their
// HessianProductOrthogonal; a term without one (a user term, a ceres::CostFunction)
// is differentiated numerically: (skew(Q Omega_t(C Q)) - Omega_t(C)) / h with
// Q = Retract(h Om), Omega_t its Riemannian gradient, h = 2^-14 / ||Om||, which is
// O(h) accurate (exact() is then false).
//
// Preconditioner data. HessianDiagonal() gives d(i, j) = <E_ij, H(E_ij)> for the unit
// skew basis E_ij = (e_i e_j^T - e_j e_i^T) / sqrt(2), i != j, of the terms with an
// exact Hessian (folded form and operator terms in closed form, O(k^2) and
// O(k^2 m) per point; other exact terms contribute only through the sym(C^T G)
// part): what the diagonal preconditioner of the trust-region solver inverts.
//
// The flat block. HessianBlock(V, idx) is the exact Hessian restricted to the rotations
// among the columns idx of an orthogonal V: the dense symmetric n(n-1)/2 x n(n-1)/2
// matrix B(ab, cd) = <Omega_ab, H(Omega_cd)>, Omega_ab = V (E_ab - E_ba) V^T / sqrt(2)
// for positions a < b of idx (pairs ordered (0,1), (0,2), ..., (1,2), ...). With V the
// eigenvectors of the multiplier S and idx those whose eigenvalues are near zero, it is
// where Eq. 6 is flat (docs/solvers.md, "Preconditioning"): there every term maps the
// block into itself as X -> skew(sum_p L_p X R_p) with n x n matrices L_p, R_p, so B
// costs one (n^2 x P) (P x n^2) product, P = 3 + the operator pairs. Only for
// structured W and closed-form terms (returns false otherwise).
//
// Errors. SetPoint throws pcofm::Error(term name, "...") when a term's value or
// gradient is not finite, HessianProduct when a product is not finite: the solve
// ends with a message naming the term, never with a silently wrong C.
//
// Not thread-safe (SetPoint changes the point, products use work space); copies are
// independent.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "pcofm/fmap/functional_map.h"
#include "pcofm/manifolds/orthogonal_group.h"

namespace pcofm {

class RiemannianDerivatives {
 public:
  // Analyses the terms once (which have exact Hessians, the structure of W). The
  // problem must outlive this object.
  explicit RiemannianDerivatives(const FunctionalMapProblem& problem,
                                 OrthogonalGroupManifold::Retraction retraction =
                                     OrthogonalGroupManifold::Retraction::kCayley);

  int k() const { return k_; }
  // True when every weighted term has an exact Hessian product (no finite differences).
  bool exact() const { return numeric_.empty(); }

  // Moves to C (k x k, orthogonal; not checked) and returns f(C).
  // \throw pcofm::Error("C", problem) for a wrong shape, Error(term name, problem) for
  // a non-finite value or gradient.
  double SetPoint(const Eigen::MatrixXd& C);
  // f(C) only, without moving (the trust-region ratio at a trial point); O(k^2) for the
  // folded form and the operator terms. Same errors as SetPoint.
  double Value(const Eigen::MatrixXd& C) const;

  const Eigen::MatrixXd& point() const { return C_; }
  double value() const { return value_; }
  // Omega_g (skew k x k) and ||Omega_g||_F = ||grad f(C)||_F.
  const Eigen::MatrixXd& gradient() const { return grad_; }
  double gradient_norm() const { return gradient_norm_; }
  // sym(C^T G) of the exactly differentiated terms (the Lagrange multiplier of
  // C^T C = I at a critical point).
  const Eigen::MatrixXd& multiplier() const { return S_; }

  // H(Omega) for a skew k x k Omega at the current point.
  // \throw pcofm::Error(term name, "non-finite Hessian product") if it is not finite.
  Eigen::MatrixXd HessianProduct(const Eigen::MatrixXd& Omega) const;
  // d (k x k, symmetric, zero diagonal), see above.
  Eigen::MatrixXd HessianDiagonal() const;
  // The same in the rotated basis Omega_ab = V E_ab V^T for an orthogonal V (k x k):
  // *d(a, b) = <Omega_ab, H(Omega_ab)>. In the eigenbasis of multiplier() the part
  // -skew(Omega S) is exactly diagonal; it dominates the flat directions of Eq. 6.
  // Returns false (d untouched) for V != I when W is not structured (see above).
  bool HessianDiagonal(const Eigen::MatrixXd& V, Eigen::MatrixXd* d) const;

  // *B as above; false (B untouched) unless W is structured and every weighted term has a
  // closed-form Hessian (no finite differences, no user term's product).
  // \throw pcofm::Error("V"/"idx", problem) for a V that is not k x k, or columns that
  // repeat or are out of range.
  bool HessianBlock(const Eigen::MatrixXd& V, const std::vector<int>& idx,
                    Eigen::MatrixXd* B) const;

  long hessian_products() const { return products_; }

 private:
  struct Term {
    std::string name;
    const FunctionalMapTerm* term;
    double weight;
    const OperatorCommutativityTerm* op;  // closed-form operator term, or nullptr
  };
  void CheckTerm(const Term& t, double value, const Eigen::MatrixXd* gradient) const;
  double FoldedValue(const Eigen::MatrixXd& C) const;
  Eigen::MatrixXd NumericGradient(const Eigen::MatrixXd& C) const;  // Omega of numeric_ terms
  void BatchOperatorTerms();  // fills op_left_, op_right_, op_constant_
  void ApplyOperatorPairs(const Eigen::MatrixXd& E11, Eigen::MatrixXd* out) const;
  double OperatorTerms(const Eigen::MatrixXd& C, Eigen::MatrixXd* G11) const;

  const FunctionalMapProblem* problem_;
  OrthogonalGroupManifold manifold_;
  int k_;
  std::vector<Term> exact_, numeric_;
  // W = a 1^T + 1 a^T - 2 sum_t w_t l_t l_t^T when structured_.
  bool structured_ = false;
  Eigen::VectorXd a_;
  std::vector<std::pair<double, Eigen::VectorXd>> spectra_;  // (w_t, l_t)
  int op_block_ = 0;  // largest active block of the operator terms
  // The operator terms' Hessian as sum_p A_p E11 B_p (BatchOperatorTerms), m x (m P):
  Eigen::MatrixXd op_left_, op_right_;  // [A_1 ... A_P], [B_1 ... B_P] (weights in B)
  double op_constant_ = 0;              // sum_t w_t (||X_t||^2 + ||Y_t||^2)

  // At the point.
  Eigen::MatrixXd C_, grad_, S_, numeric_grad_;
  Eigen::MatrixXd P_;               // structured: 2 C^T diag(a) C - S
  std::vector<Eigen::MatrixXd> N_;  // structured: C^T diag(l_t) C
  double value_ = 0, gradient_norm_ = 0;
  mutable long products_ = 0;
  // Work space of HessianProduct (no allocation per product).
  mutable Eigen::MatrixXd work_M_, work_E_, work_T_, work_Em_, work_Hm_, work_A_, work_Op_;
  mutable Eigen::MatrixXd work_C11_, work_G11_;  // OperatorTerms
};

}  // namespace pcofm
