#include "pcofm/tools/bend.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>
#include <vector>

#include "pcofm/error.h"

namespace pcofm {
namespace {

using Eigen::Vector3d;

// 16-point Gauss-Legendre nodes and weights on [-1, 1] (positive half).
constexpr std::array<double, 8> kGaussNodes = {
    0.0950125098376374, 0.2816035507792589, 0.4580167776572274, 0.6178762444026438,
    0.7554044083550030, 0.8656312023878318, 0.9445750230732326, 0.9894009349916499};
constexpr std::array<double, 8> kGaussWeights = {
    0.1894506104550685, 0.1826034150449236, 0.1691565193950025, 0.1495959888165767,
    0.1246289712555339, 0.0951585116824928, 0.0622535239386479, 0.0271524594117541};

double SmoothStep(double t) {
  t = std::clamp(t, 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}

struct Bender {
  Vector3d root, dir, axis;
  double s0, blend, angle;

  double Phi(double s) const { return angle * SmoothStep((s - s0) / blend); }
  Eigen::Matrix3d R(double s) const { return Eigen::AngleAxisd(Phi(s), axis).toRotationMatrix(); }

  // c(s) = x(s0) + integral_{s0}^{s} R(phi(t)) d dt; the integrand is smooth
  // (entire in t), so 16-point Gauss-Legendre is exact to rounding here.
  Vector3d BentAxis(double s) const {
    Vector3d c = root + s0 * dir;
    const double half = 0.5 * (s - s0), mid = 0.5 * (s + s0);
    if (half <= 0.0) return c;
    Vector3d sum = Vector3d::Zero();
    for (size_t i = 0; i < kGaussNodes.size(); ++i)
      for (int sign : {-1, 1})
        sum += kGaussWeights[i] * (R(mid + sign * half * kGaussNodes[i]) * dir);
    return c + half * sum;
  }

  Vector3d Apply(const Vector3d& rest, const Vector3d& current) const {
    const double s = (rest - root).dot(dir);
    if (s <= s0 || angle == 0.0) return current;
    const double ss = std::min(s, s0 + blend);
    // The rest-pose frame at ss, carried to the bent one. `current` equals
    // `rest` unless an earlier (distal) bend has moved it rigidly.
    return BentAxis(ss) + R(ss) * (current - (root + ss * dir));
  }
};

}  // namespace

MetricDistortion MeasureMetricDistortion(const Eigen::MatrixXd& V0, const Eigen::MatrixXd& V1,
                                         const Eigen::MatrixXi& F) {
  if (V0.rows() != V1.rows() || V0.cols() != 3 || V1.cols() != 3)
    throw Error("distortion", "the two vertex arrays must both be #V x 3");
  MetricDistortion d;
  std::vector<std::pair<int, int>> edges;
  edges.reserve(static_cast<size_t>(3 * F.rows()));
  double area_sum = 0.0;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    for (int j = 0; j < 3; ++j) {
      const int a = F(f, j), b = F(f, (j + 1) % 3);
      if (a < 0 || b < 0 || a >= V0.rows() || b >= V0.rows())
        throw Error("distortion", "face index out of range");
      edges.push_back(std::minmax(a, b));
    }
    auto area = [&](const Eigen::MatrixXd& V) {
      const Vector3d p = V.row(F(f, 0)), q = V.row(F(f, 1)), r = V.row(F(f, 2));
      return 0.5 * (q - p).cross(r - p).norm();
    };
    const double a0 = area(V0), a1 = area(V1);
    const double strain = a0 > 0 ? std::abs(a1 / a0 - 1.0) : 0.0;
    d.max_area_strain = std::max(d.max_area_strain, strain);
    area_sum += strain;
  }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  double edge_sum = 0.0;
  for (const auto& [a, b] : edges) {
    const double l0 = (V0.row(a) - V0.row(b)).norm(), l1 = (V1.row(a) - V1.row(b)).norm();
    const double strain = l0 > 0 ? std::abs(l1 / l0 - 1.0) : 0.0;
    d.max_edge_strain = std::max(d.max_edge_strain, strain);
    edge_sum += strain;
  }
  d.mean_edge_strain = edges.empty() ? 0.0 : edge_sum / static_cast<double>(edges.size());
  d.mean_area_strain = F.rows() ? area_sum / static_cast<double>(F.rows()) : 0.0;
  for (Eigen::Index v = 0; v < V0.rows(); ++v)
    if (V0.row(v) != V1.row(v)) ++d.num_moved_vertices;
  return d;
}

BentShape BendNearIsometric(const GeneratedShape& shape, const std::vector<Bend>& bends) {
  const Eigen::MatrixXd& rest = shape.mesh.V;
  if (static_cast<Eigen::Index>(shape.limb_of_vertex.size()) != rest.rows())
    throw Error("bend", "the shape has no limb labels for its vertices");
  BentShape out;
  out.mesh = shape.mesh;
  for (const Bend& bend : bends) {
    const int li = shape.FindLimb(bend.limb);
    if (li < 0) {
      std::string known;
      for (const Limb& l : shape.limbs) known += (known.empty() ? "" : ", ") + l.name;
      throw Error("bend", "the " + shape.kind + " has no limb '" + bend.limb + "'" +
                              (known.empty() ? "" : " (limbs: " + known + ")"));
    }
    const Limb& limb = shape.limbs[static_cast<size_t>(li)];
    if (bend.joint < 0 || bend.joint >= static_cast<int>(limb.joints.size()))
      throw Error("bend", "limb '" + limb.name + "' has " + std::to_string(limb.joints.size()) +
                              " joints, no joint " + std::to_string(bend.joint));
    if (!std::isfinite(bend.angle) || !std::isfinite(bend.blend) || !bend.axis.allFinite())
      throw Error("bend", "angle, blend and axis must be finite");
    const LimbJoint& joint = limb.joints[static_cast<size_t>(bend.joint)];
    Bender b;
    b.root = limb.root;
    b.dir = limb.direction.normalized();
    b.axis = bend.axis.squaredNorm() > 0 ? bend.axis : Vector3d(b.dir.cross(limb.swing));
    if (!(b.axis.norm() > 1e-9)) throw Error("bend", "the rotation axis is zero");
    b.axis.normalize();
    b.s0 = joint.distance;
    b.blend = bend.blend > 0 ? bend.blend : joint.blend;
    b.angle = bend.angle;
    for (Eigen::Index v = 0; v < rest.rows(); ++v) {
      if (shape.limb_of_vertex[static_cast<size_t>(v)] != li) continue;
      const Vector3d p = b.Apply(rest.row(v).transpose(), out.mesh.V.row(v).transpose());
      out.mesh.V.row(v) = p.transpose();
    }
  }
  out.distortion = MeasureMetricDistortion(rest, out.mesh.V, out.mesh.F);
  return out;
}

}  // namespace pcofm
