#include "pcofm/geometry/laplacian.h"

#include <Eigen/Geometry>

#include "geometry/triangulation.h"
#include "mesh/mesh_checks.h"

namespace pcofm {

Eigen::SparseMatrix<double> CotangentStiffness(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F) {
  internal::CheckTriangleMesh(V, F);
  const auto T = internal::FromPositions(V, F);
  Eigen::MatrixXd cot;
  Eigen::VectorXd area;
  internal::CornerCotangents(T, &cot, &area);
  return internal::AssembleStiffness(T.F, cot, T.num_vertices);
}

Eigen::VectorXd LumpedMass(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F) {
  internal::CheckTriangleMesh(V, F);
  const auto T = internal::FromPositions(V, F);
  Eigen::VectorXd area(F.rows());
  for (Eigen::Index t = 0; t < F.rows(); ++t)
    area(t) = internal::TriangleArea(T.L(t, 0), T.L(t, 1), T.L(t, 2));
  return internal::AssembleLumpedMass(T.F, area, T.num_vertices);
}

double SurfaceArea(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F) {
  internal::CheckTriangleMesh(V, F);
  double sum = 0;
  for (Eigen::Index t = 0; t < F.rows(); ++t) {
    const Eigen::Vector3d a = V.row(F(t, 0)), b = V.row(F(t, 1)), c = V.row(F(t, 2));
    sum += 0.5 * (b - a).cross(c - a).norm();
  }
  return sum;
}

}  // namespace pcofm
