// pcofm/mesh_io.h - reading and writing triangle meshes.
//
// Formats: OFF, OBJ, PLY (ASCII and binary little/big endian) and STL (ASCII and
// binary) for reading; OFF and PLY (with per-vertex colours) for writing. A path
// ending in ".xz" is decompressed in memory (liblzma) and the inner extension
// picks the format ("cat0.off.xz" is OFF). Polygons with more than three corners
// are fan-triangulated. STL's unshared corners are welded by exact position.
//
// Loading validates what a parser can see and throws pcofm::Error(path, problem)
// with one short sentence for: a missing, unreadable or directory path; an
// unknown format; truncated data; counts that do not match the data; NaN/Inf
// coordinates; face indices out of range or negative; faces with fewer than 3
// corners; fewer than 4 vertices; a header announcing more elements than
// LoadOptions allows or than the file can hold (no allocation is made from a
// header's counts before they are checked against the file size).
// Topological problems (degenerate faces, non-manifold edges, boundaries,
// components) are the business of mesh_validation.h, not of the loader.
#pragma once

#include <cstdint>
#include <string>

#include <Eigen/Core>

#include "pcofm/mesh.h"

namespace pcofm {

enum class MeshFormat { kAuto, kOff, kObj, kPly, kStl };

struct LoadOptions {
  MeshFormat format = MeshFormat::kAuto;  // kAuto: from the extension
  std::int64_t max_vertices = 50'000'000;
  std::int64_t max_faces = 100'000'000;
};

// \throw pcofm::Error(path, problem) on any failure; never returns a partial mesh.
Mesh LoadMesh(const std::string& path, const LoadOptions& options = {});

// Parses a mesh held in memory; `name` is what error messages call it.
Mesh ReadMesh(const std::string& bytes, MeshFormat format, const std::string& name,
              const LoadOptions& options = {});

// The format a path's extension names (".xz" stripped first); kAuto if none.
MeshFormat FormatFromPath(const std::string& path);

struct SaveOptions {
  MeshFormat format = MeshFormat::kAuto;  // kAuto: from the extension (off, ply)
  bool binary = false;                    // PLY only
};

// Writes V, F and, if vertex_colors is non-empty (#V x 3, values in [0, 1]),
// per-vertex RGB colours. The file is written atomically (temporary file in the
// same directory, then rename), so a failure leaves no partial file.
// \throw pcofm::Error(path, problem) if the directory is missing or unwritable.
void SaveMesh(const std::string& path, const Mesh& mesh,
              const Eigen::MatrixXd& vertex_colors = Eigen::MatrixXd(),
              const SaveOptions& options = {});

}  // namespace pcofm
