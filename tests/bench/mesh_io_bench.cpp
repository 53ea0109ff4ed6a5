// Loading, inspecting, cleaning and saving benchmark meshes.
//   cmake -S . -B build -DPCOFM_BUILD_BENCHMARKS=ON && cmake --build build -j2
//   build/bin/mesh_io_bench
// Meshes come from $PCOFM_DATA_DIR (default /work/shared/data); absent data is
// reported as a skipped benchmark. Temporary copies go to $TMPDIR (or /tmp) and
// are removed at exit.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "pcofm/mesh/mesh_io.h"
#include "pcofm/mesh/mesh_validation.h"

namespace {

const std::string kMichael = "tosca/michael0.off.xz";  // 52,565 vertices
const std::string kGorilla = "tosca/gorilla1.off.xz";  // 1,328 isolated vertices, 38 components

std::string DataFile(const std::string& name) {
  const char* env = std::getenv("PCOFM_DATA_DIR");
  return std::string(env ? env : "/work/shared/data") + "/" + name;
}

bool Exists(const std::string& path) { return std::ifstream(path).good(); }

std::vector<std::string>& Temporaries() {
  static std::vector<std::string> files;
  return files;
}

std::string TempPath(const std::string& suffix) {
  const char* dir = std::getenv("TMPDIR");
  const std::string path =
      std::string(dir ? dir : "/tmp") + "/pcofm_bench_" + std::to_string(::getpid()) + "_" + suffix;
  if (Temporaries().empty())
    std::atexit([] {
      for (const auto& f : Temporaries()) std::remove(f.c_str());
    });
  Temporaries().push_back(path);
  return path;
}

void Load(benchmark::State& state, const std::string& path) {
  pcofm::Mesh m;
  for (auto _ : state) {
    m = pcofm::LoadMesh(path);
    benchmark::DoNotOptimize(m.V.data());
  }
  state.counters["vertices"] = m.num_vertices();
}

// michael0.off.xz as distributed: xz decompression in memory + OFF parsing.
void BM_LoadOffXz(benchmark::State& state) {
  const std::string xz = DataFile(kMichael);
  if (!Exists(xz)) return state.SkipWithError("no benchmark data");
  Load(state, xz);
}
BENCHMARK(BM_LoadOffXz)->Unit(benchmark::kMillisecond);

// The same file decompressed by the xz tool: OFF parsing alone.
void BM_LoadOff(benchmark::State& state) {
  const std::string xz = DataFile(kMichael);
  if (!Exists(xz)) return state.SkipWithError("no benchmark data");
  static const std::string off = TempPath("michael0.off");
  if (!Exists(off) && std::system(("xz -dc '" + xz + "' > '" + off + "'").c_str()) != 0)
    return state.SkipWithError("the xz tool failed");
  Load(state, off);
}
BENCHMARK(BM_LoadOff)->Unit(benchmark::kMillisecond);

void BM_LoadPlyBinary(benchmark::State& state) {
  const std::string xz = DataFile(kMichael);
  if (!Exists(xz)) return state.SkipWithError("no benchmark data");
  static const std::string ply = TempPath("michael0.ply");
  if (!Exists(ply)) {
    pcofm::SaveOptions o;
    o.binary = true;
    pcofm::SaveMesh(ply, pcofm::LoadMesh(xz), Eigen::MatrixXd(), o);
  }
  Load(state, ply);
}
BENCHMARK(BM_LoadPlyBinary)->Unit(benchmark::kMillisecond);

void BM_InspectMesh(benchmark::State& state) {
  const std::string xz = DataFile(kMichael);
  if (!Exists(xz)) return state.SkipWithError("no benchmark data");
  const pcofm::Mesh m = pcofm::LoadMesh(xz);
  for (auto _ : state) benchmark::DoNotOptimize(pcofm::InspectMesh(m).num_edges);
}
BENCHMARK(BM_InspectMesh)->Unit(benchmark::kMillisecond);

void BM_CleanGorilla(benchmark::State& state) {
  const std::string xz = DataFile(kGorilla);
  if (!Exists(xz)) return state.SkipWithError("no benchmark data");
  const pcofm::Mesh m = pcofm::LoadMesh(xz);
  for (auto _ : state) benchmark::DoNotOptimize(pcofm::CleanMesh(m, xz).mesh.V.data());
}
BENCHMARK(BM_CleanGorilla)->Unit(benchmark::kMillisecond);

void BM_Save(benchmark::State& state, const char* ext, bool binary) {
  const std::string xz = DataFile(kMichael);
  if (!Exists(xz)) return state.SkipWithError("no benchmark data");
  const pcofm::Mesh m = pcofm::LoadMesh(xz);
  const std::string path = TempPath(std::string("save.") + ext);
  pcofm::SaveOptions o;
  o.binary = binary;
  for (auto _ : state) pcofm::SaveMesh(path, m, Eigen::MatrixXd(), o);
}
BENCHMARK_CAPTURE(BM_Save, off, "off", false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Save, ply_binary, "ply", true)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
