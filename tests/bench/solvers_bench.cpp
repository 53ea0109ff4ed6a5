// Benchmarks of the Eq. 6 solvers and of the functional -> pointwise conversion.
//
//   cmake -S . -B build -DPCOFM_BUILD_BENCHMARKS=ON && cmake --build build -j2
//   build/bin/solvers_bench --benchmark_filter=Lbfgs|WenYin     (k = 100, q = 300)
//   build/bin/solvers_bench --benchmark_filter=TrustRegion      (time vs k)
//   build/bin/solvers_bench --benchmark_filter=Pointwise        (52,565 x 100)
//   build/bin/solvers_bench --benchmark_filter=SampledZoomOut   (Algorithm 1's refinement)
//
// The instance is synthetic and needs no data: a near-diagonal orthogonal C* with
// det = -1 (a reflection's functional map: +-1 on the diagonal, slightly rotated),
// eigenvalues growing linearly (Weyl's law for surfaces), descriptor coefficients
// decaying with frequency, B = C* A + noise, Laplacian commutativity with lambda = 0.1.
// Every run starts from the projected least-squares solution (DefaultStart), which is
// included in the timing, as in OptimizeMap. Counters report the objective and the
// iterations so that speed is never bought with accuracy.
//
// The pointwise benchmark uses a real Laplace-Beltrami basis with the structure of a
// surface: the 100 real spherical harmonics of degree <= 9 (the exact eigenfunctions
// of the round sphere) at 52,565 points, and the reflection z -> -z slightly perturbed.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include <Eigen/LU>
#include <Eigen/QR>

#include "pcofm/fmap/solvers.h"
#include "pcofm/fmap/zoomout.h"

namespace {

using namespace pcofm;

Eigen::MatrixXd Gaussian(int rows, int cols, std::mt19937& rng) {
  std::normal_distribution<double> normal;
  Eigen::MatrixXd M(rows, cols);
  for (int j = 0; j < cols; ++j)
    for (int i = 0; i < rows; ++i) M(i, j) = normal(rng);
  return M;
}

// diag(+-1) times a small rotation exp(S), ||S||_F = angle.
Eigen::MatrixXd NearDiagonalReflection(int k, double angle, std::mt19937& rng) {
  const OrthogonalGroupManifold m(k);
  Eigen::VectorXd d = Gaussian(m.TangentSize(), 1, rng);
  d *= angle / d.norm();
  Eigen::MatrixXd D = Eigen::MatrixXd::Identity(k, k);
  for (int i = 1; i < k; i += 3) D(i, i) = -1.0;
  if (D.determinant() > 0) D(0, 0) = -1.0;
  OrthogonalGroupManifold::RowMatrix X = D, Y(k, k);
  m.Plus(X.data(), d.data(), Y.data());
  return Y;
}

FunctionalMapProblem MakeProblem(int k, int q, unsigned seed = 1) {
  std::mt19937 rng(seed);
  const Eigen::MatrixXd C = NearDiagonalReflection(k, 0.3, rng);
  Eigen::MatrixXd A = Gaussian(k, q, rng);
  for (int i = 0; i < k; ++i) A.row(i) /= 1.0 + i / 10.0;
  const Eigen::MatrixXd B = C * A + 0.05 * Gaussian(k, q, rng);
  Eigen::VectorXd lambda(k);
  for (int i = 0; i < k; ++i) lambda(i) = 0.02 * i;
  FunctionalMapProblem p(k);
  p.AddDescriptorTerm("descriptors", A.leftCols(q - q / 10), B.leftCols(q - q / 10));
  p.AddRegionTerm("regions", A.rightCols(q / 10), B.rightCols(q / 10));
  p.AddLaplacianCommutativity("laplacian", lambda, 0.1);
  return p;
}

void RunSolver(benchmark::State& state, SolverType type) {
  const int k = static_cast<int>(state.range(0)), q = static_cast<int>(state.range(1));
  const FunctionalMapProblem p = MakeProblem(k, q);
  SolverOptions options;
  options.solver = type;
  SolverResult r;
  for (auto _ : state) {
    r = OptimizeMap(p, options);
    benchmark::DoNotOptimize(r.C.data());
  }
  state.counters["objective"] = r.objective;
  state.counters["iterations"] = r.iterations;
  state.counters["orth_error"] = r.orthogonality_error;
  state.counters["gradient"] = r.gradient_norm;
  state.counters["inner"] = r.inner_iterations;
  state.SetLabel(r.termination);
}

void BM_RiemannianTrustRegion(benchmark::State& s) {
  RunSolver(s, SolverType::kRiemannianTrustRegion);
}
void BM_CeresLbfgs(benchmark::State& s) { RunSolver(s, SolverType::kCeresLbfgs); }
void BM_WenYin(benchmark::State& s) { RunSolver(s, SolverType::kWenYin); }
void BM_LeastSquares(benchmark::State& s) { RunSolver(s, SolverType::kLeastSquares); }
void BM_CeresTrustRegion(benchmark::State& s) { RunSolver(s, SolverType::kCeresTrustRegion); }

BENCHMARK(BM_RiemannianTrustRegion)
    ->Args({100, 300})
    ->Args({50, 300})
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);
BENCHMARK(BM_CeresLbfgs)
    ->Args({100, 300})
    ->Args({50, 300})
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);
BENCHMARK(BM_WenYin)
    ->Args({100, 300})
    ->Args({50, 300})
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);
BENCHMARK(BM_LeastSquares)->Args({100, 300})->Unit(benchmark::kMillisecond);
// q = 3k columns, as at k = 100.
BENCHMARK(BM_CeresTrustRegion)
    ->Args({10, 30})
    ->Args({15, 45})
    ->Args({20, 60})
    ->Args({25, 75})
    ->Args({26, 78})
    ->Args({27, 81})
    ->Args({28, 84})
    ->Args({29, 87})
    ->Args({30, 90})
    ->Args({35, 105})
    ->Args({40, 120})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

