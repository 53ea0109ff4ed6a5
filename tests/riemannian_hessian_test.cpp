// The Riemannian derivatives of Eq. 6 on O(k) (riemannian_hessian.h) and the
// per-term derivative checks (derivative_check.h): every built-in term, a user term
// with and one without a Hessian product, both W structures, both components.
#include "pcofm/fmap/riemannian_hessian.h"
#include "support/random_matrices.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "pcofm/error.h"
#include "pcofm/fmap/derivative_check.h"

namespace pcofm {
namespace {

using testing::Gaussian;
using testing::RandomOrthogonal;

using RowMatrix = OrthogonalGroupManifold::RowMatrix;

Eigen::MatrixXd RandomSkew(int n, std::mt19937& rng) {
  const Eigen::MatrixXd M = Gaussian(n, n, rng);
  return 0.5 * (M - M.transpose());
}

Eigen::MatrixXd Skew(const Eigen::MatrixXd& M) { return 0.5 * (M - M.transpose()); }

// A quartic user term with its exact Hessian: f = sum_ij C_ij^4 / 4 + <P, C>.
class QuarticTerm : public FunctionalMapTerm {
 public:
  QuarticTerm(Eigen::MatrixXd P, bool with_hessian) : P_(std::move(P)), hessian_(with_hessian) {}
  int size() const override { return static_cast<int>(P_.rows()); }
  std::string kind() const override { return "quartic"; }
  double Evaluate(const Eigen::MatrixXd& C, Eigen::MatrixXd* gradient) const override {
    if (gradient != nullptr) *gradient = C.array().cube().matrix() + P_;
    return 0.25 * C.array().pow(4).sum() + P_.cwiseProduct(C).sum();
  }
  bool HessianProduct(const Eigen::MatrixXd& C, const Eigen::MatrixXd& E,
                      Eigen::MatrixXd* product) const override {
    if (!hessian_) return false;
    *product = 3.0 * C.cwiseAbs2().cwiseProduct(E);
    return true;
  }

 private:
  Eigen::MatrixXd P_;
  bool hessian_;
};

// Returns NaN once C(0, 0) goes below a threshold (a term that breaks mid-solve).
class BrokenTerm : public FunctionalMapTerm {
 public:
  explicit BrokenTerm(int k) : k_(k) {}
  int size() const override { return k_; }
  std::string kind() const override { return "broken"; }
  double Evaluate(const Eigen::MatrixXd& C, Eigen::MatrixXd* gradient) const override {
    if (gradient != nullptr) gradient->setConstant(k_, k_, std::nan(""));
    return C(0, 0) * std::nan("");
  }

