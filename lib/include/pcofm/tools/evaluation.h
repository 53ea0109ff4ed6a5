// pcofm/tools/evaluation.h - how good is a symmetry map? The protocol of Kim et al. 2010.
//
// Given a vertex map T (#V, T[v] = image of v) and ground-truth pairs (u, u'),
// the geodesic error of u is d_g(T(u), u') on the mesh, in mesh units. With
//   eps = sqrt(area(M) / (20 pi))
// the correspondence rate is the fraction of pairs with error < eps, and a mesh
// "passes" when its rate is above 0.75 (the mesh rate of a collection is the
// fraction of meshes that pass). Errors are measured with the heat method on
// the intrinsic Delaunay triangulation (time factor 1), from the ground-truth
// points u' (one batched solve per mesh); HeatGeodesics' error against exact
// polyhedral distances is stated in docs/benchmark.md.
//
// Note on normalisation: Kim et al. and this file use raw geodesic units and
// eps from the area. The authors' MATLAB code normalises geodesics by the
// maximum geodesic distance instead; the two thresholds differ per shape.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "pcofm/geometry/geodesics.h"

namespace pcofm {

// "u u'" per line (0-based). \throw pcofm::Error(path, problem).
std::vector<std::pair<int, int>> LoadVertexPairs(const std::string& path);
// One 0-based index per line: the image of vertex i on line i. \throw pcofm::Error.
std::vector<int> LoadVertexMap(const std::string& path);
// Writes a map in the same format, atomically. \throw pcofm::Error.
void SaveVertexMap(const std::string& path, const std::vector<int>& map);

struct EvaluationOptions {
  bool intrinsic_delaunay = true;
};

struct MapEvaluation {
  double eps = 0;                  // sqrt(area / (20 pi)), mesh units
  double correspondence_rate = 0;  // fraction of pairs with error < eps
  double mean_error = 0;           // mean error / eps
  double max_error = 0;            // max error / eps
  Eigen::VectorXd errors;          // per pair, mesh units
  bool passes(double beta = 0.75) const { return correspondence_rate > beta; }
};

// Evaluates many maps of one mesh against one set of pairs: the geodesic
// distances from the ground-truth points are computed once, in the constructor.
class MapEvaluator {
 public:
  // V: #V x 3, F: #F x 3, pairs: ground truth (u, u') in this mesh's numbering.
  // area: the surface area that sets eps (default: the area of (V, F)).
  // \throw pcofm::Error("pairs", problem) for indices out of range.
  MapEvaluator(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
               const std::vector<std::pair<int, int>>& pairs, const EvaluationOptions& options = {},
               double area = -1);
  // The same from a heat-method solver already factorised on this mesh moved and
  // scaled by `unit` (V' = (V - c) unit, as PreparedShape's heat: its distances are
  // unit times the mesh's), with HeatGeodesicsOptions' defaults (the intrinsic Delaunay
  // triangulation, time factor 1, as EvaluationOptions' default): it saves the
  // factorisation. area: the area that sets eps, in the mesh's units (> 0).
  // \throw pcofm::Error("pairs", ...) for indices out of range, ("unit" / "area", ...)
  // unless both are positive and finite.
  MapEvaluator(const HeatGeodesics& heat, double unit,
               const std::vector<std::pair<int, int>>& pairs, double area);
  // map: #V. \throw pcofm::Error("map", problem) for a wrong size or index.
  MapEvaluation Evaluate(const std::vector<int>& map) const;
  double eps() const { return eps_; }

 private:
  std::vector<std::pair<int, int>> pairs_;
  Eigen::MatrixXd distance_;  // #V x |pairs|: distance from each u'
  double eps_ = 0;
};

// V: #V x 3, F: #F x 3, map: #V, pairs: ground truth (u, u').
// \throw pcofm::Error("map", problem) if the map has the wrong size or an index out of range.
MapEvaluation EvaluateSymmetryMap(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                                  const std::vector<int>& map,
                                  const std::vector<std::pair<int, int>>& pairs,
                                  const EvaluationOptions& options = {});

}  // namespace pcofm
