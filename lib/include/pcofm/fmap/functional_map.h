// pcofm/fmap/functional_map.h - Eq. 6 as a sum of named, weighted terms.
//
// Convention. Let T be a self-map of a mesh with eigenbasis Phi (#V x k,
// orthonormal in the inner product diag(w): Phi^T diag(w) Phi = I). The
// functional map C (k x k) takes the coefficients a = Phi^T diag(w) f of a
// function f to the coefficients b = C a of g = f o T^{-1} (the paper's Eq. 1-2).
// For the reflection, T is an involution. Pointwise recovery: row y of Phi C^T is
// close to row T(y) of Phi, so T(y) = argmin_z ||Phi_z - (Phi C^T)_y||, and
// C = Phi^T diag(w) P Phi with P(x, T^{-1}(x)) = 1 (for an involution, P(x, T(x)) = 1).
// See pointwise_map.h. An isometry gives an orthogonal C commuting with
// R = diag(eigenvalues); a reflection's C has det = (-1)^(number of odd eigenfunctions).
//
// The objective (Eq. 6 and its generalisations):
//   f(C) = sum_t  w_t f_t(C),   minimised over C^T C = I (solvers.h).
// Built-in terms (all quadratic in C):
//   descriptor / region   ||C A - B||_F^2, A, B: k x q columns of coefficients of
//                          descriptor functions (HKS, WKS) or of region indicators and
//                          their symmetric partners (b_i = C a_i is Eq. 3);
//   laplacian             ||C R - R C||_F^2 = sum_ij C_ij^2 (lam_i - lam_j)^2  (Eq. 4);
//   operator              ||C X - Y C||_F^2 for dense k x k X, Y (e.g. Y = -X for an
//                          orientation-reversing map and an orientation-aware operator X);
// and user terms: a FunctionalMapTerm subclass (value + gradient), or a
// ceres::CostFunction r(C) whose term is ||r(C)||^2.
//
// Compression. ||C A - B||^2 depends on A, B only through A A^T, B A^T and ||B||^2.
// When q > 2k a descriptor/region term is stored compressed: the thin QR
// [A^T B^T] = Q [R1 R2] (Q: q x 2k orthonormal columns) gives A = R1^T Q^T,
// B = R2^T Q^T and ||C A - B|| = ||C R1^T - R2^T|| exactly, with 2k columns
// instead of q. The term's residual form (for least-squares solvers) uses the
// compressed columns; its value and gradient are exact.
//
// Evaluation. Terms that fold into one QuadraticForm
//   q(C) = <C Q, C> - 2 <L, C> + sum_ij W_ij C_ij^2 + c
// (descriptor, region, laplacian) are summed into a single form whenever the term
// set or a weight changes, so FunctionalMapProblem::Evaluate costs one k x k x k
// product however many such terms there are; other terms are evaluated one by one.
// Breakdown() evaluates every term on its own, from its residual form where it has
// one (no cancellation), so sum(weighted) equals Evaluate() to rounding
// (~1e-15 ||B||^2 relative: the folded form subtracts O(||B||^2) quantities).
//
// Invariants: every term has k == problem.k(); names are unique; weights are
// finite and >= 0 (a zero weight keeps the term but removes it from the sum).
// Terms are immutable and shared (copying a problem is cheap). Evaluate and
// Breakdown are const and thread-safe.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <ceres/cost_function.h>
#include <Eigen/Core>

namespace pcofm {

// q(C) = <C Q, C> - 2 <L, C> + sum_ij W_ij C_ij^2 + c, all k x k (Q symmetric PSD, W >= 0).
struct QuadraticForm {
  Eigen::MatrixXd Q, L, W;
  double c = 0.0;

  QuadraticForm() = default;
  explicit QuadraticForm(int k);
  int k() const { return static_cast<int>(Q.rows()); }
  // q(C); if gradient != nullptr it is set to dq/dC = 2 C Q - 2 L + 2 W .* C.
  double Evaluate(const Eigen::MatrixXd& C, Eigen::MatrixXd* gradient = nullptr) const;
};

// One term f_t(C) of the objective. Subclass it to add your own.
class FunctionalMapTerm {
 public:
  virtual ~FunctionalMapTerm() = default;
  // C is size() x size().
  virtual int size() const = 0;
  // A short label for reports: "descriptor", "region", "laplacian", "operator", ...
  virtual std::string kind() const = 0;
  // f_t(C) for a k x k C; if gradient != nullptr, set *gradient (resized to k x k) to
  // df_t/dC. Must be deterministic and thread-safe.
  virtual double Evaluate(const Eigen::MatrixXd& C, Eigen::MatrixXd* gradient) const = 0;

