// remesh_dataset - a benchmark data set at another resolution and triangulation.
//
// The detector's results should not depend on how a surface is triangulated. This
// tool writes TOSCA or SCAPE remeshed, with the ground truth carried over, as a data
// set for `pcofm bench --manifest` (docs/benchmark.md, "Another triangulation"):
//
//   remesh_dataset --dataset tosca|scape --gt kim|u --vertices N
//                  [--mode isotropic|collapse] [--data-dir D] [--only a,b] --out DIR
//
// Each mesh is cleaned as the pipeline cleans it (CleanMesh), then
//   - isotropic: CGAL isotropic remeshing (3 iterations) at the edge length of an
//     equilateral mesh with N vertices of the same area: a regular triangulation
//     (CGAL lands 10-20% above N: 6,000 gives 6,900-7,300 on TOSCA);
//   - collapse: Lindstrom-Turk edge collapse down to 3N edges (about N vertices): an irregular,
//     curvature-adaptive one.
// A ground-truth pair (u, u') becomes (n(u), n(u')), n(x) the new vertex nearest the old
// vertex x in space. That moves a point by about half an edge, small against the
// protocol's eps = sqrt(area / (20 pi)) at the sizes this is meant for (N >= 2,000 on
// a body: eps is 5-10 edge lengths).
//
// Writes DIR/<shape>.off, DIR/<shape>.pairs and DIR/manifest.csv (class,mesh,pairs).
// Nothing of the input data is redistributed by this tool: its output stays where it
// is written.
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Count_stop_predicate.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/LindstromTurk_cost.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/LindstromTurk_placement.h>
#include <CGAL/Surface_mesh_simplification/edge_collapse.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "pcofm/error.h"
#include "pcofm/geometry/laplacian.h"
#include "pcofm/mesh/mesh_io.h"
#include "pcofm/mesh/mesh_validation.h"
#include "pcofm/tools/benchmark.h"
#include "pcofm/tools/evaluation.h"

namespace {

using Kernel = CGAL::Simple_cartesian<double>;
using Point = Kernel::Point_3;
using SurfaceMesh = CGAL::Surface_mesh<Point>;
namespace PMP = CGAL::Polygon_mesh_processing;
namespace SMS = CGAL::Surface_mesh_simplification;
namespace fs = std::filesystem;

struct Args {
  std::string dataset, gt, data_dir = "../shared/data", mode = "isotropic", out;
  int vertices = 0;
  std::vector<std::string> only;
};

[[noreturn]] void Usage(const std::string& problem) {
  std::cerr << "remesh_dataset: " << problem
            << "\nusage: remesh_dataset --dataset tosca|scape --gt kim|u --vertices N "
               "[--mode isotropic|collapse] [--data-dir D] [--only a,b] --out DIR\n";
  std::exit(2);
}

Args Parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    if (i + 1 >= argc) Usage(flag + " needs a value");
    const std::string value = argv[++i];
    if (flag == "--dataset")
      a.dataset = value;
    else if (flag == "--gt")
      a.gt = value;
    else if (flag == "--vertices")
      a.vertices = std::atoi(value.c_str());
    else if (flag == "--mode")
      a.mode = value;
    else if (flag == "--data-dir")
      a.data_dir = value;
    else if (flag == "--out")
      a.out = value;
    else if (flag == "--only") {
      std::stringstream ss(value);
      for (std::string s; std::getline(ss, s, ',');) a.only.push_back(s);
    } else {
      Usage("unknown option " + flag);
    }
  }
  if (a.dataset != "tosca" && a.dataset != "scape") Usage("--dataset must be tosca or scape");
  if (a.gt != "kim" && a.gt != "u") Usage("--gt must be kim or u");
  if (a.dataset == "scape" && a.gt != "kim") Usage("SCAPE has Kim's points only");
  if (a.mode != "isotropic" && a.mode != "collapse") Usage("--mode: isotropic or collapse");
  if (a.vertices < 100) Usage("--vertices must be at least 100");
  if (a.out.empty()) Usage("--out is required");
  return a;
}

SurfaceMesh ToSurfaceMesh(const pcofm::Mesh& m, const std::string& name) {
  std::vector<Point> points;
  std::vector<std::array<std::size_t, 3>> faces;
  for (int i = 0; i < m.num_vertices(); ++i) points.emplace_back(m.V(i, 0), m.V(i, 1), m.V(i, 2));
  for (int f = 0; f < m.num_faces(); ++f)
    faces.push_back({static_cast<std::size_t>(m.F(f, 0)), static_cast<std::size_t>(m.F(f, 1)),
                     static_cast<std::size_t>(m.F(f, 2))});
  SurfaceMesh out;
  if (!PMP::is_polygon_soup_a_polygon_mesh(faces))
    throw pcofm::Error(name, "the cleaned mesh is not a polygon mesh for CGAL");
  PMP::polygon_soup_to_polygon_mesh(points, faces, out);
  return out;
}

