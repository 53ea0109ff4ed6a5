// pcofm/mesh/mesh.h - the triangle mesh every stage works on.
//
// A Mesh is two plain Eigen matrices, as in libigl:
//   V  #V x 3  double   vertex positions
//   F  #F x 3  int      0-based vertex indices of each triangle, counter-clockwise
//                       seen from outside (the orientation is not relied upon).
// Every stage of the library takes (V, F) or a Mesh and never modifies it.
// Loading, saving and validation live in mesh_io.h and mesh_validation.h.
#pragma once

#include <Eigen/Core>

namespace pcofm {

struct Mesh {
  Eigen::MatrixXd V;  // #V x 3
  Eigen::MatrixXi F;  // #F x 3

  int num_vertices() const { return static_cast<int>(V.rows()); }
  int num_faces() const { return static_cast<int>(F.rows()); }
};

}  // namespace pcofm