 private:
  int k_;
};

// The operator terms' X and Y: a general X with Y = -X; the pipeline's orientation
// terms (X skew, Y = -X); a symmetric X with Y = X (the one-product forms).
enum class Operators { kGeneral, kSkew, kSymmetric };

// Descriptor + region + Laplacian + two block-confined operator terms, the pipeline's
// mix at small k.
FunctionalMapProblem PipelineLikeProblem(int k, std::mt19937& rng,
                                         Operators operators = Operators::kGeneral) {
  FunctionalMapProblem p(k);
  const Eigen::MatrixXd A = Gaussian(k, 3 * k, rng);
  p.AddDescriptorTerm("descriptors", A,
                      RandomOrthogonal(k, -1, rng) * A + 0.1 * Gaussian(k, 3 * k, rng));
  p.AddRegionTerm("regions", Gaussian(k, 4, rng), Gaussian(k, 4, rng), 0.5);
  Eigen::VectorXd lambda(k);
  for (int i = 0; i < k; ++i) lambda(i) = 0.1 * i + 0.05 * std::sin(i);
  p.AddLaplacianCommutativity("laplacian", lambda, 0.1);
  const int m = k / 2;
  for (int t = 0; t < 2; ++t) {
    Eigen::MatrixXd X = Eigen::MatrixXd::Zero(k, k);
    const Eigen::MatrixXd G = Gaussian(m, m, rng);
    X.topLeftCorner(m, m) = operators == Operators::kSkew ? Eigen::MatrixXd(G - G.transpose())
                            : operators == Operators::kSymmetric
                                ? Eigen::MatrixXd(G + G.transpose())
                                : G;
    const Eigen::MatrixXd Y = operators == Operators::kSymmetric ? X : Eigen::MatrixXd(-X);
    p.AddOperatorCommutativity("orientation_" + std::to_string(t), X, Y, 2.0);
  }
  return p;
}

// The reference: H(Omega) = skew(C^T D^2 f[C Omega]) - skew(Omega sym(C^T G)) with
// Evaluate's gradient and every term's own (ambient) HessianProduct: an extension
// other than the one RiemannianDerivatives uses, so agreement also checks that the
// result does not depend on it.
Eigen::MatrixXd ReferenceHessian(const FunctionalMapProblem& p, const Eigen::MatrixXd& C,
                                 const Eigen::MatrixXd& Omega) {
  Eigen::MatrixXd G;
  p.Evaluate(C, &G);
  const Eigen::MatrixXd E = C * Omega;
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(C.rows(), C.cols()), product;
  for (const auto& t : p.terms()) {
    EXPECT_TRUE(t.term->HessianProduct(C, E, &product)) << t.name;
    H += t.weight * product;
  }
  const Eigen::MatrixXd M = C.transpose() * G;
  return Skew(C.transpose() * H) - Skew(Omega * (0.5 * (M + M.transpose())));
}

// Central difference of the transported Riemannian gradient along C Retract(t Omega).
Eigen::MatrixXd NumericHessian(RiemannianDerivatives& model, const Eigen::MatrixXd& C,
                               const Eigen::MatrixXd& Omega, double h = 1e-5) {
  const OrthogonalGroupManifold manifold(static_cast<int>(C.rows()));
  auto transported = [&](double t) {
    const Eigen::MatrixXd Ct = C * Eigen::MatrixXd(manifold.Retract(RowMatrix(t * Omega)));
    model.SetPoint(Ct);
    return Eigen::MatrixXd(Skew(C.transpose() * Ct * model.gradient()));
  };
  const Eigen::MatrixXd H = (transported(h) - transported(-h)) / (2 * h);
  model.SetPoint(C);
  return H;
}

double Inner(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) { return a.cwiseProduct(b).sum(); }

// The operator terms' value and gradient come from their batched Hessian pairs (one
// pair per term for the skew and symmetric shapes): checked for the three shapes.
TEST(RiemannianDerivatives, GradientIsTheSkewPartAndValueMatchesTheProblem) {
  std::mt19937 rng(1);
  const int k = 12;
  for (Operators operators : {Operators::kGeneral, Operators::kSkew, Operators::kSymmetric}) {
    const FunctionalMapProblem p = PipelineLikeProblem(k, rng, operators);
    RiemannianDerivatives model(p);
    EXPECT_TRUE(model.exact());
    for (int det : {+1, -1}) {
      const Eigen::MatrixXd C = RandomOrthogonal(k, det, rng);
      const double f = model.SetPoint(C);
      Eigen::MatrixXd G;
      EXPECT_NEAR(f, p.Evaluate(C, &G), 1e-9 * std::abs(f));
      const Eigen::MatrixXd grad = Skew(C.transpose() * G);
      EXPECT_LT((model.gradient() - grad).norm(), 1e-10 * grad.norm());
      EXPECT_NEAR(model.gradient_norm(), grad.norm(), 1e-10 * grad.norm());
      EXPECT_LT((model.gradient() + model.gradient().transpose()).norm(), 1e-14 * grad.norm());
      EXPECT_NEAR(model.Value(C), f, 1e-12 * std::abs(f));
    }
  }
}

TEST(RiemannianDerivatives, HessianMatchesFiniteDifferencesAndTheReferenceInBothComponents) {
  std::mt19937 rng(2);
  const int k = 14;
  const FunctionalMapProblem p = PipelineLikeProblem(k, rng);
  RiemannianDerivatives model(p);
  for (int det : {+1, -1}) {
    const Eigen::MatrixXd C = RandomOrthogonal(k, det, rng);
    model.SetPoint(C);
    for (int trial = 0; trial < 3; ++trial) {
      const Eigen::MatrixXd Omega = RandomSkew(k, rng);
      const Eigen::MatrixXd H = model.HessianProduct(Omega);
      EXPECT_LT((H + H.transpose()).norm(), 1e-12 * H.norm()) << "not skew";
      const Eigen::MatrixXd numeric = NumericHessian(model, C, Omega);
      EXPECT_LT((H - numeric).norm(), 1e-6 * numeric.norm());
      const Eigen::MatrixXd reference = ReferenceHessian(p, C, Omega);
      EXPECT_LT((H - reference).norm(), 1e-10 * reference.norm());
    }
  }
}

TEST(RiemannianDerivatives, OneProductOperatorFormsMatchTheReference) {
  std::mt19937 rng(12);
  const int k = 12;
  for (Operators operators : {Operators::kSkew, Operators::kSymmetric}) {
    const FunctionalMapProblem p = PipelineLikeProblem(k, rng, operators);
    RiemannianDerivatives model(p);
    for (int det : {+1, -1}) {
      const Eigen::MatrixXd C = RandomOrthogonal(k, det, rng);
      model.SetPoint(C);
      const Eigen::MatrixXd Omega = RandomSkew(k, rng);
      const Eigen::MatrixXd H = model.HessianProduct(Omega);
      const Eigen::MatrixXd reference = ReferenceHessian(p, C, Omega);
      EXPECT_LT((H - reference).norm(), 1e-10 * reference.norm());
      EXPECT_LT((H - NumericHessian(model, C, Omega)).norm(), 1e-6 * reference.norm());
    }
  }
}

// B(ab, cd) = <Omega_ab, H(Omega_cd)>, Omega_ab = V (E_ab - E_ba) V^T / sqrt 2, for the
// pairs of a subset of V's columns, entry by entry against Hessian products.
TEST(RiemannianDerivatives, FlatBlockIsTheHessianOnTheChosenRotations) {
  std::mt19937 rng(13);
  const int k = 10;
  const std::vector<int> idx = {1, 3, 4, 8, 9};
  const int n = static_cast<int>(idx.size());
  for (Operators operators : {Operators::kGeneral, Operators::kSkew, Operators::kSymmetric}) {
    const FunctionalMapProblem p = PipelineLikeProblem(k, rng, operators);
    RiemannianDerivatives model(p);
    for (int det : {+1, -1}) {
      model.SetPoint(RandomOrthogonal(k, det, rng));
      const Eigen::MatrixXd V = RandomOrthogonal(k, 1, rng);
      Eigen::MatrixXd B;
      ASSERT_TRUE(model.HessianBlock(V, idx, &B));
      ASSERT_EQ(B.rows(), n * (n - 1) / 2);
      ASSERT_EQ(B.cols(), B.rows());
      std::vector<Eigen::MatrixXd> basis;
      for (int a = 0; a < n; ++a) {
        for (int b = a + 1; b < n; ++b) {
          Eigen::MatrixXd E = Eigen::MatrixXd::Zero(k, k);
          E(idx[a], idx[b]) = M_SQRT1_2;
          E(idx[b], idx[a]) = -M_SQRT1_2;
          basis.push_back(V * E * V.transpose());
        }
      }
      for (size_t j = 0; j < basis.size(); ++j) {
        const Eigen::MatrixXd H = model.HessianProduct(basis[j]);
        for (size_t i = 0; i < basis.size(); ++i) {
          const double exact = Inner(basis[i], H);
          EXPECT_NEAR(B(i, j), exact, 1e-10 * (std::abs(exact) + 1.0)) << i << ", " << j;
        }
      }
    }
  }
}

TEST(RiemannianDerivatives, NoFlatBlockWithoutAClosedForm) {
  std::mt19937 rng(14);
  const int k = 8;
  FunctionalMapProblem p = PipelineLikeProblem(k, rng);
  p.AddTerm("quartic", std::make_shared<QuarticTerm>(Gaussian(k, k, rng), true), 0.7);
  RiemannianDerivatives model(p);
  model.SetPoint(RandomOrthogonal(k, 1, rng));
  Eigen::MatrixXd B = Eigen::MatrixXd::Constant(2, 2, 7.0);
  EXPECT_FALSE(model.HessianBlock(Eigen::MatrixXd::Identity(k, k), {0, 1, 2}, &B));
  EXPECT_EQ(B, Eigen::MatrixXd::Constant(2, 2, 7.0));  // untouched
}

TEST(RiemannianDerivatives, FlatBlockRejectsBadColumns) {
  std::mt19937 rng(15);
  const int k = 6;
  const FunctionalMapProblem p = PipelineLikeProblem(k, rng);
  RiemannianDerivatives model(p);
  model.SetPoint(RandomOrthogonal(k, 1, rng));
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(k, k);
  Eigen::MatrixXd B;
  EXPECT_THROW(model.HessianBlock(I, {0, 2, 2}, &B), Error);
  EXPECT_THROW(model.HessianBlock(I, {0, k}, &B), Error);
  EXPECT_THROW(model.HessianBlock(I, {-1, 1}, &B), Error);
  EXPECT_THROW(model.HessianBlock(Eigen::MatrixXd::Identity(k - 1, k - 1), {0, 1}, &B), Error);
  EXPECT_TRUE(model.HessianBlock(I, {4, 1}, &B));
  EXPECT_EQ(B.rows(), 1);
}

TEST(RiemannianDerivatives, HessianIsSelfAdjointOnTheTangentSpace) {
  std::mt19937 rng(3);
  const int k = 16;
  const FunctionalMapProblem p = PipelineLikeProblem(k, rng);
  RiemannianDerivatives model(p);
  model.SetPoint(RandomOrthogonal(k, -1, rng));
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::MatrixXd u = RandomSkew(k, rng), v = RandomSkew(k, rng);
    const double uHv = Inner(u, model.HessianProduct(v)), vHu = Inner(v, model.HessianProduct(u));
    EXPECT_NEAR(uHv, vHu, 1e-11 * (std::abs(uHv) + std::abs(vHu) + 1.0));
  }
  EXPECT_EQ(model.hessian_products(), 10);
}

TEST(RiemannianDerivatives, GeneralWPathAgreesWithTheStructuredOne) {
  // A user term that folds into W (a Laplacian term the model cannot recognise) takes
  // the general three-product path; the same problem written with the built-in term
  // takes the structured one.
  class HiddenLaplacian : public FunctionalMapTerm {
   public:
    explicit HiddenLaplacian(Eigen::VectorXd l) : term_(std::move(l)) {}
    int size() const override { return term_.size(); }
    std::string kind() const override { return "hidden"; }
    double Evaluate(const Eigen::MatrixXd& C, Eigen::MatrixXd* g) const override {
      return term_.Evaluate(C, g);
    }
    bool AddToQuadraticForm(double w, QuadraticForm* form) const override {
      return term_.AddToQuadraticForm(w, form);
    }

   private:
    LaplacianCommutativityTerm term_;
  };
  std::mt19937 rng(4);
  const int k = 10;
  const Eigen::MatrixXd A = Gaussian(k, 2 * k, rng), B = Gaussian(k, 2 * k, rng);
  Eigen::VectorXd lambda(k);
  for (int i = 0; i < k; ++i) lambda(i) = i * i * 0.01;
  FunctionalMapProblem structured(k), general(k);
  structured.AddDescriptorTerm("d", A, B);
  general.AddDescriptorTerm("d", A, B);
  structured.AddLaplacianCommutativity("l", lambda, 0.3);
  general.AddTerm("l", std::make_shared<HiddenLaplacian>(lambda), 0.3);
  RiemannianDerivatives ms(structured), mg(general);
  const Eigen::MatrixXd C = RandomOrthogonal(k, +1, rng);
  ms.SetPoint(C);
  mg.SetPoint(C);
  const Eigen::MatrixXd Omega = RandomSkew(k, rng);
  const Eigen::MatrixXd hs = ms.HessianProduct(Omega), hg = mg.HessianProduct(Omega);
  EXPECT_LT((hs - hg).norm(), 1e-12 * hg.norm());
  EXPECT_LT((ms.HessianDiagonal() - mg.HessianDiagonal()).norm(),
            1e-12 * mg.HessianDiagonal().norm());
}

TEST(RiemannianDerivatives, DiagonalIsTheHessianOnTheUnitSkewBasis) {
  std::mt19937 rng(5);
  const int k = 9;
  const FunctionalMapProblem p = PipelineLikeProblem(k, rng);
  RiemannianDerivatives model(p);
  for (int det : {+1, -1}) {
    model.SetPoint(RandomOrthogonal(k, det, rng));
    const Eigen::MatrixXd d = model.HessianDiagonal();
    EXPECT_LT((d - d.transpose()).norm(), 1e-12 * d.norm());
    for (int i = 0; i < k; ++i) {
      EXPECT_EQ(d(i, i), 0.0);
      for (int j = i + 1; j < k; ++j) {
        Eigen::MatrixXd E = Eigen::MatrixXd::Zero(k, k);
        E(i, j) = M_SQRT1_2;
        E(j, i) = -M_SQRT1_2;
        const double exact = Inner(E, model.HessianProduct(E));
        EXPECT_NEAR(d(i, j), exact, 1e-10 * (std::abs(exact) + 1.0)) << i << ", " << j;
      }
    }
  }
}

TEST(RiemannianDerivatives, UserTermsWithAndWithoutAHessian) {
  std::mt19937 rng(6);
  const int k = 8;
  const Eigen::MatrixXd P = Gaussian(k, k, rng);
  for (bool with_hessian : {true, false}) {
    FunctionalMapProblem p = PipelineLikeProblem(k, rng);
    p.AddTerm("quartic", std::make_shared<QuarticTerm>(P, with_hessian), 0.7);
    RiemannianDerivatives model(p);
    EXPECT_EQ(model.exact(), with_hessian);
    const Eigen::MatrixXd C = RandomOrthogonal(k, -1, rng);
    model.SetPoint(C);
    const Eigen::MatrixXd Omega = RandomSkew(k, rng);
    const Eigen::MatrixXd H = model.HessianProduct(Omega);
    const Eigen::MatrixXd numeric = NumericHessian(model, C, Omega);
    // The fallback is a one-sided difference with h = 2^-14 / ||Omega||: O(h) accurate.
    EXPECT_LT((H - numeric).norm(), (with_hessian ? 1e-6 : 1e-3) * numeric.norm())
        << (with_hessian ? "exact" : "finite difference");
  }
}

// SetPoint at a random orthogonal C throws pcofm::Error naming `term`, "not finite".
void ExpectNonFiniteTermNamed(const FunctionalMapProblem& p, const std::string& term,
                              std::mt19937& rng) {
  RiemannianDerivatives model(p);
  try {
    model.SetPoint(RandomOrthogonal(p.k(), +1, rng));
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.subject(), term);
    EXPECT_NE(std::string(e.what()).find("not finite"), std::string::npos) << e.what();
  }
}

