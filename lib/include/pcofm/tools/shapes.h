// pcofm/tools/shapes.h - shapes the project generates itself: for tests, the demo and docs.
//
// Everything here is built by pcofm's own code, so the meshes may be shipped and
// redistributed freely (unlike the TOSCA/SCAPE benchmark meshes).
//
// MakeIcosphere(level, radius): the icosahedron subdivided `level` times and
// projected to the sphere; 10 * 4^level + 2 vertices, 20 * 4^level faces.
//
// Mirror-built shapes (MakeMirrorAnimal, MakeMirrorHumanoid, MakeMirrorInsect,
// MakeMirrorOctopus, MakeVase, MakeTable):
//   1. the shape is a smooth implicit function f (f < 0 inside): a smooth union
//      (polynomial smooth-min) of round cones and ellipsoids, evaluated at
//      (|x|, y, z) so that it is exactly even in x;
//   2. CGAL Mesh_3 meshes {f = 0} (surface criteria only, a fixed moderate
//      resolution); the result is clipped to the half x >= 0 (the quarter
//      x >= 0, y >= 0 for the table);
//   3. the half is isotropically remeshed (CGAL) at the edge length the vertex
//      budget asks for, interior vertices projected onto {f = 0} by Newton
//      steps; the cut border stays on the plane, its vertices slide along it
//      and are projected onto the section curve within the plane; then
//      intrinsic-Delaunay edge flips inside the half; seam edges much shorter
//      than the target are collapsed and interior edges joining two seam
//      vertices are split;
//   4. the half is mirrored by x -> -x and welded along the plane x = 0; if the
//      vertex count misses the budget by more than 3%, step 3 is redone with a
//      corrected edge length (at most twice).
// Invariants (tested): closed, edge-manifold, one component, genus 0 (Euler
// characteristic 2), consistently oriented with outward normals, no degenerate
// or sliver triangles (tested: every angle in (18, 125) degrees; measured over
// 125 meshes, 5 kinds x 1000..12000 vertices x 5 seeds: 24.1 to 115.9), at most
// 0.5% non-Delaunay edges (negative cotangent weights; measured: at most 4 of
// 36,000, mostly seam edges, which cannot be flipped), edge lengths within
// [0.3, 2] x their mean; and exact mirror symmetry:
//   V(symmetry[v]) == (-V(v, 0), V(v, 1), V(v, 2))   bit for bit,
//   symmetry[symmetry[v]] == v,  symmetry[v] == v  exactly when V(v, 0) == 0,
//   (a, b, c) a face  <=>  (symmetry[c], symmetry[b], symmetry[a]) a face.
// The vertex count is target_vertices to within about 5% (3% measured). Thin
// parts need a minimum resolution: below kMinShapeVertices the generators
// refuse. The mesh depends only on the options: the same options give the
// same mesh, bit for bit, on one build. `seed` seeds the mesher's random
// choices, so two seeds give two different triangulations of the same surface
// (and, for the blob, two different surfaces).
//
// Frame of the animal and the humanoid: y up, z forward (the way the head
// faces), x to the shape's left; the mirror plane is x = 0. The animal is about
// 1.72 long (tail tip to nose), 1.27 high and 0.39 wide; the humanoid is 1.75
// tall and stands on y = 0. Both have named limbs (Limb) that
// BendNearIsometric (pcofm/tools/bend.h) can pose.
//
// A build configured with -DPCOFM_WITH_MESHER=OFF (scripts/demo.sh's new tree: the
// mesher is the longest file to compile) has no step 2: every generator that meshes
// an implicit surface throws pcofm::Error("shape", ...) naming the option.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "pcofm/mesh/mesh.h"

namespace pcofm {

Mesh MakeIcosphere(int level, double radius = 1.0);

// A joint of a limb: where along the limb's axis it bends.
struct LimbJoint {
  std::string name;       // "hip", "knee", "shoulder", "elbow", "base"
  double distance = 0.0;  // from Limb::root along Limb::direction, where the bend starts
  double blend = 0.0;     // default length along the axis over which a bend is spread
};

// A limb: a straight rest-pose axis and the vertices that hang on it. Every
// vertex with limb_of_vertex[v] == index of this limb moves when it is bent.
struct Limb {
  std::string name;  // e.g. "front_left_leg", "tail", "left_arm", "neck"
  int mirror = -1;   // index of the mirror limb (its own index for a limb on the plane)
  Eigen::Vector3d root = Eigen::Vector3d::Zero();        // start of the axis (inside the body)
  Eigen::Vector3d direction = Eigen::Vector3d::UnitY();  // unit vector along the axis
  double length = 0.0;                                   // root to tip
  double radius = 0.0;                                   // largest radius of the limb
  Eigen::Vector3d swing = Eigen::Vector3d::UnitZ();      // a positive bend moves the tip this way
  std::vector<LimbJoint> joints;                         // ordered root to tip
};

struct GeneratedShape {
  std::string kind;  // one of ShapeKinds()
  Mesh mesh;
  std::vector<int> symmetry;        // #V: the mirror x -> -x; empty if the shape has none
  std::vector<int> symmetry_y;      // #V: the mirror y -> -y (the table only); else empty
  std::vector<Limb> limbs;          // empty for the vase, blob and sphere
  std::vector<int> limb_of_vertex;  // #V: index into limbs, -1 for the body

