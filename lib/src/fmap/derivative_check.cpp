#include "pcofm/fmap/derivative_check.h"

#include <cmath>
#include <limits>
#include <memory>
#include <random>

#include "pcofm/error.h"
#include "pcofm/fmap/riemannian_hessian.h"
#include "pcofm/manifolds/orthogonal_group.h"

namespace pcofm {
namespace {

using RowMatrix = OrthogonalGroupManifold::RowMatrix;

Eigen::MatrixXd Skew(const Eigen::MatrixXd& M) { return 0.5 * (M - M.transpose()); }

double RelativeError(const Eigen::MatrixXd& exact, const Eigen::MatrixXd& numeric) {
  const double scale = std::max({numeric.norm(), exact.norm(), 1e-300});
  return (exact - numeric).norm() / scale;
}

// A term shared without ownership (the caller keeps it alive).
std::shared_ptr<const FunctionalMapTerm> Borrow(const FunctionalMapTerm& term) {
  return std::shared_ptr<const FunctionalMapTerm>(&term, [](const FunctionalMapTerm*) {});
}

}  // namespace

TermDerivativeErrors CheckTermDerivatives(const FunctionalMapTerm& term, const Eigen::MatrixXd& C,
                                          double step, unsigned seed) {
  const int k = term.size();
  if (C.rows() != k || C.cols() != k) throw Error("C", "must be k x k for the term's k");
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal;
  Eigen::MatrixXd E(k, k), Omega(k, k);
  for (int j = 0; j < k; ++j)
    for (int i = 0; i < k; ++i) E(i, j) = normal(rng), Omega(i, j) = normal(rng);
  E /= E.norm();
  Omega = Skew(Omega);
  if (Omega.norm() > 0) Omega /= Omega.norm();
  const double h = step;
  TermDerivativeErrors out;

  // Ambient gradient and Hessian of Evaluate.
  Eigen::MatrixXd G, Gp, Gm;
  term.Evaluate(C, &G);
  const double fp = term.Evaluate(C + h * E, &Gp), fm = term.Evaluate(C - h * E, &Gm);
  Eigen::MatrixXd dir(1, 1), num(1, 1);
  dir(0, 0) = G.cwiseProduct(E).sum();
  num(0, 0) = (fp - fm) / (2 * h);
  out.gradient = RelativeError(dir, num);
  Eigen::MatrixXd HE;
  out.has_hessian = term.HessianProduct(C, E, &HE);
  out.hessian = out.has_hessian ? RelativeError(HE, (Gp - Gm) / (2 * h))
                                : std::numeric_limits<double>::quiet_NaN();

  // Along the manifold curve C Retract(t Omega).
  const OrthogonalGroupManifold manifold(k);
  auto curve = [&](double t) -> Eigen::MatrixXd {
    return C * Eigen::MatrixXd(manifold.Retract(RowMatrix(t * Omega)));
  };
  Eigen::MatrixXd Go;
  term.EvaluateOrthogonal(C, &Go);
  const Eigen::MatrixXd grad = Skew(C.transpose() * Go);
  dir(0, 0) = grad.cwiseProduct(Omega).sum();
  num(0, 0) =
      (term.EvaluateOrthogonal(curve(h), nullptr) - term.EvaluateOrthogonal(curve(-h), nullptr)) /
      (2 * h);
  out.riemannian_gradient = RelativeError(dir, num);

  FunctionalMapProblem problem(k);
  problem.AddTerm("term", Borrow(term));
  RiemannianDerivatives model(problem);
  auto transported = [&](double t) {
    const Eigen::MatrixXd Ct = curve(t);
    model.SetPoint(Ct);
    return Eigen::MatrixXd(Skew(C.transpose() * Ct * model.gradient()));
  };
  const Eigen::MatrixXd numeric = (transported(h) - transported(-h)) / (2 * h);
  model.SetPoint(C);
  out.riemannian_hessian = RelativeError(model.HessianProduct(Omega), numeric);
  return out;
}

}  // namespace pcofm
