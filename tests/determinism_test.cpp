// Determinism (issue 6): the same input and options give a bit-identical vertex
// map and functional maps across runs and across thread counts, both through the
// library (PCOFM_THREADS, which the geometry stages read on every call, and
// DetectOptions::num_threads) and through `pcofm detect` (its output files).
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "pcofm/mesh/mesh_io.h"
#include "pcofm/symmetry/pipeline.h"
#include "pcofm/tools/shapes.h"
#include "support/mesh_fixtures.h"
#include "support/testing.h"

namespace pcofm {
namespace {

DetectOptions Small(int threads) {
  DetectOptions o;
  o.basis.k = 40;
  o.agd.num_sources = 60;
  o.zoomout_start_k = 15;
  o.num_threads = threads;
  return o;
}

const Mesh& Animal() {
  static const Mesh m = [] {
    AnimalOptions ao;
    ao.target_vertices = 1500;
    return MakeMirrorAnimal(ao).mesh;
  }();
  return m;
}

// Sets PCOFM_THREADS for the scope.
class ThreadsEnv {
 public:
  explicit ThreadsEnv(int n) {
    if (const char* old = std::getenv("PCOFM_THREADS")) old_ = old, had_ = true;
    ::setenv("PCOFM_THREADS", std::to_string(n).c_str(), 1);
  }
  ~ThreadsEnv() {
    if (had_)
      ::setenv("PCOFM_THREADS", old_.c_str(), 1);
    else
      ::unsetenv("PCOFM_THREADS");
  }

 private:
  std::string old_;
  bool had_ = false;
};

SymmetryResult Detect(int threads) {
  ThreadsEnv env(threads);
  return DetectSymmetry(Animal(), Small(threads));
}

void ExpectIdentical(const SymmetryResult& a, const SymmetryResult& b) {
  EXPECT_EQ(a.vertex_map, b.vertex_map);
  EXPECT_TRUE(testing::Same(a.C1, b.C1));
  EXPECT_TRUE(testing::Same(a.C2, b.C2));
  EXPECT_EQ(a.path, b.path);
  EXPECT_EQ(a.confidence, b.confidence);
  EXPECT_EQ(a.objective, b.objective);
}

TEST(Determinism, LibraryAcrossRunsAndThreadCounts) {
  const SymmetryResult one = Detect(1);
  const SymmetryResult one_again = Detect(1);
  const SymmetryResult two = Detect(2);
  ASSERT_EQ(one.vertex_map.size(), static_cast<size_t>(Animal().num_vertices()));
  ASSERT_GT(one.C2.size(), 0);
  {
    SCOPED_TRACE("1 thread, twice");
    ExpectIdentical(one, one_again);
  }
  {
    SCOPED_TRACE("1 thread vs 2");
    ExpectIdentical(one, two);
  }
}

TEST(Determinism, CliOutputsAcrossRunsAndThreadCounts) {
  testing::TempDir dir;
  const std::string mesh = dir.File("animal.off");
  SaveMesh(mesh, Animal());
  auto detect = [&](int threads, const std::string& tag) {
    const std::string cmd = "PCOFM_THREADS=" + std::to_string(threads) + " " + PCOFM_CLI +
                            " detect " + mesh + " --quiet --threads " + std::to_string(threads) +
                            " --set basis.k=40 --set agd.num_sources=60 --set zoomout_start_k=15" +
                            " --out-map " + dir.File(tag + ".map") + " --out-ply " +
                            dir.File(tag + ".ply") + " --out-pairs " + dir.File(tag + ".pairs");
    std::string err;
    const int status = testing::RunCommand(cmd, nullptr, &err);
    EXPECT_TRUE(status == 0 || status == 3) << status << ": " << err;
  };
  detect(1, "a");
  detect(1, "b");
  detect(2, "c");
  for (const char* ext : {".map", ".ply", ".pairs"}) {
    SCOPED_TRACE(ext);
    const std::string a = testing::ReadFile(dir.File(std::string("a") + ext));
    EXPECT_FALSE(a.empty());
    EXPECT_EQ(a, testing::ReadFile(dir.File(std::string("b") + ext)));
    EXPECT_EQ(a, testing::ReadFile(dir.File(std::string("c") + ext)));
  }
}

}  // namespace
}  // namespace pcofm
