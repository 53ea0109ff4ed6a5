// pcofm make-shape KIND --out FILE [...]: the project's own test and demo shapes as files.
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "args.h"
#include "command.h"
#include "pcofm/error.h"
#include "pcofm/mesh/atomic_file.h"
#include "pcofm/mesh/mesh_io.h"
#include "pcofm/mesh/mesh_validation.h"
#include "pcofm/tools/bend.h"
#include "pcofm/tools/shapes.h"

namespace pcofm::cli {
namespace {

const char kUsage[] =
    R"(usage: pcofm make-shape KIND --out FILE [--out-map FILE] [--vertices N] [--seed S]
                         [--bend LIMB:DEGREES[:JOINT]]... [options]

Generates one of the project's own shapes (freely redistributable; see
docs/shapes.md) and writes it to FILE (.off, .obj or .ply, optionally .xz).
KIND is one of:
  animal     four legs, neck, head, ears, tail; exactly mirror symmetric in x
  humanoid   torso, head, two arms, two legs (A-pose); mirror symmetric in x
  insect     six legs, two antennae, abdomen with two cerci; mirror symmetric in x
  octopus    body, mantle, eight arms of four lengths; mirror symmetric in x
  vase       closed surface of revolution about y (mirror built in x)
  table      slab on four legs; mirror symmetric in x and in y
  blob       random smooth star-shaped blob, no symmetry
  sphere     icosphere (level nearest to N vertices), mirror symmetric in x

options:
  --vertices N       vertex budget, 1000..400000 (default 6000); the result has
                     N vertices to within about 5% (sphere: 10*4^l+2)
  --seed S           seeds the mesher (another triangulation of the same
                     surface) and the blob's surface (default 0)
  --bend SPEC        pose change LIMB:DEGREES[:JOINT], repeatable, applied in
                     order; JOINT is a joint name or index (default the first,
                     nearest the body). The vertex numbering does not change,
                     so the map file of the unbent shape stays valid.
                     e.g. --bend front_left_leg:25 --bend tail:40
  --out FILE         the mesh (required)
  --out-map FILE     the mirror map x -> -x: one line per vertex, the 0-based
                     index of its mirror vertex (a vertex on the plane: itself)
  --out-map-y FILE   the table's second mirror map, y -> -y
  --no-ears          animal without ears
  --amplitude A      blob: relative radial displacement, 0..0.6 (default 0.3)
  --bumps K          blob: number of random bumps, 1..200 (default 12)
  --json             print the summary as one JSON object
  --quiet            no progress on stderr

Prints a summary (counts, topology, edge lengths, smallest angle, limbs and,
with --bend, the metric distortion of the pose: relative change of edge
lengths and triangle areas) on stdout.
)";

struct BendSpec {
  std::string limb;
  double degrees = 0;
  std::string joint;  // name or index; empty = 0
};

BendSpec ParseBend(const std::string& text) {
  const auto bad = [&] {
    return Error("--bend", "expected LIMB:DEGREES[:JOINT], got '" + text + "'");
  };
  std::vector<std::string> parts;
  size_t start = 0;
  for (size_t i = 0; i <= text.size(); ++i) {
    if (i == text.size() || text[i] == ':') {
      parts.push_back(text.substr(start, i - start));
      start = i + 1;
    }
  }
  if (parts.size() < 2 || parts.size() > 3 || parts[0].empty() || parts[1].empty()) throw bad();
  BendSpec spec;
  spec.limb = parts[0];
  char* end = nullptr;
  spec.degrees = std::strtod(parts[1].c_str(), &end);
  if (*end != '\0' || !std::isfinite(spec.degrees)) throw bad();
  if (std::abs(spec.degrees) > 180.0)
    throw Error("--bend", "angle must be within [-180, 180] degrees, got '" + parts[1] + "'");
  if (parts.size() == 3) {
    if (parts[2].empty()) throw bad();
    spec.joint = parts[2];
  }
  return spec;
}

