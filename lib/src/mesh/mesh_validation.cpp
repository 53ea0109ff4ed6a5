#include "pcofm/mesh/mesh_validation.h"

#include <glog/logging.h>
#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <numeric>

#include "mesh/mesh_topology.h"
#include "pcofm/error.h"

namespace pcofm {
namespace {

using internal::AnalyzeTopology;
using internal::SplitFans;
using internal::Topology;
using internal::Tri;
using internal::TwiceArea;
using Level = MeshFinding::Level;

std::string Plural(long long n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

std::string Percent(double fraction) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.2f%%", 100.0 * fraction);
  return buf;
}

Tri Row(const Eigen::MatrixXi& F, Eigen::Index f) { return {F(f, 0), F(f, 1), F(f, 2)}; }

// ---- checks that need no topology ---------------------------------------------

struct Basic {
  std::vector<MeshFinding> errors;  // unfixable, in order
  bool shape_ok = true;
};

Basic BasicChecks(const Mesh& m) {
  Basic out;
  auto error = [&](const char* code, const std::string& msg) {
    out.errors.push_back({Level::kError, code, msg});
  };
  if (m.V.cols() != 3 && m.V.size() > 0) {
    error("bad_shape", "V must have 3 columns, it has " + std::to_string(m.V.cols()));
    out.shape_ok = false;
  }
  if (m.F.cols() != 3 && m.F.size() > 0) {
    error("bad_shape", "F must have 3 columns, it has " + std::to_string(m.F.cols()));
    out.shape_ok = false;
  }
  if (!out.shape_ok) return out;
  const Eigen::Index nv = m.V.rows(), nf = m.F.rows();
  Eigen::Index bad = 0, first = -1;
  for (Eigen::Index i = 0; i < nv; ++i)
    if (!m.V.row(i).allFinite()) {
      if (bad++ == 0) first = i;
    }
  if (bad > 0)
    error("non_finite_coordinates", Plural(bad, "vertex has", "vertices have") +
                                        " non-finite coordinates (the first is vertex " +
                                        std::to_string(first) + ")");
  bad = 0;
  first = -1;
  for (Eigen::Index f = 0; f < nf; ++f)
    for (int j = 0; j < 3; ++j)
      if (m.F(f, j) < 0 || m.F(f, j) >= nv) {
        if (bad++ == 0) first = f;
        break;
      }
  if (bad > 0)
    error("index_out_of_range", Plural(bad, "face refers", "faces refer") +
                                    " to vertices outside [0, " + std::to_string(nv) +
                                    ") (the first is face " + std::to_string(first) + ")");
  if (nv < 4)
    error("too_few_vertices",
          (nv == 0 ? std::string("no vertices") : "only " + Plural(nv, "vertex", "vertices")) +
              "; at least 4 are needed");
  if (nf == 0) error("no_faces", "no faces");
  return out;
}

// ---- face classes ---------------------------------------------------------------

enum class FaceClass : std::uint8_t { kGood, kZeroArea, kRepeatedCorner, kDuplicate, kOutOfRange };

struct FaceClasses {
  std::vector<FaceClass> cls;
  int repeated = 0, duplicate = 0, zero_area = 0;
};

// Precondition: the shapes are right. Out-of-range faces are only marked.
FaceClasses Classify(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F) {
  const int nv = static_cast<int>(V.rows());
  const int nf = static_cast<int>(F.rows());
  FaceClasses out;
  out.cls.assign(nf, FaceClass::kGood);
  std::vector<std::pair<Tri, int>> sorted;
  sorted.reserve(nf);
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(HUGE_VAL), hi = -lo;
  for (int f = 0; f < nf; ++f) {
    Tri t = Row(F, f);
    if (t[0] < 0 || t[1] < 0 || t[2] < 0 || t[0] >= nv || t[1] >= nv || t[2] >= nv) {
      out.cls[f] = FaceClass::kOutOfRange;
      continue;
    }
    for (int v : t)
      if (V.row(v).allFinite()) {
        lo = lo.cwiseMin(V.row(v).transpose());
        hi = hi.cwiseMax(V.row(v).transpose());
      }
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) {
      out.cls[f] = FaceClass::kRepeatedCorner;
      ++out.repeated;
      continue;
    }
    std::sort(t.begin(), t.end());
    sorted.emplace_back(t, f);
  }
  std::sort(sorted.begin(), sorted.end());
  for (size_t i = 1; i < sorted.size(); ++i)
    if (sorted[i].first == sorted[i - 1].first) {
      out.cls[sorted[i].second] = FaceClass::kDuplicate;
      ++out.duplicate;
    }
  const double diag2 = (hi.array() >= lo.array()).all() ? (hi - lo).squaredNorm() : 0.0;
  const double threshold = 2.0 * kZeroAreaTolerance * diag2;  // on twice the area
  for (int f = 0; f < nf; ++f)
    if (out.cls[f] == FaceClass::kGood && TwiceArea(V, Row(F, f)) <= threshold) {
      out.cls[f] = FaceClass::kZeroArea;
      ++out.zero_area;
    }
  return out;
}

// ---- topology ----------------------------------------------------------------------

std::vector<Tri> CoreFaces(const Eigen::MatrixXi& F, const FaceClasses& fc) {
  std::vector<Tri> T;
  T.reserve(fc.cls.size());
  for (size_t f = 0; f < fc.cls.size(); ++f)
    if (fc.cls[f] == FaceClass::kGood) T.push_back(Row(F, static_cast<Eigen::Index>(f)));
  return T;
}

}  // namespace