TEST(RiemannianDerivatives, NonFiniteTermIsNamed) {
  std::mt19937 rng(7);
  const int k = 6;
  FunctionalMapProblem p = PipelineLikeProblem(k, rng);
  p.AddTerm("my_broken_term", std::make_shared<BrokenTerm>(k));
  ExpectNonFiniteTermNamed(p, "my_broken_term", rng);
}

// An operator term whose value overflows at an orthogonal C is named, though the
// operator terms are evaluated together.
TEST(RiemannianDerivatives, OverflowingOperatorTermIsNamed) {
  std::mt19937 rng(8);
  const int k = 6;
  FunctionalMapProblem p = PipelineLikeProblem(k, rng, Operators::kSkew);
  Eigen::MatrixXd X = Eigen::MatrixXd::Zero(k, k);
  X.topLeftCorner(2, 2) << 0, 1e200, -1e200, 0;
  p.AddOperatorCommutativity("huge", X, X, 1.0);
  ExpectNonFiniteTermNamed(p, "huge", rng);
}

TEST(DerivativeCheck, BuiltInTermsPass) {
  std::mt19937 rng(8);
  const int k = 10;
  const FunctionalMapProblem p = PipelineLikeProblem(k, rng);
  const Eigen::MatrixXd C = RandomOrthogonal(k, -1, rng);
  for (const auto& t : p.terms()) {
    const TermDerivativeErrors e = CheckTermDerivatives(*t.term, C);
    EXPECT_TRUE(e.has_hessian) << t.name;
    EXPECT_LT(e.gradient, 1e-7) << t.name;
    EXPECT_LT(e.hessian, 1e-7) << t.name;
    EXPECT_LT(e.riemannian_gradient, 1e-7) << t.name;
    EXPECT_LT(e.riemannian_hessian, 1e-6) << t.name;
  }
}

