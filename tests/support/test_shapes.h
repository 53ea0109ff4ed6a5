// Generated shapes for the geometry test suites.
#pragma once

#include <vector>

#include "pcofm/mesh/mesh.h"

namespace pcofm::testing {

// An icosphere (level, radius 1) deformed by a radial factor even in x and
// generic in y, z: 1 + 0.3 x^2 + 0.2 y + 0.15 y z. It is mirror-symmetric under
// x -> -x and has no other symmetry, so its Laplace-Beltrami eigenvalues are
// simple. `mirror` (if given) receives the vertex permutation of the mirror:
// V(mirror[i]) = (-x_i, y_i, z_i).
Mesh MirrorSymmetricBlob(int level, std::vector<int>* mirror = nullptr);

// The level-`level` icosphere scaled to semi-axes (a, b, c).
Mesh Ellipsoid(int level, double a, double b, double c);

// A planar (z = 0) grid of n x n vertices on [0, 1]^2, each quad split along
// the diagonal from (i, j) to (i+1, j+1).
Mesh PlanarGrid(int n);

// The vertex nearest to point p.
int NearestVertex(const Mesh& m, double x, double y, double z);

}  // namespace pcofm::testing
