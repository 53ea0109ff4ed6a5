#include "pcofm/geometry/orientation.h"

#include <Eigen/Geometry>
#include <Eigen/SparseCore>
#include <vector>

#include "pcofm/error.h"

namespace pcofm {

Eigen::MatrixXd OrientationOperator(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                                    const Eigen::VectorXd& f, const Eigenbasis& basis, int k,
                                    bool normalize) {
  const int n = static_cast<int>(V.rows());
  if (f.size() != n) throw Error("f", "must have one value per vertex");
  if (k < 1 || k > basis.k()) throw Error("k", "must be between 1 and the basis size");
  // K (#V x #V): (K g)(v) = sum over faces at v of A_f / 3 * <n_f x grad f, grad g>_f,
  // so that phi_i^T K phi_j = sum_f A_f avg_f(phi_i) <n, grad f x grad phi_j>_f.
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(static_cast<size_t>(F.rows()) * 9);
  for (Eigen::Index fi = 0; fi < F.rows(); ++fi) {
    const int a[3] = {F(fi, 0), F(fi, 1), F(fi, 2)};
    const Eigen::Vector3d p0 = V.row(a[0]), p1 = V.row(a[1]), p2 = V.row(a[2]);
    const Eigen::Vector3d N = (p1 - p0).cross(p2 - p0);
    const double twice_area = N.norm();
    if (!(twice_area > 0)) continue;
    const Eigen::Vector3d nrm = N / twice_area;
    // grad lambda_c = n x e_c / (2A), e_c the edge opposite corner c, counter-clockwise.
    const Eigen::Vector3d e[3] = {p2 - p1, p0 - p2, p1 - p0};
    Eigen::Vector3d g[3];
    for (int c = 0; c < 3; ++c) g[c] = nrm.cross(e[c]) / twice_area;
    const Eigen::Vector3d grad_f = f(a[0]) * g[0] + f(a[1]) * g[1] + f(a[2]) * g[2];
    const Eigen::Vector3d w = nrm.cross(grad_f);  // <n, grad f x grad g> = <w, grad g>
    const double area = 0.5 * twice_area;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) t.emplace_back(a[r], a[c], area / 3.0 * w.dot(g[c]));
  }
  Eigen::SparseMatrix<double> K(n, n);
  K.setFromTriplets(t.begin(), t.end());
  const Eigen::MatrixXd phi = basis.eigenvectors.leftCols(k);
  Eigen::MatrixXd O = phi.transpose() * (K * phi);
  if (normalize) {
    const double s = O.norm();
    if (s > 0) O /= s;
  }
  return O;
}

}  // namespace pcofm
