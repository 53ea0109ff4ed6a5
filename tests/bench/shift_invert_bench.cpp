// Factorisation and single solve of W - sigma M (the eigensolver's shift-invert
// operator) on TOSCA michael0, for the three backends:
//   build/bin/shift_invert_bench --benchmark_enable_random_interleaving=true
// backend 0: CHOLMOD supernodal, 1: Eigen SimplicialLDLT (both through the
// library's internal SparseCholesky, as the eigensolver uses them), 2: Eigen
// SparseLU as Spectra's SymShiftInvert uses it. Main-thread CPU time is reported
// next to wall time. Data from $PCOFM_DATA_DIR (default /work/shared/data).
#include <benchmark/benchmark.h>

#include <Eigen/SparseLU>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <string>

#include "geometry/sparse_cholesky.h"  // internal (lib/src)
#include "pcofm/geometry/laplacian.h"
#include "pcofm/mesh/mesh_io.h"

namespace {

using SpMat = Eigen::SparseMatrix<double>;

const SpMat* Operator() {
  static const std::unique_ptr<SpMat> A = []() -> std::unique_ptr<SpMat> {
    const char* env = std::getenv("PCOFM_DATA_DIR");
    const std::string path =
        std::string(env ? env : "/work/shared/data") + "/tosca/michael0.off.xz";
    if (!std::ifstream(path).good()) return nullptr;
    const pcofm::Mesh m = pcofm::LoadMesh(path);
    const SpMat W = pcofm::CotangentStiffness(m.V, m.F);
    const Eigen::VectorXd M = pcofm::LumpedMass(m.V, m.F);
    const double sigma = -1e-3 / M.sum();  // the eigensolver's automatic shift
    SpMat B(M.size(), M.size());
    for (Eigen::Index i = 0; i < M.size(); ++i) B.insert(i, i) = M(i);
    return std::make_unique<SpMat>(W - sigma * B);
  }();
  return A.get();
}

void BM_Factorize(benchmark::State& state) {
  if (!Operator()) return state.SkipWithError("no benchmark data (michael0)");
  const int backend = static_cast<int>(state.range(0));
  for (auto _ : state) {
    if (backend == 2) {
      Eigen::SparseLU<SpMat> lu;
      lu.isSymmetric(true);
      lu.compute(*Operator());
      benchmark::DoNotOptimize(&lu);
    } else {
      pcofm::internal::SparseCholesky c(
          *Operator(), static_cast<pcofm::internal::CholeskyBackend>(backend), "bench");
      benchmark::DoNotOptimize(&c);
    }
  }
}
BENCHMARK(BM_Factorize)
    ->ArgName("backend")
    ->DenseRange(0, 2)
    ->Iterations(1)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

// 50 consecutive single-vector solves per iteration (as Lanczos makes them).
void BM_Solve50(benchmark::State& state) {
  if (!Operator()) return state.SkipWithError("no benchmark data (michael0)");
  const int backend = static_cast<int>(state.range(0));
  const Eigen::VectorXd b = Eigen::VectorXd::Ones(Operator()->rows());
  Eigen::VectorXd x(b.size());
  if (backend == 2) {
    Eigen::SparseLU<SpMat> lu;
    lu.isSymmetric(true);
    lu.compute(*Operator());
    for (auto _ : state)
      for (int r = 0; r < 50; ++r) x = lu.solve(b);
  } else {
    const pcofm::internal::SparseCholesky c(
        *Operator(), static_cast<pcofm::internal::CholeskyBackend>(backend), "bench");
    for (auto _ : state)
      for (int r = 0; r < 50; ++r) c.Solve(b.data(), x.data());
  }
  benchmark::DoNotOptimize(x.data());
}
BENCHMARK(BM_Solve50)
    ->ArgName("backend")
    ->DenseRange(0, 2)
    ->Iterations(1)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

// One solve with 128 right-hand sides (a block of the coarse-to-fine eigensolver),
// on the calling thread.
void BM_Solve128Block(benchmark::State& state) {
  if (!Operator()) return state.SkipWithError("no benchmark data (michael0)");
  const int backend = static_cast<int>(state.range(0));
  const Eigen::MatrixXd B = Eigen::MatrixXd::Random(Operator()->rows(), 128);
  Eigen::MatrixXd X;
  const pcofm::internal::SparseCholesky c(
      *Operator(), static_cast<pcofm::internal::CholeskyBackend>(backend), "bench");
  for (auto _ : state) X = c.Solve(B);
  benchmark::DoNotOptimize(X.data());
}
BENCHMARK(BM_Solve128Block)
    ->ArgName("backend")
    ->DenseRange(0, 1)
    ->Iterations(1)
    ->Repetitions(3)
    ->ReportAggregatesOnly(true)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
