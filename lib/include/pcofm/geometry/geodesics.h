// pcofm/geometry/geodesics.h - geodesic distances on a triangle mesh, and regions built from them.
//
// Three ways to measure d_g(source, x) for every vertex x, from cheapest to exact:
//  - DijkstraDistances: shortest paths along mesh edges (an upper bound, a few
//    percent too long on irregular meshes); good for sampling and averages.
//  - HeatGeodesics (Crane et al. 2013): one backward-Euler heat step
//    (M + t W) u = delta_sources for t = time_factor * h^2, h the root mean square
//    edge length, X = -grad |u| / |grad |u|| per face (|u| as CGAL does: heat that
//    turns negative across non-Delaunay edges must not reverse X), then the
//    Poisson problem W phi = div X (regularised as (W + 1e-6/area M) phi = div X),
//    phi shifted so that its mean over the sources of each connected component is
//    0, and clamped at 0. The two Cholesky factorisations are made once in the
//    constructor and reused by every query, from any thread; DistanceMatrix
//    solves many sources at once (multi right-hand side batches, spread over up
//    to 2 threads; results do not depend on the thread count). With
//    intrinsic_delaunay the operators are built on the intrinsic Delaunay
//    triangulation (edge flips on edge lengths, as CGAL's Intrinsic_Delaunay mode),
//    more accurate on meshes with obtuse or needle triangles. Boundaries get the
//    natural (Neumann) condition. backend = kCgal wraps CGAL's Heat_method_3 instead
//    (CGAL's time step, the squared mean edge length; one source set per solve, no
//    batching), for comparison.
//    Defaults, from the exact-distance comparison in docs/geometry.md (mean
//    relative error against exact distances, 10 TOSCA/SCAPE meshes): intrinsic
//    Delaunay on, and h the RMS rather than the mean edge length (TOSCA meshes mix
//    0.02- and 2.7-unit edges, and with the mean, t is too short for the coarse
//    parts). Errors: 1.45% with the defaults; 2.1% with the mean edge length;
//    6.2% with neither (CGAL's Direct mode, same numbers); Dijkstra 5.2%.
//  - ExactGeodesicDistances: CGAL Surface_mesh_shortest_path (Xin-Wang / MMP),
//    exact polyhedral distances, for a few sources (about 6 s per source on a
//    52k-vertex mesh). Non-manifold vertices are cut into one copy per fan for
//    CGAL, and paths through them are restored exactly (one extra solve per such
//    vertex, up to 64 of them).
// Distances are in mesh units; unreachable vertices (other components) get +inf.
//
// Regions: GeodesicDisk is {x : d(x) < radius}; GeodesicStrips cuts a disk into
// `num_strips` rings of equal radial width, as indicator columns (#V x num_strips).
#pragma once

#include <memory>
#include <vector>

#include <Eigen/Core>

namespace pcofm {

// Multi-source Dijkstra along edges: distance to the nearest source. #V.
Eigen::VectorXd DijkstraDistances(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                                  const std::vector<int>& sources);

enum class HeatBackend {
  kPcofm,  // this library's implementation (CHOLMOD, batched multi-source solves)
  kCgal,   // CGAL::Heat_method_3::Surface_mesh_geodesic_distances_3 (needs a manifold mesh)
};

struct HeatGeodesicsOptions {
  double time_factor = 1.0;        // t = time_factor * (RMS edge length)^2
  bool intrinsic_delaunay = true;  // build the operators on the intrinsic Delaunay mesh
  HeatBackend backend = HeatBackend::kPcofm;
};

class HeatGeodesics {
 public:
  // V: #V x 3, F: #F x 3. Factorises the heat and Poisson systems.
  HeatGeodesics(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                const HeatGeodesicsOptions& options = {});
  ~HeatGeodesics();
  HeatGeodesics(HeatGeodesics&&) noexcept;
  HeatGeodesics& operator=(HeatGeodesics&&) noexcept;

  // Distance from the nearest of `sources` (heat started from all of them). #V.
  Eigen::VectorXd Distance(const std::vector<int>& sources) const;
  // One column per source: #V x sources.size(); sources solved in batches.
  Eigen::MatrixXd DistanceMatrix(const std::vector<int>& sources) const;

  int num_vertices() const;
  // Edge flips made to reach the intrinsic Delaunay triangulation (0 unless
  // intrinsic_delaunay, or with the CGAL backend).
  int num_flips() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// One-shot heat-method distance from `sources` (nearest source). #V.
Eigen::VectorXd HeatGeodesicDistance(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                                     const std::vector<int>& sources,
                                     const HeatGeodesicsOptions& options = {});

// Exact polyhedral geodesic distance from each source: #V x sources.size().
// Sources run on up to 2 threads. \throw pcofm::Error("F", ...) unless the mesh is
// an oriented manifold (CGAL's Surface_mesh must accept every face).
Eigen::MatrixXd ExactGeodesicDistances(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                                       const std::vector<int>& sources);

enum class GeodesicMethod { kDijkstra, kHeat, kExact };

struct FarthestPointOptions {
  int count = 150;
  int first = -1;  // first sample; -1: the vertex farthest from vertex 0 (see below)
  GeodesicMethod method = GeodesicMethod::kDijkstra;
};

// Geodesic farthest-point sampling: sample j+1 is the vertex farthest from samples
// 0..j (ties: the smallest index; unreachable vertices count as infinitely far, so
// every connected component is sampled before any gets a second sample; vertices
// in no face are never sampled, and `first = -1` measures from the first vertex
// in a face). Returns
// `count` vertex indices; if `distances` is given it receives #V x count, the
// distance from each sample. With kDijkstra the sampling itself runs pruned
// Dijkstra searches (each touches only the new sample's Voronoi cell) and the
// distance columns are computed afterwards on up to 2 threads. With kHeat, each
// sample costs one heat-method solve; with kExact one exact solve (slow: seconds
// per sample on 50k vertices).
// \throw pcofm::Error("count", ...) unless 1 <= count <= number of vertices in faces;
// ("first", ...) if out of range.
std::vector<int> FarthestPointSampling(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                                       const FarthestPointOptions& options,
                                       Eigen::MatrixXd* distances = nullptr);

// Vertices with distance(x) < radius, ascending index order.
// \throw pcofm::Error("radius", ...) if radius is negative or NaN.
std::vector<int> GeodesicDisk(const Eigen::VectorXd& distance, double radius);

// #V x num_strips indicators: column s is 1 where s*radius/n <= distance < (s+1)*radius/n.
// The columns sum to the indicator of GeodesicDisk(distance, radius).
// \throw pcofm::Error("radius" / "num_strips", ...) unless radius > 0 and num_strips >= 1.
Eigen::MatrixXd GeodesicStrips(const Eigen::VectorXd& distance, double radius, int num_strips);

}  // namespace pcofm