pcofm::Mesh FromSurfaceMesh(const SurfaceMesh& sm) {
  SurfaceMesh m = sm;
  m.collect_garbage();
  pcofm::Mesh out;
  out.V.resize(static_cast<Eigen::Index>(m.number_of_vertices()), 3);
  out.F.resize(static_cast<Eigen::Index>(m.number_of_faces()), 3);
  for (auto v : m.vertices()) {
    const Point& p = m.point(v);
    out.V.row(static_cast<Eigen::Index>(v.idx())) << p.x(), p.y(), p.z();
  }
  Eigen::Index f = 0;
  for (auto face : m.faces()) {
    int c = 0;
    for (auto v : CGAL::vertices_around_face(m.halfedge(face), m))
      out.F(f, c++) = static_cast<int>(v.idx());
    ++f;
  }
  return out;
}

pcofm::Mesh Remesh(const pcofm::Mesh& clean, const Args& a, const std::string& name) {
  SurfaceMesh sm = ToSurfaceMesh(clean, name);
  if (a.mode == "isotropic") {
    // An equilateral triangle of side L has area sqrt(3)/4 L^2; N vertices, 2N faces.
    const double length =
        std::sqrt(4.0 * pcofm::SurfaceArea(clean.V, clean.F) / (std::sqrt(3.0) * 2.0 * a.vertices));
    PMP::isotropic_remeshing(faces(sm), length, sm, CGAL::parameters::number_of_iterations(3));
  } else {
    const SMS::Count_stop_predicate<SurfaceMesh> stop(static_cast<std::size_t>(3 * a.vertices));
    SMS::edge_collapse(sm, stop,
                       CGAL::parameters::get_cost(SMS::LindstromTurk_cost<SurfaceMesh>())
                           .get_placement(SMS::LindstromTurk_placement<SurfaceMesh>()));
  }
  return FromSurfaceMesh(sm);
}

int Nearest(const pcofm::Mesh& m, const Eigen::RowVector3d& p) {
  Eigen::Index best = 0;
  (m.V.rowwise() - p).rowwise().squaredNorm().minCoeff(&best);
  return static_cast<int>(best);
}

}  // namespace

int main(int argc, char** argv) {
  const Args a = Parse(argc, argv);
  std::vector<pcofm::BenchmarkShape> shapes;
  try {
    for (auto& s : pcofm::ListBenchmarkShapes(a.data_dir, a.dataset, a.gt))
      if (a.only.empty() || std::find(a.only.begin(), a.only.end(), s.name) != a.only.end())
        shapes.push_back(std::move(s));
  } catch (const pcofm::Error& e) {
    std::cerr << "remesh_dataset: " << e.what() << '\n';
    return 1;
  }
  if (shapes.empty()) {
    std::cerr << "remesh_dataset: " << a.data_dir << ": no shapes with ground truth\n";
    return 1;
  }
  fs::create_directories(a.out);
  std::ofstream manifest(fs::path(a.out) / "manifest.csv");
  manifest << "class,mesh,pairs\n";
  for (const auto& s : shapes) {
    try {
      const pcofm::Mesh raw = pcofm::LoadMesh(s.mesh_path);
      const pcofm::CleanedMesh clean = pcofm::CleanMesh(raw, s.mesh_path);
      const pcofm::Mesh out = Remesh(clean.mesh, a, s.mesh_path);
      const auto pairs = pcofm::LoadVertexPairs(s.pairs_path);
      std::ofstream pf(fs::path(a.out) / (s.name + ".pairs"));
      int carried = 0;
      for (const auto& [u, w] : pairs) {
        if (u < 0 || w < 0 || u >= raw.num_vertices() || w >= raw.num_vertices()) continue;
        pf << Nearest(out, raw.V.row(u)) << ' ' << Nearest(out, raw.V.row(w)) << '\n';
        ++carried;
      }
      pcofm::SaveMesh((fs::path(a.out) / (s.name + ".off")).string(), out);
      manifest << s.shape_class << ',' << s.name << ".off," << s.name << ".pairs\n";
      std::fprintf(stderr, "%-12s %6d -> %6d vertices, %d pairs\n", s.name.c_str(),
                   raw.num_vertices(), out.num_vertices(), carried);
    } catch (const pcofm::Error& e) {
      std::cerr << "remesh_dataset: " << e.what() << '\n';
      return 1;
    }
  }
  return 0;
}
