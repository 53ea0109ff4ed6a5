// EstablishPairs (Algorithm 1, step 1.2) on invariant sets of growing size: the branch
// and bound against the enumeration of every map, on the invariant sets of generated
// shapes (no benchmark data needed).
//   build/tests/bench/establish_pairs_bench
// Octopus and insect: num_samples FPS samples climbed and pruned (ExtractInvariantSet),
// so the set's size is whatever survives; the label says how many samples were drawn.
#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <string>

#include "pcofm/symmetry/detector.h"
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
