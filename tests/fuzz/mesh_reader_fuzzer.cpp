// libFuzzer target for the mesh readers: any bytes, any format, must give a
// valid mesh or a pcofm::Error, never a crash, a hang or a huge allocation.
// A mesh that loads goes on through InspectMesh and CleanMesh, which must
// not crash either, and whose result must validate.
//   cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DPCOFM_BUILD_FUZZERS=ON
//   cmake --build build-fuzz --target mesh_reader_fuzzer
//   build-fuzz/bin/mesh_reader_fuzzer -max_len=4096 -max_total_time=600 CORPUS_DIR
// The first byte picks the format (and whether colours are asked for).
#include <cstdint>
#include <cstdlib>
#include <string>

#include "pcofm/error.h"
#include "pcofm/mesh_io.h"
#include "pcofm/mesh_validation.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  if (size == 0) return 0;
  static const pcofm::MeshFormat kFormats[] = {pcofm::MeshFormat::kAuto, pcofm::MeshFormat::kOff,
                                               pcofm::MeshFormat::kObj, pcofm::MeshFormat::kPly,
                                               pcofm::MeshFormat::kStl};
  pcofm::LoadOptions options;
  options.format = kFormats[data[0] % 5];
  options.max_vertices = 1 << 20;
  options.max_faces = 1 << 20;
  options.max_bytes = 1 << 26;
  const std::string bytes(reinterpret_cast<const char*>(data) + 1, size - 1);
  Eigen::MatrixXd colors;
  try {
    const pcofm::Mesh m =
        pcofm::ReadMesh(bytes, "fuzz", options, (data[0] & 8) ? &colors : nullptr);
    if (m.num_vertices() < 4 || m.num_faces() < 1 || m.V.cols() != 3 || m.F.cols() != 3 ||
        !m.V.allFinite() || m.F.minCoeff() < 0 || m.F.maxCoeff() >= m.num_vertices())
      std::abort();
    if (colors.size() > 0 && (colors.rows() != m.V.rows() || colors.cols() != 3)) std::abort();
    const pcofm::MeshInfo info = pcofm::InspectMesh(m);
    if (info.num_vertices != m.num_vertices()) std::abort();
    try {
      pcofm::CleanOptions clean;
      clean.keep_largest_component = (data[0] & 16) == 0;
      clean.remove_degenerate_faces = (data[0] & 32) == 0;
      const pcofm::CleanedMesh c = pcofm::CleanMesh(m, "fuzz", clean);
      if (clean.remove_degenerate_faces) pcofm::ValidateMesh(c.mesh, "cleaned");
      for (int v : c.new_to_old)
        if (v < 0 || v >= m.num_vertices()) std::abort();
    } catch (const pcofm::Error& e) {
      if (std::string(e.subject()) == "cleaned") std::abort();  // clean-up must give a valid mesh
    }
  } catch (const pcofm::Error& e) {
    if (std::string(e.what()).find('\n') != std::string::npos) std::abort();
  }
  return 0;
}
