// pcofm/shapes.h - shapes the project generates itself: for tests, the demo and docs.
//
// MakeIcosphere(level, radius): the icosahedron subdivided `level` times and
// projected to the sphere; 10 * 4^level + 2 vertices, 20 * 4^level faces.
#pragma once

#include "pcofm/mesh.h"

namespace pcofm {

Mesh MakeIcosphere(int level, double radius = 1.0);

}  // namespace pcofm
