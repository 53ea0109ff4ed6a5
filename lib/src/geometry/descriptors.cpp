#include "pcofm/geometry/descriptors.h"

#include <cmath>
#include <vector>

#include "mesh/mesh_checks.h"
#include "pcofm/error.h"
#include "pcofm/parallel.h"

namespace pcofm {

namespace {

// Indices of the eigenvalues the descriptors use: all but the (near) zero ones.
std::vector<int> NonZeroEigenvalues(const Eigenbasis& basis) {
  if (basis.k() < 2 || basis.eigenvectors.cols() != basis.k())
    throw Error("basis", "basis needs at least two eigenpairs");
  const double lmax = basis.eigenvalues.maxCoeff();
  if (!(lmax > 0)) throw Error("basis", "basis has no positive eigenvalue");
  std::vector<int> idx;
  for (int i = 0; i < basis.k(); ++i)
    if (basis.eigenvalues(i) > 1e-8 * lmax) idx.push_back(i);
  return idx;
}

// out = (Phi .^ 2) * G, G: k x m (rows of skipped eigenvalues are zero). Rows are
// processed in fixed chunks, so the result does not depend on the thread count.
Eigen::MatrixXd SquaredBasisTimes(const Eigenbasis& basis, const Eigen::MatrixXd& G) {
  const Eigen::Index n = basis.eigenvectors.rows();
  Eigen::MatrixXd out(n, G.cols());
  constexpr Eigen::Index kChunk = 4096;
  const int chunks = static_cast<int>((n + kChunk - 1) / kChunk);
  ParallelFor(chunks, [&](int c) {
    const Eigen::Index begin = c * kChunk, rows = std::min(kChunk, n - begin);
    out.middleRows(begin, rows).noalias() =
        basis.eigenvectors.middleRows(begin, rows).array().square().matrix() * G;
  });
  return out;
}

}  // namespace

Eigen::MatrixXd HeatKernelSignature(const Eigenbasis& basis, const HksOptions& options) {
  if (options.num_scales < 1) throw Error("num_scales", "at least one time scale is needed");
  const std::vector<int> idx = NonZeroEigenvalues(basis);
  const double l1 = basis.eigenvalues(idx.front()), lmax = basis.eigenvalues(idx.back());
  const int S = options.num_scales;
  const double log_tmin = std::log(4.0 * std::log(10.0) / lmax);
  const double log_tmax = std::log(4.0 * std::log(10.0) / l1);
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(basis.k(), S);
  const double total_weight = basis.weights.sum();
  for (int s = 0; s < S; ++s) {
    const double t = std::exp(S == 1 ? log_tmax : log_tmin + (log_tmax - log_tmin) * s / (S - 1));
    double trace = 0;
    for (int i : idx) trace += G(i, s) = std::exp(-basis.eigenvalues(i) * t);
    if (options.normalize) G.col(s) *= total_weight / trace;
  }
  return SquaredBasisTimes(basis, G);
}

Eigen::MatrixXd WaveKernelSignature(const Eigenbasis& basis, const WksOptions& options) {
  if (options.num_energies < 1) throw Error("num_energies", "at least one energy is needed");
  if (!(options.variance > 0)) throw Error("variance", "variance must be positive");
  const std::vector<int> idx = NonZeroEigenvalues(basis);
  const int E = options.num_energies;
  const double log_l1 = std::log(basis.eigenvalues(idx.front()));
  const double log_lmax = std::log(basis.eigenvalues(idx.back()));
  const double delta = (log_lmax - log_l1) / (E - 1 + 4.0 * options.variance);
  if (!(delta > 0)) throw Error("basis", "wks needs two distinct non-zero eigenvalues");
  const double sigma = options.variance * delta;
  const double total_weight = basis.weights.sum();
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(basis.k(), E);
  for (int e = 0; e < E; ++e) {
    const double energy = log_l1 + 2 * sigma + delta * e;
    double sum = 0;
    for (int i : idx) {
      const double d = energy - std::log(basis.eigenvalues(i));
      sum += G(i, e) = std::exp(-d * d / (2 * sigma * sigma));
    }
    if (options.normalize) {
      if (!(sum > 0)) throw Error("basis", "eigenvalues too spread for the wks energies");
      G.col(e) *= total_weight / sum;
    }
  }
  return SquaredBasisTimes(basis, G);
}

}  // namespace pcofm
