// pcofm/fmap/derivative_check.h - test a FunctionalMapTerm's derivatives against finite
// differences.
//
// For a term f (functional_map.h) at an orthogonal C (k x k) and random directions
// (a pseudo-random ambient E and skew Omega, unit Frobenius norm, fixed seed):
//
//   gradient             Evaluate's gradient G:  <G, E>  against  (f(C + hE) - f(C - hE)) / 2h
//   hessian              HessianProduct(C, E)    against  (G(C + hE) - G(C - hE)) / 2h
//   riemannian_gradient  skew(C^T G_o), G_o from EvaluateOrthogonal, against the derivative
//                        of EvaluateOrthogonal's value along the curve C Retract(t Omega)
//   riemannian_hessian   RiemannianDerivatives::HessianProduct of the one-term problem
//                        (riemannian_hessian.h) against the central difference of the
//                        transported Riemannian gradient skew(Q^T ... ) along that curve
//
// Each error is ||exact - numeric|| / max(||numeric||, ||exact||, tiny): a correct term
// gives ~1e-8 or less at the default step; a wrong derivative gives O(1). A term
// without a Hessian product gets NaN for `hessian` and for `riemannian_hessian` the
// error of the solvers' own finite-difference fallback.
#pragma once

#include <Eigen/Core>

#include "pcofm/fmap/functional_map.h"

namespace pcofm {

struct TermDerivativeErrors {
  double gradient = 0;
  double hessian = 0;  // NaN when the term has no HessianProduct
  double riemannian_gradient = 0;
  double riemannian_hessian = 0;
  bool has_hessian = false;
};

// \throw pcofm::Error("C", problem) unless C is size() x size().
TermDerivativeErrors CheckTermDerivatives(const FunctionalMapTerm& term, const Eigen::MatrixXd& C,
                                          double step = 1e-5, unsigned seed = 1);

}  // namespace pcofm
