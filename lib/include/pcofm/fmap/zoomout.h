// pcofm/fmap/zoomout.h - ZoomOut (Melzi et al. 2019) and the one vertex sample.
//
// ZoomOut grows a functional map C0 (k0 x k0) to k_end x k_end by alternating the
// two conversions of pointwise_map.h on the rows of a sample S of the vertices:
//
//   T   = NN(Phi_S,k C^T)                    the vertex map of C (T(i): a row of Phi_S)
//   C^T = argmin_X || W^1/2 (Phi_S,k' X - Phi_T(S),k') ||,   k' = min(k + step, k_end)
//
// (Phi_S,k: the first k columns of the basis at the sample rows, W: their weights, or
// the identity when none are given), optionally followed by C <- (C + C^T) / 2 (the
// map of an area-preserving involution is symmetric) and by the projection of C onto
// the orthogonal group. The least squares use one thin QR of W^1/2 Phi_S,k_end: the QR
// of its first k' columns is its leading block, so each step costs |S| k'^2.
//
// Every ZoomOut in pcofm is this loop:
//   - SampledZoomOut: Algorithm 1's refinement of C2 (beyond the paper), unweighted, on
//     SampleVertices(#V, max(num_samples, k_end + 1), seed);
//   - the zoomout solver of solvers.h: weighted by the lumped mass, on num_samples
//     vertices or all of them;
//   - SymmetryDetector::FallbackStart: orthogonal steps on the AGD sources.
//
// SampleVertices is the one vertex sample (ZoomOut, ICP): a partial Fisher-Yates
// shuffle driven by std::mt19937 with `rng() % (n - i)`, sorted. Unlike
// std::uniform_int_distribution, whose algorithm is the standard library's choice,
// every platform draws the same sample.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "pcofm/fmap/pointwise_map.h"
#include "pcofm/geometry/eigenbasis.h"

namespace pcofm {

// `count` distinct indices in [0, n), increasing; all of them if count >= n.
// \throw pcofm::Error if n < 1 or count < 1.
std::vector<int> SampleVertices(int n, int count, unsigned seed);

struct ZoomOutLoopOptions {
  int step = 1;                 // basis functions added per iteration
  int iterations_at_start = 0;  // ICP steps at size k0 before the map grows
  bool orthogonal = false;      // project each C onto the orthogonal group
  // Replace each C by its symmetric part (C + C^T) / 2: the functional map of an
  // area-preserving involution is symmetric (C_ij = <phi_i, phi_j o T> = C_ji).
  bool symmetric = false;
  PointwiseMapOptions search;
};

struct ZoomOutRun {
  Eigen::MatrixXd C;     // k_end x k_end
  std::vector<int> map;  // the T the last C was fitted to (rows of phi); empty if no step
  int steps = 0;         // least-squares steps taken
};

// phi: m x (>= k_end) basis rows of the sample, m >= k_end; weights: m (or empty:
// unweighted); C0: k0 x k0 with 1 <= k0 <= k_end. With k0 = k_end and no start
// iterations it returns C0 unchanged.
// \throw pcofm::Error on inconsistent sizes.
ZoomOutRun ZoomOutOnSample(const Eigen::MatrixXd& C0, const Eigen::MatrixXd& phi,
                           const Eigen::VectorXd& weights, int k_end,
                           const ZoomOutLoopOptions& options = {});

struct SampledZoomOutOptions {
  int num_samples = 3000;  // vertices used (all if fewer); chosen by SampleVertices
  int step = 5;
  bool symmetric = false;  // ZoomOutLoopOptions::symmetric: the map is an involution
  unsigned seed = 1;
  int num_threads = 2;  // nearest-neighbour queries; the result does not depend on it
};

// Algorithm 1's refinement: C0 (k0 x k0), k0 <= k_end <= basis.k(). Returns k_end x k_end.
Eigen::MatrixXd SampledZoomOut(const Eigen::MatrixXd& C0, const Eigenbasis& basis, int k_end,
                               const SampledZoomOutOptions& options = {});

}  // namespace pcofm
