// pcofm/geometry/descriptors.h - spectral point descriptors: HKS and WKS.
//
// Heat Kernel Signature (Sun et al. 2009):
//   HKS(x, t) = sum_{i>=1} exp(-lambda_i t) phi_i(x)^2
// at `num_scales` times log-spaced in [4 ln10 / lambda_max, 4 ln10 / lambda_1]
// (lambda_1 the first non-zero eigenvalue, lambda_max the last one of the basis).
// With `normalize` (the default), each column is divided by its heat trace
// sum_{i>=1} exp(-lambda_i t) (Sun et al.'s scaled HKS) and multiplied by the total
// weight trace(B) = sum_x w_x, so that every column has B-weighted mean 1:
//   sum_x w_x HKS(x, t) = sum_x w_x.
// This makes HKS dimensionless: unchanged by a uniform scaling of the shape with
// either basis normalisation (phi_i^2 scales like 1 / trace(B), t like 1 / lambda).
//
// Wave Kernel Signature (Aubry et al. 2011):
//   WKS(x, e) = C_e sum_{i>=1} exp(-(e - log lambda_i)^2 / (2 s^2)) phi_i(x)^2,
// at `num_energies` energies e evenly spaced in [log lambda_1 + 2s, log lambda_max - 2s],
// s = variance * delta, delta the energy spacing (Aubry's wks_variance = 6..7), so
// delta = (log lambda_max - log lambda_1) / (num_energies - 1 + 4 variance).
// With `normalize`, C_e = trace(B) / sum_{i>=1} exp(-(e - log lambda_i)^2 / (2 s^2))
// (Aubry's normalisation times trace(B): B-weighted column mean 1, scale-invariant);
// without it C_e = 1.
// lambda_0 ~ 0 (the constant function) is skipped by both. Eigenvalues below
// 1e-8 lambda_max count as zero (one per connected component) and are skipped too.
//
// Outputs are #V x num_scales and #V x num_energies. Both are intrinsic, so they
// are unchanged by a rigid motion and equal on the two vertices of a
// mirror-symmetric pair (when the basis holds whole eigenspaces).
// \throw pcofm::Error("basis", ...) unless the basis has a non-zero eigenvalue,
//        pcofm::Error("num_scales" / "num_energies" / "variance", ...) for bad options.
#pragma once

#include <Eigen/Core>

#include "pcofm/geometry/eigenbasis.h"
#include "pcofm/option_fields.h"

namespace pcofm {

struct HksOptions {
  int num_scales = 10;
  bool normalize = true;
};

template <class Fields>  // pcofm/option_fields.h
void DeclareFields(Fields& f, HksOptions& o) {
  f.Int("num_scales", &o.num_scales, "HKS time scales", Bounds::Between(1, 10000));
  f.Bool("normalize", &o.normalize, "divide each scale by its heat trace (scaled HKS)");
}

struct WksOptions {
  int num_energies = 100;
  double variance = 6.0;
  bool normalize = true;
};

template <class Fields>  // pcofm/option_fields.h
void DeclareFields(Fields& f, WksOptions& o) {
  f.Int("num_energies", &o.num_energies, "WKS energies", Bounds::Between(1, 10000));
  f.Double("variance", &o.variance, "WKS variance (in energy steps)", Bounds::Positive());
  f.Bool("normalize", &o.normalize, "Aubry's normalisation (column mean 1)");
}

Eigen::MatrixXd HeatKernelSignature(const Eigenbasis& basis, const HksOptions& options = {});
Eigen::MatrixXd WaveKernelSignature(const Eigenbasis& basis, const WksOptions& options = {});

}  // namespace pcofm