TEST(DerivativeCheck, CatchesAWrongHessian) {
  class WrongHessian : public QuarticTerm {
   public:
    using QuarticTerm::QuarticTerm;
    bool HessianProduct(const Eigen::MatrixXd& C, const Eigen::MatrixXd& E,
                        Eigen::MatrixXd* product) const override {
      *product = 2.0 * C.cwiseAbs2().cwiseProduct(E);  // should be 3
      return true;
    }
  };
  std::mt19937 rng(9);
  const int k = 7;
  const Eigen::MatrixXd C = RandomOrthogonal(k, +1, rng);
  const TermDerivativeErrors good = CheckTermDerivatives(QuarticTerm(Gaussian(k, k, rng), true), C);
  const TermDerivativeErrors bad = CheckTermDerivatives(WrongHessian(Gaussian(k, k, rng), true), C);
  EXPECT_LT(good.hessian, 1e-7);
  EXPECT_LT(good.riemannian_hessian, 1e-6);
  EXPECT_GT(bad.hessian, 0.1);
  EXPECT_GT(bad.riemannian_hessian, 1e-2);
  const TermDerivativeErrors none =
      CheckTermDerivatives(QuarticTerm(Gaussian(k, k, rng), false), C);
  EXPECT_FALSE(none.has_hessian);
  EXPECT_TRUE(std::isnan(none.hessian));
  EXPECT_LT(none.riemannian_hessian, 1e-3);  // the solvers' finite-difference fallback
}

}  // namespace
}  // namespace pcofm