  // Optional: for orthogonal C only (the constrained solvers' inner loop), f_t(C) and
  // a gradient with the same Riemannian part skewpart(C^T G) as df_t/dC, if that is
  // cheaper. The default calls Evaluate.
  virtual double EvaluateOrthogonal(const Eigen::MatrixXd& C, Eigen::MatrixXd* gradient) const;
  // Optional second derivatives, for the Riemannian trust-region solver
  // (riemannian_hessian.h). HessianProduct sets *product (k x k) to the directional
  // derivative of Evaluate's gradient along E: D^2 f_t(C)[E] = d/dt grad f_t(C + t E)
  // at t = 0, and returns true; the default returns false, and the solver then
  // differentiates the term's Riemannian gradient numerically along the retraction.
  // HessianProductOrthogonal is the same for the gradient EvaluateOrthogonal returns
  // (for orthogonal C; the two gradients may differ off the manifold, and the
  // Riemannian Hessian needs the gradient and its derivative of the same extension).
  // Its default calls HessianProduct, which is right when EvaluateOrthogonal is not
  // overridden: a term that overrides EvaluateOrthogonal should override this too.
  // CheckTermDerivatives (derivative_check.h) tests both against finite differences.
  // Must be deterministic and thread-safe.
  virtual bool HessianProduct(const Eigen::MatrixXd& C, const Eigen::MatrixXd& E,
                              Eigen::MatrixXd* product) const;
  virtual bool HessianProductOrthogonal(const Eigen::MatrixXd& C, const Eigen::MatrixXd& E,
                                        Eigen::MatrixXd* product) const;
  // Optional: a term of the QuadraticForm shape adds weight * f_t to *form and returns
  // true; it is then evaluated through the folded form (and the `ls` solver can solve
  // it row by row).
  virtual bool AddToQuadraticForm(double weight, QuadraticForm* form) const;
  // Optional: a residual form f_t(C) = ||r(C)||^2 + *offset for least-squares solvers
  // (ceres-trust-region). nullptr if the term has none.
  virtual std::shared_ptr<ceres::CostFunction> MakeCostFunction(double* offset) const;
  // Optional: the same term for the leading k0 x k0 block of C (k0 <= size()), used by
  // the ZoomOut solver; nullptr if the term cannot be truncated.
  virtual std::shared_ptr<const FunctionalMapTerm> Truncated(int k0) const;
};

struct LinearTermOptions {
  // Compress q > 2k columns to 2k by a thin QR (exact; see above).
  bool compress = true;
};

// ||C A - B||^2. kind is "descriptor" or "region" (any label is accepted).
class LinearTerm : public FunctionalMapTerm {
 public:
  // A, B: k x q, finite. \throw pcofm::Error("A"/"B", problem).
  LinearTerm(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, std::string kind = "descriptor",
             const LinearTermOptions& options = {});
  int size() const override { return static_cast<int>(A_.rows()); }
  std::string kind() const override { return kind_; }
  double Evaluate(const Eigen::MatrixXd& C, Eigen::MatrixXd* gradient) const override;
  // D^2 f[E] = 2 E A A^T.
  bool HessianProduct(const Eigen::MatrixXd& C, const Eigen::MatrixXd& E,
                      Eigen::MatrixXd* product) const override;
  bool AddToQuadraticForm(double weight, QuadraticForm* form) const override;
  std::shared_ptr<ceres::CostFunction> MakeCostFunction(double* offset) const override;
  std::shared_ptr<const FunctionalMapTerm> Truncated(int k0) const override;

  int num_columns() const { return original_columns_; }  // q as given
  int num_stored_columns() const {
    return static_cast<int>(A_.cols());
  }                                                // min(q, 2k) if compressed
  const Eigen::MatrixXd& A() const { return A_; }  // stored (possibly compressed) columns
  const Eigen::MatrixXd& B() const { return B_; }

