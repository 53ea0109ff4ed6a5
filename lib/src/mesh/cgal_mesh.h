// Internal: the CGAL Surface_mesh view of (V, F) used by the CGAL-backed stages
// (exact geodesics, CGAL's heat method, SDF).
#pragma once

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include <string>
#include <vector>

#include <Eigen/Core>

namespace pcofm::internal {

using CgalKernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using CgalMesh = CGAL::Surface_mesh<CgalKernel::Point_3>;

struct CgalMeshView {
  CgalMesh mesh;
  // original[c]: the input vertex CGAL vertex c stands for. Vertex i < #V of the
  // input is CGAL vertex i; a non-manifold vertex (several fans of faces meeting
  // at one point, as in the SCAPE meshes) gets one extra copy per extra fan,
  // numbered from #V on. Face t is CGAL face t.
  std::vector<int> original;
  int num_input_vertices = 0;
  // All CGAL vertices that stand for input vertex v (v itself first).
  std::vector<int> Copies(int v) const;
};

// Faces are re-oriented consistently (TOSCA meshes have a few flipped faces) and
// each component is turned so that its signed volume is positive (outward
// normals: the SDF casts rays against them). Isolated vertices are kept.
// \throw pcofm::Error(subject, problem) for an edge with more than two faces, a
// face with a repeated vertex, or a non-orientable component.
CgalMeshView ToCgalMesh(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                        const std::string& subject);

}  // namespace pcofm::internal
