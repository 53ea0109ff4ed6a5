#include "mesh/cgal_mesh.h"

#include <algorithm>
#include <numeric>
#include <vector>

#include <Eigen/Geometry>

#include "mesh/mesh_topology.h"
#include "pcofm/error.h"

namespace pcofm::internal {

namespace {

// mesh_topology.h's orientation (consistent patches, closed components outwards),
// and open components too turned so that the volume they sweep about the centroid
// is positive: the SDF casts its rays against the inward normals.
// \throw pcofm::Error(subject, ...) for a non-manifold edge or a non-orientable component.
// T may hold copies (vertex v stands for original[v]).
void Orient(const Eigen::MatrixXd& V, const Topology& topo, const std::vector<int>& original,
            std::vector<Tri>* T, const std::string& subject) {
  if (topo.num_nonmanifold_edges > 0)
    throw Error(subject, "mesh has a non-manifold edge (more than two faces); clean it first");
  if (!topo.orientable) throw Error(subject, "mesh is not orientable; clean it first");
  for (size_t t = 0; t < T->size(); ++t)
    if (topo.flip[t]) std::swap((*T)[t][1], (*T)[t][2]);
  std::vector<double> volume(static_cast<size_t>(topo.num_components), 0.0);
  const Eigen::RowVector3d origin = V.colwise().mean();  // keeps holes' effect small
  auto component = [&](const Tri& t) { return topo.component[original[t[0]]]; };
  for (const Tri& t : *T) {
    const Eigen::Vector3d a = V.row(original[t[0]]) - origin, b = V.row(original[t[1]]) - origin,
                          c = V.row(original[t[2]]) - origin;
    volume[component(t)] += a.dot(b.cross(c));
  }
  for (Tri& t : *T)
    if (topo.component_open[component(t)] && volume[component(t)] < 0) std::swap(t[1], t[2]);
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
  std::vector<Tri> G(static_cast<size_t>(F.rows()));
  for (Eigen::Index t = 0; t < F.rows(); ++t) G[t] = {F(t, 0), F(t, 1), F(t, 2)};
  const Topology topo = AnalyzeTopology(V, view.num_input_vertices, G);
  view.original.resize(static_cast<size_t>(view.num_input_vertices));
  std::iota(view.original.begin(), view.original.end(), 0);
  G = SplitFans(G, topo, &view.original);  // the faces keep their corner order: flip after
  Orient(V, topo, view.original, &G, subject);
  CgalMesh& mesh = view.mesh;
  mesh.reserve(static_cast<CgalMesh::size_type>(view.original.size()),
               static_cast<CgalMesh::size_type>(3 * G.size()),
               static_cast<CgalMesh::size_type>(G.size()));
  for (int v : view.original) mesh.add_vertex(CgalKernel::Point_3(V(v, 0), V(v, 1), V(v, 2)));
  for (size_t t = 0; t < G.size(); ++t) {
    const auto f = mesh.add_face(CgalMesh::Vertex_index(G[t][0]), CgalMesh::Vertex_index(G[t][1]),
                                 CgalMesh::Vertex_index(G[t][2]));
    if (f == CgalMesh::null_face())
      throw Error(subject, "mesh is not manifold (face " + std::to_string(t) +
                               " cannot be added); clean it first");
  }
  return view;
}

}  // namespace pcofm::internal
