// MapEvaluator (evaluation.h): Kim et al.'s protocol on a mirror-built shape, and the
// evaluator built from an existing heat solver (as pcofm bench does with the prepared
// shape's) gives the mesh's own evaluation.
#include "pcofm/tools/evaluation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <utility>
#include <vector>

#include "pcofm/error.h"
#include "pcofm/geometry/geodesics.h"
#include "pcofm/geometry/laplacian.h"
#include "pcofm/tools/shapes.h"

namespace pcofm {
namespace {

struct Case {
  GeneratedShape shape;
  std::vector<std::pair<int, int>> pairs;  // every 25th vertex and its mirror
};

const Case& Animal() {
  static const Case c = [] {
    AnimalOptions ao;
    ao.target_vertices = 1500;
    Case x{MakeMirrorAnimal(ao), {}};
    for (int v = 0; v < x.shape.mesh.num_vertices(); v += 25)
      x.pairs.emplace_back(v, x.shape.symmetry[static_cast<size_t>(v)]);
    return x;
  }();
  return c;
}

TEST(MapEvaluator, TheMirrorScoresOneAndTheIdentityLess) {
  const Case& c = Animal();
  const Mesh& m = c.shape.mesh;
  const MapEvaluator evaluator(m.V, m.F, c.pairs);
  EXPECT_DOUBLE_EQ(evaluator.eps(), std::sqrt(SurfaceArea(m.V, m.F) / (20.0 * M_PI)));
  const MapEvaluation mirror = evaluator.Evaluate(c.shape.symmetry);
  EXPECT_DOUBLE_EQ(mirror.correspondence_rate, 1.0);
  EXPECT_LT(mirror.max_error, 0.05);  // the exact mirror: d(T u, u') = 0 up to the solver
  std::vector<int> identity(static_cast<size_t>(m.num_vertices()));
  std::iota(identity.begin(), identity.end(), 0);
  const MapEvaluation still = evaluator.Evaluate(identity);
  EXPECT_LT(still.correspondence_rate, 0.6);
  EXPECT_TRUE(mirror.passes());
  EXPECT_FALSE(still.passes());
}

TEST(MapEvaluator, FromAMovedAndScaledHeatSolverEqualsTheMeshsOwn) {
  const Case& c = Animal();
  const Mesh& m = c.shape.mesh;
  const double area = SurfaceArea(m.V, m.F);
  const MapEvaluator direct(m.V, m.F, c.pairs, {}, area);
  const double unit = 1.0 / std::sqrt(area);
  const Eigen::MatrixXd moved = (m.V.rowwise() - Eigen::RowVector3d(0.3, -2.0, 5.0)) * unit;
  const HeatGeodesics heat(moved, m.F);
  const MapEvaluator reused(heat, unit, c.pairs, area);
  EXPECT_DOUBLE_EQ(reused.eps(), direct.eps());
  std::vector<int> shifted(static_cast<size_t>(m.num_vertices()));
  for (size_t v = 0; v < shifted.size(); ++v)
    shifted[v] = c.shape.symmetry[(v + 7) % shifted.size()];  // a poor map: large errors
  const std::vector<const std::vector<int>*> maps = {&c.shape.symmetry, &shifted};
  for (const std::vector<int>* map : maps) {
    const MapEvaluation a = direct.Evaluate(*map), b = reused.Evaluate(*map);
    ASSERT_EQ(a.errors.size(), b.errors.size());
    for (Eigen::Index i = 0; i < a.errors.size(); ++i)
      EXPECT_NEAR(b.errors(i), a.errors(i), 1e-9 * (1.0 + a.errors(i)));
    EXPECT_DOUBLE_EQ(b.correspondence_rate, a.correspondence_rate);
  }
  EXPECT_THROW(MapEvaluator(heat, 0.0, c.pairs, area), Error);
  EXPECT_THROW(MapEvaluator(heat, unit, c.pairs, -1.0), Error);
  EXPECT_THROW(MapEvaluator(heat, unit, {{0, m.num_vertices()}}, area), Error);
}

}  // namespace
}  // namespace pcofm
