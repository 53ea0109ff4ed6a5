// Random test matrices, reproducible from a std::mt19937.
#pragma once

#include <random>

#include <Eigen/Core>

namespace pcofm::testing {

// rows x cols, entries i.i.d. N(0, 1), filled column by column.
Eigen::MatrixXd Gaussian(int rows, int cols, std::mt19937& rng);

// A random n x n orthogonal matrix (Q of the QR of a Gaussian matrix) with
// determinant sign(det).
Eigen::MatrixXd RandomOrthogonal(int n, int det, std::mt19937& rng);

}  // namespace pcofm::testing
