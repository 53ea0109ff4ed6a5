#include "pcofm/geometry/sdf.h"

#include <CGAL/mesh_segmentation.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>
#include <vector>

#include "geometry/edge_graph.h"
#include "mesh/cgal_mesh.h"
#include "mesh/mesh_checks.h"
#include "pcofm/error.h"
#include "pcofm/parallel.h"

namespace pcofm {

namespace {

using Mesh = internal::CgalMesh;
using PointMap = boost::property_map<Mesh, boost::vertex_point_t>::type;
// CGAL's own ray casting (the class CGAL::sdf_values uses). Its
// calculate_sdf_values takes any range of faces and is const, so chunks of faces
// can share one AABB tree across threads; each face's value is computed
// independently, so the result does not depend on the thread count.
using Calculator = CGAL::internal::SDF_calculation<Mesh, PointMap, internal::CgalKernel>;
using FaceValues = Mesh::Property_map<Mesh::Face_index, double>;

void CastRays(const Calculator& calc, const std::vector<Mesh::Face_index>& faces,
              const SdfOptions& options, FaceValues values) {
  const int nf = static_cast<int>(faces.size());
  constexpr int kChunk = 512;
  ParallelFor((nf + kChunk - 1) / kChunk, [&](int c) {
    const auto begin = faces.begin() + static_cast<std::ptrdiff_t>(c) * kChunk;
    const auto end = faces.begin() + std::min<std::ptrdiff_t>(nf, (c + 1LL) * kChunk);
    calc.calculate_sdf_values(begin, end, options.cone_angle,
                              static_cast<std::size_t>(options.num_rays), values);
  });
}

double FaceArea(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, Eigen::Index t) {
  const Eigen::Vector3d a = V.row(F(t, 0)), b = V.row(F(t, 1)), c = V.row(F(t, 2));
  return 0.5 * (b - a).cross(c - a).norm();
}

// Every face: CGAL::sdf_values semantics.
Eigen::VectorXd AllFaces(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, Mesh& mesh,
                         const Calculator& calc, const SdfOptions& options) {
  FaceValues sdf = mesh.add_property_map<Mesh::Face_index, double>("f:pcofm_sdf", -1.0).first;
  std::vector<Mesh::Face_index> faces(mesh.faces().begin(), mesh.faces().end());
  const int nf = static_cast<int>(faces.size());
  CastRays(calc, faces, options, sdf);
  // No hit at all (a flat sheet): nothing to fill the faces from (CGAL's postprocessing
  // would return arbitrary values); ShapeDiameterFunction decides.
  if (std::none_of(faces.begin(), faces.end(), [&](Mesh::Face_index f) { return sdf[f] >= 0; }))
    return Eigen::VectorXd::Zero(V.rows());
  std::vector<double> face_value(static_cast<size_t>(nf));
  if (options.postprocess) {
    // Fills faces without a hit, smooths (bilateral), maps linearly to [0, 1];
    // undo the linear map so the result is normalised by the maximum only.
    const auto [lo, hi] = CGAL::sdf_values_postprocessing(mesh, sdf);
    for (int t = 0; t < nf; ++t) face_value[t] = lo + sdf[faces[t]] * (hi - lo);
  } else {
    double min_valid = std::numeric_limits<double>::infinity();
    for (int t = 0; t < nf; ++t)
      if (sdf[faces[t]] >= 0) min_valid = std::min(min_valid, sdf[faces[t]]);
    if (!std::isfinite(min_valid)) min_valid = 0;
    for (int t = 0; t < nf; ++t) face_value[t] = sdf[faces[t]] >= 0 ? sdf[faces[t]] : min_valid;
  }
  const Eigen::Index n = V.rows();
  Eigen::VectorXd num = Eigen::VectorXd::Zero(n), den = Eigen::VectorXd::Zero(n);
  for (int t = 0; t < nf; ++t) {
    const double area = FaceArea(V, F, t) + 1e-300;
    for (int k = 0; k < 3; ++k) {
      num(F(t, k)) += area * face_value[t];
      den(F(t, k)) += area;
    }
  }
  Eigen::VectorXd out = Eigen::VectorXd::Zero(n);
  for (Eigen::Index v = 0; v < n; ++v)
    if (den(v) > 0) out(v) = num(v) / den(v);
  return out;
}

// About `target` faces spread evenly: the face whose centroid is nearest the
// centre of each occupied cell of a uniform grid (cell side sqrt(area / target)).
std::vector<int> SampleFaces(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, int target) {
  const Eigen::Index nf = F.rows();
  double area = 0;
  for (Eigen::Index t = 0; t < nf; ++t) area += FaceArea(V, F, t);
  const double cell = std::sqrt(area / target);
  if (!(cell > 0)) throw Error("V", "mesh has zero area");
  const Eigen::RowVector3d lo = V.colwise().minCoeff();
  struct Best {
    int face;
    double d2;
  };
  std::unordered_map<long long, Best> best;
  best.reserve(static_cast<size_t>(2 * target));
  for (Eigen::Index t = 0; t < nf; ++t) {
    const Eigen::RowVector3d c = (V.row(F(t, 0)) + V.row(F(t, 1)) + V.row(F(t, 2))) / 3.0;
    const Eigen::RowVector3d g = (c - lo) / cell;
    const long long i = static_cast<long long>(g(0)), j = static_cast<long long>(g(1)),
                    k = static_cast<long long>(g(2));
    const double d2 = (g - Eigen::RowVector3d(i + 0.5, j + 0.5, k + 0.5)).squaredNorm();
    const long long key = (i * 1000003LL + j) * 1000003LL + k;
    auto [it, inserted] = best.emplace(key, Best{static_cast<int>(t), d2});
    if (!inserted && (d2 < it->second.d2 || (d2 == it->second.d2 && t < it->second.face)))
      it->second = Best{static_cast<int>(t), d2};
  }
  std::vector<int> faces;
  faces.reserve(best.size());
  for (const auto& kv : best) faces.push_back(kv.second.face);
  std::sort(faces.begin(), faces.end());
  return faces;
}

Eigen::VectorXd Sampled(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, Mesh& mesh,
                        const Calculator& calc, const SdfOptions& options) {
  const std::vector<int> sample = SampleFaces(V, F, options.max_samples);
  FaceValues sdf = mesh.add_property_map<Mesh::Face_index, double>("f:pcofm_sdf", -1.0).first;
  std::vector<Mesh::Face_index> faces;
  faces.reserve(sample.size());
  for (int t : sample) faces.push_back(Mesh::Face_index(t));
  CastRays(calc, faces, options, sdf);

  // Seeds: the corners of sampled faces with a value (a corner shared by several
  // sampled faces takes their mean).
  const Eigen::Index n = V.rows();
  Eigen::VectorXd seed_sum = Eigen::VectorXd::Zero(n), seed_count = Eigen::VectorXd::Zero(n);
  for (int t : sample) {
    const double s = sdf[Mesh::Face_index(t)];
    if (s < 0) continue;
    for (int k = 0; k < 3; ++k) {
      seed_sum(F(t, k)) += s;
      seed_count(F(t, k)) += 1;
    }
  }
  std::vector<int> seeds;
  for (Eigen::Index v = 0; v < n; ++v)
    if (seed_count(v) > 0) seeds.push_back(static_cast<int>(v));
  if (seeds.empty()) return Eigen::VectorXd::Zero(n);  // no hit: ShapeDiameterFunction decides

  // Nearest seed along edges: Dijkstra from every seed, carrying its value.
  const auto g = internal::BuildEdgeGraph(V, F);
  std::vector<double> dist(static_cast<size_t>(n), std::numeric_limits<double>::infinity());
  Eigen::VectorXd value = Eigen::VectorXd::Zero(n);
  std::vector<int> label(static_cast<size_t>(n), -1);
  {
    std::vector<std::pair<double, int>> heap;
    for (int s : seeds) {
      dist[s] = 0;
      label[s] = s;
      heap.emplace_back(0.0, s);
    }
    auto cmp = [](const auto& a, const auto& b) { return a > b; };
    std::make_heap(heap.begin(), heap.end(), cmp);
    while (!heap.empty()) {
      std::pop_heap(heap.begin(), heap.end(), cmp);
      const auto [d, v] = heap.back();
      heap.pop_back();
      if (d > dist[v]) continue;
      for (int e = g.offset[v]; e < g.offset[v + 1]; ++e) {
        const int w = g.nbr[e];
        const double nd = d + g.len[e];
        if (nd < dist[w] || (nd == dist[w] && label[v] < label[w])) {
          dist[w] = nd;
          label[w] = label[v];
          heap.emplace_back(nd, w);
          std::push_heap(heap.begin(), heap.end(), cmp);
        }
      }
    }
  }
  for (Eigen::Index v = 0; v < n; ++v)
    if (label[v] >= 0) value(v) = seed_sum(label[v]) / seed_count(label[v]);

  // Neighbour averaging (Jacobi): each vertex becomes the mean of itself and its
  // neighbours.
  Eigen::VectorXd next(n);
  for (int it = 0; it < options.smoothing_iterations; ++it) {
    for (Eigen::Index v = 0; v < n; ++v) {
      double sum = value(v);
      for (int e = g.offset[v]; e < g.offset[v + 1]; ++e) sum += value(g.nbr[e]);
      next(v) = sum / (1 + g.offset[v + 1] - g.offset[v]);
    }
    value.swap(next);
  }
  return value;
}

}  // namespace

Eigen::VectorXd ShapeDiameterFunction(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                                      const SdfOptions& options) {
  internal::CheckTriangleMesh(V, F);
  if (options.num_rays < 1 || options.num_rays > 10000)
    throw Error("num_rays", "number of rays must be between 1 and 10000");
  if (!(options.cone_angle > 0) || !(options.cone_angle < M_PI))
    throw Error("cone_angle", "cone angle must be in (0, pi)");
  if (options.max_samples < 0) throw Error("max_samples", "sample count must be non-negative");
  if (options.smoothing_iterations < 0 || options.smoothing_iterations > 10000)
    throw Error("smoothing_iterations", "must be between 0 and 10000");
  internal::CgalMeshView view = internal::ToCgalMesh(V, F, "F");
  Mesh& mesh = view.mesh;
  const PointMap vpm = get(boost::vertex_point, mesh);
  const Calculator calc(mesh, vpm, false, true);
  const bool all = options.max_samples == 0 || options.max_samples >= F.rows();
  Eigen::VectorXd out =
      all ? AllFaces(V, F, mesh, calc, options) : Sampled(V, F, mesh, calc, options);
  const double mx = out.maxCoeff();
  if (!(mx > 0)) {
    if (options.zero_without_hits) return Eigen::VectorXd::Zero(out.size());
    throw Error("sdf", "no ray hit the surface (is the mesh closed?)");
  }
  return out / mx;
}

}  // namespace pcofm
