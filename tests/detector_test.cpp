// SymmetryDetector (detector.h): the stages of Algorithm 1 one by one, with the caller's
// own P1, give the map DetectSymmetry gives for those pairs; and the default script is
// the stages in order.
#include "pcofm/symmetry/detector.h"

#include <gtest/gtest.h>

#include <set>
#include <utility>
#include <vector>

#include "pcofm/error.h"
#include "pcofm/fmap/convert_map.h"
#include "pcofm/symmetry/pipeline.h"
#include "pcofm/tools/bend.h"
#include "pcofm/tools/shapes.h"

namespace pcofm {
namespace {

GeneratedShape SmallAnimal() {
  AnimalOptions ao;
  ao.target_vertices = 1500;
  GeneratedShape g = MakeMirrorAnimal(ao);
  g.mesh = BendNearIsometric(g, {{"front_left_leg", 0.5}, {"tail", 0.6}}).mesh;  // same numbering
  return g;
}

DetectOptions SmallOptions() {
  DetectOptions o;
  o.basis.k = 30;
  o.agd.num_sources = 60;
  o.zoomout_samples = 800;
  return o;
}

// Fraction of vertices mapped within 2% of the bounding-box diagonal of their mirror.
double Agreement(const Mesh& m, const std::vector<int>& map, const std::vector<int>& truth) {
  const double tol = 0.02 * (m.V.colwise().maxCoeff() - m.V.colwise().minCoeff()).norm();
  int good = 0;
  for (size_t v = 0; v < map.size(); ++v)
    good += (m.V.row(map[v]) - m.V.row(truth[v])).norm() < tol;
  return static_cast<double>(good) / static_cast<double>(map.size());
}

TEST(SymmetryDetector, StagesOneByOneWithTheCallersPairsGiveDetectSymmetrysMap) {
  const GeneratedShape g = SmallAnimal();
  const DetectOptions o = SmallOptions();
  const PreparedShape shape = PrepareShape(g.mesh, o);
  // The caller's P1: eight AGD sources (not the invariant set) with their true mirrors,
  // in the prepared numbering; points on the mirror plane are stationary.
  SymmetricPairs mine;
  std::set<int> used;
  for (int i = 0; i < 8; ++i) {
    const int v = shape.agd.sources[static_cast<size_t>(i)];
    const int w = shape.cleaned.old_to_new[g.symmetry[shape.cleaned.new_to_old[v]]];
    if (used.count(v) || used.count(w)) continue;
    used.insert(v), used.insert(w);
    if (v == w)
      mine.stationary.push_back(v);
    else
      mine.pairs.emplace_back(v, w);
  }
  ASSERT_GE(mine.pairs.size(), 3u);

  const SymmetryDetector d(shape, o);
  const InitialConstraints c = d.BuildConstraints(mine);  // 1.3
  ASSERT_EQ(c.regions.size(), mine.pairs.size() + mine.stationary.size());
  const SolveRecord c1 = d.OptimizeC1(c);  // 1.4
  EXPECT_TRUE(c1.result.converged);
  const std::vector<ElectorGroup> electors = d.SelectElectors(c1.result.C, c);  // 1.5
  const VotedConstraints voted = d.ElectorsVoting(electors, c);                 // 2.1-2.2
  const SolveRecord c2 = d.OptimizeC2(c, voted, c1.result.C);                   // 2.3
  const Eigen::MatrixXd C2 = d.RefineZoomOut(c2.result.C);
  const std::vector<int> T = d.ConvertMap(C2, c.regions);  // 3.1
  const MapVerification check = d.Verify(T);

  const SymmetryResult r = DetectSymmetry(shape, mine, o);
  ASSERT_EQ(r.path, "pairs");
  EXPECT_EQ(r.C1, c1.result.C);
  EXPECT_EQ(r.C2, C2);
  ASSERT_EQ(r.solves.size(), 2u);
  EXPECT_EQ(r.solves[1].start, c1.result.C);
  EXPECT_EQ(r.voted_pairs.size(), voted.pairs.size());
  EXPECT_DOUBLE_EQ(r.confidence, check.confidence);
  std::vector<int> T_input(static_cast<size_t>(g.mesh.num_vertices()));
  for (int v = 0; v < g.mesh.num_vertices(); ++v)
    T_input[v] = shape.cleaned.new_to_old[T[shape.cleaned.old_to_new[v]]];
  EXPECT_EQ(r.vertex_map, T_input);
  // And the pairs were right, so the map is the mirror.
  EXPECT_GT(Agreement(g.mesh, r.vertex_map, g.symmetry), 0.9);
  EXPECT_TRUE(check.reliable) << check.confidence;
  // Every input vertex is labelled with its region (or -1).
  ASSERT_EQ(r.region_of_vertex.size(), static_cast<size_t>(g.mesh.num_vertices()));
  int labelled = 0;
  for (int label : r.region_of_vertex) {
    EXPECT_GE(label, -1);
    EXPECT_LT(label, static_cast<int>(r.regions.size()));
    labelled += label >= 0;
  }
  EXPECT_GT(labelled, 0);
}

// ConvertMapAt is ConvertMap where it is computed (with the regions' restricted
// searches), and the sampled verification is the full one when every face is sampled;
// on fewer faces its bound is above the estimate and the true confidence.
TEST(SymmetryDetector, SampledConversionAndVerificationAgreeWithTheFullOnes) {
  const GeneratedShape g = SmallAnimal();
  const DetectOptions o = SmallOptions();
  const PreparedShape shape = PrepareShape(g.mesh, o);
  const SymmetryDetector d(shape, o);
  const SymmetricPairs P1 = d.EstablishPairs();
  const InitialConstraints c = d.BuildConstraints(d.PairsOf(P1, d.CandidateInvolutions(P1)[0]));
  ASSERT_FALSE(c.regions.empty());
  const SolveRecord c1 = d.OptimizeC1(c);
  const VotedConstraints voted = d.ElectorsVoting(d.SelectElectors(c1.result.C, c), c);
  const Eigen::MatrixXd C2 = d.RefineZoomOut(d.OptimizeC2(c, voted, c1.result.C).result.C);
  const std::vector<int> T = d.ConvertMap(C2, c.regions);
  const int n = static_cast<int>(T.size());

  std::vector<int> subset;
  for (int v = 0; v < n; v += 7) subset.push_back(v);
  for (const auto& p : c.regions) subset.push_back(p.source.vertices.front());  // in a disk
  const std::vector<int> only = ConvertMapAt(C2, shape.basis, shape.F, c.regions, subset);
  const std::vector<int> closed = ConvertMapAt(C2, shape.basis, shape.F, c.regions, subset, true);
  const std::set<int> in_subset(subset.begin(), subset.end());
  int known = 0;
  for (int v = 0; v < n; ++v) {
    if (in_subset.count(v)) {
      EXPECT_EQ(only[v], T[v]) << v;
      EXPECT_EQ(closed[v], T[v]) << v;
      EXPECT_EQ(closed[T[v]], T[T[v]]) << v;
    } else {
      EXPECT_EQ(only[v], -1) << v;
    }
    known += closed[v] >= 0;
  }
  EXPECT_LE(known, 2 * static_cast<int>(in_subset.size()));
  EXPECT_THROW(ConvertMapAt(C2, shape.basis, shape.F, c.regions, {n}), Error);

  const MapVerification full = d.Verify(T);
  const SampledVerification all = d.EstimateVerification(C2, c.regions, shape.F.rows());
  EXPECT_DOUBLE_EQ(all.estimate.confidence, full.confidence);
  EXPECT_DOUBLE_EQ(all.estimate.involution_rate, full.involution_rate);
  EXPECT_DOUBLE_EQ(all.estimate.orientation_reversal, full.orientation_reversal);
  EXPECT_DOUBLE_EQ(all.estimate.distortion, full.distortion);
  EXPECT_GE(all.confidence_bound, all.estimate.confidence);
  const SampledVerification few = d.EstimateVerification(C2, c.regions, 400);
  EXPECT_NEAR(few.estimate.involution_rate, full.involution_rate, 0.1);
  EXPECT_DOUBLE_EQ(few.estimate.distortion, full.distortion);  // exact: only the sources
  EXPECT_GE(few.confidence_bound, few.estimate.confidence);
  EXPECT_GE(few.confidence_bound, full.confidence);
  EXPECT_GT(few.faces_mapped, 0);
  EXPECT_THROW(d.EstimateVerification(C2, c.regions, 0), Error);
  // The sample must be converted where it is read.
  std::vector<int> holes = T;
  holes[shape.F(0, 0)] = -1;
  EXPECT_THROW(
      VerifyMapOnSample(shape.V, shape.F, shape.agd, shape.max_geodesic_distance, holes, {0}),
      Error);

  // The detector keeps its last conversion's search structures: conversions with other
  // regions, other sizes and a copy's options in between still give the free
  // function's maps.
  EXPECT_EQ(T, ConvertMap(C2, shape.basis, shape.F, c.regions));
  const std::vector<RegionPair> fewer(c.regions.begin(), c.regions.begin() + 1);
  EXPECT_EQ(d.ConvertMap(C2, fewer), ConvertMap(C2, shape.basis, shape.F, fewer));
  const Eigen::MatrixXd C10 = C2.topLeftCorner(10, 10);
  EXPECT_EQ(d.ConvertMap(C10, {}), ConvertMap(C10, shape.basis, shape.F, {}));
  DetectOptions whole = o;
  whole.restrict_to_parts = false;
  ConvertMapOptions unrestricted;
  unrestricted.restrict_to_parts = false;
  EXPECT_EQ(d.WithOptions(whole).ConvertMap(C2, c.regions),
            ConvertMap(C2, shape.basis, shape.F, c.regions, unrestricted));
  EXPECT_EQ(d.ConvertMap(C2, c.regions), T);
}

TEST(SymmetryDetector, DefaultScriptIsTheStagesInOrder) {
  const GeneratedShape g = SmallAnimal();
  const DetectOptions o = SmallOptions();
  const PreparedShape shape = PrepareShape(g.mesh, o);
  const SymmetryResult r = DetectSymmetry(shape, o);
  ASSERT_EQ(r.path, "pairs");
  ASSERT_FALSE(r.retried);
  const SymmetryDetector d(shape, o);
  const SymmetricPairs P1 = d.EstablishPairs();
  const std::vector<std::vector<int>> candidates = d.CandidateInvolutions(P1);
  ASSERT_EQ(candidates.size(), 1u);  // num_hypotheses = 1
  const InitialConstraints c = d.BuildConstraints(d.PairsOf(P1, candidates[0]));
  const SolveRecord c1 = d.OptimizeC1(c);
  EXPECT_EQ(r.C1, c1.result.C);
  const VotedConstraints voted = d.ElectorsVoting(d.SelectElectors(c1.result.C, c), c);
  const Eigen::MatrixXd C2 = d.RefineZoomOut(d.OptimizeC2(c, voted, c1.result.C).result.C);
  EXPECT_EQ(r.C2, C2);
  const std::vector<int> T = d.ConvertMap(C2, c.regions);
  EXPECT_DOUBLE_EQ(r.confidence, d.Verify(T).confidence);
  // min_confidence decides `reliable` (and with it the CLI's exit 3 and the retry):
  // for the map found and for the identity (not a reflection: confidence 0).
  std::vector<int> identity_map(T.size());
  for (size_t v = 0; v < T.size(); ++v) identity_map[v] = static_cast<int>(v);
  const std::vector<int>& identity = identity_map;
  for (double min_confidence : {0.0, 0.25, 0.5, 0.75, 1.0}) {
    DetectOptions strict = o;
    strict.min_confidence = min_confidence;
    const SymmetryDetector ds(shape, strict);
    for (const std::vector<int>* map : {&T, &identity}) {
      const MapVerification check = ds.Verify(*map);
      EXPECT_EQ(check.reliable, check.confidence >= min_confidence) << min_confidence;
    }
  }
  EXPECT_EQ(d.Verify(identity).confidence, 0.0);
}

TEST(SymmetryDetector, BadPairsAndOptionsNameTheProblem) {
  const GeneratedShape g = SmallAnimal();
  DetectOptions o = SmallOptions();
  const PreparedShape shape = PrepareShape(g.mesh, o);
  const SymmetryDetector d(shape, o);
  SymmetricPairs bad;
  bad.pairs.emplace_back(0, g.mesh.num_vertices() + 5);
  try {
    d.BuildConstraints(bad);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.subject(), "pairs");
  }
  EXPECT_THROW(d.Verify(std::vector<int>(3, 0)), Error);
  o.voting.vote_fraction = 3;
  try {
    SymmetryDetector(shape, o);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.subject(), "voting.vote_fraction");
  }
}

}  // namespace
}  // namespace pcofm