Bend ResolveBend(const BendSpec& spec, const GeneratedShape& shape) {
  Bend bend;
  bend.limb = spec.limb;
  bend.angle = spec.degrees * M_PI / 180.0;
  const int li = shape.FindLimb(spec.limb);
  if (li < 0 || spec.joint.empty()) return bend;  // BendNearIsometric reports unknown limbs
  const Limb& limb = shape.limbs[static_cast<size_t>(li)];
  std::string names;
  for (size_t j = 0; j < limb.joints.size(); ++j) {
    if (limb.joints[j].name == spec.joint) {
      bend.joint = static_cast<int>(j);
      return bend;
    }
    names += (names.empty() ? "" : ", ") + limb.joints[j].name;
  }
  char* end = nullptr;
  const long j = std::strtol(spec.joint.c_str(), &end, 10);
  if (*end != '\0' || j < 0 || j >= static_cast<long>(limb.joints.size()))
    throw Error("--bend", "limb '" + limb.name + "' has no joint '" + spec.joint +
                              "' (joints: " + names + ")");
  bend.joint = static_cast<int>(j);
  return bend;
}

void WriteMap(const std::string& path, const std::vector<int>& map) {
  WriteFileAtomically(path, [&](std::ostream& os) {
    std::string buf;
    buf.reserve(map.size() * 7);
    for (int v : map) {
      buf += std::to_string(v);
      buf += '\n';
    }
    os << buf;
  });
}

struct EdgeStats {
  double mean = 0, min = 0, max = 0, min_angle_deg = 0;
};

EdgeStats MeasureEdges(const Mesh& m) {
  EdgeStats s;
  s.min = 1e300;
  s.min_angle_deg = 180;
  double sum = 0;
  long n = 0;
  for (int f = 0; f < m.num_faces(); ++f) {
    for (int j = 0; j < 3; ++j) {
      const Eigen::Vector3d a = m.V.row(m.F(f, j)), b = m.V.row(m.F(f, (j + 1) % 3)),
                            c = m.V.row(m.F(f, (j + 2) % 3));
      const double len = (b - a).norm();
      sum += len;
      ++n;
      s.min = std::min(s.min, len);
      s.max = std::max(s.max, len);
      const double angle = std::atan2((b - a).cross(c - a).norm(), (b - a).dot(c - a));
      s.min_angle_deg = std::min(s.min_angle_deg, angle * 180.0 / M_PI);
    }
  }
  s.mean = n ? sum / static_cast<double>(n) : 0.0;  // each edge counted from both faces
  return s;
}

std::string Num(double x, int digits = 6) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*g", digits, x);
  return buf;
}