  // Index of the limb called `name`; -1 if none.
  int FindLimb(const std::string& name) const;
};

struct ShapeOptions {
  int target_vertices = 6000;  // allowed: [kMinShapeVertices, kMaxShapeVertices]
  std::uint32_t seed = 0;      // seeds the mesher (and the blob's surface)
};

inline constexpr int kMinShapeVertices = 1000;
inline constexpr int kMaxShapeVertices = 400000;

struct AnimalOptions : ShapeOptions {
  bool ears = true;
};

// A four-legged animal: body, four legs with paws, neck, head with a snout,
// two ears (optional) and a tail. Limbs: front_left_leg, front_right_leg,
// hind_left_leg, hind_right_leg (joints "hip", "knee"), tail ("base"), neck
// ("base"; carries the head). \throw pcofm::Error("target_vertices", ...) if out of range.
GeneratedShape MakeMirrorAnimal(const AnimalOptions& options = {});

// A human in an A-pose: pelvis, torso, shoulders, neck, head with a nose, two
// arms with hands, two legs with feet (the feet and nose point to +z, so the
// front/back near-symmetry is broken only by small parts, as on real scans).
// Limbs: left_arm, right_arm ("shoulder", "elbow"), left_leg, right_leg
// ("hip", "knee"), neck ("base"). \throw pcofm::Error("target_vertices", ...).
GeneratedShape MakeMirrorHumanoid(const ShapeOptions& options = {});

// An insect: thorax, head with eyes, abdomen with two cerci (tail filaments), six
// straight legs splayed out and down from the thorax and two antennae; ten
// extremities, more than the nine points of the paper's invariant set. Frame as
// the animal's (y up, z forward); about 1.2 long and 0.9 across the legs. Limbs:
// front_left_leg, front_right_leg, middle_left_leg, middle_right_leg,
// hind_left_leg, hind_right_leg ("hip", "knee"), left_antenna, right_antenna
// ("base"), abdomen ("base"; carries the cerci).
GeneratedShape MakeMirrorInsect(const ShapeOptions& options = {});

// An octopus: a body with eyes under a mantle and eight arms around it, four on
// each side, longer towards the back (so the mirror x -> -x is its one symmetry).
// Frame as the animal's; about 1.6 across the arms. Limbs: left_arm_1..4 and
// right_arm_1..4, 1 the front pair ("base", "middle").
GeneratedShape MakeMirrorOctopus(const ShapeOptions& options = {});

// A closed surface of revolution about the y axis (a vase with a foot, a belly
// and a neck): every plane through the y axis is a mirror, so it has no single
// answer. Built mirror-symmetric in x (symmetry is x -> -x, one of them).
GeneratedShape MakeVase(const ShapeOptions& options = {});

// A table-like body: a rounded slab with four legs at (+-a, +-b), exactly
// symmetric under x -> -x (symmetry) and y -> -y (symmetry_y); two reflective
// symmetries, so two valid answers. The legs point down -z here (the slab lies
// in the x-y plane). Limbs: the four legs ("leg_pp", "leg_mp", "leg_pm",
// "leg_mm" for the signs of x and y), joint "top".
GeneratedShape MakeTable(const ShapeOptions& options = {});

struct BlobOptions : ShapeOptions {
  double amplitude = 0.3;  // relative size of the random radial displacement, in [0, 0.6]
  int num_bumps = 12;      // number of random smooth bumps, in [1, 200]
};

// A random asymmetric star-shaped blob: the unit sphere with radius
// r(u) = 1 + amplitude * sum_i w_i exp(-(1 - u.c_i) / s_i^2), random centres
// c_i, widths s_i and signed weights w_i drawn from `seed`. No symmetry
// (symmetry is empty). \throw pcofm::Error("amplitude" | "num_bumps", ...).
GeneratedShape MakeRandomBlob(const BlobOptions& options = {});

// The icosphere with the level whose vertex count is nearest target_vertices,
// radius 1, with its exact mirror map x -> -x (the icosphere is mirror
// symmetric in each coordinate plane by construction).
GeneratedShape MakeSphereShape(const ShapeOptions& options = {});

// The kinds MakeShape understands, in a stable order.
std::vector<std::string> ShapeKinds();

// Dispatch by name ("animal", "humanoid", "insect", "octopus", "vase", "blob",
// "table", "sphere"), with default kind-specific options. \throw pcofm::Error("kind", ...) if
// unknown.
GeneratedShape MakeShape(const std::string& kind, const ShapeOptions& options = {});

}  // namespace pcofm
