// Internal to the shape generators (not installed): the implicit-surface
// mesher shared by lib/src/tools/shapes.cpp, implemented with CGAL in
// lib/src/tools/shapes_mesher.cpp so that CGAL's headers stay in one file.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include <Eigen/Core>

#include "pcofm/mesh/mesh.h"

namespace pcofm::internal {

struct ImplicitSurface {
  // f(p) < 0 inside, > 0 outside, roughly a signed distance (|grad f| ~ 1 near
  // the surface). Must be even in x if mirror_x and even in y if mirror_y.
  std::function<double(const Eigen::Vector3d&)> value;
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  // a bounding sphere, with f(center) < 0
  double radius = 1.0;
  double feature_size = 0.05;  // the smallest local radius of the shape
  bool mirror_x = true;        // build the half x >= 0 and mirror it
  bool mirror_y = false;       // also build y >= 0 only and mirror it
};

struct MirroredMesh {
  Mesh mesh;
  std::vector<int> mirror_x;  // #V if surface.mirror_x, else empty
  std::vector<int> mirror_y;  // #V if surface.mirror_y, else empty
};

// Meshes {f = 0} with about `target_vertices` vertices (see pcofm/tools/shapes.h for
// the steps and the invariants). Throws pcofm::Error("shape", ...) if the mesher
// does not produce a closed manifold surface.
MirroredMesh MeshImplicitSurface(const ImplicitSurface& surface, int target_vertices,
                                 std::uint32_t seed);

}  // namespace pcofm::internal
