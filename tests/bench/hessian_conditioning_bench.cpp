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
// (kEigenbasisDiagonal), plus the 1% and 10% quantiles of the last. k = 100 takes
// about a minute per instance (a dense 4950 x 4950 eigensolve per preconditioner).
// Not a Google Benchmark: a measurement program, built with the benchmarks.
#include <cstdio>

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
    Report("eigenbasis-diagonal", AssembleHessian(model, s.eigenvectors()), true);
  }
  return 0;
}