int RunMakeShape(const std::vector<std::string>& args) {
  ArgParser parser("make-shape", args);
  const int vertices = parser.Int("--vertices", 6000);
  const int seed = parser.Int("--seed", 0);
  const std::vector<std::string> bend_texts = parser.Values("--bend");
  const std::string out = parser.Value("--out", "");
  const std::string out_map = parser.Value("--out-map", "");
  const std::string out_map_y = parser.Value("--out-map-y", "");
  const bool no_ears = parser.Flag("--no-ears");
  const bool has_amplitude = parser.Has("--amplitude"), has_bumps = parser.Has("--bumps");
  const double amplitude = parser.Double("--amplitude", BlobOptions().amplitude);
  const int bumps = parser.Int("--bumps", BlobOptions().num_bumps);
  const bool json = parser.Flag("--json");
  const bool quiet = parser.Flag("--quiet");
  const std::string kind = parser.Positional(1, 1, "KIND")[0];
  parser.Finish();

  if (out.empty()) throw UsageError("make-shape: --out FILE is required");
  if (FormatFromPath(out) == MeshFormat::kAuto || FormatFromPath(out) == MeshFormat::kStl)
    throw Error(out, "unknown output format (use .off, .obj or .ply)");
  if (seed < 0) throw Error("--seed", "must be a non-negative integer");
  const auto kinds = ShapeKinds();
  if (std::find(kinds.begin(), kinds.end(), kind) == kinds.end()) MakeShape(kind);  // throws
  if (no_ears && kind != "animal") throw Error("--no-ears", "applies to the animal only");
  if ((has_amplitude || has_bumps) && kind != "blob")
    throw Error(has_amplitude ? "--amplitude" : "--bumps", "applies to the blob only");
  if (vertices < kMinShapeVertices || vertices > kMaxShapeVertices)
    throw Error("--vertices", "must be between " + std::to_string(kMinShapeVertices) + " and " +
                                  std::to_string(kMaxShapeVertices) + ", got " +
                                  std::to_string(vertices));
  if (!out_map.empty() && kind == "blob")
    throw Error("--out-map", "the blob has no mirror symmetry");
  if (!out_map_y.empty() && kind != "table")
    throw Error("--out-map-y", "the " + kind + " has no second mirror symmetry");
  std::vector<BendSpec> specs;
  for (const auto& t : bend_texts) specs.push_back(ParseBend(t));

  if (!quiet)
    std::cerr << "pcofm: generating " << kind << " with about " << vertices << " vertices\n";
  GeneratedShape shape;
  if (kind == "animal") {
    AnimalOptions o;
    o.target_vertices = vertices;
    o.seed = static_cast<std::uint32_t>(seed);
    o.ears = !no_ears;
    shape = MakeMirrorAnimal(o);
  } else if (kind == "blob") {
    BlobOptions o;
    o.target_vertices = vertices;
    o.seed = static_cast<std::uint32_t>(seed);
    o.amplitude = amplitude;
    o.num_bumps = bumps;
    shape = MakeRandomBlob(o);
  } else {
    ShapeOptions o;
    o.target_vertices = vertices;
    o.seed = static_cast<std::uint32_t>(seed);
    shape = MakeShape(kind, o);
  }
  if (!out_map.empty() && shape.symmetry.empty())
    throw Error("--out-map", "the " + kind + " has no mirror symmetry");
  if (!out_map_y.empty() && shape.symmetry_y.empty())
    throw Error("--out-map-y", "the " + kind + " has no second mirror symmetry");

  Mesh mesh = shape.mesh;
  MetricDistortion distortion;
  std::vector<Bend> bends;
  for (const auto& spec : specs) bends.push_back(ResolveBend(spec, shape));
  if (!bends.empty()) {
    if (shape.limbs.empty()) throw Error("--bend", "the " + kind + " has no limbs to bend");
    try {
      BentShape bent = BendNearIsometric(shape, bends);
      mesh = std::move(bent.mesh);
      distortion = bent.distortion;
    } catch (const Error& e) {
      throw Error("--bend", e.problem());
    }
  }

  SaveMesh(out, mesh);
  if (!out_map.empty()) WriteMap(out_map, shape.symmetry);
  if (!out_map_y.empty()) WriteMap(out_map_y, shape.symmetry_y);
  if (!quiet) std::cerr << "pcofm: wrote " << out << "\n";

  const MeshInfo info = InspectMesh(mesh);
  const EdgeStats edges = MeasureEdges(mesh);
  int on_plane = 0;
  for (size_t v = 0; v < shape.symmetry.size(); ++v)
    on_plane += shape.symmetry[v] == static_cast<int>(v);

  if (json) {
    nlohmann::ordered_json j;
    j["kind"] = kind;
    j["seed"] = seed;
    j["file"] = out;
    j["map"] = out_map.empty() ? nullptr : nlohmann::ordered_json(out_map);
    j["vertices"] = info.num_vertices;
    j["faces"] = info.num_faces;
    j["edges"] = info.num_edges;
    j["surface_area"] = info.surface_area;
    j["components"] = info.num_components;
    j["euler_characteristic"] = info.euler_characteristic;
    j["boundary_loops"] = info.num_boundary_loops;
    j["mirror_symmetric"] = !shape.symmetry.empty();  // intrinsically, once bent
    j["extrinsically_symmetric"] = !shape.symmetry.empty() && bends.empty();
    j["vertices_on_mirror_plane"] = on_plane;
    j["mean_edge_length"] = edges.mean;
    j["min_edge_length"] = edges.min;
    j["max_edge_length"] = edges.max;
    j["min_angle_degrees"] = edges.min_angle_deg;
    j["limbs"] = nlohmann::ordered_json::array();
    for (const auto& l : shape.limbs) {
      nlohmann::ordered_json joints = nlohmann::ordered_json::array();
      for (const auto& jt : l.joints) joints.push_back(jt.name);
      j["limbs"].push_back({{"name", l.name}, {"joints", joints}});
    }
    j["bends"] = nlohmann::ordered_json::array();
    for (size_t i = 0; i < bends.size(); ++i)
      j["bends"].push_back(
          {{"limb", bends[i].limb}, {"degrees", specs[i].degrees}, {"joint", bends[i].joint}});
    if (!bends.empty())
      j["distortion"] = {{"max_edge_strain", distortion.max_edge_strain},
                         {"mean_edge_strain", distortion.mean_edge_strain},
                         {"max_area_strain", distortion.max_area_strain},
                         {"mean_area_strain", distortion.mean_area_strain},
                         {"moved_vertices", distortion.num_moved_vertices}};
    std::cout << j.dump(2) << "\n";
    return kExitOk;
  }
  auto row = [](const char* key, const std::string& value) {
    std::printf("%-22s%s\n", key, value.c_str());
  };
  row("kind", kind);
  row("seed", std::to_string(seed));
  row("file", out);
  if (!out_map.empty()) row("map", out_map);
  row("vertices", std::to_string(info.num_vertices));
  row("faces", std::to_string(info.num_faces));
  row("surface area", Num(info.surface_area, 8));
  row("components", std::to_string(info.num_components));
  row("euler characteristic", std::to_string(info.euler_characteristic));
  row("boundary loops", std::to_string(info.num_boundary_loops));
  const std::string on_plane_text = std::to_string(on_plane) + " vertices on x = 0";
  row("mirror symmetric", shape.symmetry.empty() ? "no"
                          : bends.empty()
                              ? "yes (" + on_plane_text + ")"
                              : "intrinsically (the rest pose's map, " + on_plane_text + ")");
  row("edge length",
      "mean " + Num(edges.mean) + ", min " + Num(edges.min) + ", max " + Num(edges.max));
  row("smallest angle", Num(edges.min_angle_deg, 4) + " degrees");
  std::string limbs;
  for (const auto& l : shape.limbs) {
    std::string joints;
    for (const auto& jt : l.joints) joints += (joints.empty() ? "" : ",") + jt.name;
    limbs += (limbs.empty() ? "" : " ") + l.name + "(" + joints + ")";
  }
  row("limbs", limbs.empty() ? "none" : limbs);
  if (!bends.empty()) {
    std::string list;
    for (size_t i = 0; i < bends.size(); ++i) {
      const Limb& l = shape.limbs[static_cast<size_t>(shape.FindLimb(bends[i].limb))];
      list += (list.empty() ? "" : ", ") + bends[i].limb + " " + Num(specs[i].degrees) +
              " deg at " + l.joints[static_cast<size_t>(bends[i].joint)].name;
    }
    row("bends", list);
    row("edge strain", "max " + Num(distortion.max_edge_strain, 4) + ", mean " +
                           Num(distortion.mean_edge_strain, 4));
    row("area strain", "max " + Num(distortion.max_area_strain, 4) + ", mean " +
                           Num(distortion.mean_area_strain, 4));
    row("moved vertices", std::to_string(distortion.num_moved_vertices));
  }
  std::fflush(stdout);
  return kExitOk;
}

PCOFM_REGISTER_COMMAND("make-shape", "generate the project's own test and demo shapes", kUsage,
                       RunMakeShape);

}  // namespace
}  // namespace pcofm::cli
