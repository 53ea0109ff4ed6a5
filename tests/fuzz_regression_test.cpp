// Replays the fuzz corpora kept under tests/data/fuzz/<target>/ (seeds written
// by tests/fuzz/make_seeds.py and the inputs that once crashed a fuzzer) through
// the same bodies the libFuzzer targets run (tests/fuzz/fuzz_targets.h), so a
// regression fails a normal ctest without clang or libFuzzer.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "fuzz/fuzz_targets.h"
#include "support/mesh_fixtures.h"

namespace pcofm {
namespace {

namespace fs = std::filesystem;

std::vector<fs::path> Inputs(const std::string& target) {
  std::vector<fs::path> files;
  const fs::path dir = fs::path(PCOFM_TEST_DATA_DIR) / "fuzz" / target;
  if (fs::is_directory(dir))
    for (const auto& e : fs::directory_iterator(dir))
      if (e.is_regular_file()) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

template <typename Body>
void Replay(const std::string& target, Body body) {
  const std::vector<fs::path> files = Inputs(target);
  ASSERT_FALSE(files.empty()) << "no inputs under tests/data/fuzz/" << target;
  for (const auto& f : files) {
    // Printed first: a broken invariant aborts the process.
    std::fprintf(stderr, "%s: %s\n", target.c_str(), f.filename().c_str());
    const std::string bytes = testing::ReadFile(f.string());
    body(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
  }
}

void Mesh(MeshFormat format, const std::uint8_t* data, size_t size) {
  fuzz::FuzzMeshInput(format, data, size);
}

TEST(FuzzRegression, MeshDispatch) {
  Replay("mesh_fuzzer", [](auto d, auto n) { Mesh(MeshFormat::kAuto, d, n); });
}
TEST(FuzzRegression, Off) {
  Replay("off_fuzzer", [](auto d, auto n) { Mesh(MeshFormat::kOff, d, n); });
}
TEST(FuzzRegression, Obj) {
  Replay("obj_fuzzer", [](auto d, auto n) { Mesh(MeshFormat::kObj, d, n); });
}
TEST(FuzzRegression, Ply) {
  Replay("ply_fuzzer", [](auto d, auto n) { Mesh(MeshFormat::kPly, d, n); });
}
TEST(FuzzRegression, Stl) {
  Replay("stl_fuzzer", [](auto d, auto n) { Mesh(MeshFormat::kStl, d, n); });
}
TEST(FuzzRegression, Options) {
  Replay("options_fuzzer", [](auto d, auto n) { fuzz::FuzzOptionsInput(d, n); });
}

}  // namespace
}  // namespace pcofm
