#include "pcofm/symmetry/map_verification.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "pcofm/geometry/agd.h"
#include "pcofm/geometry/laplacian.h"
#include "pcofm/tools/shapes.h"

namespace pcofm {
namespace {

const double kEps = 1.0 / std::sqrt(20.0 * M_PI);  // the benchmark's threshold at unit area

// m sources on a line at 0, 1, ..., m - 1, each a vertex of its own: d(v, s) = |v - s|.
AgdResult LineSources(int m) {
  AgdResult agd;
  agd.source_distances.resize(m, m);
  for (int s = 0; s < m; ++s) {
    agd.sources.push_back(s);
    for (int v = 0; v < m; ++v) agd.source_distances(v, s) = static_cast<float>(std::abs(v - s));
  }
  agd.max_geodesic_distance = m - 1;
  return agd;
}

// The reflection s -> m - 1 - s of the line is an isometry: no source is distorted. With
// the two sources at one end kept in place (a tenth of them), the mean over all pairs
// dilutes their error; the 90th percentile of the sources' own means is one of theirs.
TEST(WorstSourceDistortion, IsTheWorstDecileOfTheSourcesOwnMeans) {
  const int m = 20;
  const AgdResult agd = LineSources(m);
  const double D = agd.max_geodesic_distance;
  std::vector<int> image(m);
  for (int s = 0; s < m; ++s) image[s] = m - 1 - s;
  EXPECT_EQ(SourceDistortion(agd, image, D), 0.0);
  EXPECT_EQ(WorstSourceDistortion(agd, image, D), 0.0);

  image[0] = 0;
  image[1] = 1;
  std::vector<double> own(m);
  for (int s = 0; s < m; ++s) {
    double sum = 0;
    for (int t = 0; t < m; ++t)
      if (t != s) sum += std::abs(std::abs(image[t] - s) - std::abs(image[s] - t));
    own[s] = sum / (m - 1) / D;
  }
  std::vector<double> sorted = own;
  std::sort(sorted.begin(), sorted.end());
  const double worst = WorstSourceDistortion(agd, image, D);
  EXPECT_DOUBLE_EQ(worst, sorted[18]);  // the 90th percentile of 20: the second largest
  EXPECT_TRUE(worst == own[0] || worst == own[1]) << "a kept source is the worst decile";
  EXPECT_GT(worst, 2.0 * SourceDistortion(agd, image, D));
}

struct Humanoid {
  Eigen::MatrixXd V;  // unit area
  Eigen::MatrixXi F;
  AgdResult agd;
  GeneratedShape shape;
};

const Humanoid& TheHumanoid() {
  static const Humanoid h = [] {
    Humanoid out;
    ShapeOptions o;
    o.target_vertices = 3000;
    out.shape = MakeMirrorHumanoid(o);
    out.F = out.shape.mesh.F;
    out.V = out.shape.mesh.V / std::sqrt(SurfaceArea(out.shape.mesh.V, out.F));
    out.agd = AverageGeodesicDistance(out.V, out.F);
    return out;
  }();
  return h;
}

// The true mirror: its worst sources stay well below one eps, so the worst-decile
// factor leaves its confidence as it was.
TEST(MapVerification, WorstSourcesOfTheTrueMirrorAreBelowEps) {
  const Humanoid& h = TheHumanoid();
  const double D = h.agd.max_geodesic_distance;
  const MapVerification with = VerifyMap(h.V, h.F, h.agd, D, h.shape.symmetry, 0.7, true);
  const MapVerification without = VerifyMap(h.V, h.F, h.agd, D, h.shape.symmetry, 0.7, false);
  EXPECT_LT(with.worst_distortion * D, 0.5 * kEps);
  EXPECT_DOUBLE_EQ(with.confidence, without.confidence);
  EXPECT_GT(with.confidence, 0.9);
}

// The mirror, except that the left arm and the left leg stay where they are (and the
// right ones follow the mirror onto them): their sources are distorted by more than
// one eps, and the confidence is lowered by exactly clamp(2 - worst D / eps, 0, 1).
TEST(MapVerification, WorstSourcesLowerTheConfidenceOfAMapWrongOnTwoLimbs) {
  const Humanoid& h = TheHumanoid();
  const double D = h.agd.max_geodesic_distance;
  std::vector<int> T = h.shape.symmetry;
  const int leg = h.shape.FindLimb("left_leg"), arm = h.shape.FindLimb("left_arm");
  ASSERT_GE(leg, 0);
  ASSERT_GE(arm, 0);
  for (size_t v = 0; v < T.size(); ++v)
    if (h.shape.limb_of_vertex[v] == leg || h.shape.limb_of_vertex[v] == arm)
      T[v] = static_cast<int>(v);
  const MapVerification with = VerifyMap(h.V, h.F, h.agd, D, T, 0.7, true);
  const MapVerification without = VerifyMap(h.V, h.F, h.agd, D, T, 0.7, false);
  EXPECT_GT(with.worst_distortion * D, kEps);
  EXPECT_GT(with.worst_distortion, 1.5 * with.distortion);
  EXPECT_DOUBLE_EQ(with.distortion, without.distortion);
  EXPECT_DOUBLE_EQ(with.worst_distortion, without.worst_distortion);
  const double factor = std::clamp(2.0 - with.worst_distortion * D / kEps, 0.0, 1.0);
  EXPECT_LT(factor, 1.0);
  EXPECT_NEAR(with.confidence, without.confidence * factor, 1e-12);

  // The sampled estimate has the sources' distortion exactly: the same worst decile,
  // and its confidence bound falls by the same factor.
  std::vector<int> faces;
  for (int f = 0; f < h.F.rows(); f += 7) faces.push_back(f);
  const SampledVerification s_with = VerifyMapOnSample(h.V, h.F, h.agd, D, T, faces, 0.7, true);
  const SampledVerification s_without = VerifyMapOnSample(h.V, h.F, h.agd, D, T, faces, 0.7, false);
  EXPECT_DOUBLE_EQ(s_with.estimate.worst_distortion, with.worst_distortion);
  EXPECT_NEAR(s_with.confidence_bound, s_without.confidence_bound * factor, 1e-12);
}

}  // namespace
}  // namespace pcofm