const char* LevelName(MeshFinding::Level level) {
  switch (level) {
    case Level::kNote:
      return "note";
    case Level::kRepaired:
      return "repaired";
    case Level::kError:
      return "error";
  }
  return "note";
}

bool MeshInfo::HasErrors() const { return FirstError() != nullptr; }

const MeshFinding* MeshInfo::FirstError() const {
  for (const auto& f : findings)
    if (f.level == Level::kError) return &f;
  return nullptr;
}

MeshInfo InspectMesh(const Mesh& mesh) {
  MeshInfo info;
  const Eigen::MatrixXd& V = mesh.V;
  const Eigen::MatrixXi& F = mesh.F;
  info.num_vertices = static_cast<int>(V.rows());
  info.num_faces = static_cast<int>(F.rows());
  Basic basic = BasicChecks(mesh);
  info.findings = basic.errors;
  if (!basic.shape_ok) return info;
  const int nv = info.num_vertices;

  bool any = false;
  for (int i = 0; i < nv; ++i) {
    if (!V.row(i).allFinite()) continue;
    if (!any) {
      info.bbox_min = info.bbox_max = V.row(i).transpose();
      any = true;
    }
    info.bbox_min = info.bbox_min.cwiseMin(V.row(i).transpose());
    info.bbox_max = info.bbox_max.cwiseMax(V.row(i).transpose());
  }

  const FaceClasses fc = Classify(V, F);
  std::vector<char> used(nv, 0);
  for (int f = 0; f < info.num_faces; ++f)
    if (fc.cls[f] != FaceClass::kOutOfRange)
      for (int j = 0; j < 3; ++j) used[F(f, j)] = 1;
  info.num_isolated_vertices = static_cast<int>(std::count(used.begin(), used.end(), 0));
  info.num_degenerate_faces = fc.repeated + fc.zero_area;
  info.num_duplicate_faces = fc.duplicate;

  const std::vector<Tri> T = CoreFaces(F, fc);
  const Topology topo = AnalyzeTopology(V, nv, T);
  info.num_edges = topo.num_edges;
  info.num_boundary_edges = topo.num_boundary_edges;
  info.num_boundary_loops = topo.num_boundary_loops;
  info.num_components = topo.num_components;
  info.surface_area = topo.area;
  info.euler_characteristic = topo.num_referenced - topo.num_edges + static_cast<int>(T.size());
  info.num_nonmanifold_edges = topo.num_nonmanifold_edges;
  info.num_nonmanifold_vertices = topo.num_nonmanifold_vertices;
  info.consistently_oriented = topo.num_inconsistent_edges == 0;
  info.orientable = topo.orientable;
  if (topo.num_components == 1 && topo.num_nonmanifold_edges == 0 &&
      topo.num_nonmanifold_vertices == 0 && topo.orientable) {
    const int twice_genus = 2 - info.euler_characteristic - info.num_boundary_loops;
    if (twice_genus >= 0 && twice_genus % 2 == 0) info.genus = twice_genus / 2;
  }

  auto add = [&](Level level, const char* code, const std::string& message) {
    info.findings.push_back({level, code, message});
  };
  if (topo.num_nonmanifold_edges > 0)
    add(Level::kError, "non_manifold_edges",
        Plural(topo.num_nonmanifold_edges, "non-manifold edge", "non-manifold edges") +
            " (more than two faces on one edge)");
  if (info.num_isolated_vertices > 0)
    add(Level::kRepaired, "isolated_vertices",
        Plural(info.num_isolated_vertices, "isolated vertex", "isolated vertices") +
            " (used by no face)");
  if (info.num_degenerate_faces > 0)
    add(Level::kRepaired, "degenerate_faces",
        Plural(info.num_degenerate_faces, "degenerate face", "degenerate faces") + " (" +
            std::to_string(fc.repeated) + " with a repeated corner, " +
            std::to_string(fc.zero_area) + " with zero area)");
  if (info.num_duplicate_faces > 0)
    add(Level::kRepaired, "duplicate_faces",
        Plural(info.num_duplicate_faces, "duplicate face", "duplicate faces"));
  if (topo.num_components > 1) {
    const double largest =
        *std::max_element(topo.component_area.begin(), topo.component_area.end());
    add(Level::kRepaired, "components",
        std::to_string(topo.num_components) + " connected components; the largest holds " +
            Percent(topo.area > 0 ? largest / topo.area : 0.0) + " of the area");
  }
  if (topo.num_nonmanifold_vertices > 0)
    add(Level::kRepaired, "non_manifold_vertices",
        Plural(topo.num_nonmanifold_vertices, "non-manifold vertex", "non-manifold vertices") +
            " (faces meet at a single vertex)");
  if (topo.num_boundary_loops > 0)
    add(Level::kNote, "boundary",
        Plural(topo.num_boundary_loops, "boundary loop", "boundary loops") + " (" +
            Plural(topo.num_boundary_edges, "boundary edge", "boundary edges") + ")");
  if (!info.consistently_oriented) {
    const std::string edges = Plural(topo.num_inconsistent_edges, "edge is", "edges are") +
                              " traversed the same way by both faces";
    if (topo.orientable)
      add(Level::kRepaired, "inconsistent_orientation",
          "inconsistent orientation: " +
              Plural(topo.num_consistency_flips, "face is", "faces are") +
              " turned against their neighbours (" + edges + ")");
    else
      add(Level::kNote, "non_orientable", "the surface is not orientable (" + edges + ")");
  }
  if (topo.num_inward_components > 0)
    add(Level::kRepaired, "inward_orientation",
        Plural(topo.num_inward_components, "closed component faces", "closed components face") +
            " inwards (negative enclosed volume)");
  return info;
}

