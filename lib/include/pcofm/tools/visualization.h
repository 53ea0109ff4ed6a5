// pcofm/tools/visualization.h - colours that show a symmetry map on the mesh.
//
// SymmetryColors(V, F, T) gives each vertex an RGB colour (#V x 3 in [0, 1]):
//   hue        from a symmetric function h(v) = (g(v) + g(T v)) / 2, g the geodesic
//              distance from a reference point r: v and T(v) share a hue;
//   lightness  from the antisymmetric s(v) = d(v, a) - d(v, T a), a the vertex
//              farthest from r's mirror plane: one half light, the other dark, the
//              symmetry plane (s ~ 0) in between.
// A correct map shows mirrored hue bands and two cleanly split halves; a wrong
// one shows hue bands that jump. Distances are along mesh edges (Dijkstra).
// MapErrorColors colours per-vertex errors (0 green -> max red), for benchmarks.
#pragma once

#include <vector>

#include <Eigen/Core>

namespace pcofm {

// V: #V x 3, F: #F x 3, T: #V vertex map. Returns #V x 3.
Eigen::MatrixXd SymmetryColors(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                               const std::vector<int>& T);

// errors: #V values >= 0; values >= max_error are red. Returns #V x 3.
Eigen::MatrixXd MapErrorColors(const Eigen::VectorXd& errors, double max_error);

}  // namespace pcofm
