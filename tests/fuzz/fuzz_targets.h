// The bodies of the libFuzzer targets, shared with tests/fuzz_regression_test.cpp,
// which replays the corpus and crash inputs kept under tests/data/fuzz/ in a
// normal ctest. Each body aborts on a broken invariant; any pcofm::Error that
// it catches must be a single line.
#pragma once

#include <cstdint>
#include <cstdlib>
#include <string>

#include <nlohmann/json.hpp>

#include "pcofm/error.h"
#include "pcofm/mesh/mesh_io.h"
#include "pcofm/mesh/mesh_validation.h"
#include "pcofm/symmetry/options.h"

namespace pcofm::fuzz {

inline void Require(bool ok) {
  if (!ok) std::abort();
}

inline void RequireOneLine(const pcofm::Error& e) {
  Require(std::string(e.what()).find_first_of("\n\r") == std::string::npos);
}

// One mesh file in `format` (kAuto: sniffed from the content), flags picking
// whether colours are asked for and how CleanMesh runs. A mesh that loads must
// be well formed and go through InspectMesh and CleanMesh without a crash.
inline void FuzzMesh(pcofm::MeshFormat format, std::uint8_t flags, const std::string& bytes) {
  pcofm::LoadOptions options;
  options.format = format;
  options.max_vertices = 1 << 20;
  options.max_faces = 1 << 20;
  options.max_bytes = 1 << 26;
  Eigen::MatrixXd colors;
  try {
    const pcofm::Mesh m = pcofm::ReadMesh(bytes, "fuzz", options, (flags & 1) ? &colors : nullptr);
    Require(m.num_vertices() >= 4 && m.num_faces() >= 1 && m.V.cols() == 3 && m.F.cols() == 3);
    Require(m.V.allFinite() && m.F.minCoeff() >= 0 && m.F.maxCoeff() < m.num_vertices());
    if (colors.size() > 0) Require(colors.rows() == m.V.rows() && colors.cols() == 3);
    const pcofm::MeshInfo info = pcofm::InspectMesh(m);
    Require(info.num_vertices == m.num_vertices());
    try {
      pcofm::CleanOptions clean;
      clean.keep_largest_component = (flags & 2) == 0;
      clean.remove_degenerate_faces = (flags & 4) == 0;
      const pcofm::CleanedMesh c = pcofm::CleanMesh(m, "fuzz", clean);
      if (clean.remove_degenerate_faces) pcofm::ValidateMesh(c.mesh, "cleaned");
      for (int v : c.new_to_old) Require(v >= 0 && v < m.num_vertices());
      Require(static_cast<int>(c.old_to_new.size()) == m.num_vertices());
    } catch (const pcofm::Error& e) {
      Require(e.subject() != "cleaned");  // clean-up must give a valid mesh
      RequireOneLine(e);
    }
  } catch (const pcofm::Error& e) {
    RequireOneLine(e);
  }
}

// The first byte of a mesh input: bits 0..2 are FuzzMesh's flags, and for the
// format-dispatching target, (byte >> 3) % 5 picks the format.
inline void FuzzMeshInput(pcofm::MeshFormat format, const std::uint8_t* data, size_t size) {
  if (size == 0) return;
  if (format == pcofm::MeshFormat::kAuto) {
    static const pcofm::MeshFormat kFormats[] = {pcofm::MeshFormat::kAuto, pcofm::MeshFormat::kOff,
                                                 pcofm::MeshFormat::kObj, pcofm::MeshFormat::kPly,
                                                 pcofm::MeshFormat::kStl};
    format = kFormats[(data[0] >> 3) % 5];
  }
  FuzzMesh(format, data[0], std::string(reinterpret_cast<const char*>(data) + 1, size - 1));
}

// An options file: JSON if the first byte is even, else the YAML subset. What
// parses must print as JSON that parses back to the same options.
inline void FuzzOptionsInput(const std::uint8_t* data, size_t size) {
  if (size == 0) return;
  const bool yaml = (data[0] & 1) != 0;
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  pcofm::DetectOptions options;
  try {
    pcofm::ParseDetectOptions(text, yaml ? "fuzz.yaml" : "fuzz.json", yaml, &options);
  } catch (const pcofm::Error& e) {
    RequireOneLine(e);
    return;
  }
  const std::string json = pcofm::DetectOptionsToJson(options);
  pcofm::DetectOptions again;
  try {
    pcofm::ParseDetectOptions(json, "again.json", false, &again);
  } catch (const pcofm::Error&) {
    std::abort();  // our own output must parse
  }
  Require(pcofm::DetectOptionsToJson(again) == json);
}

}  // namespace pcofm::fuzz
