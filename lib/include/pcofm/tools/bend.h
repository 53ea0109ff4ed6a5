// pcofm/tools/bend.h - near-isometric pose changes of a generated shape, and the
// metric distortion they introduce.
//
// A Bend turns the part of a limb beyond a joint about an axis, spreading the
// turn over a blend length so that the surface stretches only a little. With
// the limb's rest axis x(s) = root + s d (d the unit direction), a rest point
// p of the limb at axial coordinate s = (p - root).d moves to
//
//   p' = c(s*) + R(phi(s*)) (p - x(s*)),     s* = clamp(s, s0, s0 + b),
//   phi(s) = angle * smoothstep((s - s0) / b),
//   c(s)   = x(s0) + integral_{s0}^{s} R(phi(t)) d dt     (the bent axis),
//
// where s0 is the joint's distance, b the blend length and R(phi) the rotation
// by phi about `axis`. Points with s <= s0 do not move; points beyond s0 + b
// move rigidly; in between every cross-section turns with the axis. The map
// is smooth (C1) and keeps lengths along the axis; an arc at distance r from
// the axis, in the plane of the bend, is stretched by r phi'(s), so
//
//   edge strain <= 1.5 |angle| r_max / b    (to first order in the edge length),
//
// with r_max the largest distance of a limb vertex from the axis inside the
// blend zone (about Limb::radius). Only vertices with limb_of_vertex == the
// limb move, so bending one leg breaks the extrinsic mirror symmetry while
// the intrinsic one survives up to that strain. The vertex numbering, the
// faces and therefore GeneratedShape::symmetry are unchanged.
//
// Bends are applied in the order given, each computed from the rest pose (s
// and the limb membership of every vertex come from the rest positions). To
// bend a knee and a hip of the same leg, list the knee (distal) first.
// Large angles can make the surface intersect itself; intrinsic quantities
// are unaffected, extrinsic ones (e.g. the shape diameter function) are not.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "pcofm/mesh/mesh.h"
#include "pcofm/tools/shapes.h"

namespace pcofm {

struct Bend {
  std::string limb;    // a name in GeneratedShape::limbs, e.g. "front_left_leg"
  double angle = 0.0;  // radians; > 0 turns the limb toward Limb::swing
  int joint = 0;       // index into Limb::joints (0: the joint nearest the body)
  // The rotation axis; zero: normalize(direction x swing), so that a positive
  // angle moves the tip toward Limb::swing. Need not be perpendicular to the
  // limb (a component along it twists the limb).
  Eigen::Vector3d axis = Eigen::Vector3d::Zero();
  double blend = 0.0;  // blend length; <= 0: the joint's default (LimbJoint::blend)
};

// Relative change of the edge lengths and triangle areas between two
// embeddings V0, V1 (#V x 3) of the same faces F (#F x 3):
//   edge strain |l1 / l0 - 1| per edge, area strain |a1 / a0 - 1| per face.
struct MetricDistortion {
  double max_edge_strain = 0.0;
  double mean_edge_strain = 0.0;  // over all edges
  double max_area_strain = 0.0;
  double mean_area_strain = 0.0;  // over all faces
  int num_moved_vertices = 0;     // vertices whose position changed
};

MetricDistortion MeasureMetricDistortion(const Eigen::MatrixXd& V0, const Eigen::MatrixXd& V1,
                                         const Eigen::MatrixXi& F);

struct BentShape {
  Mesh mesh;                    // same #V, same F, same vertex numbering as the input
  MetricDistortion distortion;  // of mesh relative to the rest pose
};

// \throw pcofm::Error("bend", problem) for an unknown limb, a joint index out
// of range, a non-finite angle, or a rotation axis that is zero after the default.
BentShape BendNearIsometric(const GeneratedShape& shape, const std::vector<Bend>& bends);

}  // namespace pcofm
