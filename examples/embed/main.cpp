// embed: the detected symmetry as a building block of a larger task.
//
// Two tasks on a bent mirror-built humanoid (whose true symmetry is known):
//
// 1. Symmetrise a scalar field. f is a deliberately one-sided field (a bump on
//    the left hand plus height). With the vertex map T, f_T = (f + f o T) / 2;
//    with the functional map C (which takes coefficients of f to those of
//    f o T^-1 = f o T for an involution), f_C = Phi (a + C a) / 2, a = Phi^T M f,
//    a band-limited symmetrisation that needs no pointwise map. Both must be
//    invariant: f_T o T = f_T wherever T is an involution, C a_C = a_C up to
//    ||C^2 - I||; and both must agree with each other (up to the band limit).
//
// 2. Tell left from right. Given one landmark the user calls "left" (a left
//    hand vertex) and the symmetry, every vertex is labelled by
//    side(v) = d(v, T(l)) - d(v, l) > 0 (nearer the landmark than its mirror):
//    the two labels must be swapped by T and must match the true halves (x > 0
//    in the rest pose) on almost every vertex.
//
// Exit status 1 if any of these checks fails (the test of this example).
#include <cmath>
#include <cstdio>
#include <vector>

#include <Eigen/Core>

#include "pcofm/symmetry/pipeline.h"
#include "pcofm/tools/bend.h"
#include "pcofm/tools/shapes.h"

namespace {

bool ok = true;
void Check(bool condition, const char* what, double value) {
  std::printf("  %-58s %10.4g  %s\n", what, value, condition ? "ok" : "FAILED");
  ok = ok && condition;
}

}  // namespace

int main() {
  pcofm::ShapeOptions shape_options;
  shape_options.target_vertices = 2000;
  const pcofm::GeneratedShape shape = pcofm::MakeMirrorHumanoid(shape_options);
  pcofm::Bend elbow{"left_arm", 0.6};
  elbow.joint = 1;
  const pcofm::Mesh mesh = pcofm::BendNearIsometric(shape, {elbow, {"right_leg", 0.3}}).mesh;
  const int n = mesh.num_vertices();

  pcofm::DetectOptions options;
  options.basis.k = 60;
  options.agd.num_sources = 80;
  options.zoomout_start_k = 20;
  const pcofm::PreparedShape prepared = pcofm::PrepareShape(mesh, options);
  const pcofm::SymmetryResult result = pcofm::DetectSymmetry(prepared, options);
  if (prepared.V.rows() != n || !result.reliable) {
    std::printf("no reliable symmetry found (confidence %.2f)\n", result.confidence);
    return 1;
  }
  const std::vector<int>& T = result.vertex_map;
  const Eigen::MatrixXd& C = result.C2;
  const pcofm::Eigenbasis& basis = prepared.basis;  // C2's basis (the cleaned mesh)
  const Eigen::MatrixXd& Phi = basis.eigenvectors;
  std::printf("humanoid: %d vertices; symmetry found, confidence %.2f, involution rate %.3f\n", n,
              result.confidence, result.involution_rate);

  // --- 1. Symmetrise a one-sided field.
  int hand = -1;  // the left hand: the left arm's vertex farthest along the arm
  const int arm = shape.FindLimb("left_arm");
  double best = -1e300;
  for (int v = 0; v < n; ++v) {
    if (shape.limb_of_vertex[v] != arm) continue;
    const double along =
        (shape.mesh.V.row(v).transpose() - shape.limbs[arm].root).dot(shape.limbs[arm].direction);
    if (along > best) best = along, hand = v;
  }
  const Eigen::VectorXd d_hand = prepared.heat->Distance({hand});
  const double D = prepared.max_geodesic_distance;
  Eigen::VectorXd f(n);
  for (int v = 0; v < n; ++v)
    f(v) = std::exp(-std::pow(d_hand(v) / (0.15 * D), 2)) + 0.1 * prepared.V(v, 1);
  const double range = f.maxCoeff() - f.minCoeff();
  auto asymmetry = [&](const Eigen::VectorXd& g) {  // mean |g o T - g| / range(f)
    double s = 0;
    for (int v = 0; v < n; ++v) s += std::abs(g(T[v]) - g(v));
    return s / n / range;
  };

  Eigen::VectorXd f_T(n);
  for (int v = 0; v < n; ++v) f_T(v) = 0.5 * (f(v) + f(T[v]));

  const Eigen::VectorXd a = basis.Project(f);  // k coefficients
  const Eigen::VectorXd a_C = 0.5 * (a + C * a);
  const Eigen::VectorXd f_C = Phi * a_C;
  // f projected on the basis, for a band-limited comparison of f_T and f_C.
  const Eigen::VectorXd f_T_band = Phi * basis.Project(f_T);

  std::printf("\n1. symmetrise f = left-hand bump + 0.1 height\n");
  const double before = asymmetry(f);
  Check(before > 0.02, "asymmetry of f, mean |f o T - f| / range (large)", before);
  Check(asymmetry(f_T) < 0.1 * before, "asymmetry of f_T = (f + f o T) / 2", asymmetry(f_T));
  Check(asymmetry(f_C) < 0.15 * before, "asymmetry of f_C = Phi (a + C a) / 2", asymmetry(f_C));
  const double spectral = (C * a_C - a_C).norm() / a_C.norm();
  Check(spectral < 0.1, "||C a_C - a_C|| / ||a_C||", spectral);
  const double agree = (f_C - f_T_band).cwiseAbs().mean() / range;
  Check(agree < 0.05, "mean |f_C - band-limited f_T| / range", agree);

  // --- 2. Left or right.
  const Eigen::VectorXd& d_left = d_hand;
  const Eigen::VectorXd d_right = prepared.heat->Distance({T[hand]});
  std::vector<int> side(n);
  for (int v = 0; v < n; ++v) side[v] = d_right(v) > d_left(v) ? +1 : -1;
  int swapped = 0, correct = 0, labelled = 0;
  for (int v = 0; v < n; ++v) {
    if (side[T[v]] == -side[v]) ++swapped;
    const double x = shape.mesh.V(v, 0);  // rest pose: left is x > 0
    if (std::abs(x) < 0.02) continue;     // the plane itself is neither
    ++labelled;
    if ((x > 0) == (side[v] > 0)) ++correct;
  }
  std::printf("\n2. left/right labels from one left landmark (vertex %d) and its mirror %d\n", hand,
              T[hand]);
  Check(shape.mesh.V(hand, 0) > 0 && shape.mesh.V(T[hand], 0) < 0,
        "the landmark's mirror is on the right (x of mirror)", shape.mesh.V(T[hand], 0));
  Check(swapped > 0.95 * n, "fraction of vertices whose label T swaps",
        static_cast<double>(swapped) / n);
  Check(correct > 0.95 * labelled, "fraction labelled as the true half (off the plane)",
        static_cast<double>(correct) / labelled);
  return ok ? 0 : 1;
}
