#include "pcofm/tools/shapes.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <random>
#include <tuple>
#include <utility>
#include <vector>

#include "pcofm/error.h"
#include "tools/shapes_internal.h"

namespace pcofm {

Mesh MakeIcosphere(int level, double radius) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Eigen::Vector3d> verts = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0},
                                        {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
                                        {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  std::vector<std::array<int, 3>> faces = {
      {0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
      {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
      {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (auto& v : verts) v.normalize();
  for (int l = 0; l < level; ++l) {
    std::map<std::pair<int, int>, int> midpoint;
    auto mid = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      auto it = midpoint.find(key);
      if (it != midpoint.end()) return it->second;
      verts.push_back((verts[a] + verts[b]).normalized());
      const int id = static_cast<int>(verts.size()) - 1;
      midpoint.emplace(key, id);
      return id;
    };
    std::vector<std::array<int, 3>> next;
    next.reserve(faces.size() * 4);
    for (const auto& f : faces) {
      const int a = mid(f[0], f[1]), b = mid(f[1], f[2]), c = mid(f[2], f[0]);
      next.push_back({f[0], a, c});
      next.push_back({f[1], b, a});
      next.push_back({f[2], c, b});
      next.push_back({a, b, c});
    }
    faces.swap(next);
  }
  Mesh m;
  m.V.resize(static_cast<Eigen::Index>(verts.size()), 3);
  for (size_t i = 0; i < verts.size(); ++i)
    m.V.row(static_cast<Eigen::Index>(i)) = radius * verts[i];
  m.F.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (size_t i = 0; i < faces.size(); ++i)
    for (int j = 0; j < 3; ++j) m.F(static_cast<Eigen::Index>(i), j) = faces[i][j];
  return m;
}

int GeneratedShape::FindLimb(const std::string& name) const {
  for (size_t i = 0; i < limbs.size(); ++i)
    if (limbs[i].name == name) return static_cast<int>(i);
  return -1;
}

namespace {

using Eigen::Vector3d;

// ---------------------------------------------------------------------------
// Primitives: signed distances (exact for the round cone and the box, a
// first-order estimate for the ellipsoid), negative inside.

struct Primitive {
  enum class Type { kRoundCone, kEllipsoid, kRoundBox };
  Type type = Type::kRoundCone;
  Vector3d a = Vector3d::Zero();  // cone: first centre; ellipsoid, box: centre
  Vector3d b = Vector3d::Zero();  // cone: second centre; ellipsoid: radii; box: half sizes
  double ra = 0, rb = 0;          // cone: radii at a and b; box: rounding radius
  int limb = -1;                  // the limb the primitive belongs to, -1 = body

  double Distance(const Vector3d& p) const {
    switch (type) {
      case Type::kRoundCone: {
        // The convex hull of the spheres (a, ra) and (b, rb). In the plane of
        // the axis, with u along it from a and v >= 0 the distance from it, the
        // side is the common tangent line with outward normal n = (sin t, cos t),
        // sin t = (ra - rb) / L; it touches the sphere at a where w = 0 and the
        // sphere at b where w = L cos t, w the coordinate along the side.
        const Vector3d axis = b - a;
        const double len = axis.norm();
        const double u = (p - a).dot(axis) / len;
        const double v = std::sqrt(std::max(0.0, (p - a).squaredNorm() - u * u));
        const double st = (ra - rb) / len, ct = std::sqrt(std::max(0.0, 1.0 - st * st));
        const double w = u * ct - v * st;
        if (w < 0) return std::hypot(u, v) - ra;
        if (w > len * ct) return std::hypot(u - len, v) - rb;
        return u * st + v * ct - ra;
      }
      case Type::kEllipsoid: {
        // F = |q / r| - 1 divided by |grad F|: the distance to first order.
        const Vector3d q = p - a;
        const double k0 = q.cwiseQuotient(b).norm();
        const double k1 = q.cwiseQuotient(b.cwiseProduct(b)).norm();
        if (k1 < 1e-300) return -b.minCoeff();
        return k0 * (k0 - 1.0) / k1;
      }
      case Type::kRoundBox: {
        const Vector3d q = (p - a).cwiseAbs() - b;
        return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0) - ra;
      }
    }
    return 0.0;
  }
};

Primitive RoundCone(Vector3d a, double ra, Vector3d b, double rb, int limb = -1) {
  Primitive p;
  p.type = Primitive::Type::kRoundCone;
  p.a = a;
  p.b = b;
  p.ra = ra;
  p.rb = rb;
  p.limb = limb;
  return p;
}

Primitive Ellipsoid(Vector3d center, Vector3d radii, int limb = -1) {
  Primitive p;
  p.type = Primitive::Type::kEllipsoid;
  p.a = center;
  p.b = radii;
  p.limb = limb;
  return p;
}

Primitive RoundBox(Vector3d center, Vector3d half, double rounding) {
  Primitive p;
  p.type = Primitive::Type::kRoundBox;
  p.a = center;
  p.b = half;
  p.ra = rounding;
  return p;
}

// Polynomial smooth minimum (C1): equal to min(a, b) when |a - b| >= k.
double SmoothMin(double a, double b, double k) {
  const double h = std::max(k - std::abs(a - b), 0.0) / k;
  return std::min(a, b) - h * h * k * 0.25;
}

Vector3d MirrorX(Vector3d p) {
  p.x() = -p.x();
  return p;
}

// A figure: primitives joined by a smooth union, and the limbs they form.
struct Figure {
  std::vector<Primitive> parts;
  std::vector<Limb> limbs;
  double blend = 0.04;  // smooth-min width
  bool fold_x = true;   // evaluate at (|x|, y, z): exactly even in x
  bool fold_y = false;

  double Value(Vector3d p) const {
    if (fold_x) p.x() = std::abs(p.x());
    if (fold_y) p.y() = std::abs(p.y());
    double d = parts.front().Distance(p);
    for (size_t i = 1; i < parts.size(); ++i) d = SmoothMin(d, parts[i].Distance(p), blend);
    return d;
  }

  // Adds a limb on the +x side and its mirror image; returns the left index.
  int AddMirroredLimbs(Limb left, const std::string& right_name) {
    Limb right = left;
    right.name = right_name;
    right.root = MirrorX(left.root);
    right.direction = MirrorX(left.direction);
    right.swing = MirrorX(left.swing);
    const int l = static_cast<int>(limbs.size());
    left.mirror = l + 1;
    right.mirror = l;
    limbs.push_back(left);
    limbs.push_back(right);
    return l;
  }
  int AddLimb(Limb limb) {
    limb.mirror = static_cast<int>(limbs.size());
    limbs.push_back(limb);
    return limb.mirror;
  }
  // Adds a primitive of the +x side and, mirrored, of the -x side.
  void AddMirroredPart(const Primitive& left) {
    parts.push_back(left);
    Primitive right = left;
    right.a = MirrorX(left.a);
    right.b = right.type == Primitive::Type::kRoundCone ? MirrorX(left.b) : left.b;
    right.limb = left.limb >= 0 ? limbs[static_cast<size_t>(left.limb)].mirror : -1;
    parts.push_back(right);
  }
};

// length and radius are filled in by BuildFigure from the limb's primitives.
Limb MakeLimb(const std::string& name, const Vector3d& root, const Vector3d& toward,
              const Vector3d& swing, std::vector<LimbJoint> joints) {
  Limb l;
  l.name = name;
  l.root = root;
  l.direction = (toward - root).normalized();
  l.swing = swing;
  l.joints = std::move(joints);
  return l;
}

// Length (root to the farthest point of its primitives along the axis) and
// radius (largest radius of its round cones) of every limb.
void MeasureLimbs(std::vector<Limb>& limbs, const std::vector<Primitive>& parts) {
  for (size_t i = 0; i < limbs.size(); ++i) {
    Limb& l = limbs[i];
    l.length = 0;
    l.radius = 0;
    for (const Primitive& p : parts) {
      if (p.limb != static_cast<int>(i)) continue;
      if (p.type == Primitive::Type::kRoundCone) {
        l.length = std::max({l.length, (p.a - l.root).dot(l.direction) + p.ra,
                             (p.b - l.root).dot(l.direction) + p.rb});
        l.radius = std::max({l.radius, p.ra, p.rb});
      } else {
        l.length = std::max(l.length, (p.a - l.root).dot(l.direction) + p.b.maxCoeff());
      }
    }
  }
}

void CheckOptions(const ShapeOptions& o) {
  if (o.target_vertices < kMinShapeVertices || o.target_vertices > kMaxShapeVertices)
    throw Error("target_vertices", "must be between " + std::to_string(kMinShapeVertices) +
                                       " and " + std::to_string(kMaxShapeVertices) + ", got " +
                                       std::to_string(o.target_vertices));
}

// Meshes the figure and labels the vertices with their limbs (the nearest
// primitive decides; labels are made exactly mirror-consistent).
GeneratedShape BuildFigure(const std::string& kind, const Figure& figure,
                           internal::ImplicitSurface surface, const ShapeOptions& options) {
  CheckOptions(options);
  surface.value = [&figure](const Vector3d& p) { return figure.Value(p); };
  internal::MirroredMesh mm =
      internal::MeshImplicitSurface(surface, options.target_vertices, options.seed);
  GeneratedShape shape;
  shape.kind = kind;
  shape.mesh = std::move(mm.mesh);
  shape.symmetry = std::move(mm.mirror_x);
  shape.symmetry_y = std::move(mm.mirror_y);
  shape.limbs = figure.limbs;
  MeasureLimbs(shape.limbs, figure.parts);
  const int n = shape.mesh.num_vertices();
  shape.limb_of_vertex.assign(static_cast<size_t>(n), -1);
  if (figure.limbs.empty()) return shape;
  // A vertex on the mirror plane belongs to the body or to a limb on the plane, never
  // to one side's limb (the octopus's front and back arms reach the plane inside the body).
  auto label = [&](const Vector3d& p) {
    const bool on_plane = p.x() == 0.0;
    double best = 1e300;
    int limb = -1;
    for (const Primitive& prim : figure.parts) {
      if (on_plane && prim.limb >= 0 &&
          figure.limbs[static_cast<size_t>(prim.limb)].mirror != prim.limb)
        continue;
      const double d = prim.Distance(p);
      if (d < best) best = d, limb = prim.limb;
    }
    return limb;
  };
  for (int v = 0; v < n; ++v)
    if (shape.mesh.V(v, 0) >= 0.0)
      shape.limb_of_vertex[static_cast<size_t>(v)] = label(shape.mesh.V.row(v).transpose());
  for (int v = 0; v < n; ++v) {
    if (shape.mesh.V(v, 0) >= 0.0) continue;
    const int m = shape.limb_of_vertex[static_cast<size_t>(shape.symmetry[static_cast<size_t>(v)])];
    shape.limb_of_vertex[static_cast<size_t>(v)] =
        m < 0 ? -1 : figure.limbs[static_cast<size_t>(m)].mirror;
  }
  return shape;
}

// A deterministic generator independent of the standard library's distributions.
class Rng {
 public:
  explicit Rng(std::uint32_t seed) : engine_(0x9e3779b97f4a7c15ULL ^ seed) {}
  double Uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  Vector3d UnitVector() {
    // Uniform on the sphere: z uniform in [-1, 1], angle uniform.
    const double z = Uniform(-1.0, 1.0), phi = Uniform(0.0, 2.0 * M_PI);
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    return {r * std::cos(phi), r * std::sin(phi), z};
  }

 private:
  std::mt19937_64 engine_;
};

}  // namespace

// ---------------------------------------------------------------------------

GeneratedShape MakeMirrorAnimal(const AnimalOptions& options) {
  Figure fig;
  fig.blend = 0.045;
  const Vector3d forward = Vector3d::UnitZ(), left = Vector3d::UnitX();
  // Legs hang from y = -0.02 inside the body down to the paws; they leave the
  // body about 0.13 below their root, where the "hip" bend starts.
  struct LegSpec {
    const char* left;
    const char* right;
    double z, r_top;
  };
  const LegSpec legs[] = {{"front_left_leg", "front_right_leg", 0.27, 0.066},
                          {"hind_left_leg", "hind_right_leg", -0.29, 0.078}};
  const double leg_x = 0.115, leg_top = -0.02, leg_bottom = -0.58;
  int leg_index[2];
  for (int i = 0; i < 2; ++i) {
    const Vector3d root(leg_x, leg_top, legs[i].z);
    leg_index[i] =
        fig.AddMirroredLimbs(MakeLimb(legs[i].left, root, root - Vector3d::UnitY(), forward,
                                      {{"hip", 0.16, 0.2}, {"knee", 0.36, 0.2}}),
                             legs[i].right);
  }
  const Vector3d neck_a(0, 0.05, 0.27), neck_b(0, 0.38, 0.55);
  const int neck = fig.AddLimb(MakeLimb("neck", neck_a, neck_b, left, {{"base", 0.24, 0.2}}));
  const Vector3d tail_a(0, 0.06, -0.36), tail_b(0, 0.32, -0.84);
  const int tail = fig.AddLimb(MakeLimb("tail", tail_a, tail_b, left, {{"base", 0.12, 0.36}}));

  // The parts on the plane x = 0, then the mirrored pairs.
  fig.parts.push_back(RoundCone({0, 0.0, -0.34}, 0.175, {0, 0.02, 0.27}, 0.19));  // body
  fig.parts.push_back(RoundCone(neck_a, 0.1, neck_b, 0.077, neck));
  fig.parts.push_back(Ellipsoid({0, 0.43, 0.6}, {0.1, 0.095, 0.125}, neck));             // head
  fig.parts.push_back(RoundCone({0, 0.42, 0.62}, 0.072, {0, 0.385, 0.79}, 0.05, neck));  // snout
  fig.parts.push_back(RoundCone(tail_a, 0.068, tail_b, 0.045, tail));
  for (int i = 0; i < 2; ++i) {
    const double z = legs[i].z;
    fig.AddMirroredPart(
        RoundCone({leg_x, leg_top, z}, legs[i].r_top, {leg_x, leg_bottom, z}, 0.045, leg_index[i]));
    fig.AddMirroredPart(Ellipsoid({leg_x, leg_bottom - 0.015, z + 0.03}, {0.052, 0.036, 0.072},
                                  leg_index[i]));  // paw, pointing forward
  }
  if (options.ears)
    fig.AddMirroredPart(RoundCone({0.05, 0.49, 0.57}, 0.042, {0.085, 0.6, 0.55}, 0.03, neck));

  internal::ImplicitSurface s;
  s.center = Vector3d(0, 0, 0);
  s.radius = 1.15;
  s.feature_size = 0.03;
  return BuildFigure("animal", fig, s, options);
}

GeneratedShape MakeMirrorHumanoid(const ShapeOptions& options) {
  Figure fig;
  fig.blend = 0.035;
  const Vector3d forward = Vector3d::UnitZ();
  // Arms in an A-pose, 33 degrees from the vertical; legs slightly apart.
  const Vector3d shoulder(0.15, 1.4, 0.0);
  const Vector3d arm_dir = Vector3d(0.55, -0.835, 0.0).normalized();
  const int arm = fig.AddMirroredLimbs(MakeLimb("left_arm", shoulder, shoulder + arm_dir, forward,
                                                {{"shoulder", 0.08, 0.2}, {"elbow", 0.3, 0.16}}),
                                       "right_arm");
  const Vector3d hip(0.1, 0.95, 0.0), ankle(0.2, 0.08, 0.0);
  const Vector3d leg_dir = (ankle - hip).normalized();
  const double leg_len = (ankle - hip).norm();
  const int leg = fig.AddMirroredLimbs(
      MakeLimb("left_leg", hip, ankle, forward, {{"hip", 0.1, 0.3}, {"knee", 0.45, 0.2}}),
      "right_leg");
  const Vector3d neck_a(0, 1.38, 0), neck_b(0, 1.54, 0.01);
  const int neck =
      fig.AddLimb(MakeLimb("neck", neck_a, neck_b, Vector3d::UnitX(), {{"base", 0.08, 0.1}}));

  fig.parts.push_back(Ellipsoid({0, 0.95, 0}, {0.16, 0.12, 0.11}));               // pelvis
  fig.parts.push_back(Ellipsoid({0, 1.16, 0}, {0.155, 0.24, 0.105}));             // waist
  fig.parts.push_back(Ellipsoid({0, 1.29, 0.012}, {0.17, 0.13, 0.115}));          // chest
  fig.parts.push_back(RoundCone({-0.16, 1.39, 0}, 0.06, {0.16, 1.39, 0}, 0.06));  // shoulders
  fig.parts.push_back(RoundCone(neck_a, 0.06, neck_b, 0.054, neck));
  fig.parts.push_back(Ellipsoid({0, 1.635, 0.012}, {0.085, 0.11, 0.1}, neck));   // head
  fig.parts.push_back(Ellipsoid({0, 1.615, 0.1}, {0.024, 0.036, 0.032}, neck));  // nose
  const Vector3d elbow = shoulder + 0.31 * arm_dir, wrist = shoulder + 0.57 * arm_dir;
  fig.AddMirroredPart(RoundCone(shoulder, 0.056, elbow, 0.045, arm));
  fig.AddMirroredPart(RoundCone(elbow, 0.045, wrist, 0.034, arm));
  fig.AddMirroredPart(
      RoundCone(wrist + 0.01 * arm_dir, 0.038, shoulder + 0.72 * arm_dir, 0.03, arm));  // hand
  const Vector3d knee = hip + 0.47 * leg_dir, shin_end = hip + (leg_len - 0.02) * leg_dir;
  fig.AddMirroredPart(RoundCone(hip, 0.078, knee, 0.052, leg));
  fig.AddMirroredPart(RoundCone(knee, 0.052, shin_end, 0.038, leg));
  fig.AddMirroredPart(RoundCone(ankle + Vector3d(0, -0.03, -0.03), 0.04,
                                Vector3d(ankle.x(), 0.032, 0.15), 0.032, leg));  // foot

  internal::ImplicitSurface s;
  s.center = Vector3d(0, 0.95, 0);
  s.radius = 1.05;
  s.feature_size = 0.03;
  return BuildFigure("humanoid", fig, s, options);
}

GeneratedShape MakeMirrorInsect(const ShapeOptions& options) {
  Figure fig;
  fig.blend = 0.03;
  const Vector3d forward = Vector3d::UnitZ(), up = Vector3d::UnitY();
  // Six straight legs from the thorax, splayed out and down; the front pair
  // leans forward, the hind pair back.
  struct LegSpec {
    const char* left;
    const char* right;
    double z, dz;
  };
  const LegSpec legs[] = {{"front_left_leg", "front_right_leg", 0.07, 0.17},
                          {"middle_left_leg", "middle_right_leg", 0.0, 0.0},
                          {"hind_left_leg", "hind_right_leg", -0.07, -0.2}};
  for (const LegSpec& l : legs) {
    const Vector3d root(0.04, 0.24, l.z), tip(0.43, 0.0, l.z + l.dz);
    const int leg = fig.AddMirroredLimbs(
        MakeLimb(l.left, root, tip, forward, {{"hip", 0.1, 0.1}, {"knee", 0.26, 0.12}}), l.right);
    fig.AddMirroredPart(RoundCone(root, 0.034, tip, 0.022, leg));
  }
  const Vector3d antenna_root(0.025, 0.3, 0.23), antenna_tip(0.15, 0.47, 0.46);
  const int antenna = fig.AddMirroredLimbs(
      MakeLimb("left_antenna", antenna_root, antenna_tip, up, {{"base", 0.05, 0.08}}),
      "right_antenna");
  fig.AddMirroredPart(RoundCone(antenna_root, 0.022, antenna_tip, 0.016, antenna));
  const Vector3d abdomen_a(0, 0.25, -0.1), abdomen_b(0, 0.29, -0.56);
  const int abdomen =
      fig.AddLimb(MakeLimb("abdomen", abdomen_a, abdomen_b, up, {{"base", 0.1, 0.15}}));
  // Two cerci, tail filaments at the end of the abdomen (they bend with it).
  fig.AddMirroredPart(RoundCone({0.03, 0.28, -0.5}, 0.022, {0.13, 0.31, -0.74}, 0.016, abdomen));
  fig.parts.push_back(Ellipsoid({0, 0.25, 0}, {0.075, 0.065, 0.13}));              // thorax
  fig.parts.push_back(Ellipsoid({0, 0.27, 0.19}, {0.07, 0.065, 0.065}));           // head
  fig.parts.push_back(Ellipsoid({0, 0.27, -0.34}, {0.11, 0.095, 0.21}, abdomen));  // abdomen
  fig.AddMirroredPart(Ellipsoid({0.045, 0.29, 0.225}, {0.03, 0.03, 0.03}));        // eyes

  internal::ImplicitSurface s;
  s.center = Vector3d(0, 0.22, -0.04);
  s.radius = 0.8;
  s.feature_size = 0.02;
  return BuildFigure("insect", fig, s, options);
}

GeneratedShape MakeMirrorOctopus(const ShapeOptions& options) {
  Figure fig;
  fig.blend = 0.05;
  // Eight arms around the body, four on each side, at 67.5, 22.5, -22.5 and -67.5
  // degrees from the +x axis in the x-z plane (front to back), reaching out and
  // down; they grow longer towards the back, so no rotation maps the arms onto
  // themselves: the mirror x -> -x is the one symmetry.
  const double angles[] = {67.5, 22.5, -22.5, -67.5}, lengths[] = {0.62, 0.7, 0.78, 0.86};
  for (int i = 0; i < 4; ++i) {
    const double t = angles[i] * M_PI / 180.0;
    const Vector3d out(std::cos(t), 0.0, std::sin(t));
    const Vector3d root = Vector3d(0, 0.2, 0) + 0.06 * out;
    const Vector3d tip = root + lengths[i] * (out - 0.45 * Vector3d::UnitY()).normalized();
    const std::string k = std::to_string(i + 1);
    const int arm = fig.AddMirroredLimbs(MakeLimb("left_arm_" + k, root, tip, Vector3d::UnitY(),
                                                  {{"base", 0.16, 0.14}, {"middle", 0.42, 0.14}}),
                                         "right_arm_" + k);
    fig.AddMirroredPart(RoundCone(root, 0.07, tip, 0.022, arm));
  }
  fig.parts.push_back(Ellipsoid({0, 0.26, 0}, {0.19, 0.13, 0.19}));        // body
  fig.parts.push_back(Ellipsoid({0, 0.5, -0.12}, {0.19, 0.25, 0.23}));     // mantle
  fig.AddMirroredPart(Ellipsoid({0.11, 0.37, 0.14}, {0.05, 0.05, 0.05}));  // eyes

  internal::ImplicitSurface s;
  s.center = Vector3d(0, 0.2, 0);
  s.radius = 1.1;
  s.feature_size = 0.025;
  return BuildFigure("octopus", fig, s, options);
}

GeneratedShape MakeVase(const ShapeOptions& options) {
  CheckOptions(options);
  // Profile r(y), y in [0, 1]: a foot, a belly, a narrow neck and a lip.
  auto radius = [](double y) {
    return 0.2 + 0.17 * std::exp(-std::pow((y - 0.38) / 0.2, 2)) -
           0.07 * std::exp(-std::pow((y - 0.8) / 0.08, 2)) +
           0.05 * std::exp(-std::pow((y - 0.03) / 0.05, 2)) +
           0.06 * std::exp(-std::pow((y - 0.98) / 0.05, 2));
  };
  auto value = [radius](const Vector3d& p) {
    const double rho = std::hypot(p.x(), p.z());
    const double side = rho - radius(p.y());
    const double caps = std::abs(p.y() - 0.5) - 0.5;
    // Smooth maximum (intersection) rounds the rims.
    return -SmoothMin(-side, -caps, 0.06);
  };
  internal::ImplicitSurface s;
  s.value = value;
  s.center = Vector3d(0, 0.5, 0);
  s.radius = 0.8;
  s.feature_size = 0.06;
  internal::MirroredMesh mm =
      internal::MeshImplicitSurface(s, options.target_vertices, options.seed);
  GeneratedShape shape;
  shape.kind = "vase";
  shape.mesh = std::move(mm.mesh);
  shape.symmetry = std::move(mm.mirror_x);
  shape.limb_of_vertex.assign(static_cast<size_t>(shape.mesh.num_vertices()), -1);
  return shape;
}

GeneratedShape MakeTable(const ShapeOptions& options) {
  Figure fig;
  fig.blend = 0.04;
  fig.fold_y = true;
  const double ax = 0.47, ay = 0.27, top = 0.6;
  fig.parts.push_back(RoundBox({0, 0, top}, {0.58, 0.38, 0.025}, 0.03));
  const char* names[4] = {"leg_pp", "leg_mp", "leg_pm", "leg_mm"};
  const double sx[4] = {1, -1, 1, -1}, sy[4] = {1, 1, -1, -1};
  for (int i = 0; i < 4; ++i) {
    const Vector3d root(sx[i] * ax, sy[i] * ay, top);
    Limb l = MakeLimb(names[i], root, root - Vector3d::UnitZ(), Vector3d(sx[i], 0, 0),
                      {{"top", 0.1, 0.25}});
    l.mirror = i ^ 1;  // the x mirror: flips the sign of x
    fig.limbs.push_back(l);
    fig.parts.push_back(RoundCone(root, 0.06, root - Vector3d(0, 0, top - 0.045), 0.045, i));
  }
  internal::ImplicitSurface s;
  s.center = Vector3d(0, 0, top);
  s.radius = 1.0;
  s.feature_size = 0.045;
  s.mirror_y = true;
  return BuildFigure("table", fig, s, options);
}

GeneratedShape MakeRandomBlob(const BlobOptions& options) {
  CheckOptions(options);
  if (!(options.amplitude >= 0.0 && options.amplitude <= 0.6))
    throw Error("amplitude", "must be between 0 and 0.6");
  if (options.num_bumps < 1 || options.num_bumps > 200)
    throw Error("num_bumps", "must be between 1 and 200");
  Rng rng(options.seed);
  struct Bump {
    Vector3d c;
    double inv_s2, w;
  };
  std::vector<Bump> bumps;
  for (int i = 0; i < options.num_bumps; ++i) {
    const Vector3d c = rng.UnitVector();
    const double s = rng.Uniform(0.35, 0.8);
    const double w = rng.Uniform(-1.0, 1.0);
    bumps.push_back({c, 1.0 / (s * s), w});
  }
  auto g = [bumps](const Vector3d& u) {
    double sum = 0;
    for (const Bump& b : bumps) sum += b.w * std::exp(-(1.0 - u.dot(b.c)) * b.inv_s2);
    return sum;
  };
  // Normalise so that |g| <= 1 on a dense set of directions (Fibonacci sphere).
  double gmax = 1e-12;
  const int samples = 4000;
  for (int i = 0; i < samples; ++i) {
    const double z = 1.0 - (2.0 * i + 1.0) / samples, r = std::sqrt(1.0 - z * z);
    const double phi = i * M_PI * (3.0 - std::sqrt(5.0));
    gmax = std::max(gmax, std::abs(g(Vector3d(r * std::cos(phi), r * std::sin(phi), z))));
  }
  const double scale = options.amplitude / gmax;
  internal::ImplicitSurface s;
  s.value = [g, scale](const Vector3d& p) {
    const double n = p.norm();
    if (n < 1e-12) return -1.0;
    return n - (1.0 + scale * g(p / n));
  };
  s.center = Vector3d::Zero();
  s.radius = 1.0 + options.amplitude + 0.2;
  s.feature_size = 0.15;
  s.mirror_x = false;
  internal::MirroredMesh mm =
      internal::MeshImplicitSurface(s, options.target_vertices, options.seed);
  GeneratedShape shape;
  shape.kind = "blob";
  shape.mesh = std::move(mm.mesh);
  shape.limb_of_vertex.assign(static_cast<size_t>(shape.mesh.num_vertices()), -1);
  return shape;
}

GeneratedShape MakeSphereShape(const ShapeOptions& options) {
  CheckOptions(options);
  int level = 0;
  auto count = [](int l) { return 10.0 * std::pow(4.0, l) + 2.0; };
  while (std::abs(count(level + 1) - options.target_vertices) <
         std::abs(count(level) - options.target_vertices))
    ++level;
  GeneratedShape shape;
  shape.kind = "sphere";
  shape.mesh = MakeIcosphere(level, 1.0);
  const int n = shape.mesh.num_vertices();
  // The mirror image of every vertex is a vertex, bit for bit.
  std::map<std::tuple<double, double, double>, int> index;
  for (int v = 0; v < n; ++v)
    index.emplace(std::make_tuple(shape.mesh.V(v, 0), shape.mesh.V(v, 1), shape.mesh.V(v, 2)), v);
  shape.symmetry.resize(static_cast<size_t>(n));
  for (int v = 0; v < n; ++v) {
    auto it = index.find(
        std::make_tuple(-shape.mesh.V(v, 0) + 0.0, shape.mesh.V(v, 1), shape.mesh.V(v, 2)));
    if (it == index.end()) throw Error("sphere", "icosphere is not mirror symmetric");
    shape.symmetry[static_cast<size_t>(v)] = it->second;
  }
  shape.limb_of_vertex.assign(static_cast<size_t>(n), -1);
  return shape;
}

std::vector<std::string> ShapeKinds() {
  return {"animal", "humanoid", "insect", "octopus", "vase", "blob", "table", "sphere"};
}

GeneratedShape MakeShape(const std::string& kind, const ShapeOptions& options) {
  if (kind == "animal") {
    AnimalOptions o;
    static_cast<ShapeOptions&>(o) = options;
    return MakeMirrorAnimal(o);
  }
  if (kind == "humanoid") return MakeMirrorHumanoid(options);
  if (kind == "insect") return MakeMirrorInsect(options);
  if (kind == "octopus") return MakeMirrorOctopus(options);
  if (kind == "vase") return MakeVase(options);
  if (kind == "table") return MakeTable(options);
  if (kind == "sphere") return MakeSphereShape(options);
  if (kind == "blob") {
    BlobOptions o;
    static_cast<ShapeOptions&>(o) = options;
    return MakeRandomBlob(o);
  }
  std::string known;
  for (const auto& k : ShapeKinds()) known += (known.empty() ? "" : ", ") + k;
  throw Error("kind", "unknown shape '" + kind + "' (known: " + known + ")");
}

}  // namespace pcofm
