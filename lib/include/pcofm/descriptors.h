// pcofm/descriptors.h - spectral point descriptors: HKS and WKS.
//
// Heat Kernel Signature (Sun et al. 2009):
//   HKS(x, t) = sum_i exp(-lambda_i t) phi_i(x)^2
// at `num_scales` times log-spaced in [4 ln10 / lambda_max, 4 ln10 / lambda_1].
// With `normalize`, each column is divided by its heat trace
// sum_i exp(-lambda_i t) (scaled HKS), which makes it invariant to a uniform
// scaling of the shape up to the area normalisation of the basis.
//
// Wave Kernel Signature (Aubry et al. 2011):
//   WKS(x, e) = C_e sum_i exp(-(e - log lambda_i)^2 / (2 s^2)) phi_i(x)^2,
//   C_e = 1 / sum_i exp(-(e - log lambda_i)^2 / (2 s^2)),
// at `num_energies` energies e evenly spaced in [log lambda_1 + 2s, log lambda_k - 2s],
// s = variance * delta, delta the energy spacing (Aubry's wks_variance = 6..7).
// lambda_0 ~ 0 is skipped by both.
//
// Outputs are #V x num_scales and #V x num_energies. Both are intrinsic, so they
// are unchanged by a rigid motion and equal on the two vertices of a
// mirror-symmetric pair.
#pragma once

#include <Eigen/Core>

#include "pcofm/eigenbasis.h"

namespace pcofm {

struct HksOptions {
  int num_scales = 10;
  bool normalize = true;
};

struct WksOptions {
  int num_energies = 100;
  double variance = 6.0;
  bool normalize = true;
};

Eigen::MatrixXd HeatKernelSignature(const Eigenbasis& basis, const HksOptions& options = {});
Eigen::MatrixXd WaveKernelSignature(const Eigenbasis& basis, const WksOptions& options = {});

}  // namespace pcofm
