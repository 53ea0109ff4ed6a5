// pcofm/mesh/mesh_io.h - reading and writing triangle meshes.
//
// Formats: OFF, OBJ, PLY (ASCII and binary little/big endian) and STL (ASCII and
// binary) for reading; OFF, OBJ and PLY (ASCII or binary, with per-vertex
// colours) for writing. A path ending in ".xz" is decompressed in memory
// (liblzma) and the inner extension picks the format ("cat0.off.xz" is OFF);
// xz data is also recognised by its magic bytes, whatever the name. The path
// "-" reads standard input (give the format explicitly, or let the content name
// it: OFF and PLY are recognised by their first bytes).
//
// What each reader accepts:
//   OFF  [ST][C][N][4]OFF headers, "#" comments, the counts on the header line or
//        the next one, one vertex and one face per line (extra values on a line,
//        such as COFF colours or face colours, are read or ignored), and the
//        binary variant "OFF BINARY".
//   OBJ  v and f statements; corners "i", "i/t", "i//n", "i/t/n"; negative
//        (relative) indices; "\" line continuation; other statements ignored.
//        Faces may only refer to vertices defined above them. OBJ has no
//        counts, so a file cut at the end of a line reads as the mesh so far.
//   PLY  any elements and properties; the vertex element needs x, y, z; faces are
//        the list property vertex_indices (or vertex_index) of element "face";
//        all PLY scalar types as list counts and values.
//   STL  ASCII (several solids) and binary; corners welded by exact position
//        (-0 and +0 are the same position), in order of first appearance.
// Polygons with more than three corners are fan-triangulated: (0 1 2), (0 2 3), ...
//
// Loading validates what a parser can see and throws pcofm::Error(path, problem)
// with one short sentence, with the line number where there is one, for: a
// missing, unreadable or directory path; an unknown format; an empty file;
// binary data in a text format; truncated data; counts that do not match the
// data; NaN/Inf coordinates; face indices out of range or negative; faces with
// fewer than 3 corners; fewer than LoadOptions::min_vertices vertices; no faces;
// a header announcing more elements than LoadOptions allows or than the rest of
// the file can hold (no allocation is made from a header's counts before they
// are checked against the file size).
// Topological problems (degenerate faces, non-manifold edges, boundaries,
// components, isolated vertices) are the business of mesh_validation.h, not of
// the loader: a file that parses is returned as it is.
//
// Writing uses the shortest decimal that reads back to the same double (ASCII)
// or doubles (binary PLY), so V and F survive a round trip exactly; colours are
// stored as 8-bit RGB, so they survive to within 1/510.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "pcofm/mesh/mesh.h"

namespace pcofm {

enum class MeshFormat { kAuto, kOff, kObj, kPly, kStl };

struct LoadOptions {
  MeshFormat format = MeshFormat::kAuto;  // kAuto: from the extension, else the content
  std::int64_t max_vertices = 50'000'000;
  std::int64_t max_faces = 100'000'000;            // triangles, after fan triangulation
  std::int64_t max_bytes = std::int64_t{8} << 30;  // file size, and size after decompression
  int min_vertices = 4;                            // the smallest closed mesh, a tetrahedron
};

// Reads a mesh file. If vertex_colors is non-null it receives the file's
// per-vertex colours as #V x 3 RGB in [0, 1] (PLY red/green/blue, COFF colours,
// OBJ "v x y z r g b"), or an empty matrix if the file has none.
// \throw pcofm::Error(path, problem) on any failure; never returns a partial mesh.
Mesh LoadMesh(const std::string& path, const LoadOptions& options = {},
              Eigen::MatrixXd* vertex_colors = nullptr);

// Parses a mesh held in memory (possibly xz-compressed); `name` is what error
// messages call it, and its extension picks the format if options.format is kAuto.
Mesh ReadMesh(const std::string& bytes, const std::string& name, const LoadOptions& options = {},
              Eigen::MatrixXd* vertex_colors = nullptr);

// The format a path's extension names, case-insensitively (".xz" stripped first);
// kAuto if none.
MeshFormat FormatFromPath(const std::string& path);

// "off", "obj", "ply", "stl" (any case) -> the format; kAuto for anything else.
MeshFormat FormatFromName(const std::string& name);

// "off", "obj", "ply", "stl", or "auto".
const char* FormatName(MeshFormat format);

struct SaveOptions {
  MeshFormat format = MeshFormat::kAuto;  // kAuto: from the extension (off, obj, ply)
  bool binary = false;                    // PLY only: binary_little_endian
  // PLY only: extra per-vertex `property float NAME` columns, each #V finite values, in
  // this order after the colours. MeshLab shows one named "quality" as the vertex
  // quality (Filters > Quality Measure and Computations, or Render > Color > Per Vertex
  // Quality) and loads the others as custom per-vertex attributes. Names: [A-Za-z_]
  // then [A-Za-z0-9_], distinct, not x/y/z/red/green/blue.
  std::vector<std::pair<std::string, Eigen::VectorXd>> vertex_scalars;
};

// Writes V, F and, if vertex_colors is non-empty (#V x 3, values in [0, 1]),
// per-vertex RGB colours (COFF, PLY uchar red/green/blue, OBJ "v x y z r g b").
// A path ending in ".xz" is xz-compressed. The file is written atomically
// (temporary file in the same directory, then rename), so a failure leaves no
// partial file.
// \throw pcofm::Error(path, problem) if the format is unknown, the directory is
//        missing or unwritable, or vertex_scalars are given for OFF/OBJ;
//        pcofm::Error("mesh", "vertex_colors" or "vertex_scalars", problem) if
//        the arrays have the wrong shape, non-finite values or out-of-range indices.
void SaveMesh(const std::string& path, const Mesh& mesh,
              const Eigen::MatrixXd& vertex_colors = Eigen::MatrixXd(),
              const SaveOptions& options = {});

}  // namespace pcofm
