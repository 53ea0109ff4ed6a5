// Small hand-built meshes with known topology, for the mesh I/O and validation tests.
// All closed ones are oriented counter-clockwise seen from outside.
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "pcofm/mesh/mesh.h"

namespace pcofm::testing {

// The unit cube [0,1]^3: 8 vertices (index x + 2y + 4z), 12 faces, 18 edges, area 6.
Mesh UnitCube();

// The tetrahedron (0,0,0), (s,0,0), (0,s,0), (0,0,s), shifted by `offset`.
Mesh Tetrahedron(double s = 1.0, const Eigen::Vector3d& offset = Eigen::Vector3d::Zero());

// An open cylinder: `around` vertices per ring, `rings` rings (>= 2); two boundary loops.
Mesh OpenCylinder(int around, int rings, double radius = 1.0, double height = 1.0);

// A torus, around x around_tube vertices; genus 1.
Mesh Torus(int around, int around_tube, double R = 2.0, double r = 0.5);

// A Moebius strip of `segments` quads (two triangles each): one boundary loop, not orientable.
Mesh MoebiusStrip(int segments);

// Three triangles on the edge (0, 1), like the pages of a book: one non-manifold edge.
Mesh Book();

// The vertices and faces of b appended to those of a.
Mesh Concat(const Mesh& a, const Mesh& b);

// Signed volume enclosed by the faces (positive if they face outwards).
double SignedVolume(const Mesh& m);

// Same size and the same entries (safe to use on matrices of different sizes,
// unlike Eigen's operator==). EXPECT_TRUE(Same(a, b)).
template <typename A, typename B>
::testing::AssertionResult Same(const Eigen::MatrixBase<A>& a, const Eigen::MatrixBase<B>& b) {
  if (a.rows() != b.rows() || a.cols() != b.cols())
    return ::testing::AssertionFailure() << "sizes differ: " << a.rows() << " x " << a.cols()
                                         << " vs " << b.rows() << " x " << b.cols();
  for (Eigen::Index j = 0; j < a.cols(); ++j)
    for (Eigen::Index i = 0; i < a.rows(); ++i)
      if (!(a(i, j) == b(i, j)))
        return ::testing::AssertionFailure()
               << "entry (" << i << ", " << j << "): " << a(i, j) << " vs " << b(i, j);
  return ::testing::AssertionSuccess();
}

// Reads a whole file (binary). Aborts the test on failure.
std::string ReadFile(const std::string& path);

}  // namespace pcofm::testing