void BM_BuildProblem(benchmark::State& state) {
  const int k = static_cast<int>(state.range(0)), q = static_cast<int>(state.range(1));
  for (auto _ : state) benchmark::DoNotOptimize(MakeProblem(k, q).quadratic_part().Q.data());
}
BENCHMARK(BM_BuildProblem)->Args({100, 300})->Unit(benchmark::kMillisecond);

// --- pointwise conversion --------------------------------------------------------

// Real spherical harmonics of degree <= L at unit vectors P (n x 3): n x (L + 1)^2,
// orthonormal on the sphere up to the 4 pi / n quadrature weight.
Eigen::MatrixXd SphericalHarmonics(const Eigen::MatrixXd& P, int L) {
  const Eigen::Index n = P.rows();
  Eigen::MatrixXd Y(n, (L + 1) * (L + 1));
  for (Eigen::Index v = 0; v < n; ++v) {
    const double theta = std::acos(std::clamp(P(v, 2), -1.0, 1.0));
    const double phi = std::atan2(P(v, 1), P(v, 0));
    int c = 0;
    for (int l = 0; l <= L; ++l) {
      for (int m = -l; m <= l; ++m) {
        const double s = std::sph_legendre(l, std::abs(m), theta);
        Y(v, c++) = m == 0  ? s
                    : m > 0 ? std::sqrt(2.0) * s * std::cos(m * phi)
                            : std::sqrt(2.0) * s * std::sin(-m * phi);
      }
    }
  }
  return Y * std::sqrt(4.0 * M_PI / static_cast<double>(n));
}

struct SphereBasis {
  Eigen::MatrixXd Phi;  // 52,565 x 100
  Eigen::MatrixXd C;    // the z-reflection's map (diagonal +-1), slightly rotated
};

const SphereBasis& Sphere() {
  static const SphereBasis s = [] {
    std::mt19937 rng(5);
    Eigen::MatrixXd P = Gaussian(52565, 3, rng);
    P.rowwise().normalize();
    SphereBasis out;
    out.Phi = SphericalHarmonics(P, 9);
    // Y_lm(x, y, -z) = (-1)^(l + m) Y_lm(x, y, z).
    const int k = static_cast<int>(out.Phi.cols());
    Eigen::VectorXd parity(k);
    int c = 0;
    for (int l = 0; l <= 9; ++l)
      for (int m = -l; m <= l; ++m) parity(c++) = ((l + m) % 2 == 0) ? 1.0 : -1.0;
    const OrthogonalGroupManifold man(k);
    Eigen::VectorXd d = Gaussian(man.TangentSize(), 1, rng);
    d *= 0.1 / d.norm();
    OrthogonalGroupManifold::RowMatrix X = Eigen::MatrixXd(parity.asDiagonal()), Y(k, k);
    man.Plus(X.data(), d.data(), Y.data());
    out.C = Y;
    return out;
  }();
  return s;
}

void RunPointwise(benchmark::State& state, NearestNeighborMethod method) {
  const SphereBasis& s = Sphere();
  PointwiseMapOptions o;
  o.method = method;
  o.num_threads = static_cast<int>(state.range(0));
  if (method == NearestNeighborMethod::kKdTreeReranked)
    o.kdtree_dims = static_cast<int>(state.range(1));
  std::vector<int> T;
  for (auto _ : state) {
    T = FunctionalToPointwise(s.C, s.Phi, o);
    benchmark::DoNotOptimize(T.data());
  }
}

void BM_PointwiseKdTree(benchmark::State& s) { RunPointwise(s, NearestNeighborMethod::kKdTree); }
void BM_PointwiseReranked(benchmark::State& s) {
  RunPointwise(s, NearestNeighborMethod::kKdTreeReranked);
}
void BM_PointwiseBruteForce(benchmark::State& s) {
  RunPointwise(s, NearestNeighborMethod::kBruteForce);
}
BENCHMARK(BM_PointwiseKdTree)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_PointwiseReranked)
    ->Args({1, 8})
    ->Args({1, 16})
    ->Args({1, 32})
    ->Args({2, 16})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);
BENCHMARK(BM_PointwiseBruteForce)->Arg(2)->Unit(benchmark::kMillisecond)->Iterations(1);

// The pipeline's refinement of C2 (SampledZoomOut with the detector's defaults: 2000
// samples, from the leading 10 x 10 block to k = 100 in steps of 5), on the sphere's
// basis; the argument is the thread count.
void BM_SampledZoomOut(benchmark::State& state) {
  const SphereBasis& s = Sphere();
  Eigenbasis basis;
  basis.eigenvectors = s.Phi;
  basis.eigenvalues = Eigen::VectorXd::LinSpaced(s.Phi.cols(), 0.0, 1.0);
  SampledZoomOutOptions o;
  o.num_samples = 2000;
  o.step = 5;
  o.num_threads = static_cast<int>(state.range(0));
  Eigen::MatrixXd C;
  for (auto _ : state) {
    C = SampledZoomOut(s.C.topLeftCorner(10, 10), basis, 100, o);
    benchmark::DoNotOptimize(C.data());
  }
  state.counters["distance_to_truth"] = (C - s.C).norm();
}
BENCHMARK(BM_SampledZoomOut)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
