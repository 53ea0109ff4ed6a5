// Uses an installed pcofm: the library headers, the manifold header that
// pcofm::pcofm carries, and enough of the library (CGAL meshing, the
// eigensolver, Ceres, CHOLMOD geodesics) that every link dependency is needed.
// Exit 0 only if the detected symmetry of a small mirror-built animal matches
// the known one.
#include <cmath>
#include <cstdio>
#include <vector>

#include <Eigen/Core>

#include "pcofm/error.h"
#include "pcofm/manifolds/orthogonal_group.h"
#include "pcofm/symmetry/pipeline.h"
#include "pcofm/tools/shapes.h"

int main() {
  // The manifold header, on its own.
  pcofm::OrthogonalGroupManifold manifold(3);
  std::vector<double> x = {1, 0, 0, 0, 1, 0, 0, 0, 1}, y(9);
  const double delta[3] = {0.1, -0.2, 0.3};
  manifold.Plus(x.data(), delta, y.data());
  Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> Y(y.data());
  const double orth = (Y.transpose() * Y - Eigen::Matrix3d::Identity()).norm();
  std::printf("manifold: Plus(I, d) orthogonality error %.2e\n", orth);
  if (!(orth < 1e-12)) return 1;

  // The library: a small run of the whole pipeline.
  pcofm::AnimalOptions shape_options;
  shape_options.target_vertices = 1200;
  const pcofm::GeneratedShape shape = pcofm::MakeMirrorAnimal(shape_options);
  pcofm::DetectOptions options;
  options.basis.k = 30;
  options.agd.num_sources = 40;
  options.zoomout_start_k = 15;
  const pcofm::SymmetryResult result = pcofm::DetectSymmetry(shape.mesh, options);
  const Eigen::MatrixXd& V = shape.mesh.V;
  int close = 0;
  const int n = shape.mesh.num_vertices();
  for (int v = 0; v < n; ++v)
    if ((V.row(result.vertex_map[v]) - V.row(shape.symmetry[v])).norm() < 0.05) ++close;
  std::printf("pipeline: %d vertices, %.1f%% mapped within 0.05 of the mirror vertex\n", n,
              100.0 * close / n);
  if (close < 0.8 * n) return 1;

  // Errors are pcofm::Error.
  try {
    options.basis.k = n;
    pcofm::DetectSymmetry(shape.mesh, options);
    return 1;
  } catch (const pcofm::Error& e) {
    std::printf("error: %s\n", e.what());
  }
  return 0;
}
