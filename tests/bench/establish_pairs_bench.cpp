// EstablishPairs (Algorithm 1, step 1.2) on invariant sets of growing size: the branch
// and bound against the enumeration of every map, on the invariant sets of generated
// shapes (no benchmark data needed).
//   build/tests/bench/establish_pairs_bench
// Octopus and insect: num_samples FPS samples climbed and pruned (ExtractInvariantSet),
// so the set's size is whatever survives; the label says how many samples were drawn.
#include <benchmark/benchmark.h>

#include <cmath>
#include <map>
#include <memory>
#include <random>
#include <string>

#include "pcofm/symmetry/detector.h"
#include "pcofm/symmetry/establish_pairs.h"
#include "pcofm/symmetry/pipeline.h"
#include "pcofm/tools/shapes.h"

namespace {

struct Fixture {
  std::unique_ptr<pcofm::PreparedShape> shape;
  std::unique_ptr<pcofm::SymmetryDetector> detector;
};

// One prepared shape per (kind, samples), made once.
pcofm::SymmetryDetector& Detector(const std::string& kind, int samples) {
  static std::map<std::pair<std::string, int>, Fixture> cache;
  Fixture& f = cache[{kind, samples}];
  if (!f.detector) {
    pcofm::ShapeOptions so;
    so.target_vertices = 4000;
    const pcofm::GeneratedShape g =
        kind == "octopus" ? pcofm::MakeMirrorOctopus(so) : pcofm::MakeMirrorInsect(so);
    pcofm::DetectOptions o;
    o.invariant_set.num_samples = samples;
    f.shape = std::make_unique<pcofm::PreparedShape>(pcofm::PrepareShape(g.mesh, o));
    f.detector = std::make_unique<pcofm::SymmetryDetector>(*f.shape, o);
  }
  return *f.detector;
}

void EstablishPairs(benchmark::State& state, const std::string& kind, pcofm::MapSearchMethod m) {
  const int samples = static_cast<int>(state.range(0));
  pcofm::SymmetryDetector& base = Detector(kind, samples);
  pcofm::DetectOptions o = base.options();
  o.pairs.search = m;
  const pcofm::SymmetryDetector d = base.WithOptions(o);
  pcofm::SymmetricPairs p;
  for (auto _ : state) benchmark::DoNotOptimize(p = d.EstablishPairs());
  state.counters["points"] = static_cast<double>(d.invariant_set().points.size());
  state.counters["pairs"] = static_cast<double>(p.pairs.size());
  state.counters["nodes"] = static_cast<double>(p.search_nodes);
  state.counters["maps_scored"] = static_cast<double>(p.maps_scored);
}

void BM_OctopusBranchAndBound(benchmark::State& s) {
  EstablishPairs(s, "octopus", pcofm::MapSearchMethod::kBranchAndBound);
}
void BM_InsectBranchAndBound(benchmark::State& s) {
  EstablishPairs(s, "insect", pcofm::MapSearchMethod::kBranchAndBound);
}
void BM_OctopusEnumerate(benchmark::State& s) {
  EstablishPairs(s, "octopus", pcofm::MapSearchMethod::kEnumerate);
}
void BM_InsectEnumerate(benchmark::State& s) {
  EstablishPairs(s, "insect", pcofm::MapSearchMethod::kEnumerate);
}
// n mirrored points: n/2 pairs (x, y, z) and (-x, y, z) with x >= 0.2 in a unit cube
// (Euclidean distances plus noise 0.003 for geodesics, the pairs' descriptors equal):
// a set with many near-isometries, since random points in a cube lie close together.
void BM_MirroredPoints(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0)), pairs = n / 2;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::normal_distribution<double> e(0.0, 0.003);
  Eigen::MatrixXd P(n, 3), D(n, 4);
  for (int p = 0; p < pairs; ++p) {
    const Eigen::RowVector3d x(0.2 + 0.8 * std::abs(u(rng)), u(rng), u(rng));
    const Eigen::RowVector4d d(1 + u(rng), 1 + u(rng), 1 + u(rng), 1 + u(rng));
    P.row(2 * p) = x;
    P.row(2 * p + 1) = Eigen::RowVector3d(-x(0), x(1), x(2));
    D.row(2 * p) = D.row(2 * p + 1) = d;
  }
  for (int q = 2 * pairs; q < n; ++q) {
    P.row(q) = Eigen::RowVector3d(0, u(rng), u(rng));
    D.row(q) = Eigen::RowVector4d(1 + u(rng), 1 + u(rng), 1 + u(rng), 1 + u(rng));
  }
  Eigen::MatrixXd G(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j <= i; ++j)
      G(i, j) = G(j, i) = i == j ? 0.0 : (P.row(i) - P.row(j)).norm() + e(rng);
  G /= G.maxCoeff();
  const Eigen::VectorXd agd = Eigen::VectorXd::Ones(n) + 0.1 * P.rowwise().norm();
  const Eigen::MatrixXd wks = D.array().square() + 0.5;
  std::vector<int> ids(n);
  for (int i = 0; i < n; ++i) ids[i] = i;
  pcofm::SymmetricPairs p;
  for (auto _ : state) benchmark::DoNotOptimize(p = pcofm::EstablishPairs(ids, G, agd, D, wks));
  state.counters["pairs"] = static_cast<double>(p.pairs.size());
  state.counters["nodes"] = static_cast<double>(p.search_nodes);
  state.counters["ambiguous"] = static_cast<double>(p.ambiguous.size());
}
BENCHMARK(BM_MirroredPoints)->Arg(12)->Arg(16)->Arg(24)->Arg(32)->Unit(benchmark::kMillisecond);

BENCHMARK(BM_OctopusBranchAndBound)
    ->Arg(9)
    ->Arg(16)
    ->Arg(24)
    ->Arg(32)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_InsectBranchAndBound)
    ->Arg(9)
    ->Arg(16)
    ->Arg(24)
    ->Arg(32)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OctopusEnumerate)->Arg(9)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_InsectEnumerate)->Arg(9)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
