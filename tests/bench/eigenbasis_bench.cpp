// The exact eigenbasis (shift-invert Lanczos) against the coarse-to-fine one
// (geometry/coarse_to_fine_eigenbasis.h), k = 100, on TOSCA and SCAPE meshes:
//   build/bin/eigenbasis_bench --benchmark_enable_random_interleaving=true
//   PCOFM_EIGEN_MESHES=tosca/michael0,scape/mesh000 build/bin/eigenbasis_bench
// Per mesh: wall time of each method (one solve per repetition), and for the
// approximate one, against the exact basis of the same mesh:
//   eig_err     max_i |theta_i - lambda_i| / lambda_i, i >= 1
//   eig_err50   the same over i < 50
//   angle10/50/100  the largest principal angle (degrees) between the spans of
//               the first 10 / 50 / 100 functions, in the mass inner product
//   residual    the largest relative residual the solver reports
// Data from $PCOFM_DATA_DIR (default /work/shared/data).
#include <benchmark/benchmark.h>

#include <Eigen/SVD>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "pcofm/geometry/coarse_to_fine_eigenbasis.h"
#include "pcofm/geometry/eigenbasis.h"
#include "pcofm/geometry/laplacian.h"
#include "pcofm/mesh/mesh_io.h"
#include "pcofm/mesh/mesh_validation.h"

namespace {

using SpMat = Eigen::SparseMatrix<double>;

struct Problem {
  SpMat W;
  Eigen::VectorXd M;
  pcofm::Eigenbasis exact;  // computed on first use
  bool has_exact = false;
};

std::vector<std::string> MeshNames() {
  const char* env = std::getenv("PCOFM_EIGEN_MESHES");
  std::stringstream list(env ? env : "tosca/michael0,tosca/cat0,tosca/horse0,scape/mesh000");
  std::vector<std::string> names;
  for (std::string name; std::getline(list, name, ',');) names.push_back(name);
  return names;
}

Problem* GetProblem(int index) {
  static std::map<int, std::unique_ptr<Problem>> cache;
  auto& slot = cache[index];
  if (slot) return slot.get();
  const char* env = std::getenv("PCOFM_DATA_DIR");
  const std::string path =
      std::string(env ? env : "/work/shared/data") + "/" + MeshNames()[index] + ".off.xz";
  if (!std::ifstream(path).good()) return nullptr;
  const pcofm::Mesh mesh = pcofm::CleanMesh(pcofm::LoadMesh(path), path).mesh;
  slot = std::make_unique<Problem>();
  slot->W = pcofm::CotangentStiffness(mesh.V, mesh.F);
  slot->M = pcofm::LumpedMass(mesh.V, mesh.F);
  return slot.get();
}

double LargestAngleDegrees(const pcofm::Eigenbasis& a, const pcofm::Eigenbasis& b, int j) {
  const Eigen::MatrixXd S = a.eigenvectors.leftCols(j).transpose() *
                            (a.weights.asDiagonal() * b.eigenvectors.leftCols(j));
  const double smallest = Eigen::JacobiSVD<Eigen::MatrixXd>(S).singularValues().minCoeff();
  return std::acos(std::min(1.0, smallest)) * 180.0 / M_PI;
}

void BM_Eigenbasis(benchmark::State& state) {
  const int index = static_cast<int>(state.range(0));
  const bool approximate = state.range(1) != 0;
  Problem* p = GetProblem(index);
  if (!p) return state.SkipWithError("no benchmark data");
  state.SetLabel(MeshNames()[index] + (approximate ? " coarse-to-fine" : " exact"));
  pcofm::EigenbasisOptions o;
  o.k = 100;
  o.method = approximate ? pcofm::EigenbasisMethod::kCoarseToFine : pcofm::EigenbasisMethod::kExact;
  if (const char* t = std::getenv("PCOFM_C2F_TOLERANCE")) o.coarse_to_fine.tolerance = std::atof(t);
  if (const char* t = std::getenv("PCOFM_C2F_EXTRA")) o.coarse_to_fine.extra = std::atoi(t);
  if (const char* t = std::getenv("PCOFM_C2F_RATIO")) o.coarse_to_fine.ratio = std::atof(t);
  if (const char* t = std::getenv("PCOFM_C2F_ITERATIONS"))
    o.coarse_to_fine.max_iterations = std::atoi(t);
  pcofm::Eigenbasis basis;
  for (auto _ : state) basis = pcofm::ComputeEigenbasis(p->W, p->M, o);
  if (!approximate) {
    p->exact = basis;
    p->has_exact = true;
    return;
  }
  if (!p->has_exact) {
    o.method = pcofm::EigenbasisMethod::kExact;
    p->exact = pcofm::ComputeEigenbasis(p->W, p->M, o);
    p->has_exact = true;
  }
  const pcofm::Eigenbasis& e = p->exact;
  double err = 0, err50 = 0;
  for (int i = 1; i < o.k; ++i) {
    const double rel = std::abs(basis.eigenvalues(i) - e.eigenvalues(i)) / e.eigenvalues(i);
    err = std::max(err, rel);
    if (i < 50) err50 = std::max(err50, rel);
  }
  state.counters["eig_err"] = err;
  state.counters["eig_err50"] = err50;
  state.counters["angle10"] = LargestAngleDegrees(e, basis, 10);
  state.counters["angle50"] = LargestAngleDegrees(e, basis, 50);
  state.counters["angle100"] = LargestAngleDegrees(e, basis, 100);
  state.counters["residual"] = basis.max_residual;
  state.counters["coarse"] = basis.coarse_size;
  state.counters["iterations"] = basis.iterations;
}

void Args(benchmark::internal::Benchmark* b) {
  for (int i = 0; i < static_cast<int>(MeshNames().size()); ++i)
    for (int a = 0; a <= 1; ++a) b->Args({i, a});
}
BENCHMARK(BM_Eigenbasis)
    ->Apply(Args)
    ->Iterations(1)
    ->Repetitions(3)
    ->ReportAggregatesOnly(true)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace

#ifdef PCOFM_HAVE_OPENBLAS
extern "C" void openblas_set_num_threads(int);
#endif

int main(int argc, char** argv) {
#ifdef PCOFM_HAVE_OPENBLAS
  openblas_set_num_threads(1);  // as the CLI (app/main.cpp)
#endif
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
