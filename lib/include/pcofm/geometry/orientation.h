// pcofm/geometry/orientation.h - orientation-aware operators, to tell a reflection from the
// identity.
//
// Descriptors (HKS, WKS, AGD) are preserved by every symmetry and by the
// identity alike, so Eq. 6 alone cannot prefer the reflection; region
// constraints do so only near the pairs. Ren et al. (2018, "Continuous and
// orientation-preserving correspondences via functional maps") give a term
// that does so everywhere: for a function f, the operator
//   O_f(g) = < n, grad f x grad g >       (n the outward unit normal)
// changes sign under a reflection. For a self-map T that reverses orientation
// and preserves f (f o T = f), the functional map satisfies
//   C O_f = - O_f C,
// while the identity satisfies C O_f = O_f C. In the eigenbasis
//   O_f(i, j) = < phi_i, <n, grad f x grad phi_j> >_M,  i, j < k,
// computed per face (gradients of piecewise-linear functions, a face's value
// weighted by its area and integrated against the face average of phi_i).
// The term ||C O_f + O_f C||^2 (FunctionalMapProblem::AddOperatorCommutativity
// with X = O_f, Y = -O_f) is what the pipeline adds, for a few descriptor
// columns f. It needs consistently oriented faces (CleanMesh orients them).
//
// Per face t (area A_t, vertices a, b, c), with grad phi_j constant on t,
//   O_f(i, j) = sum_t A_t avg_t(phi_i) <n_t x grad_t f, grad_t phi_j> = (U^T W_f)(i, j),
//   U(t, i)   = A_t (phi_i(a) + phi_i(b) + phi_i(c)) / 3,
//   W_f(t, j) = <n_t x grad_t f, grad_t phi_j>.
// U and the face gradients of the basis do not depend on f: OrientationOperators
// computes them once for all the functions (one #F x k product per f).
//
// Inputs: V #V x 3, F #F x 3, f #V (fs: each #V), basis (the first k eigenvectors are
// used). Output: k x k (one per f), scaled to unit Frobenius norm when `normalize` (O_f
// is linear in f, so the scale of f would otherwise set the term's weight).
#pragma once

#include <vector>

#include <Eigen/Core>

#include "pcofm/geometry/eigenbasis.h"

namespace pcofm {

Eigen::MatrixXd OrientationOperator(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                                    const Eigen::VectorXd& f, const Eigenbasis& basis, int k,
                                    bool normalize = true);

// O_f for every f of fs, sharing the per-face work; `threads` (0: the default) split the
// functions. The same matrices as OrientationOperator, whatever the thread count.
std::vector<Eigen::MatrixXd> OrientationOperators(const Eigen::MatrixXd& V,
                                                  const Eigen::MatrixXi& F,
                                                  const std::vector<Eigen::VectorXd>& fs,
                                                  const Eigenbasis& basis, int k,
                                                  bool normalize = true, int threads = 0);

}  // namespace pcofm
