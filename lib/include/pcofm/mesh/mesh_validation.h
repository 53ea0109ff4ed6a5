// pcofm/mesh/mesh_validation.h - what is wrong with a mesh, and what can be repaired.
//
// InspectMesh computes the statistics `pcofm info` prints and a list of
// findings. A finding's level says what the pipeline does about it:
//   kError    the mesh cannot be used as is (NaN coordinates, index out of
//             range, non-manifold edges, fewer than 4 vertices, no faces);
//   kRepaired CleanMesh fixes it (isolated vertices, duplicate faces,
//             degenerate faces, extra components, non-manifold vertices,
//             inconsistent or inward orientation, with the default CleanOptions);
//   kNote     reported, not a problem (boundary loops, a non-orientable surface).
//
// Definitions. A face is degenerate if two of its corners are the same vertex
// ("repeated corner") or its area is at most kZeroAreaTolerance times the squared
// diagonal of the bounding box ("zero area"). A face is a duplicate if an earlier
// face has the same three vertices, in any order or orientation. The topological
// statistics (edges, area, components, boundary loops, Euler characteristic,
// manifoldness, orientation) are computed over the faces CleanMesh keeps before
// it selects a component: faces with valid indices, three distinct corners and
// non-zero area, the first copy of each duplicate. So a duplicated face is
// reported once, as a duplicate, and not also as three non-manifold edges.
//   - An edge is non-manifold if more than two faces share it; a vertex is
//     non-manifold if its faces form more than one fan (faces around a vertex
//     linked through shared edges), as at the tip of two cones.
//   - Components: faces linked through shared vertices; isolated vertices are
//     not a component. Boundary loops: closed chains of edges with one face,
//     followed around each vertex's fan (if the mesh has non-manifold edges,
//     the connected pieces of the boundary are counted instead).
//   - Euler characteristic V - E + F counts referenced vertices only; genus is
//     (2 - chi - boundary loops) / 2 for a single, manifold, orientable
//     component, -1 otherwise.
//   - Orientation is consistent if every interior edge is traversed in opposite
//     directions by its two faces. A closed component faces inwards if, once
//     consistent, it encloses a negative signed volume (faces should be
//     counter-clockwise seen from outside: the spectral stages do not care, ray
//     casting such as the SDF's does).
// All of this is O(#F log #F) time and O(#F) memory.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "pcofm/mesh/mesh.h"
#include "pcofm/option_fields.h"

namespace pcofm {

// Zero-area threshold, relative to the squared bounding-box diagonal.
inline constexpr double kZeroAreaTolerance = 1e-14;

struct MeshFinding {
  enum class Level { kNote, kRepaired, kError };
  Level level = Level::kNote;
  std::string code;     // stable identifier, e.g. "non_manifold_edges"
  std::string message;  // one sentence with counts, e.g. "3 non-manifold edges"
};

// "note", "repaired", "error".
const char* LevelName(MeshFinding::Level level);

struct MeshInfo {
  int num_vertices = 0;
  int num_faces = 0;
  int num_edges = 0;
  double surface_area = 0.0;
  int num_components = 0;  // connected components of faces (isolated vertices excluded)
  int num_boundary_loops = 0;
  int num_boundary_edges = 0;
  int euler_characteristic = 0;                        // V - E + F over referenced vertices
  int genus = -1;                                      // see above; -1 if not defined
  Eigen::Vector3d bbox_min = Eigen::Vector3d::Zero();  // over all finite vertices
  Eigen::Vector3d bbox_max = Eigen::Vector3d::Zero();
  int num_isolated_vertices = 0;  // used by no face at all
  int num_degenerate_faces = 0;   // zero area (relative to the mesh scale) or repeated corner
  int num_duplicate_faces = 0;    // copies after the first
  int num_nonmanifold_edges = 0;  // edges with more than two faces
  int num_nonmanifold_vertices = 0;
  bool consistently_oriented = true;  // as given
  bool orientable = true;             // some choice of face orientations is consistent
  std::vector<MeshFinding> findings;  // errors first, then repairs, then notes

  bool HasErrors() const;
  const MeshFinding* FirstError() const;  // nullptr if none
};

// Any V, F; never throws (a wrongly shaped array is reported as an error finding).
MeshInfo InspectMesh(const Mesh& mesh);

// \throw pcofm::Error(name, first error message) if InspectMesh finds an error.
void ValidateMesh(const Mesh& mesh, const std::string& name);

struct CleanOptions {
  bool remove_isolated_vertices = true;  // also those left unused by removed faces
  bool remove_duplicate_faces = true;
  bool remove_degenerate_faces = true;
  // Keep only the largest component (by area). Other components' vertices are
  // dropped from the cleaned mesh; new_to_old/old_to_new record it.
  bool keep_largest_component = true;
  // Give each extra fan of a non-manifold vertex its own copy of the vertex
  // (appended after the others), so every vertex is manifold. Done before the
  // component selection, so two bodies touching at a vertex are two components.
  bool split_nonmanifold_vertices = true;
  // Turn faces so that each patch of faces linked by edges is consistently
  // oriented (the minority of each patch is turned), then turn every closed
  // component that encloses a negative volume, so that it faces outwards.
  // Non-orientable patches are left as they are.
  bool orient_faces = true;
};

template <class Fields>  // pcofm/option_fields.h
void DeclareFields(Fields& f, CleanOptions& o) {
  f.Bool("keep_largest_component", &o.keep_largest_component,
         "work on the largest connected component only");
  f.Bool("remove_isolated_vertices", &o.remove_isolated_vertices, "drop vertices used by no face");
  f.Bool("remove_duplicate_faces", &o.remove_duplicate_faces, "drop repeated faces");
  f.Bool("remove_degenerate_faces", &o.remove_degenerate_faces, "drop zero-area faces");
  f.Bool("split_nonmanifold_vertices", &o.split_nonmanifold_vertices,
         "give each fan of a non-manifold vertex its own copy");
  f.Bool("orient_faces", &o.orient_faces,
         "orient patches consistently and closed components outwards");
}

struct CleanedMesh {
  Mesh mesh;
  std::vector<int> new_to_old;  // #V(clean): index in the input mesh
  std::vector<int> old_to_new;  // #V(input): index in the cleaned mesh (for a split vertex,
                                // its first kept copy), -1 if dropped
  std::vector<std::string>
      repairs;  // one sentence per repair made, e.g. "removed 1328 isolated vertices"
};

// The steps, in order: remove degenerate and duplicate faces; fail on non-manifold
// edges; split non-manifold vertices; keep the largest component; orient faces;
// remove the vertices no face uses. Kept vertices stay in their input order
// (copies of split vertices at the end); F keeps the order of the kept faces.
// \throw pcofm::Error(name, problem) if the mesh has an error CleanMesh cannot fix
//        (non-finite coordinates, indices out of range, non-manifold edges that
//        are not duplicates) or if fewer than 4 vertices or no face would remain.
CleanedMesh CleanMesh(const Mesh& mesh, const std::string& name, const CleanOptions& options = {});

}  // namespace pcofm
