#include "pcofm/tools/bend.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <vector>

#include "pcofm/error.h"
#include "pcofm/tools/shapes.h"

namespace pcofm {
namespace {

constexpr double kDeg = M_PI / 180.0;

// One animal and one humanoid per test binary run (each TEST is its own process
// under ctest, so keep them small).
const GeneratedShape& Animal() {
  static const GeneratedShape s = [] {
    AnimalOptions o;
    o.target_vertices = 1500;
    return MakeMirrorAnimal(o);
  }();
  return s;
}

const GeneratedShape& Humanoid() {
  static const GeneratedShape s = [] {
    ShapeOptions o;
    o.target_vertices = 1500;
    return MakeMirrorHumanoid(o);
  }();
  return s;
}

double AxialCoordinate(const Limb& l, const Eigen::Vector3d& p) {
  return (p - l.root).dot(l.direction);
}

// The documented first-order strain bound 1.5 |angle| r_max / b, with r_max the
// largest distance from the axis of a limb vertex in the blend zone.
double StrainBound(const GeneratedShape& s, const std::string& limb, int joint, double angle) {
  const int li = s.FindLimb(limb);
  const Limb& l = s.limbs[static_cast<size_t>(li)];
  const LimbJoint& j = l.joints[static_cast<size_t>(joint)];
  double r_max = 0;
  for (int v = 0; v < s.mesh.num_vertices(); ++v) {
    if (s.limb_of_vertex[static_cast<size_t>(v)] != li) continue;
    const Eigen::Vector3d p = s.mesh.V.row(v).transpose() - l.root;
    const double t = p.dot(l.direction);
    if (t >= j.distance && t <= j.distance + j.blend)
      r_max = std::max(r_max, (p - t * l.direction).norm());
  }
  return 1.5 * std::abs(angle) * r_max / j.blend;
}

TEST(MeasureMetricDistortion, UniformScalingIsAnalytic) {
  const Mesh m = MakeIcosphere(2);
  const MetricDistortion d = MeasureMetricDistortion(m.V, 1.1 * m.V, m.F);
  EXPECT_NEAR(d.max_edge_strain, 0.1, 1e-12);
  EXPECT_NEAR(d.mean_edge_strain, 0.1, 1e-12);
  EXPECT_NEAR(d.max_area_strain, 0.21, 1e-12);
  EXPECT_NEAR(d.mean_area_strain, 0.21, 1e-12);
  EXPECT_EQ(d.num_moved_vertices, m.num_vertices());
  // A rigid motion distorts nothing.
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).matrix();
  const Eigen::MatrixXd moved = (m.V * R.transpose()).rowwise() + Eigen::RowVector3d(1, -2, 0.5);
  const MetricDistortion r = MeasureMetricDistortion(m.V, moved, m.F);
  EXPECT_LT(r.max_edge_strain, 1e-12);
  EXPECT_LT(r.max_area_strain, 1e-12);
  EXPECT_THROW(MeasureMetricDistortion(m.V, m.V.topRows(5), m.F), Error);
}

TEST(BendNearIsometric, ZeroAngleIsTheIdentity) {
  Bend b;
  b.limb = "tail";
  const BentShape out = BendNearIsometric(Animal(), {b});
  EXPECT_TRUE(out.mesh.V == Animal().mesh.V);
  EXPECT_EQ(out.distortion.num_moved_vertices, 0);
  EXPECT_EQ(out.distortion.max_edge_strain, 0.0);
}

TEST(BendNearIsometric, MovesOnlyTheLimbBeyondTheJointAndKeepsNumbering) {
  const GeneratedShape& s = Animal();
  Bend b;
  b.limb = "front_left_leg";
  b.angle = 30 * kDeg;
  const BentShape out = BendNearIsometric(s, {b});
  ASSERT_EQ(out.mesh.num_vertices(), s.mesh.num_vertices());
  EXPECT_TRUE(out.mesh.F == s.mesh.F);
  const int li = s.FindLimb(b.limb);
  const Limb& l = s.limbs[static_cast<size_t>(li)];
  int moved = 0;
  for (int v = 0; v < s.mesh.num_vertices(); ++v) {
    const bool same = out.mesh.V.row(v) == s.mesh.V.row(v);
    const bool beyond = s.limb_of_vertex[static_cast<size_t>(v)] == li &&
                        AxialCoordinate(l, s.mesh.V.row(v).transpose()) > l.joints[0].distance;
    EXPECT_EQ(!same, beyond) << "vertex " << v;
    moved += !same;
  }
  EXPECT_EQ(moved, out.distortion.num_moved_vertices);
  EXPECT_GT(moved, 50);
  // The paw swung forward (+z, the limb's swing direction) and up.
  const int tip = [&] {
    int best = 0;
    for (int v = 0; v < s.mesh.num_vertices(); ++v)
      if (s.mesh.V(v, 1) < s.mesh.V(best, 1) && s.limb_of_vertex[static_cast<size_t>(v)] == li)
        best = v;
    return best;
  }();
  EXPECT_GT(out.mesh.V(tip, 2), s.mesh.V(tip, 2) + 0.1);
  EXPECT_GT(out.mesh.V(tip, 1), s.mesh.V(tip, 1) + 0.02);
}

TEST(BendNearIsometric, RigidBeyondTheBlendZone) {
  const GeneratedShape& s = Humanoid();
  Bend b;
  b.limb = "left_arm";
  b.joint = 1;  // elbow
  b.angle = 60 * kDeg;
  const BentShape out = BendNearIsometric(s, {b});
  const int li = s.FindLimb(b.limb);
  const Limb& l = s.limbs[static_cast<size_t>(li)];
  const double end = l.joints[1].distance + l.joints[1].blend;
  std::vector<int> rigid;
  for (int v = 0; v < s.mesh.num_vertices(); ++v)
    if (s.limb_of_vertex[static_cast<size_t>(v)] == li &&
        AxialCoordinate(l, s.mesh.V.row(v).transpose()) > end)
      rigid.push_back(v);
  ASSERT_GT(rigid.size(), 20u);
  for (size_t i = 0; i < rigid.size(); i += 3)
    for (size_t j = i + 1; j < rigid.size(); j += 5) {
      const double d0 = (s.mesh.V.row(rigid[i]) - s.mesh.V.row(rigid[j])).norm();
      const double d1 = (out.mesh.V.row(rigid[i]) - out.mesh.V.row(rigid[j])).norm();
      EXPECT_NEAR(d1, d0, 1e-12);
    }
}

TEST(BendNearIsometric, EdgeStrainWithinTheStatedBound) {
  struct Case {
    const GeneratedShape* shape;
    const char* limb;
    int joint;
    double degrees;
  };
  const Case cases[] = {{&Animal(), "front_left_leg", 0, 30}, {&Animal(), "hind_right_leg", 1, -25},
                        {&Animal(), "tail", 0, 45},           {&Animal(), "neck", 0, 20},
                        {&Humanoid(), "left_arm", 0, 40},     {&Humanoid(), "right_leg", 1, -30},
                        {&Humanoid(), "left_leg", 0, 20}};
  for (const Case& c : cases) {
    Bend b;
    b.limb = c.limb;
    b.joint = c.joint;
    b.angle = c.degrees * kDeg;
    const MetricDistortion d = BendNearIsometric(*c.shape, {b}).distortion;
    const double bound = StrainBound(*c.shape, c.limb, c.joint, b.angle);
    EXPECT_LE(d.max_edge_strain, bound) << c.limb;
    EXPECT_GT(d.max_edge_strain, 0.2 * bound) << c.limb << ": the bend did not bend";
    EXPECT_LT(d.mean_edge_strain, 0.01) << c.limb;
  }
}

TEST(BendNearIsometric, StrainIsLinearInTheAngle) {
  Bend b;
  b.limb = "tail";
  b.angle = 10 * kDeg;
  const double s10 = BendNearIsometric(Animal(), {b}).distortion.max_edge_strain;
  b.angle = 20 * kDeg;
  const double s20 = BendNearIsometric(Animal(), {b}).distortion.max_edge_strain;
  EXPECT_NEAR(s20 / s10, 2.0, 0.2);
}

TEST(BendNearIsometric, KeepsTheIntrinsicSymmetryAndBreaksTheExtrinsicOne) {
  const GeneratedShape& s = Animal();
  Bend leg, tail;
  leg.limb = "hind_left_leg";
  leg.angle = -25 * kDeg;
  tail.limb = "tail";
  tail.angle = 40 * kDeg;
  const BentShape out = BendNearIsometric(s, {leg, tail});
  const Mesh& m = out.mesh;
  const std::vector<int>& sym = s.symmetry;
  // Extrinsically the mirror is gone: a vertex and its mirror partner no longer
  // sit at mirrored positions.
  double asym = 0;
  for (int v = 0; v < m.num_vertices(); ++v) {
    Eigen::RowVector3d p = m.V.row(sym[static_cast<size_t>(v)]);
    p.x() = -p.x();
    asym = std::max(asym, (p - m.V.row(v)).norm());
  }
  EXPECT_GT(asym, 0.15);
  // Intrinsically it survives: an edge and its mirror edge had equal lengths,
  // and each changed by at most the strain of the pose (the tail, on the plane,
  // stretches on one side and shrinks on the other: twice the strain at most);
  // likewise the one-ring areas of a vertex and its mirror vertex.
  double max_edge = 0;
  for (int f = 0; f < m.num_faces(); ++f)
    for (int j = 0; j < 3; ++j) {
      const int a = m.F(f, j), b = m.F(f, (j + 1) % 3);
      const int sa = sym[static_cast<size_t>(a)], sb = sym[static_cast<size_t>(b)];
      const double l = (m.V.row(a) - m.V.row(b)).norm(), ls = (m.V.row(sa) - m.V.row(sb)).norm();
      max_edge = std::max(max_edge, std::abs(l - ls) / std::max(l, ls));
    }
  EXPECT_LE(max_edge, 2.0 * out.distortion.max_edge_strain + 1e-12);
  EXPECT_GT(max_edge, 0.0);
  Eigen::VectorXd ring = Eigen::VectorXd::Zero(m.num_vertices());
  for (int f = 0; f < m.num_faces(); ++f) {
    const Eigen::Vector3d a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), c = m.V.row(m.F(f, 2));
    const double area = 0.5 * (b - a).cross(c - a).norm();
    for (int j = 0; j < 3; ++j) ring(m.F(f, j)) += area;
  }
  double max_ring = 0, mean_ring = 0;
  for (int v = 0; v < m.num_vertices(); ++v) {
    const double r = ring(v), rs = ring(sym[static_cast<size_t>(v)]);
    const double diff = std::abs(r - rs) / std::max(r, rs);
    max_ring = std::max(max_ring, diff);
    mean_ring += diff / m.num_vertices();
  }
  EXPECT_LE(max_ring, 2.0 * out.distortion.max_area_strain + 1e-12);
  EXPECT_LT(mean_ring, 0.02);
}