void ValidateMesh(const Mesh& mesh, const std::string& name) {
  const MeshInfo info = InspectMesh(mesh);
  if (const MeshFinding* e = info.FirstError()) throw Error(name, e->message);
}

CleanedMesh CleanMesh(const Mesh& mesh, const std::string& name, const CleanOptions& options) {
  // Errors no repair can fix. Too few vertices or no faces are checked at the end.
  const Basic basic = BasicChecks(mesh);
  for (const auto& e : basic.errors)
    if (e.code != "too_few_vertices" && e.code != "no_faces") throw Error(name, e.message);
  const Eigen::MatrixXd& V = mesh.V;
  const Eigen::MatrixXi& F = mesh.F;
  const int nv = static_cast<int>(V.rows());
  const int nf = static_cast<int>(F.rows());
  CleanedMesh out;

  // 1. Faces.
  const FaceClasses fc = Classify(V, F);
  std::vector<Tri> T;
  T.reserve(nf);
  int removed_repeated = 0, removed_zero = 0, removed_duplicate = 0;
  for (int f = 0; f < nf; ++f) {
    switch (fc.cls[f]) {
      case FaceClass::kRepeatedCorner:
        if (options.remove_degenerate_faces) {
          ++removed_repeated;
          continue;
        }
        break;
      case FaceClass::kZeroArea:
        if (options.remove_degenerate_faces) {
          ++removed_zero;
          continue;
        }
        break;
      case FaceClass::kDuplicate:
        if (options.remove_duplicate_faces) {
          ++removed_duplicate;
          continue;
        }
        break;
      default:
        break;
    }
    T.push_back(Row(F, f));
  }
  if (removed_repeated + removed_zero > 0)
    out.repairs.push_back(
        "removed " +
        Plural(removed_repeated + removed_zero, "degenerate face", "degenerate faces") + " (" +
        std::to_string(removed_repeated) + " with a repeated corner, " +
        std::to_string(removed_zero) + " with zero area)");
  if (removed_duplicate > 0)
    out.repairs.push_back("removed " +
                          Plural(removed_duplicate, "duplicate face", "duplicate faces"));

  Topology topo = AnalyzeTopology(V, nv, T);
  if (topo.num_nonmanifold_edges > 0)
    throw Error(name,
                Plural(topo.num_nonmanifold_edges, "non-manifold edge", "non-manifold edges") +
                    " (more than two faces on one edge), which clean-up cannot repair");

  // 2. Non-manifold vertices: every fan after the first gets a copy of the vertex.
  // Vertices are numbered 0..nv-1 (the input's) and nv.. (copies); source maps back.
  std::vector<int> source(nv);
  std::iota(source.begin(), source.end(), 0);
  Eigen::MatrixXd Vx;  // V with the copies appended, if any
  if (options.split_nonmanifold_vertices && topo.num_nonmanifold_vertices > 0) {
    std::vector<Tri> split = SplitFans(T, topo, &source);
    const int copies = static_cast<int>(source.size()) - nv;
    out.repairs.push_back(
        "split " +
        Plural(topo.num_nonmanifold_vertices, "non-manifold vertex", "non-manifold vertices") +
        " (" + Plural(copies, "copy", "copies") + " added)");
    T.swap(split);
    Vx.resize(static_cast<Eigen::Index>(source.size()), 3);
    for (size_t v = 0; v < source.size(); ++v)
      Vx.row(static_cast<Eigen::Index>(v)) = V.row(source[v]);
    topo = AnalyzeTopology(Vx, static_cast<int>(source.size()), T);
  }
  const Eigen::MatrixXd& VV = Vx.rows() > 0 ? Vx : V;
  const int nvx = static_cast<int>(source.size());

  // 3. Components.
  std::vector<char> dropped_by_component(nvx, 0);
  if (options.keep_largest_component && topo.num_components > 1) {
    const int largest =
        static_cast<int>(std::max_element(topo.component_area.begin(), topo.component_area.end()) -
                         topo.component_area.begin());
    int dropped_vertices = 0;
    for (int v = 0; v < nvx; ++v)
      if (topo.component[v] >= 0 && topo.component[v] != largest) {
        dropped_by_component[v] = 1;
        ++dropped_vertices;
      }
    const double dropped_area = topo.area - topo.component_area[largest];
    T.erase(std::remove_if(T.begin(), T.end(),
                           [&](const Tri& t) { return topo.component[t[0]] != largest; }),
            T.end());
    out.repairs.push_back(
        "kept the largest of " + std::to_string(topo.num_components) + " components (dropped " +
        Plural(topo.num_components - 1, "component", "components") + " with " +
        Plural(dropped_vertices, "vertex", "vertices") + ", " +
        Percent(topo.area > 0 ? dropped_area / topo.area : 0.0) + " of the area)");
    topo = AnalyzeTopology(VV, nvx, T);
  }

  // 4. Orientation (topo describes T as it is now).
  if (options.orient_faces) {
    for (size_t f = 0; f < T.size(); ++f)
      if (topo.flip[f]) std::swap(T[f][1], T[f][2]);
    if (topo.num_consistency_flips > 0)
      out.repairs.push_back("turned " + Plural(topo.num_consistency_flips, "face", "faces") +
                            " to make the orientation consistent");
    if (topo.num_inward_components > 0)
      out.repairs.push_back(
          "turned " + Plural(topo.num_inward_components, "closed component", "closed components") +
          " to face outwards");
  }

  // 5. Vertices: kept ones in order, input vertices before copies.
  std::vector<char> used(nvx, 0), used_in_input(nv, 0);
  for (const Tri& t : T)
    for (int v : t) used[v] = 1;
  for (int f = 0; f < nf; ++f)
    for (int j = 0; j < 3; ++j) used_in_input[F(f, j)] = 1;
  out.old_to_new.assign(nv, -1);
  std::vector<int> remap(nvx, -1);
  int isolated = 0, orphaned = 0;
  for (int v = 0; v < nvx; ++v) {
    bool keep = used[v] != 0;
    if (!keep && !dropped_by_component[v] && v < nv) {
      if (options.remove_isolated_vertices)
        ++(used_in_input[v] ? orphaned : isolated);
      else
        keep = true;
    }
    if (!keep) continue;
    remap[v] = static_cast<int>(out.new_to_old.size());
    out.new_to_old.push_back(source[v]);
    if (out.old_to_new[source[v]] < 0) out.old_to_new[source[v]] = remap[v];
  }
  if (isolated > 0)
    out.repairs.push_back("removed " + Plural(isolated, "isolated vertex", "isolated vertices"));
  if (orphaned > 0)
    out.repairs.push_back("removed " + Plural(orphaned, "vertex", "vertices") +
                          " used only by removed faces");

  const int new_nv = static_cast<int>(out.new_to_old.size());
  if (T.empty()) throw Error(name, "no faces are left after clean-up");
  if (new_nv < 4)
    throw Error(name, "only " + Plural(new_nv, "vertex is", "vertices are") +
                          " left after clean-up; at least 4 are needed");
  out.mesh.V.resize(new_nv, 3);
  for (int i = 0; i < new_nv; ++i) out.mesh.V.row(i) = V.row(out.new_to_old[i]);
  out.mesh.F.resize(static_cast<Eigen::Index>(T.size()), 3);
  for (size_t f = 0; f < T.size(); ++f)
    for (int j = 0; j < 3; ++j) out.mesh.F(static_cast<Eigen::Index>(f), j) = remap[T[f][j]];
  for (const auto& r : out.repairs) VLOG(1) << name << ": " << r;
  return out;
}

}  // namespace pcofm
