#include "support/random_matrices.h"

#include <Eigen/LU>
#include <Eigen/QR>

namespace pcofm::testing {

Eigen::MatrixXd Gaussian(int rows, int cols, std::mt19937& rng) {
  std::normal_distribution<double> normal;
  Eigen::MatrixXd M(rows, cols);
  for (int j = 0; j < cols; ++j)
    for (int i = 0; i < rows; ++i) M(i, j) = normal(rng);
  return M;
}

Eigen::MatrixXd RandomOrthogonal(int n, int det, std::mt19937& rng) {
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(Gaussian(n, n, rng));
  Eigen::MatrixXd Q = qr.householderQ();
  if ((Q.determinant() > 0) != (det > 0)) Q.col(0) *= -1.0;
  return Q;
}

}  // namespace pcofm::testing
