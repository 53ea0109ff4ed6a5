// The implicit-surface mesher behind the generated shapes (see shapes_internal.h
// and pcofm/tools/shapes.h). The only file of the shape generators that includes CGAL.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Labeled_mesh_domain_3.h>
#include <CGAL/Mesh_complex_3_in_triangulation_3.h>
#include <CGAL/Mesh_criteria_3.h>
#include <CGAL/Mesh_triangulation_3.h>
#include <CGAL/Polygon_mesh_processing/clip.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <CGAL/Polygon_mesh_processing/tangential_relaxation.h>
#include <CGAL/Random.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/facets_in_complex_3_to_triangle_mesh.h>
#include <CGAL/make_mesh_3.h>
#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "pcofm/error.h"
#include "tools/shapes_internal.h"

namespace pcofm::internal {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;
using SurfaceMesh = CGAL::Surface_mesh<Point>;
using VertexIndex = SurfaceMesh::Vertex_index;
using Domain = CGAL::Labeled_mesh_domain_3<K>;
using Tr = CGAL::Mesh_triangulation_3<Domain, CGAL::Default, CGAL::Sequential_tag>::type;
using C3t3 = CGAL::Mesh_complex_3_in_triangulation_3<Tr>;
using Criteria = CGAL::Mesh_criteria_3<Tr>;
namespace PMP = CGAL::Polygon_mesh_processing;

const char* const kTooCoarse =
    "too few vertices to resolve the thin parts of this shape; ask for more";

Eigen::Vector3d ToEigen(const Point& p) { return {p.x(), p.y(), p.z()}; }
Point ToPoint(const Eigen::Vector3d& p) { return {p.x(), p.y(), p.z()}; }

// Moves p onto {f = 0} by Newton steps along the gradient. Coordinates listed in
// `fixed` (0 = x, 1 = y) keep their value: a vertex on a mirror plane stays on
// it (f is even there, so the surface meets the plane at a right angle).
Eigen::Vector3d ProjectToSurface(const ImplicitSurface& s, Eigen::Vector3d p, bool fix_x,
                                 bool fix_y) {
  const double h = 1e-6 * s.radius;
  const double tol = 1e-13 * s.radius;
  for (int it = 0; it < 12; ++it) {
    const double f = s.value(p);
    if (std::abs(f) < tol) break;
    Eigen::Vector3d g;
    for (int d = 0; d < 3; ++d) {
      Eigen::Vector3d a = p, b = p;
      a(d) += h;
      b(d) -= h;
      g(d) = (s.value(a) - s.value(b)) / (2 * h);
    }
    if (fix_x) g.x() = 0.0;
    if (fix_y) g.y() = 0.0;
    const double gg = g.squaredNorm();
    if (!(gg > 1e-12)) break;
    Eigen::Vector3d step = f * g / gg;
    const double max_step = 0.25 * s.feature_size;  // never jump to another part
    if (step.norm() > max_step) step *= max_step / step.norm();
    p -= step;
  }
  return p;
}

// Projection of the remesher's free (interior) vertices onto the exact surface.
struct ImplicitProjection {
  const ImplicitSurface* surface;
  const SurfaceMesh* mesh;
  Point operator()(VertexIndex v) const {
    return ToPoint(ProjectToSurface(*surface, ToEigen(mesh->point(v)), false, false));
  }
};

SurfaceMesh MeshWithMesh3(const ImplicitSurface& s, std::uint32_t seed) {
  CGAL::Random rng(seed);
  std::function<double(const Point&)> f = [&s](const Point& p) { return s.value(ToEigen(p)); };
  Domain domain = Domain::create_implicit_mesh_domain(
      f, K::Sphere_3(ToPoint(s.center), s.radius * s.radius),
      CGAL::parameters::relative_error_bound = 1e-7, CGAL::parameters::p_rng = &rng);
  // Surface criteria only (no cell refinement): a moderately fine, topologically
  // faithful surface; the remesher sets the final resolution.
  const double size = std::min(s.radius / 30.0, 1.5 * s.feature_size);
  const double distance = s.feature_size / 10.0;
  Criteria criteria(CGAL::parameters::facet_angle = 25, CGAL::parameters::facet_size = size,
                    CGAL::parameters::facet_distance = distance);
  C3t3 c3t3 = CGAL::make_mesh_3<C3t3>(domain, criteria, CGAL::parameters::no_perturb(),
                                      CGAL::parameters::no_exude(), CGAL::parameters::manifold());
  SurfaceMesh mesh;
  CGAL::facets_in_complex_3_to_triangle_mesh(c3t3, mesh);
  if (mesh.number_of_faces() == 0 || !CGAL::is_closed(mesh))
    throw Error("shape", "the implicit mesher did not produce a closed surface");
  if (!PMP::is_outward_oriented(mesh)) PMP::reverse_face_orientations(mesh);
  return mesh;
}

double MeanEdgeLength(const SurfaceMesh& m) {
  double sum = 0;
  for (auto e : m.edges()) sum += PMP::edge_length(e, m);
  return sum / std::max<double>(1.0, m.number_of_edges());
}

// Vertex on the plane `axis` = 0 (after snapping), i.e. on the seam.
bool OnPlane(const Point& p, int axis) { return (axis == 0 ? p.x() : p.y()) == 0.0; }

// Cuts away the part with coordinate `axis` < 0 and checks that the border
// lies on the mirror planes of `s`.
void ClipHalf(SurfaceMesh& mesh, int axis, double snap, const ImplicitSurface& s) {
  // Vertices very close to the plane go onto it, so the cut makes no slivers.
  for (auto v : mesh.vertices()) {
    Point p = mesh.point(v);
    if (axis == 0 && std::abs(p.x()) < snap) mesh.point(v) = Point(0.0, p.y(), p.z());
    if (axis == 1 && std::abs(p.y()) < snap) mesh.point(v) = Point(p.x(), 0.0, p.z());
  }
  const K::Plane_3 plane = axis == 0 ? K::Plane_3(-1, 0, 0, 0) : K::Plane_3(0, -1, 0, 0);
  PMP::clip(mesh, plane, CGAL::parameters::clip_volume(false));
  mesh.collect_garbage();
  for (auto h : mesh.halfedges()) {
    if (!mesh.is_border(h)) continue;
    const Point& p = mesh.point(mesh.target(h));
    if (!(s.mirror_x && OnPlane(p, 0)) && !(s.mirror_y && OnPlane(p, 1)))
      throw Error("shape", "the cut boundary left the mirror plane");
  }
}

// Flips interior edges whose two opposite angles sum to more than pi (the
// intrinsic Delaunay criterion), which removes the flat obtuse triangles the
// remesher leaves between the seam and a vertex that came close to it. An edge
// is not flipped if the new edge would join two border vertices (a chord),
// already exists, or if a new triangle would turn against the old ones.
int DelaunayFlips(SurfaceMesh& mesh) {
  auto angle = [&](VertexIndex a, VertexIndex b, VertexIndex c) {  // at a
    const K::Vector_3 u = mesh.point(b) - mesh.point(a), w = mesh.point(c) - mesh.point(a);
    return std::atan2(std::sqrt(CGAL::cross_product(u, w).squared_length()), u * w);
  };
  int flips = 0;
  for (int pass = 0; pass < 10; ++pass) {
    int flipped = 0;
    for (auto e : mesh.edges()) {
      if (mesh.is_border(e)) continue;
      const auto h = mesh.halfedge(e), o = mesh.opposite(h);
      const VertexIndex a = mesh.source(h), b = mesh.target(h);
      const VertexIndex c = mesh.target(mesh.next(h)), d = mesh.target(mesh.next(o));
      if (angle(c, a, b) + angle(d, b, a) <= M_PI + 1e-9) continue;
      if (mesh.is_border(c) && mesh.is_border(d)) continue;
      if (CGAL::halfedge(c, d, mesh).second) continue;
      const K::Vector_3 n_old = CGAL::normal(mesh.point(a), mesh.point(b), mesh.point(c)) +
                                CGAL::normal(mesh.point(b), mesh.point(a), mesh.point(d));
      const K::Vector_3 n1 = CGAL::normal(mesh.point(c), mesh.point(d), mesh.point(b));
      const K::Vector_3 n2 = CGAL::normal(mesh.point(d), mesh.point(c), mesh.point(a));
      if (n1 * n_old <= 0 || n2 * n_old <= 0) continue;
      CGAL::Euler::flip_edge(h, mesh);
      ++flipped;
    }
    flips += flipped;
    if (flipped == 0) break;
  }
  return flips;
}

struct HalfMesh {
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
};

HalfMesh Remesh(const SurfaceMesh& clipped, const ImplicitSurface& s, double target_length,
                int iterations) {
  SurfaceMesh mesh = clipped;
  // Vertices on both planes (the table's quarter) are corners of the border: pinned.
  auto pinned = mesh.add_property_map<VertexIndex, bool>("v:pinned", false).first;
  for (auto v : mesh.vertices()) {
    const Point& p = mesh.point(v);
    if (s.mirror_x && s.mirror_y && OnPlane(p, 0) && OnPlane(p, 1)) pinned[v] = true;
  }
  ImplicitProjection projection{&s, &mesh};
  auto remesh = [&](int n) {
    PMP::isotropic_remeshing(faces(mesh), target_length, mesh,
                             CGAL::parameters::number_of_iterations(n)
                                 .relax_constraints(true)
                                 .vertex_is_constrained_map(pinned)
                                 .projection_functor(projection));
  };
  // The border polyline comes from the coarse input; after a first pass its
  // vertices are put on the exact section curve, then remeshing continues.
  remesh(std::max(1, iterations / 2));
  auto snap_border = [&] {
    for (auto v : mesh.vertices()) {
      if (!mesh.is_border(v)) continue;
      const Point& p = mesh.point(v);
      const bool fx = OnPlane(p, 0), fy = OnPlane(p, 1);
      mesh.point(v) = ToPoint(ProjectToSurface(s, ToEigen(p), fx, fy));
    }
  };
  snap_border();
  remesh(std::max(1, iterations - iterations / 2));
  snap_border();
  // Snapping moves border vertices by up to the chord error of the coarse
  // polyline and can bunch them up at a tip; one more pass evens them out
  // along the (now accurate) polyline, and the last snap moves them very little.
  remesh(1);
  snap_border();
  DelaunayFlips(mesh);
  // Repairs the remesher leaves to us, both at tips of thin parts on the plane
  // at coarse resolutions:
  // - a very short border edge (two seam vertices bunched up by the snapping):
  //   collapsed to its midpoint, which stays on the plane;
  // - an interior edge between two border vertices, which once mirrored would
  //   be shared by four triangles (and a triangle with three border vertices
  //   would coincide with its mirror image): split at its midpoint, the new
  //   vertex put on the surface.
  // The neighbourhood is then relaxed and put back on the surface.
  bool repaired = false;
  for (bool again = true; again;) {
    again = false;
    for (auto e : mesh.edges()) {
      if (!mesh.is_border(e) || PMP::edge_length(e, mesh) >= 0.35 * target_length) continue;
      const auto h = mesh.halfedge(e);
      const VertexIndex a = mesh.source(h), b = mesh.target(h);
      if ((pinned[a] && pinned[b]) || !CGAL::Euler::does_satisfy_link_condition(e, mesh)) continue;
      const Point p = pinned[a]   ? mesh.point(a)
                      : pinned[b] ? mesh.point(b)
                                  : CGAL::midpoint(mesh.point(a), mesh.point(b));
      const bool keep_pin = pinned[a] || pinned[b];
      const VertexIndex v = CGAL::Euler::collapse_edge(e, mesh);
      mesh.point(v) = p;
      pinned[v] = keep_pin;
      repaired = again = true;
      break;  // the edge range changed
    }
  }
  mesh.collect_garbage();  // new vertices get indices from number_of_vertices() on
  std::vector<SurfaceMesh::Edge_index> chords;
  for (auto e : mesh.edges()) {
    const auto h = mesh.halfedge(e);
    if (!mesh.is_border(e) && mesh.is_border(mesh.source(h)) && mesh.is_border(mesh.target(h)))
      chords.push_back(e);
  }
  const auto before = mesh.number_of_vertices();
  for (auto e : chords) {
    const std::vector<SurfaceMesh::Edge_index> one{e};
    PMP::split_long_edges(one, 0.51 * PMP::edge_length(e, mesh), mesh);
    repaired = true;
  }
  for (auto v : mesh.vertices())
    if (v.idx() >= before) mesh.point(v) = projection(v);
  if (repaired) {
    snap_border();
    PMP::tangential_relaxation(
        mesh, CGAL::parameters::number_of_iterations(3).vertex_is_constrained_map(pinned));
    for (auto v : mesh.vertices())
      if (!mesh.is_border(v)) mesh.point(v) = projection(v);
    DelaunayFlips(mesh);
  }
  mesh.collect_garbage();

  HalfMesh out;
  out.V.resize(mesh.number_of_vertices(), 3);
  for (auto v : mesh.vertices()) {
    const Point& p = mesh.point(v);
    const bool fx = OnPlane(p, 0), fy = OnPlane(p, 1);
    Eigen::Vector3d q = ProjectToSurface(s, ToEigen(p), fx, fy);
    out.V.row(static_cast<Eigen::Index>(v.idx())) = q.transpose();
  }
  out.F.resize(mesh.number_of_faces(), 3);
  for (auto f : mesh.faces()) {
    int j = 0;
    for (auto v : CGAL::vertices_around_face(mesh.halfedge(f), mesh))
      out.F(static_cast<Eigen::Index>(f.idx()), j++) = static_cast<int>(v.idx());
    CHECK_EQ(j, 3);
  }
  // Seam vertices are exactly the border vertices, and every other vertex is
  // strictly inside the half (x > 0, y > 0), so mirroring cannot fold.
  std::vector<char> border(static_cast<size_t>(out.V.rows()), 0);
  for (auto h : mesh.halfedges())
    if (mesh.is_border(h)) border[mesh.target(h).idx()] = 1;
  for (Eigen::Index v = 0; v < out.V.rows(); ++v) {
    const bool on_plane = (s.mirror_x && out.V(v, 0) == 0.0) || (s.mirror_y && out.V(v, 1) == 0.0);
    const bool inside = (!s.mirror_x || out.V(v, 0) > 0.0) && (!s.mirror_y || out.V(v, 1) > 0.0);
    if (border[static_cast<size_t>(v)] ? !on_plane : !inside)
      throw Error("target_vertices", kTooCoarse);
  }
  return out;
}

// Appends the mirror image (coordinate `axis` negated) of (V, F), welding the
// vertices with V(v, axis) == 0. Returns the mirror map of the result; the maps
// in `others` (of the input) are extended to the result.
std::vector<int> MirrorWeld(Eigen::MatrixXd& V, Eigen::MatrixXi& F, int axis,
                            std::vector<std::vector<int>*> others) {
  const int n = static_cast<int>(V.rows());
  std::vector<int> copy(static_cast<size_t>(n));
  int next = n;
  for (int v = 0; v < n; ++v) copy[static_cast<size_t>(v)] = V(v, axis) == 0.0 ? v : next++;
  Eigen::MatrixXd V2(next, 3);
  V2.topRows(n) = V;
  for (int v = 0; v < n; ++v) {
    const int c = copy[static_cast<size_t>(v)];
    if (c == v) continue;
    V2.row(c) = V.row(v);
    V2(c, axis) = -V(v, axis);
  }
  const Eigen::Index nf = F.rows();
  Eigen::MatrixXi F2(2 * nf, 3);
  F2.topRows(nf) = F;
  for (Eigen::Index f = 0; f < nf; ++f)
    for (int j = 0; j < 3; ++j) F2(nf + f, j) = copy[static_cast<size_t>(F(f, 2 - j))];
  std::vector<int> mirror(static_cast<size_t>(next));
  for (int v = 0; v < n; ++v) {
    const int c = copy[static_cast<size_t>(v)];
    mirror[static_cast<size_t>(v)] = c;
    mirror[static_cast<size_t>(c)] = v;
  }
  for (std::vector<int>* map : others) {
    std::vector<int> m2(static_cast<size_t>(next));
    for (int v = 0; v < n; ++v) {
      const int image = (*map)[static_cast<size_t>(v)];
      m2[static_cast<size_t>(v)] = image;
      m2[static_cast<size_t>(copy[static_cast<size_t>(v)])] = copy[static_cast<size_t>(image)];
    }
    *map = std::move(m2);
  }
  V = std::move(V2);
  F = std::move(F2);
  return mirror;
}

// Every directed edge once and its opposite once (closed, edge-manifold,
// consistently oriented), and the faces around every vertex form one fan.
bool IsClosedOrientedManifold(Eigen::Index num_vertices, const Eigen::MatrixXi& F) {
  std::vector<std::vector<std::pair<int, int>>> out(static_cast<size_t>(num_vertices));
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int j = 0; j < 3; ++j)
      out[static_cast<size_t>(F(f, j))].push_back({F(f, (j + 1) % 3), F(f, (j + 2) % 3)});
  for (size_t v = 0; v < out.size(); ++v) {
    auto& fan = out[v];  // (next, previous) corner of each face around v
    if (fan.size() < 3) return false;
    std::sort(fan.begin(), fan.end());
    for (size_t i = 1; i < fan.size(); ++i)
      if (fan[i].first == fan[i - 1].first) return false;  // a directed edge twice
    // Walk the fan: from a face (a, b) go to the face whose `next` is b.
    size_t steps = 0;
    int cur = fan.front().first;
    do {
      auto it = std::lower_bound(fan.begin(), fan.end(), std::make_pair(cur, -1));
      if (it == fan.end() || it->first != cur) return false;  // a border edge
      cur = it->second;
      ++steps;
    } while (cur != fan.front().first && steps <= fan.size());
    if (steps != fan.size()) return false;  // several fans: a non-manifold vertex
  }
  return true;
}

}  // namespace

