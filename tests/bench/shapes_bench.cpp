// Generation time of the project's own shapes (no benchmark data needed).
//   build/tests/bench/shapes_bench --benchmark_filter=Animal
#include <benchmark/benchmark.h>

#include "pcofm/tools/bend.h"
#include "pcofm/tools/shapes.h"

namespace {

void BM_MirrorAnimal(benchmark::State& state) {
  pcofm::AnimalOptions o;
  o.target_vertices = static_cast<int>(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(pcofm::MakeMirrorAnimal(o));
}
BENCHMARK(BM_MirrorAnimal)->Arg(1500)->Arg(6000)->Arg(25000)->Unit(benchmark::kMillisecond);

void BM_MirrorHumanoid(benchmark::State& state) {
  pcofm::ShapeOptions o;
  o.target_vertices = static_cast<int>(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(pcofm::MakeMirrorHumanoid(o));
}
BENCHMARK(BM_MirrorHumanoid)->Arg(1500)->Arg(6000)->Arg(25000)->Unit(benchmark::kMillisecond);

void BM_BendNearIsometric(benchmark::State& state) {
  pcofm::AnimalOptions o;
  o.target_vertices = 6000;
  const pcofm::GeneratedShape shape = pcofm::MakeMirrorAnimal(o);
  pcofm::Bend leg, tail;
  leg.limb = "front_left_leg";
  leg.angle = 0.5;
  tail.limb = "tail";
  tail.angle = 0.8;
  for (auto _ : state) benchmark::DoNotOptimize(pcofm::BendNearIsometric(shape, {leg, tail}));
}
BENCHMARK(BM_BendNearIsometric)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
