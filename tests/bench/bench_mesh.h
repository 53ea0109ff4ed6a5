// Benchmark helper: loads a benchmark mesh from $PCOFM_DATA_DIR (default
// /work/shared/data), e.g. BenchMesh("tosca/michael0"). The benchmark data is
// read, never copied into the repository.
//
// A tiny local OFF(.xz) reader keeps the geometry benchmarks independent of
// pcofm/mesh_io.h; it reads plain triangle OFF files only.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <memory>
#include <optional>
#include <sstream>
#include <string>

#include <Eigen/Core>

#include "pcofm/mesh.h"

namespace pcofm::bench {

inline std::string DataDir() {
  const char* env = std::getenv("PCOFM_DATA_DIR");
  return env ? env : "/work/shared/data";
}

// Returns nullopt if the file is missing (the benchmark then skips).
inline std::optional<Mesh> BenchMesh(const std::string& name) {
  const std::string path = DataDir() + "/" + name + ".off.xz";
  if (FILE* f = std::fopen(path.c_str(), "rb")) {
    std::fclose(f);
  } else {
    return std::nullopt;
  }
  const std::string cmd = "xz -dc '" + path + "'";
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(cmd.c_str(), "r"), pclose);
  if (!pipe) return std::nullopt;
  std::string text;
  char buf[1 << 16];
  size_t got;
  while ((got = std::fread(buf, 1, sizeof(buf), pipe.get())) > 0) text.append(buf, got);
  std::istringstream in(text);
  std::string magic;
  long nv = 0, nf = 0, ne = 0;
  in >> magic >> nv >> nf >> ne;
  if (magic != "OFF" || nv <= 0 || nf <= 0) return std::nullopt;
  Mesh m;
  m.V.resize(nv, 3);
  m.F.resize(nf, 3);
  for (long i = 0; i < nv; ++i) in >> m.V(i, 0) >> m.V(i, 1) >> m.V(i, 2);
  for (long i = 0; i < nf; ++i) {
    int c = 0;
    in >> c >> m.F(i, 0) >> m.F(i, 1) >> m.F(i, 2);
    if (c != 3) return std::nullopt;
  }
  if (!in) return std::nullopt;
  return m;
}

}  // namespace pcofm::bench
