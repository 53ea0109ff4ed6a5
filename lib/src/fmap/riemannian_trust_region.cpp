// The Riemannian trust region with truncated CG on O(k) (solvers.h,
// "riemannian-trust-region"). Tangent vectors are skew k x k matrices Omega
// (riemannian_hessian.h); the trust region is measured in the preconditioner's norm
// ||eta||_P^2 = <eta, P eta>, as in Steihaug's method and Manopt's tCG.
#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "fmap/solver_internal.h"
#include "pcofm/fmap/riemannian_hessian.h"

#ifdef PCOFM_HAVE_OPENBLAS
// LAPACK, in OpenBLAS.
extern "C" void spotrf_(const char* uplo, const int* n, float* a, const int* lda, int* info,
                        size_t uplo_length);
extern "C" void dsyevd_(const char* jobz, const char* uplo, const int* n, double* a, const int* lda,
                        double* w, double* work, const int* lwork, int* iwork, const int* liwork,
                        int* info, size_t jobz_length, size_t uplo_length);
#endif

namespace pcofm::internal {
namespace {

using RowMatrix = OrthogonalGroupManifold::RowMatrix;

double Dot(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) { return a.cwiseProduct(b).sum(); }

// P^{-1}: an elementwise division by a symmetric positive matrix in the basis
// V E_ab V^T (V empty: the standard basis), or the identity; with a flat block, the
// rotations (a, b) of block_pairs are solved with the block's Cholesky factor instead
// (coordinates sqrt(2) Z_ab of Z = V^T r V, in HessianBlock's pair order).
struct InversePreconditioner {
  Eigen::MatrixXd inverse_diagonal;              // empty: identity
  Eigen::MatrixXd V;                             // empty: identity
  std::vector<std::pair<int, int>> block_pairs;  // empty: no flat block
  Eigen::MatrixXf block_factor;                  // its lower Cholesky factor L (float)
  double block_scale = 1.0;  // the same scale as inverse_diagonal's (MakePreconditioner)
  bool has_block() const { return !block_pairs.empty(); }
  // *z = P^{-1} r.
  void Apply(const Eigen::MatrixXd& r, Eigen::MatrixXd* z) const {
    if (inverse_diagonal.size() == 0) {
      *z = r;
    } else if (V.size() == 0) {
      *z = r.cwiseProduct(inverse_diagonal);
    } else {
      work.noalias() = r * V;
      rotated.noalias() = V.transpose() * work;
      if (has_block()) Gather(rotated);
      rotated = rotated.cwiseProduct(inverse_diagonal);
      if (has_block()) Scatter(&rotated);
      work.noalias() = V * rotated;
      z->noalias() = work * V.transpose();
      *z = 0.5 * (*z - z->transpose()).eval();  // exactly skew despite rounding
    }
  }
  Eigen::MatrixXd operator()(const Eigen::MatrixXd& r) const {
    Eigen::MatrixXd z;
    Apply(r, &z);
    return z;
  }
  // The block's coordinates go to single precision divided by their largest magnitude
  // (the solve is linear; no float overflow or underflow whatever r's scale).
  void Gather(const Eigen::MatrixXd& Z) const {
    coordinates.resize(static_cast<Eigen::Index>(block_pairs.size()));
    coordinates_scale = 0;
    for (const auto& [a, b] : block_pairs)
      coordinates_scale = std::max(coordinates_scale, M_SQRT2 * std::abs(Z(a, b)));
    const double to_float = coordinates_scale > 0 ? 1.0 / coordinates_scale : 0.0;
    for (size_t i = 0; i < block_pairs.size(); ++i)
      coordinates(i) =
          static_cast<float>(to_float * M_SQRT2 * Z(block_pairs[i].first, block_pairs[i].second));
  }
  void Scatter(Eigen::MatrixXd* Z) const {
    const auto L = block_factor.triangularView<Eigen::Lower>();
    L.solveInPlace(coordinates);
    L.adjoint().solveInPlace(coordinates);
    for (size_t i = 0; i < block_pairs.size(); ++i) {
      const auto [a, b] = block_pairs[i];
      const double x = block_scale * coordinates_scale * M_SQRT1_2 * coordinates(i);
      (*Z)(a, b) = x;
      (*Z)(b, a) = -x;
    }
  }
  mutable Eigen::MatrixXd work, rotated;
  mutable Eigen::VectorXf coordinates;
  mutable double coordinates_scale = 0;
};

// B = L L^T: L in B's lower triangle (the upper one is left as it was). False when B
// is not positive definite. LAPACK's spotrf where OpenBLAS is linked (twice as fast
// at the block's size, ~1,000), Eigen's LLT otherwise. In single precision: the factor
// is a preconditioner, so a factor of B to float accuracy serves as well, and it is
// made and applied twice as fast (half the memory: 6 MB at 1,225 rotations).
bool CholeskyInPlace(Eigen::MatrixXf* B) {
#ifdef PCOFM_HAVE_OPENBLAS
  const int n = static_cast<int>(B->rows());
  int info = 0;
  spotrf_("L", &n, B->data(), &n, &info, 1);
  return info == 0;
#else
  Eigen::LLT<Eigen::Ref<Eigen::MatrixXf>> llt(*B);
  return llt.info() == Eigen::Success;
#endif
}

// S = V diag(mu) V^T, mu ascending. LAPACK's divide and conquer dsyevd where OpenBLAS is
// linked (1.9x faster than Eigen's QR iteration at k = 100), Eigen's otherwise.
bool SymmetricEigen(const Eigen::MatrixXd& S, Eigen::VectorXd* mu, Eigen::MatrixXd* V) {
#ifdef PCOFM_HAVE_OPENBLAS
  const int n = static_cast<int>(S.rows());
  *V = S;
  mu->resize(n);
  const int lwork = 1 + 6 * n + 2 * n * n, liwork = 3 + 5 * n;
  std::vector<double> work(lwork);
  std::vector<int> iwork(liwork);
  int info = 0;
  dsyevd_("V", "L", &n, V->data(), &n, mu->data(), work.data(), &lwork, iwork.data(), &liwork,
          &info, 1, 1);
  return info == 0;
#else
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(S);
  if (eig.info() != Eigen::Success) return false;
  *mu = eig.eigenvalues();
  *V = eig.eigenvectors();
  return true;
#endif
}

// The flat block of kEigenbasisBlock: the eigenvectors of S (eigenvalues mu) with
// |mu| <= threshold max |mu|, at most block_size of the smallest |mu|. Returns why there
// is none (p untouched), or nullptr.
const char* AddFlatBlock(const RiemannianDerivatives& model, const TrustRegionOptions& o,
                         const Eigen::VectorXd& mu, InversePreconditioner* p) {
  const int k = static_cast<int>(mu.size());
  std::vector<int> order(k);
  for (int i = 0; i < k; ++i) order[i] = i;
  std::sort(order.begin(), order.end(),
            [&](int a, int b) { return std::abs(mu(a)) < std::abs(mu(b)); });
  const double limit = o.block_threshold * mu.cwiseAbs().maxCoeff();
  std::vector<int> block;
  for (int i : order)
    if (static_cast<int>(block.size()) < o.block_size && std::abs(mu(i)) <= limit)
      block.push_back(i);
  if (block.size() < 2) return "fewer than two eigenvalues of S near zero";
  std::sort(block.begin(), block.end());
  Eigen::MatrixXd B;
  if (!model.HessianBlock(p->V, block, &B)) return "no closed form for these terms";
  // (NaN fails the test; entries beyond 1e30 would not fit a float.)
  if (!(B.cwiseAbs().maxCoeff() < 1e30)) return "not finite, or too large for single precision";
  Eigen::MatrixXf Bf = B.cast<float>();
  B.resize(0, 0);
  if (!CholeskyInPlace(&Bf)) return "not positive definite";
  p->block_factor = std::move(Bf);
  for (size_t a = 0; a < block.size(); ++a)
    for (size_t b = a + 1; b < block.size(); ++b) p->block_pairs.emplace_back(block[a], block[b]);
  return nullptr;
}

// flat_block: try kEigenbasisBlock's block; *no_block then says why there is none.
InversePreconditioner MakePreconditioner(const RiemannianDerivatives& model,
                                         const TrustRegionOptions& o, double relative_gradient,
                                         bool flat_block, const char** no_block) {
  InversePreconditioner p;
  // Far from a critical point the steps follow the Frobenius metric (see solvers.h).
  if (o.preconditioner == Preconditioner::kNone || relative_gradient >= o.precondition_below)
    return p;
  Eigen::MatrixXd d;
  if (o.preconditioner == Preconditioner::kEigenbasisDiagonal ||
      o.preconditioner == Preconditioner::kEigenbasisBlock) {
    Eigen::VectorXd mu;
    Eigen::MatrixXd V;
    if (SymmetricEigen(model.multiplier(), &mu, &V) && model.HessianDiagonal(V, &d)) {
      p.V = std::move(V);
      if (flat_block) *no_block = AddFlatBlock(model, o, mu, &p);
    }
  }
  if (p.V.size() == 0) d = model.HessianDiagonal();
  d = d.cwiseAbs();
  const double largest = d.maxCoeff();
  if (!(largest > 0) || !std::isfinite(largest)) return InversePreconditioner{};
  const double floor = o.preconditioner_floor * largest;
  p.inverse_diagonal = d.cwiseMax(floor).cwiseInverse();
  p.inverse_diagonal.diagonal().setOnes();  // the diagonal of a skew matrix is zero
  // Scale P so that the gradient has the same P-norm as Frobenius norm: the radius then
  // means the same step length whichever preconditioner runs (CG's iterates do not
  // depend on the scale).
  const Eigen::MatrixXd& g = model.gradient();
  const double gg = Dot(g, g), gPg = Dot(g, p(g));
  if (gg > 0 && gPg > 0) {
    p.inverse_diagonal *= gg / gPg;
    p.block_scale = gg / gPg;
  }
  return p;
}

struct InnerResult {
  Eigen::MatrixXd eta, Heta;
  int iterations = 0;
  bool boundary = false;  // stopped at the trust-region boundary or negative curvature
};

// Steihaug-Toint truncated CG for min <g, eta> + <H eta, eta> / 2, ||eta||_P <= radius.
InnerResult TruncatedCg(const RiemannianDerivatives& model, const InversePreconditioner& Pinv,
                        double radius, double target, int max_inner) {
  const Eigen::MatrixXd& g = model.gradient();
  const int k = model.k();
  InnerResult out;
  out.eta = Eigen::MatrixXd::Zero(k, k);
  out.Heta = Eigen::MatrixXd::Zero(k, k);
  Eigen::MatrixXd r = g, z, Hdelta;
  Pinv.Apply(r, &z);
  double z_r = Dot(z, r);
  Eigen::MatrixXd delta = -z;
  // P-norms: e_Pe = <eta, P eta>, e_Pd = <eta, P delta>, d_Pd = <delta, P delta>.
  double e_Pe = 0, e_Pd = 0, d_Pd = z_r;
  const double r0 = r.norm();
  for (int j = 0; j < max_inner; ++j) {
    Hdelta = model.HessianProduct(delta);
    const double d_Hd = Dot(delta, Hdelta);
    const double alpha = z_r / d_Hd;
    const double e_Pe_new = e_Pe + 2.0 * alpha * e_Pd + alpha * alpha * d_Pd;
    out.iterations = j + 1;
    if (!(d_Hd > 0) || e_Pe_new >= radius * radius) {
      // To the boundary along delta: tau >= 0 with ||eta + tau delta||_P = radius.
      const double tau =
          (-e_Pd + std::sqrt(std::max(0.0, e_Pd * e_Pd + d_Pd * (radius * radius - e_Pe)))) / d_Pd;
      out.eta += tau * delta;
      out.Heta += tau * Hdelta;
      out.boundary = true;
      return out;
    }
    out.eta += alpha * delta;
    out.Heta += alpha * Hdelta;
    e_Pe = e_Pe_new;
    r += alpha * Hdelta;
    if (r.norm() <= target * r0) return out;
    Pinv.Apply(r, &z);
    const double z_r_new = Dot(z, r);
    const double beta = z_r_new / z_r;
    z_r = z_r_new;
    delta = beta * delta - z;
    e_Pd = beta * (e_Pd + alpha * d_Pd);
    d_Pd = z_r + beta * beta * d_Pd;
  }
  return out;
}

}  // namespace

SkewPreconditioner EigenbasisDiagonalInverse(const RiemannianDerivatives& model,
                                             const TrustRegionOptions& options) {
  TrustRegionOptions o = options;
  o.preconditioner = Preconditioner::kEigenbasisDiagonal;
  const char* no_block = nullptr;
  auto p =
      std::make_shared<InversePreconditioner>(MakePreconditioner(model, o, 0.0, false, &no_block));
  return [p](const Eigen::MatrixXd& r, Eigen::MatrixXd* z) { p->Apply(r, z); };
}

RunInfo RiemannianTrustRegion(const FunctionalMapProblem& problem, const Eigen::MatrixXd& start,
                              const SolverOptions& o, Clock::time_point t0) {
  const int k = problem.k();
  const TrustRegionOptions& tr = o.trust_region;
  const OrthogonalGroupManifold manifold(k, o.retraction);
  RiemannianDerivatives model(problem, o.retraction);
  const int dim = manifold.TangentSize();
  const int max_inner = tr.max_inner_iterations > 0 ? tr.max_inner_iterations : std::max(1, dim);
  const double max_radius = tr.max_radius > 0 ? tr.max_radius : M_PI * std::sqrt(double(k));
  double radius = tr.initial_radius > 0 ? tr.initial_radius : max_radius / 8.0;

  RunInfo out;
  double f = model.SetPoint(start);
  out.initial_gradient_norm = model.gradient_norm();
  const double g0 = GradientReference(problem, model.gradient_norm());
  // The folded form's constants (tr Q + c) are large next to f's changes near the
  // optimum: the ratio rho is regularised at that rounding level (as in Manopt).
  const QuadraticForm& q = problem.quadratic_part();
  const double scale = std::max({1.0, std::abs(f), std::abs(q.Q.trace() + q.c)});
  const double rho_reg = 1e3 * std::numeric_limits<double>::epsilon() * scale;
  auto relative = [&](double g) { return g0 > 0 ? g / g0 : 0.0; };
  auto record = [&] {
    if (o.trace) out.trace.push_back({SecondsSince(t0), f, relative(model.gradient_norm())});
  };
  record();

  InversePreconditioner Pinv;
  bool fresh = true;  // the model is at a new point (preconditioner to rebuild)
  double block_failed_at = std::numeric_limits<double>::infinity();  // relative gradient
  int it = 0;
  Eigen::VectorXd d(dim);
  RowMatrix X(k, k), Y(k, k);
  for (;;) {
    const double rel = relative(model.gradient_norm());
    if (rel <= o.gradient_tolerance) {
      out.termination = Termination::kGradientTolerance;
      break;
    }
    if (it >= o.max_iterations) {
      out.termination = Termination::kIterationLimit;
      break;
    }
    if (SecondsSince(t0) > o.max_seconds) {
      out.termination = Termination::kTimeLimit;
      break;
    }
    ++it;
    // A flat block, once built, is kept to the end (the point moves little from there);
    // where it fails (not positive definite yet), it is tried again 10x closer.
    if (fresh && !Pinv.has_block()) {
      const bool flat_block = tr.preconditioner == Preconditioner::kEigenbasisBlock &&
                              tr.block_size >= 2 && rel < tr.block_below &&
                              rel < 0.1 * block_failed_at;
      const char* no_block = "no eigenbasis";
      Pinv = MakePreconditioner(model, tr, rel, flat_block, &no_block);
      if (flat_block && !Pinv.has_block()) block_failed_at = rel;
      if (flat_block && o.verbose)
        LOG(INFO) << "rtr flat block: "
                  << (!Pinv.has_block() ? std::string("none (") + no_block + ")"
                                        : std::to_string(Pinv.block_pairs.size()) + " rotations");
    }
    fresh = false;
    // Superlinear: ||r|| <= ||r_0|| min(kappa, rel^theta); but never more accurate than
    // the outer tolerance needs (after the step the gradient is about the residual).
    const double target =
        std::min(tr.kappa, std::max(std::pow(rel, tr.theta), 0.5 * o.gradient_tolerance / rel));
    const InnerResult inner = TruncatedCg(model, Pinv, radius, target, max_inner);
    out.inner_iterations += inner.iterations;

    const double model_decrease =
        -(Dot(model.gradient(), inner.eta) + 0.5 * Dot(inner.Heta, inner.eta));
    X = model.point();
    manifold.SkewCoordinates(inner.eta, d.data());
    manifold.Plus(X.data(), d.data(), Y.data());
    const Eigen::MatrixXd candidate = Y;
    const double f_new = model.Value(candidate);
    const double rho = (f - f_new + rho_reg) / (std::max(model_decrease, 0.0) + rho_reg);
    const double step = inner.eta.norm();
    if (rho < 0.25) {
      radius /= 4.0;
    } else if (rho > 0.75 && inner.boundary) {
      radius = std::min(2.0 * radius, max_radius);
    }
    const bool accept = rho > tr.acceptance && f_new <= f + rho_reg;
    if (o.verbose)
      LOG(INFO) << "rtr iteration " << it << " f " << f << " |grad| " << model.gradient_norm()
                << " rho " << rho << " radius " << radius << " step " << step << " inner "
                << inner.iterations << (accept ? " accepted" : " rejected");
    if (accept) {
      f = model.SetPoint(candidate);
      fresh = true;
      record();
    }
    // No step the model trusts is larger than the rounding of C itself: stop.
    if (!accept && radius <= o.parameter_tolerance * std::sqrt(double(k))) {
      out.termination = Termination::kStepTolerance;
      break;
    }
    // (An accepted point that meets the gradient test is reported as such, above.)
    if (accept && step <= o.parameter_tolerance * std::sqrt(double(k)) &&
        relative(model.gradient_norm()) > o.gradient_tolerance) {
      out.termination = Termination::kStepTolerance;
      break;
    }
  }
  out.C = model.point();
  out.iterations = it;
  out.gradient_norm = relative(model.gradient_norm());
  out.hessian_products = model.hessian_products();
  return out;
}

}  // namespace pcofm::internal
