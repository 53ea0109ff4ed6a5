#include "mesh/cgal_mesh.h"

#include <algorithm>
#include <unordered_map>
#include <vector>

#include <Eigen/Geometry>

#include "pcofm/error.h"

namespace pcofm::internal {

namespace {

// Flips faces so that every manifold edge is used once in each direction
// (breadth-first over edge-adjacent faces), then flips each component whose
// signed volume is negative, so closed surfaces face outwards. Vertex indices
// are unchanged.
// \throw pcofm::Error(subject, ...) for a non-manifold edge or a non-orientable component.
Eigen::MatrixXi OrientConsistently(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                                   const std::string& subject) {
  const Eigen::Index n = V.rows();
  const Eigen::Index nf = F.rows();
  std::unordered_map<long long, std::vector<int>> edge_faces;
  edge_faces.reserve(static_cast<size_t>(3 * nf));
  auto key = [n](long long a, long long b) { return std::min(a, b) * n + std::max(a, b); };
  for (Eigen::Index t = 0; t < nf; ++t)
    for (int c = 0; c < 3; ++c) {
      auto& list = edge_faces[key(F(t, c), F(t, (c + 1) % 3))];
      list.push_back(static_cast<int>(t));
      if (list.size() > 2)
        throw Error(subject, "mesh has a non-manifold edge (more than two faces); clean it first");
    }
  // +1 if face t runs a -> b, -1 if b -> a, 0 if it has no such edge.
  auto direction = [&](int t, int a, int b) {
    for (int c = 0; c < 3; ++c) {
      if (F(t, c) == a && F(t, (c + 1) % 3) == b) return 1;
      if (F(t, c) == b && F(t, (c + 1) % 3) == a) return -1;
    }
    return 0;
  };
  std::vector<signed char> flip(static_cast<size_t>(nf), -1);  // -1 unvisited, 0 keep, 1 flip
  std::vector<int> queue, component(static_cast<size_t>(nf), -1);
  int num_components = 0;
  for (Eigen::Index seed = 0; seed < nf; ++seed) {
    if (flip[seed] >= 0) continue;
    flip[seed] = 0;
    component[seed] = num_components++;
    queue.assign(1, static_cast<int>(seed));
    while (!queue.empty()) {
      const int t = queue.back();
      queue.pop_back();
      for (int c = 0; c < 3; ++c) {
        const int a = F(t, c), b = F(t, (c + 1) % 3);
        const int dt = flip[t] ? -1 : 1;  // direction of a -> b in the oriented face t
        for (int s : edge_faces[key(a, b)]) {
          if (s == t) continue;
          // The neighbour must run b -> a once oriented.
          const int want = direction(s, a, b) == -dt ? 0 : 1;
          if (flip[s] < 0) {
            flip[s] = static_cast<signed char>(want);
            component[s] = component[t];
            queue.push_back(s);
          } else if (flip[s] != want) {
            throw Error(subject, "mesh is not orientable; clean it first");
          }
        }
      }
    }
  }
  Eigen::MatrixXi out = F;
  for (Eigen::Index t = 0; t < nf; ++t)
    if (flip[t] == 1) std::swap(out(t, 1), out(t, 2));
  std::vector<double> volume(static_cast<size_t>(num_components), 0.0);
  const Eigen::RowVector3d origin = V.colwise().mean();  // keeps holes' effect small
  for (Eigen::Index t = 0; t < nf; ++t) {
    const Eigen::Vector3d a = V.row(out(t, 0)) - origin, b = V.row(out(t, 1)) - origin,
                          c = V.row(out(t, 2)) - origin;
    volume[component[t]] += a.dot(b.cross(c));
  }
  for (Eigen::Index t = 0; t < nf; ++t)
    if (volume[component[t]] < 0) std::swap(out(t, 1), out(t, 2));
  return out;
}

// Gives each extra fan of faces around a vertex its own vertex: wedges (face,
// corner) are joined across manifold edges; each class of wedges is one fan.
// Returns the new face array; `original` receives the input vertex of each
// output vertex.
Eigen::MatrixXi SplitNonManifoldVertices(const Eigen::MatrixXi& F, int n,
                                         std::vector<int>* original) {
  const Eigen::Index nf = F.rows();
  std::vector<int> parent(static_cast<size_t>(3 * nf));
  for (size_t w = 0; w < parent.size(); ++w) parent[w] = static_cast<int>(w);
  auto find = [&](int w) {
    while (parent[w] != w) w = parent[w] = parent[parent[w]];
    return w;
  };
  auto unite = [&](int a, int b) {
    a = find(a), b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  };
  std::unordered_map<long long, int> first;  // undirected edge -> 3 * face + corner of its start
  first.reserve(static_cast<size_t>(3 * nf));
  const long long nn = n;
  for (Eigen::Index t = 0; t < nf; ++t)
    for (int c = 0; c < 3; ++c) {
      const long long a = F(t, c), b = F(t, (c + 1) % 3);
      const long long key = std::min(a, b) * nn + std::max(a, b);
      auto [it, inserted] = first.emplace(key, static_cast<int>(3 * t + c));
      if (inserted) continue;
      const int s = it->second / 3;
      // Wedges of a and b in face s.
      int wa = -1, wb = -1;
      for (int d = 0; d < 3; ++d) {
        if (F(s, d) == a) wa = 3 * s + d;
        if (F(s, d) == b) wb = 3 * s + d;
      }
      unite(static_cast<int>(3 * t + c), wa);
      unite(static_cast<int>(3 * t + (c + 1) % 3), wb);
    }
  original->resize(static_cast<size_t>(n));
  for (int v = 0; v < n; ++v) (*original)[v] = v;
  std::vector<int> fan_vertex(parent.size(), -1);  // root wedge -> output vertex
  std::vector<char> taken(static_cast<size_t>(n), 0);
  Eigen::MatrixXi out = F;
  for (Eigen::Index t = 0; t < nf; ++t)
    for (int c = 0; c < 3; ++c) {
      const int root = find(static_cast<int>(3 * t + c));
      if (fan_vertex[root] < 0) {
        const int v = F(t, c);
        if (!taken[v]) {
          taken[v] = 1;
          fan_vertex[root] = v;
        } else {
          fan_vertex[root] = static_cast<int>(original->size());
          original->push_back(v);
        }
      }
      out(t, c) = fan_vertex[root];
    }
  return out;
}

}  // namespace

std::vector<int> CgalMeshView::Copies(int v) const {
  std::vector<int> out = {v};
  for (size_t c = static_cast<size_t>(num_input_vertices); c < original.size(); ++c)
    if (original[c] == v) out.push_back(static_cast<int>(c));
  return out;
}

CgalMeshView ToCgalMesh(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                        const std::string& subject) {
  for (Eigen::Index t = 0; t < F.rows(); ++t)
    if (F(t, 0) == F(t, 1) || F(t, 1) == F(t, 2) || F(t, 2) == F(t, 0))
      throw Error(subject, "face " + std::to_string(t) + " repeats a vertex; clean the mesh first");
  CgalMeshView view;
  view.num_input_vertices = static_cast<int>(V.rows());
  const Eigen::MatrixXi G = SplitNonManifoldVertices(OrientConsistently(V, F, subject),
                                                     static_cast<int>(V.rows()), &view.original);
  CgalMesh& mesh = view.mesh;
  mesh.reserve(static_cast<CgalMesh::size_type>(view.original.size()),
               static_cast<CgalMesh::size_type>(3 * G.rows()),
               static_cast<CgalMesh::size_type>(G.rows()));
  for (int v : view.original) mesh.add_vertex(CgalKernel::Point_3(V(v, 0), V(v, 1), V(v, 2)));
  for (Eigen::Index t = 0; t < G.rows(); ++t) {
    const auto f = mesh.add_face(CgalMesh::Vertex_index(G(t, 0)), CgalMesh::Vertex_index(G(t, 1)),
                                 CgalMesh::Vertex_index(G(t, 2)));
    if (f == CgalMesh::null_face())
      throw Error(subject, "mesh is not manifold (face " + std::to_string(t) +
                               " cannot be added); clean it first");
  }
  return view;
}

}  // namespace pcofm::internal
