// pcofm info MESH [--json] [--format FMT]: counts, topology and validation findings.
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "args.h"
#include "command.h"
#include "pcofm/error.h"
#include "pcofm/mesh/mesh_io.h"
#include "pcofm/mesh/mesh_validation.h"

namespace pcofm::cli {
namespace {

const char kUsage[] =
    R"(usage: pcofm info MESH [--json] [--format off|obj|ply|stl]

Loads MESH (.off, .obj, .ply or .stl, optionally .xz-compressed; "-" reads
standard input) and prints its vertex, face and edge counts, surface area,
connected components, boundary loops, Euler characteristic, genus, bounding box
and every validation finding, each with its level:
  error     the pipeline cannot use the mesh as it is;
  repaired  the pipeline's clean-up fixes it;
  note      worth knowing, not a problem.
Statistics are computed over the faces the clean-up keeps (valid, distinct
corners, duplicates once); see pcofm/mesh/mesh_validation.h.

options:
  --json          print one JSON object instead of the table
  --format FMT    read as FMT, whatever the extension (needed for "-" unless
                  the data starts with an OFF or PLY header)

Exit status: 0 if the mesh was read (whatever its findings), 1 if it could not
be read (one line "pcofm: FILE: problem" on stderr, nothing on stdout).
)";

std::string Num(double x, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*g", digits, x);
  return buf;
}

std::string Vec(const Eigen::Vector3d& v) {
  return "[" + Num(v.x(), 7) + ", " + Num(v.y(), 7) + ", " + Num(v.z(), 7) + "]";
}

int RunInfo(const std::vector<std::string>& args) {
  ArgParser parser("info", args);
  const bool json = parser.Flag("--json");
  const std::string format_name = parser.Value("--format", "");
  const std::string path = parser.Positional(1, 1, "MESH")[0];
  parser.Finish();

  LoadOptions load;
  if (!format_name.empty()) {
    load.format = FormatFromName(format_name);
    if (load.format == MeshFormat::kAuto)
      throw Error("--format", "expected off, obj, ply or stl, got '" + format_name + "'");
  }
  Eigen::MatrixXd colors;
  const Mesh mesh = LoadMesh(path, load, &colors);
  const MeshInfo info = InspectMesh(mesh);
  const MeshFormat format = load.format != MeshFormat::kAuto ? load.format : FormatFromPath(path);

  if (json) {
    nlohmann::ordered_json j;
    j["file"] = path;
    j["format"] =
        format == MeshFormat::kAuto ? nullptr : nlohmann::ordered_json(FormatName(format));
    j["vertices"] = info.num_vertices;
    j["faces"] = info.num_faces;
    j["edges"] = info.num_edges;
    j["surface_area"] = info.surface_area;
    j["components"] = info.num_components;
    j["boundary_loops"] = info.num_boundary_loops;
    j["boundary_edges"] = info.num_boundary_edges;
    j["euler_characteristic"] = info.euler_characteristic;
    j["genus"] = info.genus >= 0 ? nlohmann::ordered_json(info.genus) : nullptr;
    j["bbox"] = {{"min", {info.bbox_min.x(), info.bbox_min.y(), info.bbox_min.z()}},
                 {"max", {info.bbox_max.x(), info.bbox_max.y(), info.bbox_max.z()}}};
    j["isolated_vertices"] = info.num_isolated_vertices;
    j["degenerate_faces"] = info.num_degenerate_faces;
    j["duplicate_faces"] = info.num_duplicate_faces;
    j["non_manifold_edges"] = info.num_nonmanifold_edges;
    j["non_manifold_vertices"] = info.num_nonmanifold_vertices;
    j["consistently_oriented"] = info.consistently_oriented;
    j["vertex_colors"] = colors.size() > 0;
    j["has_errors"] = info.HasErrors();
    j["findings"] = nlohmann::ordered_json::array();
    for (const auto& f : info.findings)
      j["findings"].push_back(
          {{"level", LevelName(f.level)}, {"code", f.code}, {"message", f.message}});
    std::cout << j.dump(2) << "\n";
    return kExitOk;
  }

  auto row = [](const char* key, const std::string& value) {
    std::printf("%-23s%s\n", key, value.c_str());
  };
  row("file", path);
  row("format", FormatName(format));
  row("vertices", std::to_string(info.num_vertices));
  row("faces", std::to_string(info.num_faces));
  row("edges", std::to_string(info.num_edges));
  row("surface area", Num(info.surface_area, 10));
  row("components", std::to_string(info.num_components));
  row("boundary loops", std::to_string(info.num_boundary_loops));
  row("euler characteristic", std::to_string(info.euler_characteristic));
  row("genus", info.genus >= 0 ? std::to_string(info.genus) : "-");
  row("bbox min", Vec(info.bbox_min));
  row("bbox max", Vec(info.bbox_max));
  row("bbox size", Vec(info.bbox_max - info.bbox_min));
  row("isolated vertices", std::to_string(info.num_isolated_vertices));
  row("degenerate faces", std::to_string(info.num_degenerate_faces));
  row("duplicate faces", std::to_string(info.num_duplicate_faces));
  row("non-manifold edges", std::to_string(info.num_nonmanifold_edges));
  row("non-manifold vertices", std::to_string(info.num_nonmanifold_vertices));
  row("consistently oriented", info.consistently_oriented ? "yes" : "no");
  row("vertex colours", colors.size() > 0 ? "yes" : "no");
  if (info.findings.empty()) {
    row("findings", "none");
  } else {
    std::printf("findings:\n");
    for (const auto& f : info.findings)
      std::printf("  %-9s %s: %s\n", LevelName(f.level), f.code.c_str(), f.message.c_str());
  }
  std::fflush(stdout);
  return kExitOk;
}

PCOFM_REGISTER_COMMAND("info", "counts, topology and validation findings of a mesh", kUsage,
                       RunInfo);

}  // namespace
}  // namespace pcofm::cli