 private:
  Eigen::MatrixXd A_, B_;
  std::string kind_;
  int original_columns_ = 0;
};

// ||C R - R C||^2 with R = diag(eigenvalues). kind "laplacian".
class LaplacianCommutativityTerm : public FunctionalMapTerm {
 public:
  // eigenvalues: k, finite. \throw pcofm::Error("eigenvalues", problem).
  explicit LaplacianCommutativityTerm(const Eigen::VectorXd& eigenvalues);
  int size() const override { return static_cast<int>(eigenvalues_.size()); }
  std::string kind() const override { return "laplacian"; }
  double Evaluate(const Eigen::MatrixXd& C, Eigen::MatrixXd* gradient) const override;
  // D^2 f[E] = 2 D .* E, D_ij = (lam_i - lam_j)^2.
  bool HessianProduct(const Eigen::MatrixXd& C, const Eigen::MatrixXd& E,
                      Eigen::MatrixXd* product) const override;
  bool AddToQuadraticForm(double weight, QuadraticForm* form) const override;
  std::shared_ptr<ceres::CostFunction> MakeCostFunction(double* offset) const override;
  std::shared_ptr<const FunctionalMapTerm> Truncated(int k0) const override;
  const Eigen::VectorXd& eigenvalues() const { return eigenvalues_; }

 private:
  Eigen::VectorXd eigenvalues_;
  Eigen::MatrixXd D_;  // D_ij = (lam_i - lam_j)^2
};

// ||C X - Y C||^2, X, Y: dense k x k. kind "operator". Gradient 2 (E X^T - Y^T E), E = C X - Y C.
// When X and Y vanish outside their leading m x m blocks (an operator on the first m
// eigenfunctions, like the orientation terms), Evaluate works on the blocks of C:
// O(m^2 k) instead of O(k^3). For orthogonal C, ||C X||^2 = ||X||^2 and
// ||Y C||^2 = ||Y||^2, so f = ||X||^2 + ||Y||^2 - 2 <C X, Y C>, which reads only the
// leading block C11: EvaluateOrthogonal costs O(m^3), with the gradient
// -2 (Y C X^T + Y^T C X) (same Riemannian part; the dropped 2 C X X^T + 2 Y^T Y C
// has none).
class OperatorCommutativityTerm : public FunctionalMapTerm {
 public:
  // \throw pcofm::Error("X"/"Y", problem).
  OperatorCommutativityTerm(const Eigen::MatrixXd& X, const Eigen::MatrixXd& Y);
  int size() const override { return static_cast<int>(X_.rows()); }
  std::string kind() const override { return "operator"; }
  double Evaluate(const Eigen::MatrixXd& C, Eigen::MatrixXd* gradient) const override;
  double EvaluateOrthogonal(const Eigen::MatrixXd& C, Eigen::MatrixXd* gradient) const override;
  // D^2 f[E] = 2 ((E X - Y E) X^T - Y^T (E X - Y E)); for EvaluateOrthogonal's gradient
  // -2 (Y E X^T + Y^T E X), which reads and writes only the leading m x m block.
  bool HessianProduct(const Eigen::MatrixXd& C, const Eigen::MatrixXd& E,
                      Eigen::MatrixXd* product) const override;
  bool HessianProductOrthogonal(const Eigen::MatrixXd& C, const Eigen::MatrixXd& E,
                                Eigen::MatrixXd* product) const override;
  std::shared_ptr<ceres::CostFunction> MakeCostFunction(double* offset) const override;
  const Eigen::MatrixXd& X() const { return X_; }
  const Eigen::MatrixXd& Y() const { return Y_; }
  // The leading k0 x k0 blocks of X and Y (exact when X, Y keep the leading subspace,
  // e.g. when they are diagonal in the eigenbasis).
  std::shared_ptr<const FunctionalMapTerm> Truncated(int k0) const override;
  // The leading block X and Y are confined to (k when they are dense).
  int active_block() const { return m_; }

 private:
  Eigen::MatrixXd X_, Y_;
  int m_ = 0;
  double norms_ = 0;  // ||X||^2 + ||Y||^2
};

// A user's ceres::CostFunction r(C) (one parameter block of k^2 doubles, C row-major)
// as the term ||r(C)||^2; gradient 2 J^T r. kind "cost_function" unless given.
class CostFunctionTerm : public FunctionalMapTerm {
 public:
  // \throw pcofm::Error("cost_function", problem) unless it has one block of k*k.
  CostFunctionTerm(int k, std::shared_ptr<ceres::CostFunction> cost_function,
                   std::string kind = "cost_function");
  int size() const override { return k_; }
  std::string kind() const override { return kind_; }
  double Evaluate(const Eigen::MatrixXd& C, Eigen::MatrixXd* gradient) const override;
  std::shared_ptr<ceres::CostFunction> MakeCostFunction(double* offset) const override;