MirroredMesh MeshImplicitSurface(const ImplicitSurface& s, int target_vertices,
                                 std::uint32_t seed) {
  SurfaceMesh mesh = MeshWithMesh3(s, seed);
  const double full_area = PMP::area(mesh);
  const double snap = 1e-3 * MeanEdgeLength(mesh);
  // A shape without a mirror plane is remeshed whole (it has no border).
  if (s.mirror_x) ClipHalf(mesh, 0, snap, s);
  if (s.mirror_y) ClipHalf(mesh, 1, snap, s);

  // Edge length for the vertex budget: a closed mesh of N vertices has about 2N
  // triangles; equilateral ones of side L cover sqrt(3)/4 L^2 each. The
  // remesher's edges come out a little shorter than its target, hence 1.08;
  // one correction from the first result brings the count within a few percent.
  double length = 1.08 * std::sqrt(2.0 * full_area / (std::sqrt(3.0) * target_vertices));
  const int iterations = 6;
  MirroredMesh best;
  for (int attempt = 0; attempt < 3; ++attempt) {
    HalfMesh half = Remesh(mesh, s, length, iterations);
    MirroredMesh out;
    out.mesh.V = std::move(half.V);
    out.mesh.F = std::move(half.F);
    if (s.mirror_y) out.mirror_y = MirrorWeld(out.mesh.V, out.mesh.F, 1, {});
    if (s.mirror_x) {
      std::vector<std::vector<int>*> others;
      if (s.mirror_y) others.push_back(&out.mirror_y);
      out.mirror_x = MirrorWeld(out.mesh.V, out.mesh.F, 0, others);
    }
    if (!IsClosedOrientedManifold(out.mesh.V.rows(), out.mesh.F))
      throw Error("target_vertices", kTooCoarse);
    const double ratio = static_cast<double>(out.mesh.num_vertices()) / target_vertices;
    VLOG(1) << "shape mesher: target edge " << length << " -> " << out.mesh.num_vertices()
            << " vertices (target " << target_vertices << ")";
    if (attempt == 0 || std::abs(out.mesh.num_vertices() - target_vertices) <
                            std::abs(best.mesh.num_vertices() - target_vertices))
      best = std::move(out);
    if (std::abs(ratio - 1.0) < 0.03) break;
    length *= std::sqrt(ratio);
  }
  return best;
}

}  // namespace pcofm::internal
