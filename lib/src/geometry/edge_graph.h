// Internal: the edge graph of a triangle mesh and Dijkstra on it.
#pragma once

#include <vector>

#include <Eigen/Core>

namespace pcofm::internal {

// Compressed adjacency: neighbours of v are nbr[offset[v] .. offset[v+1]), with
// edge lengths len[...]; each undirected edge is stored in both directions.
struct EdgeGraph {
  std::vector<int> offset;
  std::vector<int> nbr;
  std::vector<double> len;
  int num_vertices() const { return static_cast<int>(offset.size()) - 1; }
};

EdgeGraph BuildEdgeGraph(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F);
// The same adjacency for n vertices, without edge lengths (len stays empty).
EdgeGraph BuildEdgeAdjacency(int n, const Eigen::MatrixXi& F);

// Multi-source Dijkstra. dist (size #V) receives the distance to the nearest
// source (+inf where unreachable).
void Dijkstra(const EdgeGraph& g, const std::vector<int>& sources, double* dist);

// Pruned update for farthest-point sampling: lowers bound[v] to d(source, v)
// wherever that is smaller, exploring only the vertices it lowers. Exact for
// graph distances (a shortest path to a lowered vertex only visits lowered ones).
void DijkstraLowerBound(const EdgeGraph& g, int source, double* bound);

// Farthest-point sampling by pruned Dijkstra: `count` samples, the first one
// `first` or, if negative, the vertex farthest from the first vertex in an edge.
// Ties go to the smallest index; unreachable vertices count as infinitely far;
// isolated vertices (in no edge) are never chosen. \pre count <= number of
// vertices in an edge.
std::vector<int> FarthestPointSamples(const EdgeGraph& g, int count, int first);

// argmax with +inf above every finite value and ties to the smallest index.
int ArgMax(const double* d, int n);

}  // namespace pcofm::internal
