#include "pcofm/sdf.h"

#include <CGAL/mesh_segmentation.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <vector>

#include "cgal_mesh.h"
#include "mesh_checks.h"
#include "pcofm/error.h"

namespace pcofm {

Eigen::VectorXd ShapeDiameterFunction(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                                      const SdfOptions& options) {
  internal::CheckTriangleMesh(V, F);
  if (options.num_rays < 1 || options.num_rays > 10000)
    throw Error("num_rays", "number of rays must be between 1 and 10000");
  if (!(options.cone_angle > 0) || !(options.cone_angle < M_PI))
    throw Error("cone_angle", "cone angle must be in (0, pi)");
  using Mesh = internal::CgalMesh;
  internal::CgalMeshView view = internal::ToCgalMesh(V, F, "F");
  Mesh& mesh = view.mesh;
  auto sdf = mesh.add_property_map<Mesh::Face_index, double>("f:pcofm_sdf", 0.0).first;

  // CGAL's own ray casting (the class sdf_values uses), run on chunks of faces so
  // that two threads can share one AABB tree. Each face's value is computed
  // independently, so the result does not depend on the thread count.
  using PointMap = boost::property_map<Mesh, boost::vertex_point_t>::type;
  const PointMap vpm = get(boost::vertex_point, mesh);
  using Calculator = CGAL::internal::SDF_calculation<Mesh, PointMap, internal::CgalKernel>;
  const Calculator calc(mesh, vpm, false, true);
  std::vector<Mesh::Face_index> faces(mesh.faces().begin(), mesh.faces().end());
  const int nf = static_cast<int>(faces.size());
  constexpr int kChunk = 2048;
  internal::ParallelFor((nf + kChunk - 1) / kChunk, [&](int c) {
    const auto begin = faces.begin() + static_cast<std::ptrdiff_t>(c) * kChunk;
    const auto end = faces.begin() + std::min<std::ptrdiff_t>(nf, (c + 1LL) * kChunk);
    calc.calculate_sdf_values(begin, end, options.cone_angle,
                              static_cast<std::size_t>(options.num_rays), sdf);
  });
  std::vector<double> face_value(static_cast<size_t>(nf));
  if (options.postprocess) {
    // Fills faces without a hit, smooths (bilateral), maps linearly to [0, 1];
    // undo the linear map so the result is normalised by the maximum only.
    const auto [lo, hi] = CGAL::sdf_values_postprocessing(mesh, sdf);
    for (int t = 0; t < nf; ++t) face_value[t] = lo + sdf[faces[t]] * (hi - lo);
  } else {
    double min_valid = std::numeric_limits<double>::infinity();
    for (int t = 0; t < nf; ++t)
      if (sdf[faces[t]] >= 0) min_valid = std::min(min_valid, sdf[faces[t]]);
    if (!std::isfinite(min_valid)) min_valid = 0;
    for (int t = 0; t < nf; ++t) face_value[t] = sdf[faces[t]] >= 0 ? sdf[faces[t]] : min_valid;
  }

  // Faces to vertices: area-weighted mean over the incident faces.
  const Eigen::Index n = V.rows();
  Eigen::VectorXd num = Eigen::VectorXd::Zero(n), den = Eigen::VectorXd::Zero(n);
  for (int t = 0; t < nf; ++t) {
    const Eigen::Vector3d a = V.row(F(t, 0)), b = V.row(F(t, 1)), c = V.row(F(t, 2));
    const double area = 0.5 * (b - a).cross(c - a).norm() + 1e-300;
    for (int k = 0; k < 3; ++k) {
      num(F(t, k)) += area * face_value[t];
      den(F(t, k)) += area;
    }
  }
  Eigen::VectorXd out = Eigen::VectorXd::Zero(n);
  for (Eigen::Index v = 0; v < n; ++v)
    if (den(v) > 0) out(v) = num(v) / den(v);
  const double mx = out.maxCoeff();
  if (!(mx > 0)) throw Error("sdf", "no ray hit the surface (is the mesh closed?)");
  return out / mx;
}

}  // namespace pcofm
