// pcofm/geometry/laplacian.h - the cotangent Laplace-Beltrami operator of a triangle mesh.
//
// Stiffness W (#V x #V, symmetric positive semi-definite, W * 1 = 0):
//   W_ij = -(cot a_ij + cot b_ij) / 2 for an edge ij with opposite angles a_ij, b_ij
//   W_ii = -sum_j W_ij
// (a boundary edge has a single opposite angle). Lumped mass M (#V): one third
// of the area of the faces around each vertex (barycentric cells), so that
// sum(M) is the surface area. The Laplace-Beltrami eigenproblem is
//   W phi = lambda M phi   (generalised, area-normalised), or
//   W phi = lambda phi     (the paper's variant, "without area normalisation").
// Degenerate faces contribute nothing (their cotangents are clamped), so W stays
// finite; clean the mesh first for meaningful results.
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>

namespace pcofm {

// V: #V x 3, F: #F x 3. Returns the #V x #V stiffness matrix W (both triangles stored).
Eigen::SparseMatrix<double> CotangentStiffness(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F);

// V: #V x 3, F: #F x 3. Returns #V barycentric vertex areas (sum = surface area).
Eigen::VectorXd LumpedMass(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F);

// Total surface area of (V, F).
double SurfaceArea(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F);

}  // namespace pcofm
