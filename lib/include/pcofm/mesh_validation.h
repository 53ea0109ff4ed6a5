// pcofm/mesh_validation.h - what is wrong with a mesh, and what can be repaired.
//
// InspectMesh computes the statistics `pcofm info` prints and a list of
// findings. A finding's level says what the pipeline does about it:
//   kError    the mesh cannot be used as is (NaN coordinates, index out of
//             range, non-manifold edges, fewer than 4 vertices, no faces);
//   kRepaired CleanMesh fixes it (isolated vertices, duplicate faces,
//             zero-area faces, small extra components when asked);
//   kNote     reported, not a problem (boundary loops, several components,
//             inconsistent orientation, which the pipeline does not rely on).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "pcofm/mesh.h"

namespace pcofm {

struct MeshFinding {
  enum class Level { kNote, kRepaired, kError };
  Level level = Level::kNote;
  std::string code;     // stable identifier, e.g. "non_manifold_edges"
  std::string message;  // one sentence with counts, e.g. "3 non-manifold edges"
};

struct MeshInfo {
  int num_vertices = 0;
  int num_faces = 0;
  int num_edges = 0;
  double surface_area = 0.0;
  int num_components = 0;         // connected components of faces (isolated vertices excluded)
  int num_boundary_loops = 0;
  int euler_characteristic = 0;   // V - E + F over referenced vertices
  Eigen::Vector3d bbox_min = Eigen::Vector3d::Zero();
  Eigen::Vector3d bbox_max = Eigen::Vector3d::Zero();
  int num_isolated_vertices = 0;
  int num_degenerate_faces = 0;   // zero area (relative to the mesh scale) or repeated corner
  int num_duplicate_faces = 0;
  int num_nonmanifold_edges = 0;  // edges with more than two faces
  int num_nonmanifold_vertices = 0;
  bool consistently_oriented = true;
  std::vector<MeshFinding> findings;

  bool HasErrors() const;
  const MeshFinding* FirstError() const;  // nullptr if none
};

MeshInfo InspectMesh(const Mesh& mesh);

// \throw pcofm::Error(name, first error message) if InspectMesh finds an error.
void ValidateMesh(const Mesh& mesh, const std::string& name);

struct CleanOptions {
  bool remove_isolated_vertices = true;
  bool remove_duplicate_faces = true;
  bool remove_degenerate_faces = true;
  // Keep only the largest component (by area). Other components' vertices are
  // dropped from the cleaned mesh; new_to_old/old_to_new record it.
  bool keep_largest_component = true;
};

struct CleanedMesh {
  Mesh mesh;
  std::vector<int> new_to_old;  // #V(clean): index in the input mesh
  std::vector<int> old_to_new;  // #V(input): index in the cleaned mesh, -1 if dropped
  std::vector<std::string> repairs;  // one sentence per repair made, e.g. "removed 1328 isolated vertices"
};

// \throw pcofm::Error(name, problem) if the mesh has an error CleanMesh cannot fix.
CleanedMesh CleanMesh(const Mesh& mesh, const std::string& name, const CleanOptions& options = {});

}  // namespace pcofm
