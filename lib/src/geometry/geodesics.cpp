#include "pcofm/geometry/geodesics.h"

#ifndef CGAL_EIGEN3_ENABLED
#define CGAL_EIGEN3_ENABLED 1
#endif

#include <CGAL/Heat_method_3/Surface_mesh_geodesic_distances_3.h>
#include <CGAL/Surface_mesh_shortest_path.h>
#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>

#include "geometry/edge_graph.h"
#include "geometry/sparse_cholesky.h"
#include "geometry/triangulation.h"
#include "mesh/cgal_mesh.h"
#include "mesh/mesh_checks.h"
#include "pcofm/error.h"
#include "pcofm/parallel.h"

namespace pcofm {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Sources per multi right-hand-side solve. Fixed, so results never depend on the
// number of threads.
constexpr int kBatch = 16;

std::vector<char> ReferencedVertices(const Eigen::MatrixXi& F, Eigen::Index n) {
  std::vector<char> used(static_cast<size_t>(n), 0);
  for (Eigen::Index t = 0; t < F.rows(); ++t)
    for (int c = 0; c < 3; ++c) used[F(t, c)] = 1;
  return used;
}

// Connected component of each vertex (through faces); -1 for a vertex in no face.
std::vector<int> VertexComponents(const Eigen::MatrixXi& F, Eigen::Index n) {
  std::vector<int> parent(static_cast<size_t>(n));
  for (Eigen::Index v = 0; v < n; ++v) parent[v] = static_cast<int>(v);
  auto find = [&](int v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  for (Eigen::Index t = 0; t < F.rows(); ++t)
    for (int c = 1; c < 3; ++c) {
      const int a = find(F(t, 0)), b = find(F(t, c));
      if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
  const auto used = ReferencedVertices(F, n);
  std::vector<int> label(static_cast<size_t>(n), -1), id(static_cast<size_t>(n), -1);
  int count = 0;
  for (Eigen::Index v = 0; v < n; ++v) {
    if (!used[v]) continue;
    const int r = find(static_cast<int>(v));
    if (id[r] < 0) id[r] = count++;
    label[v] = id[r];
  }
  return label;
}

}  // namespace

Eigen::VectorXd DijkstraDistances(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                                  const std::vector<int>& sources) {
  internal::CheckTriangleMesh(V, F);
  internal::CheckVertexIndices(sources, static_cast<int>(V.rows()), "sources");
  const auto g = internal::BuildEdgeGraph(V, F);
  Eigen::VectorXd d(V.rows());
  internal::Dijkstra(g, sources, d.data());
  return d;
}

// ---------------------------------------------------------------------------
// Heat method.

namespace {

using CgalHeatDirect =
    CGAL::Heat_method_3::Surface_mesh_geodesic_distances_3<internal::CgalMesh,
                                                           CGAL::Heat_method_3::Direct>;
using CgalHeatIdt =
    CGAL::Heat_method_3::Surface_mesh_geodesic_distances_3<internal::CgalMesh,
                                                           CGAL::Heat_method_3::Intrinsic_Delaunay>;

}  // namespace

struct HeatGeodesics::Impl {
  int n = 0;
  int flips = 0;
  HeatGeodesicsOptions options;
  // pcofm backend
  Eigen::MatrixXi F;  // #T x 3 (intrinsic after flips)
  Eigen::MatrixXd H;  // #T x 6: corner c's vector rot90(e_c) / 2 in the face's 2D frame
  std::unique_ptr<internal::SparseCholesky> heat, poisson;
  std::vector<char> referenced;
  std::vector<int> component;  // per vertex, -1 if in no face
  int num_components = 0;
  // CGAL backend (CGAL's solver object is not thread-safe: queries are serialised)
  std::unique_ptr<internal::CgalMeshView> mesh;
  std::unique_ptr<CgalHeatDirect> cgal_direct;
  std::unique_ptr<CgalHeatIdt> cgal_idt;
  mutable std::mutex cgal_mutex;

  // Distances for the columns of `delta` (#V x m source indicators).
  Eigen::MatrixXd Solve(const Eigen::MatrixXd& delta,
                        const std::vector<std::vector<int>>& source_sets) const;
  Eigen::VectorXd SolveCgal(const std::vector<int>& sources) const;
};

Eigen::MatrixXd HeatGeodesics::Impl::Solve(const Eigen::MatrixXd& delta,
                                           const std::vector<std::vector<int>>& sets) const {
  const Eigen::MatrixXd U = heat->Solve(delta);
  const Eigen::Index m = delta.cols();
  Eigen::MatrixXd div = Eigen::MatrixXd::Zero(n, m);
  for (Eigen::Index t = 0; t < F.rows(); ++t) {
    const int a = F(t, 0), b = F(t, 1), c = F(t, 2);
    const double h0x = H(t, 0), h0y = H(t, 1), h1x = H(t, 2), h1y = H(t, 3), h2x = H(t, 4),
                 h2y = H(t, 5);
    for (Eigen::Index j = 0; j < m; ++j) {
      // |u|, as CGAL does: where the cotangent weights are negative (non-Delaunay
      // edges) the far-field heat can change sign, and the sign flip would turn
      // the gradient around (85% mean error instead of 13% on TOSCA david0).
      const double ua = std::abs(U(a, j)), ub = std::abs(U(b, j)), uc = std::abs(U(c, j));
      // grad u is proportional to sum_c u_c H_c (the 1 / area factor cancels).
      const double gx = ua * h0x + ub * h1x + uc * h2x;
      const double gy = ua * h0y + ub * h1y + uc * h2y;
      const double norm = std::sqrt(gx * gx + gy * gy);
      if (!(norm > 0)) continue;
      const double xx = -gx / norm, xy = -gy / norm;
      div(a, j) += h0x * xx + h0y * xy;
      div(b, j) += h1x * xx + h1y * xy;
      div(c, j) += h2x * xx + h2y * xy;
    }
  }
  Eigen::MatrixXd phi = poisson->Solve(div);
  // phi is defined up to a constant per connected component: shift each component
  // by the mean of phi over its sources; components without a source are +inf.
  std::vector<double> shift(static_cast<size_t>(num_components));
  std::vector<int> count(static_cast<size_t>(num_components));
  for (Eigen::Index j = 0; j < m; ++j) {
    std::fill(shift.begin(), shift.end(), 0.0);
    std::fill(count.begin(), count.end(), 0);
    for (int s : sets[j]) {
      shift[component[s]] += phi(s, j);
      ++count[component[s]];
    }
    for (int c = 0; c < num_components; ++c) shift[c] = count[c] > 0 ? shift[c] / count[c] : kInf;
    for (int v = 0; v < n; ++v) {
      const int c = component[v];
      phi(v, j) = c >= 0 && count[c] > 0 ? std::max(0.0, phi(v, j) - shift[c]) : kInf;
    }
    for (int s : sets[j]) phi(s, j) = 0;
  }
  return phi;
}

Eigen::VectorXd HeatGeodesics::Impl::SolveCgal(const std::vector<int>& sources) const {
  std::lock_guard<std::mutex> lock(cgal_mutex);
  auto& cm = mesh->mesh;
  auto dist =
      cm.add_property_map<internal::CgalMesh::Vertex_index, double>("v:pcofm_dist", 0).first;
  auto run = [&](auto& hm) {
    hm.clear_sources();
    for (int s : sources)
      for (int c : mesh->Copies(s)) hm.add_source(internal::CgalMesh::Vertex_index(c));
    hm.estimate_geodesic_distances(dist);
  };
  if (cgal_idt)
    run(*cgal_idt);
  else
    run(*cgal_direct);
  Eigen::VectorXd d = Eigen::VectorXd::Constant(n, kInf);
  for (size_t c = 0; c < mesh->original.size(); ++c) {
    const int v = mesh->original[c];
    if (referenced[v]) d(v) = std::min(d(v), dist[internal::CgalMesh::Vertex_index(c)]);
  }
  cm.remove_property_map(dist);
  return d;
}

HeatGeodesics::HeatGeodesics(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                             const HeatGeodesicsOptions& options)
    : impl_(std::make_unique<Impl>()) {
  internal::CheckTriangleMesh(V, F);
  if (!(options.time_factor > 0) || !std::isfinite(options.time_factor))
    throw Error("time_factor", "time factor must be positive");
  Impl& I = *impl_;
  I.n = static_cast<int>(V.rows());
  I.options = options;
  I.referenced = ReferencedVertices(F, V.rows());
  I.component = VertexComponents(F, V.rows());
  for (int c : I.component) I.num_components = std::max(I.num_components, c + 1);

  if (options.backend == HeatBackend::kCgal) {
    if (options.time_factor != 1.0)
      throw Error("time_factor", "the cgal backend supports only time factor 1");
    I.mesh = std::make_unique<internal::CgalMeshView>(internal::ToCgalMesh(V, F, "F"));
    if (options.intrinsic_delaunay)
      I.cgal_idt = std::make_unique<CgalHeatIdt>(I.mesh->mesh);
    else
      I.cgal_direct = std::make_unique<CgalHeatDirect>(I.mesh->mesh);
    return;
  }

  auto T = internal::FromPositions(V, F);
  // h = root mean square edge length (see geodesics.h for why not the mean).
  const double h = std::sqrt(T.L.array().square().mean());
  if (!(h > 0)) throw Error("V", "mesh has no edge of positive length");
  if (options.intrinsic_delaunay) I.flips = internal::IntrinsicDelaunayFlips(&T);
  Eigen::MatrixXd cot;
  Eigen::VectorXd area;
  internal::CornerCotangents(T, &cot, &area);
  const Eigen::SparseMatrix<double> W = internal::AssembleStiffness(T.F, cot, I.n);
  Eigen::VectorXd mass = internal::AssembleLumpedMass(T.F, area, I.n);
  const double total_area = area.sum();
  if (!(total_area > 0)) throw Error("V", "mesh has zero area");
  // Unreferenced vertices get a unit-size diagonal so both systems stay definite.
  const double mean_mass = total_area / I.n;
  for (int v = 0; v < I.n; ++v)
    if (!I.referenced[v] || !(mass(v) > 0)) mass(v) = mean_mass;

  // Per-face 2D frames: corner 0 at the origin, corner 1 on the x axis.
  I.F = T.F;
  I.H.resize(T.F.rows(), 6);
  for (Eigen::Index t = 0; t < T.F.rows(); ++t) {
    const double l0 = T.L(t, 0), l1 = T.L(t, 1), l2 = T.L(t, 2);
    if (!(area(t) > 0) || !(l2 > 0)) {
      I.H.row(t).setZero();
      continue;
    }
    const double px = (l2 * l2 + l1 * l1 - l0 * l0) / (2 * l2);
    const double py = 2 * area(t) / l2;
    const Eigen::Vector2d p[3] = {{0, 0}, {l2, 0}, {px, py}};
    for (int c = 0; c < 3; ++c) {
      const Eigen::Vector2d e = p[(c + 2) % 3] - p[(c + 1) % 3];
      I.H(t, 2 * c) = -0.5 * e.y();
      I.H(t, 2 * c + 1) = 0.5 * e.x();
    }
  }
  const double t = options.time_factor * h * h;
  Eigen::SparseMatrix<double> Mdiag(I.n, I.n);
  Mdiag.reserve(Eigen::VectorXi::Constant(I.n, 1));
  for (int v = 0; v < I.n; ++v) Mdiag.insert(v, v) = mass(v);
  // Both systems have W's pattern (its diagonal included): one symbolic analysis.
  std::vector<Eigen::SparseMatrix<double>> systems;
  systems.emplace_back(Mdiag + t * W);
  systems.emplace_back(W + (1e-6 / total_area) * Mdiag);
  auto factors = internal::SparseCholesky::SamePattern(std::move(systems), "heat geodesics");
  I.heat = std::move(factors[0]);
  I.poisson = std::move(factors[1]);
}

HeatGeodesics::~HeatGeodesics() = default;
HeatGeodesics::HeatGeodesics(HeatGeodesics&&) noexcept = default;
HeatGeodesics& HeatGeodesics::operator=(HeatGeodesics&&) noexcept = default;

int HeatGeodesics::num_vertices() const { return impl_->n; }
int HeatGeodesics::num_flips() const { return impl_->flips; }

Eigen::VectorXd HeatGeodesics::Distance(const std::vector<int>& sources) const {
  internal::CheckVertexIndices(sources, impl_->n, "sources");
  for (int s : sources)
    if (!impl_->referenced[s]) throw Error("sources", "source vertex belongs to no face");
  if (impl_->mesh) return impl_->SolveCgal(sources);
  Eigen::MatrixXd delta = Eigen::MatrixXd::Zero(impl_->n, 1);
  for (int s : sources) delta(s, 0) = 1.0;
  return impl_->Solve(delta, {sources}).col(0);
}

Eigen::MatrixXd HeatGeodesics::DistanceMatrix(const std::vector<int>& sources) const {
  internal::CheckVertexIndices(sources, impl_->n, "sources", false);
  for (int s : sources)
    if (!impl_->referenced[s]) throw Error("sources", "source vertex belongs to no face");
  const int m = static_cast<int>(sources.size());
  internal::CheckAllocation(impl_->n, m, sizeof(double), "sources");
  Eigen::MatrixXd D(impl_->n, m);
  if (impl_->mesh) {
    for (int j = 0; j < m; ++j) D.col(j) = impl_->SolveCgal({sources[j]});
    return D;
  }
  const int batches = (m + kBatch - 1) / kBatch;
  ParallelFor(batches, [&](int b) {
    const int begin = b * kBatch, count = std::min(kBatch, m - begin);
    Eigen::MatrixXd delta = Eigen::MatrixXd::Zero(impl_->n, count);
    std::vector<std::vector<int>> sets(count);
    for (int j = 0; j < count; ++j) {
      delta(sources[begin + j], j) = 1.0;
      sets[j] = {sources[begin + j]};
    }
    D.middleCols(begin, count) = impl_->Solve(delta, sets);
  });
  return D;
}

Eigen::VectorXd HeatGeodesicDistance(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                                     const std::vector<int>& sources,
                                     const HeatGeodesicsOptions& options) {
  return HeatGeodesics(V, F, options).Distance(sources);
}

// ---------------------------------------------------------------------------
// Exact geodesics (CGAL Surface_mesh_shortest_path).

Eigen::MatrixXd ExactGeodesicDistances(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                                       const std::vector<int>& sources) {
  internal::CheckTriangleMesh(V, F);
  internal::CheckVertexIndices(sources, static_cast<int>(V.rows()), "sources", false);
  const internal::CgalMeshView view = internal::ToCgalMesh(V, F, "F");
  const internal::CgalMesh& mesh = view.mesh;
  const auto referenced = ReferencedVertices(F, V.rows());
  using Traits = CGAL::Surface_mesh_shortest_path_traits<internal::CgalKernel, internal::CgalMesh>;
  using ShortestPath = CGAL::Surface_mesh_shortest_path<Traits>;
  const int n = static_cast<int>(V.rows()), m = static_cast<int>(sources.size());
  internal::CheckAllocation(n, m, sizeof(double), "sources");

  // Distances on the CGAL mesh, where non-manifold vertices are cut into one
  // copy per fan; a vertex's distance is the minimum over its copies.
  auto direct = [&](int s, double* out) {
    std::fill(out, out + n, kInf);
    if (!referenced[s]) {
      out[s] = 0;
      return;
    }
    ShortestPath sp(mesh);
    for (int c : view.Copies(s)) sp.add_source_point(internal::CgalMesh::Vertex_index(c));
    sp.build_sequence_tree();
    for (size_t c = 0; c < view.original.size(); ++c) {
      const int v = view.original[c];
      if (!referenced[v]) continue;
      const double d =
          sp.shortest_distance_to_source_points(internal::CgalMesh::Vertex_index(c)).first;
      if (d >= 0) out[v] = std::min(out[v], d);
    }
    out[s] = 0;
  };

  // Paths through non-manifold vertices (pinches): d(s, x) = min(direct(s, x),
  // min_{p, q} direct(s, q) + P*(q, p) + direct(p, x)), P* the shortest pinch-to-pinch
  // distances. Exact for any number of crossings; one extra solve per pinch.
  std::vector<int> pinches;
  for (size_t c = static_cast<size_t>(n); c < view.original.size(); ++c)
    if (pinches.empty() || pinches.back() != view.original[c]) pinches.push_back(view.original[c]);
  std::sort(pinches.begin(), pinches.end());
  pinches.erase(std::unique(pinches.begin(), pinches.end()), pinches.end());
  constexpr size_t kMaxPinches = 64;
  if (pinches.size() > kMaxPinches) {
    LOG(WARNING) << "exact geodesics: " << pinches.size()
                 << " non-manifold vertices; paths through them are ignored";
    pinches.clear();
  }
  const int np = static_cast<int>(pinches.size());
  Eigen::MatrixXd E(n, np);  // direct distance from each pinch
  ParallelFor(np, [&](int p) { direct(pinches[p], E.col(p).data()); });
  Eigen::MatrixXd closure(np, np);
  for (int p = 0; p < np; ++p)
    for (int q = 0; q < np; ++q) closure(p, q) = E(pinches[q], p);
  for (int r = 0; r < np; ++r)
    for (int p = 0; p < np; ++p)
      for (int q = 0; q < np; ++q)
        closure(p, q) = std::min(closure(p, q), closure(p, r) + closure(r, q));

  Eigen::MatrixXd D(n, m);
  ParallelFor(m, [&](int j) {
    direct(sources[j], D.col(j).data());
    if (np == 0) return;
    Eigen::VectorXd via(np);  // shortest distance from the source to each pinch
    for (int p = 0; p < np; ++p) {
      via(p) = kInf;
      for (int q = 0; q < np; ++q) via(p) = std::min(via(p), D(pinches[q], j) + closure(q, p));
    }
    for (int p = 0; p < np; ++p)
      if (std::isfinite(via(p))) D.col(j) = D.col(j).cwiseMin((E.col(p).array() + via(p)).matrix());
  });
  return D;
}

// ---------------------------------------------------------------------------
// Sampling and regions.

std::vector<int> FarthestPointSampling(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                                       const FarthestPointOptions& options,
                                       Eigen::MatrixXd* distances) {
  internal::CheckTriangleMesh(V, F);
  const int n = static_cast<int>(V.rows());
  const auto referenced = ReferencedVertices(F, V.rows());
  const int usable = static_cast<int>(std::count(referenced.begin(), referenced.end(), 1));
  if (options.count < 1 || options.count > usable)
    throw Error("count", "sample count must be between 1 and the number of vertices in faces");
  if (options.first < -1 || options.first >= n) throw Error("first", "vertex index out of range");
  const int count = options.count;
  if (distances) internal::CheckAllocation(n, count, sizeof(double), "count");
  std::vector<int> samples;
  samples.reserve(static_cast<size_t>(count));

  if (options.method == GeodesicMethod::kDijkstra) {
    const auto g = internal::BuildEdgeGraph(V, F);
    samples = internal::FarthestPointSamples(g, count, options.first);
    if (distances) {
      distances->resize(n, count);
      ParallelFor(count,
                  [&](int j) { internal::Dijkstra(g, {samples[j]}, distances->col(j).data()); });
    }
    return samples;
  }

  // Heat or exact: one full solve per sample, sequential by nature.
  std::unique_ptr<HeatGeodesics> heat;
  if (options.method == GeodesicMethod::kHeat) heat = std::make_unique<HeatGeodesics>(V, F);
  auto solve = [&](int s) -> Eigen::VectorXd {
    if (heat) return heat->Distance({s});
    return ExactGeodesicDistances(V, F, {s}).col(0);
  };
  auto mask_isolated = [&](Eigen::VectorXd& d) {
    for (int v = 0; v < n; ++v)
      if (!referenced[v]) d(v) = -kInf;
  };
  int first = options.first;
  if (first < 0) {
    const int start =
        static_cast<int>(std::find(referenced.begin(), referenced.end(), 1) - referenced.begin());
    Eigen::VectorXd d0 = solve(start);
    mask_isolated(d0);
    first = internal::ArgMax(d0.data(), n);
  }
  if (distances) distances->resize(n, count);
  Eigen::VectorXd bound = Eigen::VectorXd::Constant(n, kInf);
  mask_isolated(bound);
  samples.push_back(first);
  for (int j = 0;; ++j) {
    const Eigen::VectorXd d = solve(samples[j]);
    if (distances) distances->col(j) = d;
    bound = bound.cwiseMin(d);
    mask_isolated(bound);
    for (int s : samples) bound(s) = 0;
    if (j + 1 == count) break;
    samples.push_back(internal::ArgMax(bound.data(), n));
  }
  return samples;
}

std::vector<int> GeodesicDisk(const Eigen::VectorXd& distance, double radius) {
  if (!(radius >= 0)) throw Error("radius", "radius must be non-negative");
  std::vector<int> out;
  for (Eigen::Index v = 0; v < distance.size(); ++v)
    if (distance(v) < radius) out.push_back(static_cast<int>(v));
  return out;
}

Eigen::MatrixXd GeodesicStrips(const Eigen::VectorXd& distance, double radius, int num_strips) {
  if (!(radius > 0) || !std::isfinite(radius)) throw Error("radius", "radius must be positive");
  if (num_strips < 1) throw Error("num_strips", "at least one strip is needed");
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(distance.size(), num_strips);
  auto edge = [&](int s) { return s * radius / num_strips; };
  for (Eigen::Index v = 0; v < distance.size(); ++v) {
    const double d = distance(v);
    if (!(d >= 0) || !(d < radius)) continue;
    // Start from the quotient and correct it, so the strip matches the documented
    // half-open intervals exactly.
    int s = std::clamp(static_cast<int>(d * num_strips / radius), 0, num_strips - 1);
    while (s > 0 && d < edge(s)) --s;
    while (s + 1 < num_strips && d >= edge(s + 1)) ++s;
    S(v, s) = 1.0;
  }
  return S;
}

}  // namespace pcofm
