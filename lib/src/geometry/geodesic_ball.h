// Internal: BallSearch, the vertices within a path distance of a few sources (a
// Dijkstra on the edge graph, edge_graph.h, stopped at the radius), for cheap local
// geodesic queries. Edge lengths are Euclidean; path lengths along edges
// overestimate geodesic distances by a few percent, which is fine for growing
// balls and disks whose radius is a fraction of the shape's diameter.
#pragma once

#include <limits>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "geometry/edge_graph.h"

namespace pcofm::internal {

class BallSearch {
 public:
  BallSearch(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F);

  int num_vertices() const { return graph_.num_vertices(); }
  const EdgeGraph& graph() const { return graph_; }

  // Vertices with path distance < radius from any of `sources`, with their
  // distances, in order of increasing distance. Reuses internal scratch space,
  // so a graph must not be queried from two threads at once.
  const std::vector<std::pair<int, double>>& Ball(const std::vector<int>& sources,
                                                  double radius) const;
  const std::vector<std::pair<int, double>>& Ball(int source, double radius) const {
    return Ball(std::vector<int>{source}, radius);
  }

 private:
  EdgeGraph graph_;
  mutable std::vector<double> dist_;
  mutable std::vector<std::pair<int, double>> ball_;
};

}  // namespace pcofm::internal