TEST(BendNearIsometric, DistalFirstComposition) {
  // Knee then hip: the lower leg below the knee zone moves rigidly as a whole.
  const GeneratedShape& s = Humanoid();
  Bend knee, hip;
  knee.limb = hip.limb = "left_leg";
  knee.joint = 1;
  knee.angle = -40 * kDeg;
  hip.angle = 30 * kDeg;
  const BentShape out = BendNearIsometric(s, {knee, hip});
  const int li = s.FindLimb("left_leg");
  const Limb& l = s.limbs[static_cast<size_t>(li)];
  const double end = l.joints[1].distance + l.joints[1].blend;
  std::vector<int> foot;
  for (int v = 0; v < s.mesh.num_vertices(); ++v)
    if (s.limb_of_vertex[static_cast<size_t>(v)] == li &&
        AxialCoordinate(l, s.mesh.V.row(v).transpose()) > end)
      foot.push_back(v);
  ASSERT_GT(foot.size(), 20u);
  for (size_t i = 0; i + 1 < foot.size(); i += 2) {
    const double d0 = (s.mesh.V.row(foot[i]) - s.mesh.V.row(foot[i + 1])).norm();
    const double d1 = (out.mesh.V.row(foot[i]) - out.mesh.V.row(foot[i + 1])).norm();
    EXPECT_NEAR(d1, d0, 1e-12);
  }
  EXPECT_LE(out.distortion.max_edge_strain,
            StrainBound(s, "left_leg", 0, hip.angle) + StrainBound(s, "left_leg", 1, knee.angle));
}

