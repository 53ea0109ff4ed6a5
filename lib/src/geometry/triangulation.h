// Internal: a triangulation described by its connectivity and edge lengths only
// (an intrinsic triangulation), and the cotangent operators built from it. The
// public CotangentStiffness / LumpedMass and the heat method (extrinsic or
// intrinsic Delaunay) share this code.
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>

namespace pcofm::internal {

struct EdgeLengthTriangulation {
  int num_vertices = 0;
  Eigen::MatrixXi F;  // #T x 3 vertex indices
  Eigen::MatrixXd L;  // #T x 3, L(t, c) = length of the edge opposite corner c of face t
};

// Edge lengths of the embedded mesh (V: #V x 3, F: #F x 3).
EdgeLengthTriangulation FromPositions(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F);

// Area of a triangle with side lengths a, b, c (Kahan's stable Heron formula);
// 0 if the lengths violate the triangle inequality.
double TriangleArea(double a, double b, double c);

// Per-corner cotangents (#T x 3) and areas (#T) of every triangle. A triangle whose
// area is below 1e-14 x (sum of squared sides) gets cotangents 0 (it contributes
// nothing); the other cotangents are clamped to [-kMaxCot, kMaxCot].
constexpr double kMaxCot = 1e6;
void CornerCotangents(const EdgeLengthTriangulation& T, Eigen::MatrixXd* cot,
                      Eigen::VectorXd* area);

// W (#V x #V): W_ij = -(cot a + cot b)/2, W_ii = -sum_j W_ij. Both triangles stored.
Eigen::SparseMatrix<double> AssembleStiffness(const Eigen::MatrixXi& F, const Eigen::MatrixXd& cot,
                                              int num_vertices);

// Barycentric lumped mass: a third of each triangle's area to each corner.
Eigen::VectorXd AssembleLumpedMass(const Eigen::MatrixXi& F, const Eigen::VectorXd& area,
                                   int num_vertices);

// Flips edges of T until every interior manifold edge is locally Delaunay
// (opposite angles sum to at most pi), updating F and L. Boundary and
// non-manifold edges are never flipped. Returns the number of flips.
int IntrinsicDelaunayFlips(EdgeLengthTriangulation* T);

}  // namespace pcofm::internal
