// Internal: the topology of a triangle soup, and the two repairs built on it
// (orientation, non-manifold vertex split). Mesh clean-up (mesh_validation.cpp) and
// the CGAL view (cgal_mesh.cpp) share them.
//
// AnalyzeTopology(V, nv, T): T is #T faces with indices in [0, nv) and three distinct
// corners (else the numbers are meaningless but the function still terminates).
//   - edges: boundary (one face), manifold (two), non-manifold (more);
//   - fans: corners joined across manifold edges; a vertex with more than one fan is
//     non-manifold;
//   - components: faces linked through shared vertices, numbered by their smallest vertex;
//   - orientation: flip[f] = 1 for the faces to turn so that each patch of faces linked
//     by manifold edges is consistent (the minority of each patch turns), and then so that
//     each closed component encloses a positive volume (faces outwards);
//   - boundary loops.
// SplitFans(T, topo, source): every fan after the first of a vertex gets a copy of it,
// appended to `source` (source[v] = the vertex v stands for; on entry the identity of
// size nv); corners are visited in order, so the first fan keeps the vertex.
#pragma once

#include <array>
#include <cstddef>
#include <numeric>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace pcofm::internal {

using Tri = std::array<int, 3>;

// Union-find over [0, n).
class UnionFind {
 public:
  explicit UnionFind(size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0); }
  int Find(int x) {
    while (parent_[x] != x) {
      parent_[x] = parent_[parent_[x]];
      x = parent_[x];
    }
    return x;
  }
  // The smaller index becomes the root, so results do not depend on the order of unions.
  void Union(int a, int b) {
    a = Find(a);
    b = Find(b);
    if (a < b)
      parent_[b] = a;
    else if (b < a)
      parent_[a] = b;
  }

 private:
  std::vector<int> parent_;
};

inline double TwiceArea(const Eigen::MatrixXd& V, const Tri& t) {
  const Eigen::Vector3d a = V.row(t[0]).transpose();
  const Eigen::Vector3d b = V.row(t[1]).transpose();
  const Eigen::Vector3d c = V.row(t[2]).transpose();
  return (b - a).cross(c - a).norm();
}

struct Topology {
  int num_referenced = 0;
  int num_edges = 0, num_boundary_edges = 0, num_nonmanifold_edges = 0;
  int num_inconsistent_edges = 0;
  int num_boundary_loops = 0;
  int num_nonmanifold_vertices = 0;
  int num_components = 0;
  double area = 0;
  std::vector<int> component;  // #V: component of each vertex, -1 if unreferenced
  std::vector<double> component_area;
  std::vector<int> corner_fan;  // 3 #T: a representative corner of the fan of each corner
  // Orientation: flip[f] = 1 for the faces to turn so that each edge-connected
  // patch is consistent (the minority of each patch), and then so that each
  // closed component encloses a positive volume (faces outwards).
  std::vector<char> flip;
  bool orientable = true;
  int num_consistency_flips = 0;     // faces turned to make the patches consistent
  int num_inward_components = 0;     // closed components turned outwards
  std::vector<char> component_open;  // per component: has a boundary or non-manifold edge
};

Topology AnalyzeTopology(const Eigen::MatrixXd& V, int nv, const std::vector<Tri>& T);

// T with each extra fan's corners renumbered to a new copy (see above).
std::vector<Tri> SplitFans(const std::vector<Tri>& T, const Topology& topo,
                           std::vector<int>* source);

}  // namespace pcofm::internal
