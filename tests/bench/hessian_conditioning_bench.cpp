// The conditioning of Eq. 6's Riemannian Hessian at the optimum, with and without the
// trust region's preconditioners (docs/solvers.md, "Preconditioning").
//
//   build/bin/hessian_conditioning_bench PROBLEM_DIR...
//
// For each saved instance (pcofm detect --save-problems): solve with the default
// riemannian-trust-region, assemble the k(k-1)/2 x k(k-1)/2 Hessian from
// RiemannianDerivatives::HessianProduct on the unit skew basis, and print the extreme
// eigenvalues and the condition number of H, of D^{-1/2} H D^{-1/2} (D its diagonal:
// Preconditioner::kDiagonal) and of the same in the eigenbasis of the multiplier S
// (kEigenbasisDiagonal), plus the 1% and 10% quantiles of the last; then, in that
// basis, the preconditioned-CG steps a random right-hand side needs (relative residual
// 1e-2 and 1e-3) with the diagonal and with block-Jacobi preconditioners that invert
// the exact Hessian on the m coordinates of smallest diagonal (docs/solvers.md,
// "Preconditioning": where the flat directions live). k = 100 takes about ten minutes
// per instance on one core (three dense 4950 x 4950 eigensolves).
// Not a Google Benchmark: a measurement program, built with the benchmarks.
#include <algorithm>
#include <cstdio>
#include <numeric>
#include <random>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "pcofm/fmap/problem_io.h"
#include "pcofm/fmap/riemannian_hessian.h"
#include "pcofm/fmap/solvers.h"

namespace {

using pcofm::RiemannianDerivatives;

// The Hessian in the basis V E_ij V^T (i < j), V orthogonal k x k.
Eigen::MatrixXd AssembleHessian(const RiemannianDerivatives& model, const Eigen::MatrixXd& V) {
  const int k = model.k(), n = k * (k - 1) / 2;
  std::vector<Eigen::MatrixXd> basis;
  basis.reserve(n);
  for (int i = 0; i < k; ++i)
    for (int j = i + 1; j < k; ++j) {
      const Eigen::MatrixXd E =
          M_SQRT1_2 * (V.col(i) * V.col(j).transpose() - V.col(j) * V.col(i).transpose());
      basis.push_back(E);
    }
  Eigen::MatrixXd H(n, n);
  for (int c = 0; c < n; ++c) {
    const Eigen::MatrixXd HE = model.HessianProduct(basis[c]);
    for (int r = 0; r < n; ++r) H(r, c) = basis[r].cwiseProduct(HE).sum();
  }
  return 0.5 * (H + H.transpose());
}

void Report(const char* label, const Eigen::MatrixXd& H, bool scale) {
  Eigen::MatrixXd M = H;
  if (scale) {
    const Eigen::VectorXd s = H.diagonal().cwiseAbs().cwiseSqrt().cwiseInverse();
    M = s.asDiagonal() * H * s.asDiagonal();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(M, Eigen::EigenvaluesOnly);
  const Eigen::VectorXd& w = eig.eigenvalues();
  const Eigen::Index n = w.size();
  std::printf("  %-28s min %10.3e  max %10.3e  cond %10.3e  q01 %9.3e  q10 %9.3e\n", label, w(0),
              w(n - 1), w(n - 1) / w(0), w(n / 100), w(n / 10));
}

// Preconditioned-CG steps to reach ||r|| <= tol ||b|| (-1: not within 10,000).
template <class Apply>
int PcgSteps(const Eigen::MatrixXd& H, const Eigen::VectorXd& b, Apply inverse, double tol) {
  Eigen::VectorXd r = b, z = inverse(r), p = z;
  double rz = r.dot(z);
  for (int it = 1; it <= 10000; ++it) {
    const Eigen::VectorXd Hp = H * p;
    const double a = rz / p.dot(Hp);
    r -= a * Hp;
    if (r.norm() <= tol * b.norm()) return it;
    z = inverse(r);
    const double rz_new = r.dot(z);
    p = z + (rz_new / rz) * p;
    rz = rz_new;
  }
  return -1;
}

// H in the eigenbasis of S: CG steps with the diagonal and with exact blocks on the m
// coordinates of smallest diagonal (m = 0: the diagonal alone).
void ReportBlocks(const Eigen::MatrixXd& H) {
  const Eigen::Index n = H.rows();
  const Eigen::VectorXd d = H.diagonal().cwiseAbs();
  std::mt19937 rng(1);
  std::normal_distribution<double> normal;
  Eigen::VectorXd b(n);
  for (Eigen::Index i = 0; i < n; ++i) b(i) = normal(rng);
  std::vector<int> order(static_cast<size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int x, int y) { return d(x) < d(y); });
  for (int m : {0, 250, 500, 750, 1000, 1250, 1500}) {
    if (m > n) break;
    const std::vector<int> S(order.begin(), order.begin() + m);
    Eigen::MatrixXd HS(m, m);
    for (int i = 0; i < m; ++i)
      for (int j = 0; j < m; ++j) HS(i, j) = H(S[i], S[j]);
    const Eigen::LLT<Eigen::MatrixXd> llt(HS);
    if (m > 0 && llt.info() != Eigen::Success) {
      std::printf("  block m = %4d: not positive definite\n", m);
      continue;
    }
    auto inverse = [&](const Eigen::VectorXd& v) {
      Eigen::VectorXd z = v.cwiseQuotient(d);
      if (m == 0) return z;
      Eigen::VectorXd vs(m);
      for (int i = 0; i < m; ++i) vs(i) = v(S[i]);
      const Eigen::VectorXd zs = llt.solve(vs);
      for (int i = 0; i < m; ++i) z(S[i]) = zs(i);
      return z;
    };
    std::printf("  block m = %4d (d <= %9.3e): CG steps %4d to 1e-2, %4d to 1e-3\n", m,
                m > 0 ? d(order[static_cast<size_t>(m - 1)]) : 0.0, PcgSteps(H, b, inverse, 1e-2),
                PcgSteps(H, b, inverse, 1e-3));
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s PROBLEM_DIR...\n", argv[0]);
    return 2;
  }
  for (int a = 1; a < argc; ++a) {
    const pcofm::LoadedProblem lp = pcofm::LoadProblem(argv[a]);
    const pcofm::SolverResult r = lp.start.size() ? pcofm::OptimizeMap(lp.problem, {}, lp.start)
                                                  : pcofm::OptimizeMap(lp.problem, {});
    RiemannianDerivatives model(lp.problem);
    model.SetPoint(r.C);
    const int k = lp.problem.k();
    std::printf("%s: k = %d, f = %.10g, relative gradient %.1e (%s)\n", argv[a], k, r.objective,
                r.gradient_norm, r.termination.c_str());
    const Eigen::MatrixXd H = AssembleHessian(model, Eigen::MatrixXd::Identity(k, k));
    Report("H", H, false);
    Report("diagonal", H, true);
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> s(model.multiplier());
    const Eigen::MatrixXd Hv = AssembleHessian(model, s.eigenvectors());
    Report("eigenbasis-diagonal", Hv, true);
    ReportBlocks(Hv);
  }
  return 0;
}
