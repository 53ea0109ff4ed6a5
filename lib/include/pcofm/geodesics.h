// pcofm/geodesics.h - geodesic distances on a triangle mesh, and regions built from them.
//
// Three ways to measure d_g(source, x) for every vertex x, from cheapest to exact:
//  - DijkstraDistances: shortest paths along mesh edges (an upper bound, a few
//    percent too long on irregular meshes); good for sampling and averages.
//  - HeatGeodesics (Crane et al. 2013): heat flow for time t = time_factor * h^2
//    (h the mean edge length), normalised gradient, Poisson solve. The two
//    factorisations are made once in the constructor and reused for every query;
//    DistanceMatrix solves for many sources at once (multi right-hand side).
//    With intrinsic_delaunay the operators are built on the intrinsic Delaunay
//    triangulation (CGAL's Intrinsic_Delaunay mode), more accurate on bad meshes.
//  - ExactGeodesicDistances: CGAL Surface_mesh_shortest_path (Xin-Wang / MMP),
//    exact polyhedral distances, for a few sources.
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

struct HeatGeodesicsOptions {
  double time_factor = 1.0;         // t = time_factor * (mean edge length)^2
  bool intrinsic_delaunay = false;  // build the operators on the intrinsic Delaunay mesh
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

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// One-shot heat-method distance from `sources` (nearest source). #V.
Eigen::VectorXd HeatGeodesicDistance(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                                     const std::vector<int>& sources,
                                     const HeatGeodesicsOptions& options = {});

// Exact polyhedral geodesic distance from each source: #V x sources.size().
Eigen::MatrixXd ExactGeodesicDistances(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                                       const std::vector<int>& sources);

enum class GeodesicMethod { kDijkstra, kHeat, kExact };

struct FarthestPointOptions {
  int count = 150;
  int first = -1;  // first sample; -1: the vertex farthest from vertex 0
  GeodesicMethod method = GeodesicMethod::kDijkstra;
};

// Geodesic farthest-point sampling. Returns `count` vertex indices; if
// `distances` is given it receives #V x count, the distance from each sample.
std::vector<int> FarthestPointSampling(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                                       const FarthestPointOptions& options,
                                       Eigen::MatrixXd* distances = nullptr);

// Vertices with distance(x) < radius, ascending index order.
std::vector<int> GeodesicDisk(const Eigen::VectorXd& distance, double radius);

// #V x num_strips indicators: column s is 1 where s*radius/n <= distance < (s+1)*radius/n.
Eigen::MatrixXd GeodesicStrips(const Eigen::VectorXd& distance, double radius, int num_strips);

}  // namespace pcofm
