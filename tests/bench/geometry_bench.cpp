// The geometry core on TOSCA michael0 (52,565 vertices, 105,032 faces).
//   cmake -S . -B build -DPCOFM_BUILD_BENCHMARKS=ON && cmake --build build -j2
//   build/bin/geometry_bench --benchmark_enable_random_interleaving=true
// (random interleaving spreads the repetitions of every benchmark over the whole
// run, so the medians compare like with like on a shared machine.) Wall-clock
// times; each benchmark runs 5 repetitions of one iteration and reports
// mean / median / stddev. Filter with --benchmark_filter=Eigenbasis etc.
// The mesh comes from $PCOFM_DATA_DIR (default /work/shared/data); without it
// every benchmark is reported as skipped.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "pcofm/geometry/agd.h"
#include "pcofm/geometry/descriptors.h"
#include "pcofm/geometry/eigenbasis.h"
#include "pcofm/geometry/geodesics.h"
#include "pcofm/geometry/laplacian.h"
#include "pcofm/geometry/sdf.h"
#include "pcofm/mesh/mesh_io.h"

namespace {

using pcofm::Mesh;

const Mesh* Michael() {
  static const std::unique_ptr<Mesh> mesh = []() -> std::unique_ptr<Mesh> {
    const char* env = std::getenv("PCOFM_DATA_DIR");
    const std::string path =
        std::string(env ? env : "/work/shared/data") + "/tosca/michael0.off.xz";
    if (!std::ifstream(path).good()) return nullptr;
    return std::make_unique<Mesh>(pcofm::LoadMesh(path));
  }();
  return mesh.get();
}

struct Operators {
  Eigen::SparseMatrix<double> W;
  Eigen::VectorXd M;
};
const Operators& MichaelOperators() {
  static const Operators ops{pcofm::CotangentStiffness(Michael()->V, Michael()->F),
                             pcofm::LumpedMass(Michael()->V, Michael()->F)};
  return ops;
}

const pcofm::Eigenbasis& MichaelBasis() {
  static const pcofm::Eigenbasis basis =
      pcofm::ComputeEigenbasis(MichaelOperators().W, MichaelOperators().M);
  return basis;
}

// 200 sources spread over the mesh (farthest-point samples).
const std::vector<int>& Sources200() {
  static const std::vector<int> s = [] {
    pcofm::FarthestPointOptions o;
    o.count = 200;
    return pcofm::FarthestPointSampling(Michael()->V, Michael()->F, o);
  }();
  return s;
}

#define REQUIRE_DATA(state)                                \
  if (Michael() == nullptr) {                              \
    (state).SkipWithError("no benchmark data (michael0)"); \
    return;                                                \
  }

void Configure(benchmark::internal::Benchmark* b) {
  b->Iterations(1)->Repetitions(5)->ReportAggregatesOnly(true)->UseRealTime()->Unit(
      benchmark::kMillisecond);
}

// ---------------------------------------------------------------------------
// Laplacian and eigenbasis.

void BM_Laplacian(benchmark::State& state) {
  REQUIRE_DATA(state);
  for (auto _ : state) {
    auto W = pcofm::CotangentStiffness(Michael()->V, Michael()->F);
    auto M = pcofm::LumpedMass(Michael()->V, Michael()->F);
    benchmark::DoNotOptimize(W.valuePtr());
    benchmark::DoNotOptimize(M.data());
  }
}
BENCHMARK(BM_Laplacian)->Apply(Configure);

// Args: solver (0 CHOLMOD, 1 SimplicialLDLT, 2 Spectra's SparseLU), ncv (0 = auto,
// 2k+1), normalization (0 lumped mass, 1 none), check_multiplicity.
void BM_Eigenbasis(benchmark::State& state) {
  REQUIRE_DATA(state);
  pcofm::EigenbasisOptions o;
  o.k = 100;
  o.method = pcofm::EigenbasisMethod::kExact;  // eigenbasis_bench compares coarse-to-fine
  o.solver = static_cast<pcofm::ShiftInvertSolver>(state.range(0));
  o.ncv = static_cast<int>(state.range(1));
  o.normalization = static_cast<pcofm::LaplacianNormalization>(state.range(2));
  o.check_multiplicity = state.range(3) != 0;
  pcofm::Eigenbasis b;
  for (auto _ : state) {
    b = pcofm::ComputeEigenbasis(MichaelOperators().W, MichaelOperators().M, o);
    benchmark::DoNotOptimize(b.eigenvectors.data());
  }
  state.counters["ncv"] = b.ncv;
  state.counters["restarts"] = b.iterations;
  state.counters["ops"] = b.operations;
  state.counters["merged"] = b.merged;
  state.counters["lambda_99"] = b.eigenvalues(99);
}
BENCHMARK(BM_Eigenbasis)
    ->ArgNames({"solver", "ncv", "norm", "check"})
    ->Args({2, 201, 0, 0})  // the reference: Spectra's SymShiftInvert (SparseLU), ncv = 2k + 1
    ->Args({2, 0, 0, 0})    // the reference with our ncv (2.5k)
    ->Args({1, 0, 0, 1})    // the default: SimplicialLDLT, ncv = 2.5k, multiplicity check
    ->Args({1, 0, 0, 0})
    ->Args({0, 0, 0, 1})  // CHOLMOD supernodal
    ->Args({1, 150, 0, 1})
    ->Args({1, 201, 0, 1})
    ->Args({1, 300, 0, 1})
    ->Args({2, 201, 1, 0})  // W phi = lambda phi: reference and default
    ->Args({1, 0, 1, 1})
    ->Apply(Configure);

// ---------------------------------------------------------------------------
// Descriptors.

void BM_Hks(benchmark::State& state) {
  REQUIRE_DATA(state);
  const auto& basis = MichaelBasis();
  for (auto _ : state) benchmark::DoNotOptimize(pcofm::HeatKernelSignature(basis).data());
}
BENCHMARK(BM_Hks)->Apply(Configure);

void BM_Wks(benchmark::State& state) {
  REQUIRE_DATA(state);
  const auto& basis = MichaelBasis();
  for (auto _ : state) benchmark::DoNotOptimize(pcofm::WaveKernelSignature(basis).data());
}
BENCHMARK(BM_Wks)->Apply(Configure);

// Args: max_samples (0 = every face, CGAL::sdf_values), num_rays.
void BM_Sdf(benchmark::State& state) {
  REQUIRE_DATA(state);
  pcofm::SdfOptions o;
  o.max_samples = static_cast<int>(state.range(0));
  o.num_rays = static_cast<int>(state.range(1));
  for (auto _ : state)
    benchmark::DoNotOptimize(pcofm::ShapeDiameterFunction(Michael()->V, Michael()->F, o).data());
}
BENCHMARK(BM_Sdf)
    ->ArgNames({"samples", "rays"})
    ->Args({0, 25})      // CGAL's defaults on every face
    ->Args({16000, 10})  // the default
    ->Args({8000, 10})
    ->Args({16000, 5})
    ->Apply(Configure);

// The stage the pipeline runs: HKS + WKS + SDF with the defaults (basis given).
void BM_HksWksSdf(benchmark::State& state) {
  REQUIRE_DATA(state);
  const auto& basis = MichaelBasis();
  for (auto _ : state) {
    benchmark::DoNotOptimize(pcofm::HeatKernelSignature(basis).data());
    benchmark::DoNotOptimize(pcofm::WaveKernelSignature(basis).data());
    benchmark::DoNotOptimize(pcofm::ShapeDiameterFunction(Michael()->V, Michael()->F).data());
  }
}
BENCHMARK(BM_HksWksSdf)->Apply(Configure);

// ---------------------------------------------------------------------------
// Geodesics.

void BM_Dijkstra(benchmark::State& state) {
  REQUIRE_DATA(state);
  for (auto _ : state)
    benchmark::DoNotOptimize(pcofm::DijkstraDistances(Michael()->V, Michael()->F, {0}).data());
}
BENCHMARK(BM_Dijkstra)->Apply(Configure);

// Args: intrinsic_delaunay, backend (0 pcofm, 1 CGAL).
void BM_HeatGeodesicsConstruct(benchmark::State& state) {
  REQUIRE_DATA(state);
  pcofm::HeatGeodesicsOptions o;
  o.intrinsic_delaunay = state.range(0) != 0;
  o.backend = static_cast<pcofm::HeatBackend>(state.range(1));
  int flips = 0;
  for (auto _ : state) {
    pcofm::HeatGeodesics h(Michael()->V, Michael()->F, o);
    flips = h.num_flips();
    benchmark::DoNotOptimize(&h);
  }
  state.counters["flips"] = flips;
}
BENCHMARK(BM_HeatGeodesicsConstruct)
    ->ArgNames({"idt", "cgal"})
    ->Args({1, 0})
    ->Args({0, 0})
    ->Args({1, 1})
    ->Args({0, 1})
    ->Apply(Configure);

// DistanceMatrix for 200 sources on a constructed solver. Args as above; the CGAL
// backend solves the sources one by one.
void BM_HeatDistanceMatrix200(benchmark::State& state) {
  REQUIRE_DATA(state);
  pcofm::HeatGeodesicsOptions o;
  o.intrinsic_delaunay = state.range(0) != 0;
  o.backend = static_cast<pcofm::HeatBackend>(state.range(1));
  const pcofm::HeatGeodesics h(Michael()->V, Michael()->F, o);
  for (auto _ : state) benchmark::DoNotOptimize(h.DistanceMatrix(Sources200()).data());
}
BENCHMARK(BM_HeatDistanceMatrix200)
    ->ArgNames({"idt", "cgal"})
    ->Args({1, 0})
    ->Args({1, 1})
    ->Apply(Configure);

void BM_ExactGeodesicOneSource(benchmark::State& state) {
  REQUIRE_DATA(state);
  for (auto _ : state)
    benchmark::DoNotOptimize(pcofm::ExactGeodesicDistances(Michael()->V, Michael()->F, {0}).data());
}
BENCHMARK(BM_ExactGeodesicOneSource)
    ->Iterations(1)
    ->Repetitions(3)
    ->ReportAggregatesOnly(true)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

// AGD from 150 farthest-point sources. Arg: method (0 Dijkstra, 1 heat).
void BM_Agd(benchmark::State& state) {
  REQUIRE_DATA(state);
  pcofm::AgdOptions o;
  o.method = static_cast<pcofm::GeodesicMethod>(state.range(0));
  for (auto _ : state)
    benchmark::DoNotOptimize(
        pcofm::AverageGeodesicDistance(Michael()->V, Michael()->F, o).agd.data());
}
BENCHMARK(BM_Agd)->ArgName("method")->Arg(0)->Arg(1)->Apply(Configure);

}  // namespace

BENCHMARK_MAIN();
