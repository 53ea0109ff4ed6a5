#include "pcofm/geometry/coarse_to_fine_eigenbasis.h"

#include <glog/logging.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "geometry/eigenbasis_internal.h"
#include "geometry/sparse_cholesky.h"
#include "pcofm/error.h"
#include "pcofm/parallel.h"

namespace pcofm {
namespace {

using SpMat = Eigen::SparseMatrix<double>;
// W X for a dense X of many columns: stored by rows, each result column is a
// gather of X's column (by columns it would be a scatter of X's rows).
using RowSpMat = Eigen::SparseMatrix<double, Eigen::RowMajor>;
using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// The mesh graph: W's off-diagonal pattern, one list of neighbours per vertex.
struct Graph {
  std::vector<int> start, neighbours;
  int size() const { return static_cast<int>(start.size()) - 1; }
};

Graph MeshGraph(const SpMat& W) {
  Graph g;
  const int n = static_cast<int>(W.cols());
  g.start.assign(n + 1, 0);
  g.neighbours.reserve(W.nonZeros());
  for (int j = 0; j < n; ++j) {
    for (SpMat::InnerIterator it(W, j); it; ++it)
      if (it.row() != j && it.value() != 0.0) g.neighbours.push_back(static_cast<int>(it.row()));
    g.start[j + 1] = static_cast<int>(g.neighbours.size());
  }
  return g;
}

// Aggregates of hop radius <= r: seeds at hop distance > r from each other (greedy
// in vertex order), then every vertex joined to its nearest seed (multi-source
// breadth-first search, ties to the seed whose wave arrives first). Returns the
// aggregate of each vertex; *count the number of aggregates.
std::vector<int> Aggregate(const Graph& g, int r, int* count) {
  const int n = g.size();
  std::vector<int> depth(n, -1), queue;
  std::vector<char> covered(n, 0);
  std::vector<int> seeds;
  std::vector<int> touched;
  for (int v = 0; v < n; ++v) {
    if (covered[v]) continue;
    seeds.push_back(v);
    // Mark the ball of radius r around v.
    queue.assign(1, v);
    depth[v] = 0;
    touched.assign(1, v);
    for (size_t head = 0; head < queue.size(); ++head) {
      const int u = queue[head];
      covered[u] = 1;
      if (depth[u] == r) continue;
      for (int e = g.start[u]; e < g.start[u + 1]; ++e) {
        const int w = g.neighbours[e];
        if (depth[w] >= 0) continue;
        depth[w] = depth[u] + 1;
        queue.push_back(w);
        touched.push_back(w);
      }
    }
    for (int u : touched) depth[u] = -1;
  }
  std::vector<int> label(n, -1);
  queue.clear();
  for (size_t s = 0; s < seeds.size(); ++s) {
    label[seeds[s]] = static_cast<int>(s);
    queue.push_back(seeds[s]);
  }
  for (size_t head = 0; head < queue.size(); ++head) {
    const int u = queue[head];
    for (int e = g.start[u]; e < g.start[u + 1]; ++e) {
      const int w = g.neighbours[e];
      if (label[w] >= 0) continue;
      label[w] = label[u];
      queue.push_back(w);
    }
  }
  *count = static_cast<int>(seeds.size());
  return label;  // every component holds a seed, so every vertex is labelled
}

// P = (I - omega D^-1 W) P0 for the aggregates' indicator P0.
SpMat SmoothedProlongation(const SpMat& W, const std::vector<int>& label, int m) {
  const int n = static_cast<int>(W.rows());
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(n);
  for (int i = 0; i < n; ++i) t.emplace_back(i, label[i], 1.0);
  SpMat P0(n, m);
  P0.setFromTriplets(t.begin(), t.end());
  const Eigen::VectorXd d = W.diagonal();
  double rho = 0;
  {
    Eigen::VectorXd row_abs = Eigen::VectorXd::Zero(n);
    for (int j = 0; j < W.outerSize(); ++j)
      for (SpMat::InnerIterator it(W, j); it; ++it) row_abs(it.row()) += std::abs(it.value());
    rho = (row_abs.array() / d.array()).maxCoeff();
  }
  const double omega = 4.0 / (3.0 * rho);
  const SpMat WP0 = W * P0;
  SpMat P = P0 - SpMat((omega * d.cwiseInverse()).asDiagonal() * WP0);
  P.prune(0.0);
  return P;
}

// Column chunks of the n x p iterate, a fixed size so that nothing depends on the
// thread count, small so that the temporaries stay small (n x kChunk each).
constexpr int kChunk = 32;
// Column chunks of the sparse products, copied row-major (a block and its product:
// 2 x n x kSparseChunk, as much as one n x kChunk temporary).
constexpr int kSparseChunk = 16;

// Rayleigh-Ritz in the scaled coordinates z = D x (D = B^1/2, Wt = D^-1 W D^-1):
// Z <- Z Y with (Z^T Wt Z) Y = (Z^T Z) Y diag(theta), after normalising Z's columns.
// In place, with temporaries of n x kChunk (and row blocks of Z Y).
bool RayleighRitz(const RowSpMat& Wt, Eigen::MatrixXd* Z, Eigen::VectorXd* theta) {
  const Eigen::Index n = Z->rows(), p = Z->cols();
  const Eigen::VectorXd norms = Z->colwise().norm();
  if (!(norms.array() > 0).all() || !norms.allFinite()) return false;
  *Z = *Z * norms.cwiseInverse().asDiagonal();
  Eigen::MatrixXd G(p, p), H(p, p), T;
  G.noalias() = Z->transpose() * *Z;
  // Sparse times dense with both row-major: each nonzero adds a scaled row of the
  // block (vectorised), instead of one scalar dot product per column.
  {
    RowMatrix Zc, WZ;
    for (Eigen::Index c = 0; c < p; c += kSparseChunk) {
      const Eigen::Index cols = std::min<Eigen::Index>(kSparseChunk, p - c);
      Zc = Z->middleCols(c, cols);
      WZ.noalias() = Wt * Zc;
      H.middleCols(c, cols).noalias() = Z->transpose() * WZ;
    }
  }
  G = 0.5 * (G + G.transpose()).eval();
  H = 0.5 * (H + H.transpose()).eval();
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> ges(H, G);
  if (ges.info() != Eigen::Success) return false;
  const Eigen::MatrixXd& Y = ges.eigenvectors();
  constexpr Eigen::Index kRows = 4096;
  for (Eigen::Index r = 0; r < n; r += kRows) {
    const Eigen::Index rows = std::min(kRows, n - r);
    T.noalias() = Z->middleRows(r, rows) * Y;
    Z->middleRows(r, rows) = T;
  }
  *theta = ges.eigenvalues();
  return Z->allFinite() && theta->allFinite();
}

// Largest relative residual ||Wt z_i - theta_i z_i|| / (theta_i - sigma), i < k.
double LargestResidual(const RowSpMat& Wt, const Eigen::MatrixXd& Z, const Eigen::VectorXd& theta,
                       int k, double sigma) {
  double largest = 0;
  RowMatrix Zc, T;
  for (int c = 0; c < k; c += kSparseChunk) {
    const int cols = std::min(kSparseChunk, k - c);
    Zc = Z.middleCols(c, cols);
    T.noalias() = Wt * Zc;
    T -= Zc * theta.segment(c, cols).asDiagonal();
    for (int j = 0; j < cols; ++j)
      largest = std::max(largest, T.col(j).norm() / (theta(c + j) - sigma));
  }
  return largest;
}

// Z = D P Xc, by row blocks of the row-major P (vectorised rows, small temporaries).
Eigen::MatrixXd ScaledProlongation(const SpMat& P, const Eigen::MatrixXd& coarse,
                                   const Eigen::VectorXd& d) {
  const int n = static_cast<int>(P.rows());
  Eigen::MatrixXd Z(n, coarse.cols());
  const RowSpMat Pr = P;
  const RowMatrix Xc = coarse;
  RowMatrix block;
  constexpr int kRows = 4096;
  for (int r = 0; r < n; r += kRows) {
    const int rows = std::min(kRows, n - r);
    block.noalias() = Pr.middleRows(r, rows) * Xc;
    Z.middleRows(r, rows) = d.segment(r, rows).asDiagonal() * block;
  }
  return Z;
}

// z <- D (W - sigma B)^-1 D z for every column (x <- (W - sigma B)^-1 B x in the scaled
// coordinates), in place: a chunk of Z is contiguous (column-major), so the solve needs
// no copy.
void InverseIteration(const internal::SparseCholesky& chol, const Eigen::VectorXd& d,
                      Eigen::MatrixXd* Z) {
  const int p = static_cast<int>(Z->cols());
  ParallelFor((p + kChunk - 1) / kChunk, [&](int j) {
    const int first = j * kChunk, cols = std::min(kChunk, p - first);
    auto block = Z->middleCols(first, cols);
    block = d.asDiagonal() * block;
    chol.SolveInPlace(block.data(), cols);
    block = d.asDiagonal() * block;
  });
}

}  // namespace

Eigenbasis ComputeCoarseToFineEigenbasis(const SpMat& W, const Eigen::VectorXd& mass,
                                         const EigenbasisOptions& options) {
  internal::CheckEigenbasisInput(W, mass, options);
  return internal::ComputeCheckedCoarseToFineEigenbasis(W, mass, options);
}

namespace internal {

Eigenbasis ComputeCheckedCoarseToFineEigenbasis(const SpMat& W, const Eigen::VectorXd& mass,
                                                const EigenbasisOptions& options) {
  const CoarseToFineOptions& c = options.coarse_to_fine;
  if (!(c.ratio >= 2)) throw Error("coarse_to_fine.ratio", "must be at least 2");
  if (!(c.tolerance > 0 && c.tolerance < 1))
    throw Error("coarse_to_fine.tolerance", "must be in (0, 1)");
  if (c.max_iterations < 1) throw Error("coarse_to_fine.max_iterations", "must be at least 1");
  if (c.extra < 0) throw Error("coarse_to_fine.extra", "must be at least 0");
  const int n = static_cast<int>(W.rows());
  const int k = options.k;
  const int p = std::min(n - 1, k + (c.extra > 0 ? c.extra : std::max(10, k / 4)));
  const int target = static_cast<int>(std::ceil(n / c.ratio));
  if (target < 4 * p) return internal::ComputeExactEigenbasis(W, mass, options);

  const bool lumped = options.normalization == LaplacianNormalization::kLumpedMass;
  const Eigen::VectorXd b = lumped ? mass : Eigen::VectorXd::Ones(n);
  const double sigma = internal::EigenbasisShift(b, options);

  // 1. Aggregates, as coarse as the ratio allows.
  const Graph graph = MeshGraph(W);
  std::vector<int> label;
  int m = n;
  for (int r = 1; r <= 32 && m > target; ++r) label = Aggregate(graph, r, &m);
  if (m < 4 * p || m > target) return internal::ComputeExactEigenbasis(W, mass, options);
  if (!(W.diagonal().array() > 0).all())  // an isolated vertex: no Jacobi smoothing
    return internal::ComputeExactEigenbasis(W, mass, options);
  const SpMat P = SmoothedProlongation(W, label, m);

  // 2. The coarse problem, solved exactly.
  const SpMat Wc = SpMat(P.transpose() * W * P);
  Eigen::VectorXd bc = P.transpose() * b;
  if (!(bc.array() > 0).all()) {
    bc.setZero();
    for (int i = 0; i < n; ++i) bc(label[i]) += b(i);
  }
  EigenbasisOptions coarse = options;
  coarse.k = p;
  coarse.ncv = 0;
  coarse.normalization = LaplacianNormalization::kLumpedMass;
  coarse.sigma = sigma;  // trace(Bc) = trace(B): P 1 = 1
  if (coarse.solver == ShiftInvertSolver::kSparseLU)
    coarse.solver = ShiftInvertSolver::kSimplicialLDLT;
  const Eigenbasis coarse_basis = internal::ComputeExactEigenbasis(Wc, bc, coarse);

  // 3. Prolong, then block inverse iteration and Rayleigh-Ritz on the mesh, in the
  // scaled coordinates z = D x (B-inner products become Euclidean ones).
  SpMat B(n, n);
  B.reserve(Eigen::VectorXi::Constant(n, 1));
  for (int i = 0; i < n; ++i) B.insert(i, i) = b(i);
  B.makeCompressed();
  // CHOLMOD's supernodal solve with a block of right-hand sides runs at BLAS-3
  // speed (2.3 ms per column on michael0 against 5.9 for SimplicialLDLT's single
  // solves, tests/bench/shift_invert_bench.cpp), whatever options.solver says.
  const internal::SparseCholesky chol(SpMat(W - sigma * B),
                                      internal::CholeskyBackend::kCholmodSupernodal, "eigenbasis");
  const Eigen::VectorXd d = b.cwiseSqrt(), d_inv = d.cwiseInverse();
  const RowSpMat Wt = d_inv.asDiagonal() * W * d_inv.asDiagonal();

  Eigenbasis out;
  out.weights = b;
  out.sigma = sigma;
  out.coarse_size = m;
  Eigen::MatrixXd Z = ScaledProlongation(P, coarse_basis.eigenvectors, d);
  Eigen::VectorXd theta;
  for (int it = 0; it < c.max_iterations; ++it) {
    InverseIteration(chol, d, &Z);
    out.operations += p;
    out.iterations = it + 1;
    if (!RayleighRitz(Wt, &Z, &theta)) {
      VLOG(1) << "coarse-to-fine: the Rayleigh-Ritz step failed; the exact solver runs instead";
      return internal::ComputeExactEigenbasis(W, mass, options);
    }
    out.max_residual = LargestResidual(Wt, Z, theta, k, sigma);
    VLOG(1) << "coarse-to-fine iteration " << it + 1 << ": max relative residual "
            << out.max_residual;
    if (out.max_residual <= c.tolerance) break;
  }
  if (out.max_residual > c.tolerance)
    VLOG(1) << "coarse-to-fine: residual " << out.max_residual << " after " << out.iterations
            << " iterations (the limit), above the tolerance " << c.tolerance;
  out.eigenvalues = theta.head(k);
  // In place (no second n x k array): scale the first k columns, drop the others.
  Z.leftCols(k) = d_inv.asDiagonal() * Z.leftCols(k);
  out.eigenvectors = std::move(Z);
  out.eigenvectors.conservativeResize(n, k);
  if (!out.eigenvalues.allFinite() || !out.eigenvectors.allFinite())
    throw Error("eigenbasis", "coarse-to-fine: invalid values");
  internal::CanonicalizeEigenbasis(&out);
  VLOG(1) << "eigenbasis (coarse-to-fine): n=" << n << " coarse=" << m << " k=" << k << " p=" << p
          << " iterations=" << out.iterations << " residual=" << out.max_residual;
  return out;
}

}  // namespace internal
}  // namespace pcofm