 private:
  int k_;
  std::shared_ptr<ceres::CostFunction> cost_function_;
  std::string kind_;
};

// One term's share of the objective at some C.
struct TermValue {
  std::string name;
  std::string kind;
  double weight = 0.0;
  double value = 0.0;     // f_t(C), unweighted
  double weighted = 0.0;  // weight * value
};

class FunctionalMapProblem {
 public:
  // \throw pcofm::Error("k", problem) unless k >= 1.
  explicit FunctionalMapProblem(int k);

  int k() const { return k_; }

  // Every Add* throws pcofm::Error(name, problem) if the name is empty or taken, the
  // weight is negative or not finite, or the inputs have the wrong shape (the message
  // names the argument and both shapes) or non-finite entries.
  // ||C A - B||^2, A, B: k x q.
  void AddDescriptorTerm(const std::string& name, const Eigen::MatrixXd& A,
                         const Eigen::MatrixXd& B, double weight = 1.0,
                         const LinearTermOptions& options = {});
  // Same form for region indicator columns (kind "region").
  void AddRegionTerm(const std::string& name, const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                     double weight = 1.0, const LinearTermOptions& options = {});
  // ||C R - R C||^2, R = diag(eigenvalues), eigenvalues: k.
  void AddLaplacianCommutativity(const std::string& name, const Eigen::VectorXd& eigenvalues,
                                 double weight = 1.0);
  // ||C X - Y C||^2, X, Y: k x k.
  void AddOperatorCommutativity(const std::string& name, const Eigen::MatrixXd& X,
                                const Eigen::MatrixXd& Y, double weight = 1.0);
  // ||r(C)||^2 for a Ceres cost function with one parameter block of k^2 (C row-major).
  void AddCostFunction(const std::string& name, std::shared_ptr<ceres::CostFunction> cost,
                       double weight = 1.0);
  // Any term (term->size() must be k).
  void AddTerm(const std::string& name, std::shared_ptr<const FunctionalMapTerm> term,
               double weight = 1.0);

  // \throw pcofm::Error(name, "no such term") for an unknown name.
  void RemoveTerm(const std::string& name);
  void SetWeight(const std::string& name, double weight);
  double Weight(const std::string& name) const;
  const FunctionalMapTerm& Term(const std::string& name) const;
  bool HasTerm(const std::string& name) const;
  std::vector<std::string> TermNames() const;  // in the order added
  int num_terms() const { return static_cast<int>(terms_.size()); }

  // f(C) = sum_t w_t f_t(C) and, if gradient != nullptr, df/dC (k x k).
  // \throw pcofm::Error("C", problem) unless C is k x k.
  double Evaluate(const Eigen::MatrixXd& C, Eigen::MatrixXd* gradient = nullptr) const;
  // For orthogonal C only (the constrained solvers' inner loop): the same value and a
  // gradient with the same Riemannian part skewpart(C^T G), computed with
  // <C Q, C> = tr(Q), which saves the one k x k x k product of the folded form. The
  // gradient differs from Evaluate's by 2 C Q (whose Riemannian part is zero).
  double EvaluateOrthogonal(const Eigen::MatrixXd& C, Eigen::MatrixXd* gradient = nullptr) const;
  // Every term's value at C, in the order added.
  std::vector<TermValue> Breakdown(const Eigen::MatrixXd& C) const;

  // For solvers: the folded quadratic part (sum over foldable terms with w > 0) and
  // whether every weighted term folds into it (then the problem is row-separable).
  const QuadraticForm& quadratic_part() const { return quadratic_; }
  bool IsQuadraticForm() const { return unfolded_.empty(); }

  struct WeightedTerm {
    std::string name;
    std::shared_ptr<const FunctionalMapTerm> term;
    double weight;
  };
  const std::vector<WeightedTerm>& terms() const { return terms_; }

  // The problem on the leading k0 x k0 block of C (1 <= k0 <= k).
  // \throw pcofm::Error(name, "cannot be truncated") for a term without Truncated().
  FunctionalMapProblem Truncated(int k0) const;

 private:
  void Rebuild();
  int Find(const std::string& name) const;
  void CheckNewName(const std::string& name, double weight) const;

  int k_;
  std::vector<WeightedTerm> terms_;
  QuadraticForm quadratic_;
  std::vector<int> unfolded_;  // indices into terms_ of weighted terms not in quadratic_
};

}  // namespace pcofm