TEST(BendNearIsometric, ExplicitAxisAndBlend) {
  // Twisting the tail about its own axis over its whole length: the strain is
  // the shear r phi' of a twisted tube, below the same bound.
  const GeneratedShape& s = Animal();
  const Limb& tail = s.limbs[static_cast<size_t>(s.FindLimb("tail"))];
  Bend b;
  b.limb = "tail";
  b.angle = 30 * kDeg;
  b.axis = tail.direction;
  b.blend = 0.4;
  const BentShape out = BendNearIsometric(s, {b});
  EXPECT_GT(out.distortion.num_moved_vertices, 50);
  EXPECT_LT(out.distortion.max_edge_strain, 1.5 * b.angle * tail.radius / b.blend * 1.2);
  // A longer blend spreads the same bend: less strain.
  Bend sharp = b, soft = b;
  sharp.axis = soft.axis = Eigen::Vector3d::Zero();
  sharp.blend = 0.15;
  soft.blend = 0.4;
  EXPECT_LT(BendNearIsometric(s, {soft}).distortion.max_edge_strain,
            BendNearIsometric(s, {sharp}).distortion.max_edge_strain);
}

TEST(BendNearIsometric, RejectsBadBends) {
  const GeneratedShape& s = Animal();
  auto expect_error = [&](const Bend& b) {
    try {
      BendNearIsometric(s, {b});
      ADD_FAILURE() << "no error for limb '" << b.limb << "'";
    } catch (const Error& e) {
      EXPECT_EQ(e.subject(), "bend");
    }
  };
  Bend b;
  b.limb = "wing";
  expect_error(b);
  b.limb = "tail";
  b.joint = 5;
  expect_error(b);
  b.joint = 0;
  b.angle = std::nan("");
  expect_error(b);
  GeneratedShape no_labels = s;
  no_labels.limb_of_vertex.clear();
  b.angle = 0.1;
  EXPECT_THROW(BendNearIsometric(no_labels, {b}), Error);
}

}  // namespace
}  // namespace pcofm
