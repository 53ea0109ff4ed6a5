#include "pcofm/tools/visualization.h"

#include <algorithm>
#include <cmath>

#include "pcofm/error.h"
#include "pcofm/geometry/geodesics.h"

namespace pcofm {
namespace {

Eigen::RowVector3d Hsv(double h, double s, double v) {
  h = h - std::floor(h);
  const double c = v * s, x = c * (1 - std::abs(std::fmod(h * 6, 2.0) - 1)), m = v - c;
  Eigen::RowVector3d rgb;
  switch (static_cast<int>(h * 6) % 6) {
    case 0:
      rgb << c, x, 0;
      break;
    case 1:
      rgb << x, c, 0;
      break;
    case 2:
      rgb << 0, c, x;
      break;
    case 3:
      rgb << 0, x, c;
      break;
    case 4:
      rgb << x, 0, c;
      break;
    default:
      rgb << c, 0, x;
      break;
  }
  return rgb.array() + m;
}

}  // namespace

Eigen::MatrixXd SymmetryColors(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                               const std::vector<int>& T) {
  const int n = static_cast<int>(V.rows());
  if (static_cast<int>(T.size()) != n) throw Error("map", "must have one entry per vertex");
  for (int t : T)
    if (t < 0 || t >= n) throw Error("map", "vertex index out of range");
  // Reference r: a vertex moved least by T (on the mirror plane); a: farthest from it
  // among vertices the map moves far.
  const Eigen::VectorXd d0 = DijkstraDistances(V, F, {0});
  int r = 0;
  double best = std::numeric_limits<double>::infinity();
  for (int v = 0; v < n; ++v) {
    const double e = (V.row(v) - V.row(T[v])).norm();
    if (e < best && std::isfinite(d0(v))) best = e, r = v;
  }
  const Eigen::VectorXd dr = DijkstraDistances(V, F, {r});
  const Eigen::VectorXd drt = DijkstraDistances(V, F, {T[r]});
  Eigen::VectorXd h(n);
  for (int v = 0; v < n; ++v) h(v) = 0.5 * (dr(v) + drt(v));
  int a = 0;
  double far = -1;
  for (int v = 0; v < n; ++v) {
    const double m = (V.row(v) - V.row(T[v])).norm();
    if (std::isfinite(h(v)) && m > far) far = m, a = v;
  }
  const Eigen::VectorXd da = DijkstraDistances(V, F, {a});
  const Eigen::VectorXd dta = DijkstraDistances(V, F, {T[a]});
  double hmax = 0, smax = 0;
  for (int v = 0; v < n; ++v) {
    if (std::isfinite(h(v))) hmax = std::max(hmax, h(v));
    const double s = da(v) - dta(v);
    if (std::isfinite(s)) smax = std::max(smax, std::abs(s));
  }
  Eigen::MatrixXd rgb(n, 3);
  for (int v = 0; v < n; ++v) {
    const double hv = std::isfinite(h(v)) && hmax > 0 ? 0.5 * (h(v) + h(T[v])) / hmax : 0.0;
    double s = da(v) - dta(v);
    s = std::isfinite(s) && smax > 0 ? std::clamp(s / (0.25 * smax), -1.0, 1.0) : 0.0;
    // Light half (s < 0: nearer a): high value, low saturation; dark half: the reverse.
    const double value = 0.7 - 0.25 * s;
    const double sat = 0.75 + 0.2 * s;
    rgb.row(v) = Hsv(0.8 * hv, std::clamp(sat, 0.0, 1.0), std::clamp(value, 0.0, 1.0));
  }
  return rgb;
}

Eigen::MatrixXd MapErrorColors(const Eigen::VectorXd& errors, double max_error) {
  Eigen::MatrixXd rgb(errors.size(), 3);
  for (Eigen::Index v = 0; v < errors.size(); ++v) {
    const double t = max_error > 0 ? std::clamp(errors(v) / max_error, 0.0, 1.0) : 0.0;
    rgb.row(v) = Hsv((1 - t) / 3.0, 0.85, 0.9);  // green -> red
  }
  return rgb;
}

}  // namespace pcofm
