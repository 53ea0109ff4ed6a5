// Algorithm 1 stage by stage, and end to end, on mirror-built shapes whose
// symmetry is known exactly (pcofm/tools/shapes.h), bent near-isometrically.
#include <gtest/gtest.h>
#include <Eigen/Geometry>
#include <Eigen/SparseCore>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <set>
#include <string>

#include "pcofm/fmap/convert_map.h"
#include "pcofm/fmap/pointwise_map.h"
#include "pcofm/fmap/zoomout.h"
#include "pcofm/geometry/geodesics.h"
#include "pcofm/geometry/orientation.h"
#include "pcofm/symmetry/pipeline.h"
#include "pcofm/tools/bend.h"
#include "pcofm/tools/evaluation.h"
#include "pcofm/tools/shapes.h"

namespace pcofm {
namespace {

// Small shapes, prepared once for all tests.
struct Fixture {
  GeneratedShape shape;
  Mesh bent;
  PreparedShape prepared;
  Eigen::MatrixXd dist_to_truth;  // #V x #V geodesic distances (heat), for errors
};

DetectOptions SmallOptions() {
  DetectOptions o;
  o.basis.k = 60;
  o.agd.num_sources = 80;
  o.zoomout_start_k = 20;
  return o;
}

// The 2,000-vertex mirror animal, bent as given and prepared (a leak on purpose: fixtures
// live to the end).
Fixture* BentAnimal(const std::vector<Bend>& bends) {
  auto* x = new Fixture;
  AnimalOptions ao;
  ao.target_vertices = 2000;
  x->shape = MakeMirrorAnimal(ao);
  x->bent = BendNearIsometric(x->shape, bends).mesh;
  x->prepared = PrepareShape(x->bent, SmallOptions());
  return x;
}

const Fixture& Animal() {
  static const Fixture* f = BentAnimal({{"front_left_leg", 0.5}, {"tail", 0.6}, {"neck", 0.3}});
  return *f;
}

// Bent far more, and on both sides: a full reflection of the invariant set costs more.
const Fixture& StronglyBentAnimal() {
  static const Fixture* f = BentAnimal(
      {{"front_left_leg", 1.22}, {"hind_right_leg", -1.05}, {"tail", 0.87}, {"neck", 0.52}});
  return *f;
}

// A 1,500-vertex blob without symmetry, prepared once: every answer on it is doubtful,
// so the retry and the competing candidates run.
const PreparedShape& AsymmetricBlob() {
  static const PreparedShape* blob = [] {
    BlobOptions bo;
    bo.target_vertices = 1500;
    bo.seed = 2;
    return new PreparedShape(PrepareShape(MakeRandomBlob(bo).mesh, SmallOptions()));
  }();
  return *blob;
}

const Fixture& Humanoid() {
  static const Fixture* f = [] {
    auto* x = new Fixture;
    ShapeOptions so;
    so.target_vertices = 2000;
    x->shape = MakeMirrorHumanoid(so);
    Bend elbow{"left_arm", 0.6};
    elbow.joint = 1;
    x->bent = BendNearIsometric(x->shape, {elbow, {"right_leg", 0.3}}).mesh;
    x->prepared = PrepareShape(x->bent, SmallOptions());
    return x;
  }();
  return *f;
}

// The many-extremity shapes (shapes.h), bent at every limb, both sides differently.
const Fixture& ManyLimbed(const std::string& kind) {
  static std::map<std::string, std::unique_ptr<Fixture>> cache;  // freed at exit: no leak report
  std::unique_ptr<Fixture>& f = cache[kind];
  if (f == nullptr) {
    f = std::make_unique<Fixture>();
    ShapeOptions so;
    so.target_vertices = 2500;
    f->shape = MakeShape(kind, so);
    std::vector<Bend> bends;
    for (size_t i = 0; i < f->shape.limbs.size(); ++i)
      bends.push_back(
          {f->shape.limbs[i].name, 0.35 * std::sin(1.7 * static_cast<double>(i) + 0.4)});
    f->bent = BendNearIsometric(f->shape, bends).mesh;
    f->prepared = PrepareShape(f->bent, SmallOptions());
  }
  return *f;
}

// Fraction of vertices v whose image is within `tol` x max geodesic of truth[v].
double FractionCorrect(const Fixture& f, const std::vector<int>& T, double tol) {
  const Mesh& m = f.bent;
  const HeatGeodesics heat(m.V, m.F);
  const int n = m.num_vertices();
  std::vector<int> sources;
  for (int v = 0; v < n; ++v) sources.push_back(f.shape.symmetry[v]);
  // Columns in batches to bound memory.
  int good = 0;
  const double D = f.prepared.max_geodesic_distance / f.prepared.scale;
  for (int b = 0; b < n; b += 256) {
    std::vector<int> chunk(sources.begin() + b, sources.begin() + std::min(n, b + 256));
    const Eigen::MatrixXd d = heat.DistanceMatrix(chunk);
    for (int i = 0; i < static_cast<int>(chunk.size()); ++i)
      if (d(T[b + i], i) < tol * D) ++good;
  }
  return static_cast<double>(good) / n;
}

TEST(ExtractInvariantSet, IsMirrorSymmetricOnTheBentAnimal) {
  const Fixture& f = Animal();
  const PreparedShape& p = f.prepared;
  const InvariantSet s = ExtractInvariantSet(p.V, p.F, p.agd.agd, p.max_geodesic_distance);
  ASSERT_GE(s.points.size(), 5u);  // four feet and a head or tail at least
  // Every point's mirror lies near another point of the set (T(V) = V).
  const Eigen::MatrixXd d = p.heat->DistanceMatrix(s.points);
  for (int v : s.points) {
    const int mirror = f.shape.symmetry[p.cleaned.new_to_old[v]];
    double nearest = 1e9;
    for (size_t j = 0; j < s.points.size(); ++j)
      nearest = std::min(nearest, d(p.cleaned.old_to_new[mirror], static_cast<Eigen::Index>(j)));
    EXPECT_LT(nearest, 0.05 * p.max_geodesic_distance) << "point " << v;
  }
}

TEST(DetectSymmetry, PairsElectorsAndVotesAreSymmetric) {
  const Fixture& f = Animal();
  const SymmetryResult r = DetectSymmetry(f.prepared, SmallOptions());
  EXPECT_EQ(r.path, "pairs");
  ASSERT_GE(r.pairs.pairs.size(), 2u);  // at least the two pairs of feet
  const PreparedShape& p = f.prepared;
  std::vector<int> ends;
  for (const auto& [a, b] : r.pairs.pairs) ends.push_back(f.shape.symmetry[a]);
  const Eigen::MatrixXd d = p.heat->DistanceMatrix([&] {
    std::vector<int> v;
    for (int e : ends) v.push_back(p.cleaned.old_to_new[e]);
    return v;
  }());
  for (size_t i = 0; i < r.pairs.pairs.size(); ++i) {
    const int b = p.cleaned.old_to_new[r.pairs.pairs[i].second];
    EXPECT_LT(d(b, static_cast<Eigen::Index>(i)), 0.05 * p.max_geodesic_distance)
        << "pair " << r.pairs.pairs[i].first << " " << r.pairs.pairs[i].second;
  }
  // Electors: most of them pair a point with (a neighbour of) its mirror.
  int electors = 0, good = 0;
  for (const auto& g : r.electors)
    for (const auto& [a, b] : g.electors) {
      ++electors;
      const int ma = f.shape.symmetry[a];
      if ((f.bent.V.row(ma) - f.bent.V.row(b)).norm() < 0.05 * r.max_geodesic_distance) ++good;
    }
  ASSERT_GT(electors, 0);
  EXPECT_GT(static_cast<double>(good) / electors, 0.8);
  // Voted pairs likewise.
  int voted_good = 0;
  for (const auto& q : r.voted_pairs) {
    const int m = f.shape.symmetry[q.source];
    if ((f.bent.V.row(m) - f.bent.V.row(q.target)).norm() < 0.07 * r.max_geodesic_distance)
      ++voted_good;
  }
  if (!r.voted_pairs.empty()) {
    EXPECT_GE(static_cast<double>(voted_good) / r.voted_pairs.size(), 0.8);
  }
}

TEST(DetectSymmetry, BentAnimalAbove95Percent) {
  const Fixture& f = Animal();
  const SymmetryResult r = DetectSymmetry(f.prepared, SmallOptions());
  EXPECT_TRUE(r.reliable);
  EXPECT_GT(FractionCorrect(f, r.vertex_map, 0.03), 0.95);
  EXPECT_GT(r.involution_rate, 0.9);
}

TEST(DetectSymmetry, BentHumanoidAbove95Percent) {
  const Fixture& f = Humanoid();
  const SymmetryResult r = DetectSymmetry(f.prepared, SmallOptions());
  EXPECT_TRUE(r.reliable);
  EXPECT_GT(FractionCorrect(f, r.vertex_map, 0.03), 0.95);
}

// A flat sheet: a figure with a head, two arms and two legs cut from a grid whose
// triangulation is mirrored at x = 0, so the mesh is exactly symmetric under
// (x, y) -> (-x, y). No SDF ray hits it: the pipeline warns, grows its regions without
// the SDF bound, and must still find the mirror. (Until December 2026 the SDF's error
// stopped the run.)
TEST(DetectSymmetry, FlatSheetWithoutSdfFindsItsMirror) {
  auto capsule = [](double x, double y, double ax, double ay, double bx, double by, double r) {
    const Eigen::Vector2d p(x - ax, y - ay), d(bx - ax, by - ay);
    const double t = std::clamp(p.dot(d) / d.squaredNorm(), 0.0, 1.0);
    return (p - t * d).norm() < r;
  };
  auto inside = [&](double x, double y) {
    return capsule(x, y, 0, -0.3, 0, 0.35, 0.2) || capsule(x, y, 0, 0.3, 0.7, 0.65, 0.08) ||
           capsule(x, y, 0, 0.3, -0.7, 0.65, 0.08) || capsule(x, y, 0, -0.3, 0.4, -1.0, 0.1) ||
           capsule(x, y, 0, -0.3, -0.4, -1.0, 0.1) || std::hypot(x, y - 0.65) < 0.15;
  };
  const int N = 50;
  std::map<std::pair<int, int>, int> id;
  std::vector<Eigen::RowVector3d> points;
  for (int i = -N; i <= N; ++i)
    for (int j = -N; j <= N; ++j) {
      const double x = 0.85 * i / N, y = 1.15 * j / N;
      if (!inside(x, y)) continue;
      id[{i, j}] = static_cast<int>(points.size());
      points.emplace_back(x, y, 0.0);
    }
  auto at = [&](int i, int j) {
    const auto it = id.find({i, j});
    return it == id.end() ? -1 : it->second;
  };
  std::vector<Eigen::RowVector3i> faces;
  for (int i = -N; i < N; ++i)
    for (int j = -N; j < N; ++j) {
      const int a = at(i, j), b = at(i + 1, j), c = at(i, j + 1), d = at(i + 1, j + 1);
      if (i < 0) {  // diagonal a-d on the left, b-c on the right: mirrored
        if (a < 0 || d < 0) continue;
        if (b >= 0) faces.emplace_back(a, b, d);
        if (c >= 0) faces.emplace_back(a, d, c);
      } else {
        if (b < 0 || c < 0) continue;
        if (a >= 0) faces.emplace_back(a, b, c);
        if (d >= 0) faces.emplace_back(b, d, c);
      }
    }
  Mesh m;
  m.V.resize(static_cast<Eigen::Index>(points.size()), 3);
  for (size_t v = 0; v < points.size(); ++v) m.V.row(static_cast<Eigen::Index>(v)) = points[v];
  m.F.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (size_t f = 0; f < faces.size(); ++f) m.F.row(static_cast<Eigen::Index>(f)) = faces[f];

  const DetectOptions o = SmallOptions();
  const PreparedShape shape = PrepareShape(m, o);
  EXPECT_FALSE(shape.sdf_defined);
  EXPECT_EQ(shape.sdf.size(), m.num_vertices());
  EXPECT_EQ(shape.sdf.maxCoeff(), 0.0);
  const SymmetryResult r = DetectSymmetry(m, o);
  ASSERT_EQ(r.warnings.size(), 1U);
  EXPECT_NE(r.warnings[0].find("sdf"), std::string::npos);
  ASSERT_EQ(r.vertex_map.size(), points.size());
  int good = 0;
  for (const auto& [ij, v] : id)
    if (r.vertex_map[v] == at(-ij.first, ij.second) ||
        (m.V.row(r.vertex_map[v]) - m.V.row(at(-ij.first, ij.second))).norm() < 0.06)
      ++good;  // within 3% of the height
  EXPECT_GT(static_cast<double>(good) / m.num_vertices(), 0.95);
  EXPECT_TRUE(r.reliable);
}

// A torus with a bump on its outer equator at angle 0: two mirrors (y -> -y through the
// bump, z -> -z through the equator) and the half-turn about the x axis, their product,
// which keeps orientation. Its invariant set is the bump alone, so the sign-pattern
// starts are all there is, and the half-turn's starts score as well as the mirrors'. The
// rotations must not use up candidate_starts: with candidate_starts_limit = 16 the mirror
// is found; with them counted (the default, 0) no mirror is among the starts that run.
TEST(DetectSymmetry, RotationsDoNotCrowdOutTheMirrorsOfATorus) {
  const int nu = 60, nv = 20;
  Mesh m;
  m.V.resize(nu * nv, 3);
  m.F.resize(2 * nu * nv, 3);
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const double u = 2 * M_PI * i / nu, v = 2 * M_PI * j / nv;
      const double a = std::atan2(std::sin(u), std::cos(u));
      const double r = 0.35 * (1 + 0.25 * std::exp(-a * a / 0.1) * std::max(0.0, std::cos(v)));
      m.V.row(i * nv + j) << (1 + r * std::cos(v)) * std::cos(u),
          (1 + r * std::cos(v)) * std::sin(u), r * std::sin(v);
      const int p = i * nv + j, q = ((i + 1) % nu) * nv + j, w = ((i + 1) % nu) * nv + (j + 1) % nv,
                x = i * nv + (j + 1) % nv;
      m.F.row(2 * p) << p, q, w;
      m.F.row(2 * p + 1) << p, w, x;
    }
  DetectOptions o = SmallOptions();
  o.candidate_starts_limit = 16;
  const PreparedShape shape = PrepareShape(m, o);
  const SymmetryResult r = DetectSymmetry(shape, o);
  EXPECT_TRUE(r.reliable);
  EXPECT_GT(r.orientation_reversal, 0.9);
  double best = 0;  // the fraction of vertices on their image under either mirror
  for (const Eigen::RowVector3d& flip :
       {Eigen::RowVector3d(1, -1, 1), Eigen::RowVector3d(1, 1, -1)}) {
    int good = 0;
    for (int v = 0; v < m.num_vertices(); ++v)
      if ((m.V.row(r.vertex_map[v]) - m.V.row(v).cwiseProduct(flip)).norm() < 0.1) ++good;
    best = std::max(best, static_cast<double>(good) / m.num_vertices());
  }
  EXPECT_GT(best, 0.9);
  o.candidate_starts_limit = 0;
  EXPECT_LT(DetectSymmetry(shape, o).confidence, o.min_confidence);
}

// solve_k: C1 and C2 on the leading block of Eq. 6, then ZoomOut to the basis size.
// The solves are that size, converged, and the map is as right as the full solve's.
TEST(DetectSymmetry, SolvesOnTheLeadingBlockWithSolveK) {
  const Fixture& f = Animal();
  DetectOptions o = SmallOptions();
  o.solve_k = 30;
  const SymmetryResult r = DetectSymmetry(f.prepared, o);
  ASSERT_EQ(r.solves.size(), 2u);
  for (const SolveRecord& s : r.solves) {
    EXPECT_EQ(s.result.C.rows(), 30) << s.name;
    EXPECT_TRUE(s.result.converged) << s.name;
  }
  EXPECT_EQ(r.C1.rows(), 30);
  EXPECT_EQ(r.C2.rows(), f.prepared.basis.k());  // grown by ZoomOut
  EXPECT_TRUE(r.reliable);
  EXPECT_GT(FractionCorrect(f, r.vertex_map, 0.03), 0.95);
  o.solve_k = 1000;  // larger than the basis: the full problem
  EXPECT_EQ(DetectSymmetry(f.prepared, o).solves.front().result.C.rows(), f.prepared.basis.k());
}

// Eight arms (shapes.h): the invariant set holds the eight tips and the mantle, and
// the map is right everywhere.
TEST(DetectSymmetry, BentOctopusAbove95Percent) {
  const Fixture& f = ManyLimbed("octopus");
  const SymmetryResult r = DetectSymmetry(f.prepared, SmallOptions());
  EXPECT_TRUE(r.reliable);
  EXPECT_GT(FractionCorrect(f, r.vertex_map, 0.03), 0.95);
}

// Twelve extremities, ten of them far enough apart to be invariant points, and three
// legs a side of one length: the mirror is found (a wrong reflection or a rotation of
// the legs scores far lower), but not yet everywhere (docs/shapes.md).
TEST(DetectSymmetry, BentInsectFindsTheMirror) {
  const Fixture& f = ManyLimbed("insect");
  const SymmetryResult r = DetectSymmetry(f.prepared, SmallOptions());
  EXPECT_GT(FractionCorrect(f, r.vertex_map, 0.03), 0.75);
  EXPECT_GT(r.orientation_reversal, 0.5);
}

// The unrefined C2 against ZoomOut's refinement (DetectOptions::zoomout_competes): the
// map returned is the more confident of the two (ZoomOut's on a tie), with its C2, and
// refined says which. On the bent insect plain ZoomOut's restart from the leading block
// keeps the identity on the abdomen, which lies on the mirror (docs/pipeline.md). With
// the symmetric steps (zoomout_symmetric, the default) C2 is symmetric and the map is
// confident.
TEST(DetectSymmetry, UnrefinedMapCompetesWithZoomOut) {
  const Fixture& f = ManyLimbed("insect");
  DetectOptions base = SmallOptions();
  base.zoomout_start_k = DetectOptions().zoomout_start_k;  // 10 (the fixtures' 20 hides it)
  base.compete_below = 0;  // one candidate: the comparison alone, for a map below
  base.min_confidence = DetectOptions().compete_below;  // the usual bar, 0.95
  base.retry_unreliable = false;
  DetectOptions symmetric = base;
  symmetric.zoomout_competes = false;
  ASSERT_TRUE(symmetric.zoomout_symmetric);
  const SymmetryResult s = DetectSymmetry(f.prepared, symmetric);
  base.zoomout_symmetric = false;  // plain steps: the doubtful ZoomOut map of the insect
  DetectOptions zoomout = base, unrefined = base;
  zoomout.zoomout_competes = false;
  unrefined.refine_zoomout = false;
  const SymmetryResult z = DetectSymmetry(f.prepared, zoomout);
  const SymmetryResult u = DetectSymmetry(f.prepared, unrefined);
  const SymmetryResult r = DetectSymmetry(f.prepared, base);
  ASSERT_TRUE(z.refined);
  ASSERT_FALSE(u.refined);
  ASSERT_LT(z.confidence, base.min_confidence);  // doubtful: else the rival is not converted
  const bool keep_zoomout = z.confidence >= u.confidence;
  EXPECT_EQ(r.refined, keep_zoomout);
  EXPECT_EQ(r.confidence, std::max(z.confidence, u.confidence));
  EXPECT_EQ(r.vertex_map, keep_zoomout ? z.vertex_map : u.vertex_map);
  EXPECT_EQ(r.C2.rows(), keep_zoomout ? z.C2.rows() : u.C2.rows());
  EXPECT_FALSE(keep_zoomout);
  EXPECT_GT(FractionCorrect(f, r.vertex_map, 0.03), FractionCorrect(f, z.vertex_map, 0.03));

  ASSERT_TRUE(s.refined);
  EXPECT_EQ((s.C2 - s.C2.transpose()).norm(), 0.0);
  EXPECT_GT((z.C2 - z.C2.transpose()).norm(), 1e-3);
  EXPECT_GE(s.confidence, base.min_confidence);
  // Most of the map is right, but on this coarse fixture (60 eigenfunctions) less of it
  // than plain ZoomOut's at 0.08 D: 0.83 against 0.91 (docs/pipeline.md,
  // "Symmetric ZoomOut"). The benchmark-size insect scores 1.000 in five poses.
  EXPECT_GT(FractionCorrect(f, s.vertex_map, 0.08), 0.75);
}

// The retry of a doubtful map (DetectOptions::retry_unreliable): a confident map is
// returned as it is; a doubtful one triggers one more run with a relaxed D_iso bound
// if that bound gives other pairs, and the more confident of the two maps comes back.
TEST(DetectSymmetry, RetryOnlyWhenDoubtfulAndKeepsTheMoreConfidentMap) {
  const Fixture& f = Animal();
  const SymmetryResult good = DetectSymmetry(f.prepared, SmallOptions());
  ASSERT_GE(good.confidence, SmallOptions().compete_below);
  EXPECT_FALSE(good.retried);
  for (const auto& t : good.timings) EXPECT_NE(t.name, "retry");

  // A blob without symmetry: the map is flagged, and the relaxed bound finds the same
  // pairs, so nothing runs again.
  const PreparedShape& blob = AsymmetricBlob();  // the one answer is doubtful
  DetectOptions base = SmallOptions();
  base.compete_below = 0;  // the retry alone (the candidates: the next test)
  // Plain ZoomOut steps: the symmetric ones make the strongly bent animal's map below
  // confident even with one pair, and the retry would not run.
  base.zoomout_symmetric = false;
  DetectOptions off = base;
  off.retry_unreliable = false;
  const SymmetryResult once = DetectSymmetry(blob, off);
  ASSERT_FALSE(once.reliable);
  ASSERT_EQ(once.path, "pairs");
  DetectOptions relaxed = off;
  relaxed.pairs.max_mean_distortion *= base.retry_distortion_factor;
  ASSERT_EQ(DetectSymmetry(blob, relaxed).pairs.pairs, once.pairs.pairs);
  const SymmetryResult same = DetectSymmetry(blob, base);
  EXPECT_FALSE(same.retried);
  EXPECT_EQ(same.vertex_map, once.vertex_map);

  // A strongly bent animal under a tight D_iso bound keeps one pair of its two, and its
  // map falls short of the bar (min_confidence raised to make it doubtful); four times
  // the bound finds both pairs, and that map is kept.
  const Fixture* bent = &StronglyBentAnimal();
  base.pairs.max_mean_distortion = 0.005;
  base.retry_distortion_factor = 4;
  base.min_confidence = 0.999;
  off = base;
  off.retry_unreliable = false;
  const SymmetryResult tight = DetectSymmetry(bent->prepared, off);
  relaxed = off;
  relaxed.pairs.max_mean_distortion *= base.retry_distortion_factor;
  const SymmetryResult second = DetectSymmetry(bent->prepared, relaxed);
  ASSERT_LT(tight.confidence, base.min_confidence);
  ASSERT_LT(tight.pairs.pairs.size(), second.pairs.pairs.size());
  const SymmetryResult r = DetectSymmetry(bent->prepared, base);
  EXPECT_TRUE(r.retried);
  EXPECT_EQ(r.retry_kept, second.confidence > tight.confidence);
  EXPECT_EQ(r.confidence, std::max(tight.confidence, second.confidence));
  EXPECT_EQ(r.vertex_map, r.retry_kept ? second.vertex_map : tight.vertex_map);
  EXPECT_EQ(std::count_if(r.timings.begin(), r.timings.end(),
                          [](const StageTime& t) { return t.name == "retry"; }),
            1);
  // Doubtful rather than unreliable: below compete_below, above min_confidence.
  base.min_confidence = 0.5;
  base.compete_below = 0.999;
  EXPECT_TRUE(DetectSymmetry(bent->prepared, base).retried);
}

// compete_below (on by default): a map less confident than the bar makes the other
// candidates run; the chosen map competes with them and the most confident wins, so
// the answer is never less confident than without them. A map at the bar is untouched
// (the same as a confident map above it).
TEST(DetectSymmetry, CandidatesCompeteBelowTheBarAndTheMostConfidentWins) {
  const PreparedShape& blob = AsymmetricBlob();  // the one answer is doubtful
  DetectOptions alone = SmallOptions();
  alone.compete_below = 0;
  const SymmetryResult r0 = DetectSymmetry(blob, alone);
  EXPECT_EQ(r0.candidates_tried, 0);
  EXPECT_TRUE(r0.winner.empty());
  ASSERT_LT(r0.confidence, SmallOptions().compete_below);

  const SymmetryResult r = DetectSymmetry(blob, SmallOptions());
  EXPECT_GE(r.candidates_tried, 2);  // the chosen map and at least one other
  EXPECT_GE(r.confidence, r0.confidence);
  if (r.winner.find(":chosen") != std::string::npos) {
    EXPECT_EQ(r.vertex_map, r0.vertex_map);
  }
  EXPECT_EQ(std::count_if(r.timings.begin(), r.timings.end(),
                          [](const StageTime& t) { return t.name == "candidates"; }),
            1);

  DetectOptions at_the_bar = SmallOptions();
  at_the_bar.compete_below = r0.confidence;  // not below: no competition
  const SymmetryResult same = DetectSymmetry(blob, at_the_bar);
  EXPECT_EQ(same.candidates_tried, 0);
  EXPECT_EQ(same.vertex_map, r0.vertex_map);
}

// candidate_starts: that many sign-pattern starts join the competing candidates, in the
// order of their score, so one more start runs the same candidates and then one more
// (with several symmetries wanted every candidate runs to the end), and the best map
// is at least as confident.
TEST(DetectSymmetry, CandidateStartsAddSignPatternCandidates) {
  const PreparedShape& blob = AsymmetricBlob();  // the one answer is doubtful
  DetectOptions few = SmallOptions();
  few.max_symmetries = 2;
  few.candidate_starts = 1;
  DetectOptions more = few;
  more.candidate_starts = 2;
  DetectOptions none = few;
  none.candidate_starts = 0;
  const SymmetryResult r0 = DetectSymmetry(blob, none);
  const SymmetryResult r1 = DetectSymmetry(blob, few);
  const SymmetryResult r2 = DetectSymmetry(blob, more);
  EXPECT_EQ(r1.candidates_tried, r0.candidates_tried + 1);
  EXPECT_EQ(r2.candidates_tried, r1.candidates_tried + 1);
  EXPECT_GE(r1.confidence, r0.confidence);
  EXPECT_GE(r2.confidence, r1.confidence);
}

// prune_candidates (on by default): candidates whose sampled confidence bound cannot
// beat the best map so far skip their full vertex map; the answer is the same.
TEST(DetectSymmetry, PrunedCandidatesGiveTheSameAnswer) {
  const PreparedShape& blob = AsymmetricBlob();  // the one answer is doubtful
  DetectOptions all = SmallOptions();
  all.prune_candidates = false;
  const SymmetryResult full = DetectSymmetry(blob, all);
  const SymmetryResult pruned = DetectSymmetry(blob, SmallOptions());
  ASSERT_GE(full.candidates_tried, 2);
  EXPECT_EQ(full.candidates_pruned, 0);
  EXPECT_GE(pruned.candidates_pruned, 1);
  EXPECT_EQ(pruned.candidates_tried, full.candidates_tried);
  EXPECT_EQ(pruned.winner, full.winner);
  EXPECT_EQ(pruned.vertex_map, full.vertex_map);
  EXPECT_DOUBLE_EQ(pruned.confidence, full.confidence);
}

TEST(DetectSymmetry, PaperConfigurationAlsoWorks) {
  const Fixture& f = Animal();
  DetectOptions o = SmallOptions();
  o.num_hypotheses = 1;
  o.refine_zoomout = false;
  o.solver.max_iterations = SolverOptions{}.max_iterations;  // without ZoomOut: to convergence
  const SymmetryResult r = DetectSymmetry(f.prepared, o);
  EXPECT_GT(FractionCorrect(f, r.vertex_map, 0.05), 0.9);
}

// The mirror of the generated shape in the prepared shape's (cleaned) numbering.
std::vector<int> TruthInWorkNumbering(const Fixture& f) {
  const PreparedShape& p = f.prepared;
  std::vector<int> truth(p.V.rows());
  for (size_t v = 0; v < truth.size(); ++v)
    truth[v] = p.cleaned.old_to_new[f.shape.symmetry[p.cleaned.new_to_old[v]]];
  return truth;
}

TEST(ConvertMap, RecoversTheTruthFromItsFunctionalMap) {
  const Fixture& f = Animal();
  const PreparedShape& p = f.prepared;
  const int n = static_cast<int>(p.V.rows());
  const std::vector<int> truth = TruthInWorkNumbering(f);
  const int k = 40;
  const Eigen::MatrixXd C = PointwiseToFunctional(truth, p.basis.eigenvectors, p.basis.weights, k);
  const std::vector<int> fast = ConvertMap(C, p.basis, p.F, {});
  PointwiseMapOptions exact;
  exact.method = NearestNeighborMethod::kBruteForce;
  const std::vector<int> brute = FunctionalToPointwise(C, p.basis.eigenvectors.leftCols(k), exact);
  int agree = 0, fast_near = 0, brute_near = 0;
  const double tol = 0.03 * p.max_geodesic_distance;
  for (int v = 0; v < n; ++v) {
    if (fast[v] == brute[v]) ++agree;
    if ((p.V.row(fast[v]) - p.V.row(truth[v])).norm() < tol) ++fast_near;
    if ((p.V.row(brute[v]) - p.V.row(truth[v])).norm() < tol) ++brute_near;
  }
  // The fast search finds the exact nearest neighbour almost everywhere, and is
  // as close to the truth as the exact search (the rest is k = 40 truncation).
  EXPECT_GT(static_cast<double>(agree) / n, 0.97);
  EXPECT_GE(fast_near, brute_near - n / 100);
  EXPECT_GT(static_cast<double>(fast_near) / n, 0.85);

  // The search ends with a descent along mesh edges: no neighbour of an answer is
  // nearer to the query (up to rounding), and the answer is never farther than the
  // exact nearest neighbour's own neighbours would make it.
  const Eigen::MatrixXd Phi = p.basis.eigenvectors.leftCols(k);
  const Eigen::MatrixXd Q = Phi * C.transpose();
  std::vector<std::set<int>> ring(static_cast<size_t>(n));
  for (Eigen::Index t = 0; t < p.F.rows(); ++t)
    for (int c = 0; c < 3; ++c) {
      ring[p.F(t, c)].insert(p.F(t, (c + 1) % 3));
      ring[p.F(t, (c + 1) % 3)].insert(p.F(t, c));
    }
  int not_minimum = 0;
  for (int v = 0; v < n; ++v) {
    const double at = (Phi.row(fast[v]) - Q.row(v)).squaredNorm();
    for (int w : ring[fast[v]])
      if ((Phi.row(w) - Q.row(v)).squaredNorm() < at * (1 - 1e-12)) ++not_minimum;
  }
  EXPECT_EQ(not_minimum, 0);
}

// The orientation operator O_f (orientation.h) of a symmetric f anticommutes with
// the reflection's functional map and commutes with the identity's; the
// orientation term therefore prefers the reflection, and prefers it strongly.
TEST(OrientationOperator, AnticommutesWithTheReflectionsMap) {
  const Fixture& f = Animal();
  const PreparedShape& p = f.prepared;
  const int n = static_cast<int>(p.V.rows());
  const std::vector<int> truth = TruthInWorkNumbering(f);
  const int k = 20;
  const Eigen::MatrixXd C = PointwiseToFunctional(truth, p.basis.eigenvectors, p.basis.weights, k);
  for (const Eigen::VectorXd& fn : {Eigen::VectorXd(p.agd.agd), Eigen::VectorXd(p.hks.col(5))}) {
    const Eigen::MatrixXd O = OrientationOperator(p.V, p.F, fn, p.basis, k);
    EXPECT_NEAR(O.norm(), 1.0, 1e-12);
    const double anti = (C * O + O * C).norm(), comm = (C * O - O * C).norm();
    EXPECT_LT(anti, 0.3 * comm) << "anti " << anti << " comm " << comm;
    EXPECT_GT(comm, 1.5);  // ~ 2 ||O||: the identity would pay this
  }
  // An odd f (f o T = -f: the unbent shape's x, its mirror axis) flips the sign
  // back: its operator commutes with the reflection's map.
  Eigen::VectorXd odd(n);
  for (int v = 0; v < n; ++v) odd(v) = f.shape.mesh.V(p.cleaned.new_to_old[v], 0);
  const Eigen::MatrixXd Oodd = OrientationOperator(p.V, p.F, odd, p.basis, k);
  EXPECT_LT((C * Oodd - Oodd * C).norm(), 0.2 * (C * Oodd + Oodd * C).norm());
}

// The batch (U^T W_f per function, orientation.h) against the operator assembled
// vertex by vertex: phi^T K phi with (K g)(v) = sum over faces at v of
// A / 3 <n x grad f, grad g>; every thread count gives the same matrices.
TEST(OrientationOperator, BatchEqualsTheAssembledOperator) {
  const Fixture& f = Animal();
  const PreparedShape& p = f.prepared;
  const int k = 30;
  std::vector<Eigen::VectorXd> fs = {p.agd.agd, p.hks.col(2), p.wks.col(40)};
  std::vector<Eigen::MatrixXd> reference;
  for (const Eigen::VectorXd& fn : fs) {
    std::vector<Eigen::Triplet<double>> t;
    for (Eigen::Index fi = 0; fi < p.F.rows(); ++fi) {
      const int a[3] = {p.F(fi, 0), p.F(fi, 1), p.F(fi, 2)};
      const Eigen::Vector3d p0 = p.V.row(a[0]), p1 = p.V.row(a[1]), p2 = p.V.row(a[2]);
      const Eigen::Vector3d N = (p1 - p0).cross(p2 - p0);
      const Eigen::Vector3d nrm = N.normalized();
      const Eigen::Vector3d e[3] = {p2 - p1, p0 - p2, p1 - p0};
      Eigen::Vector3d g[3];
      for (int c = 0; c < 3; ++c) g[c] = nrm.cross(e[c]) / N.norm();
      const Eigen::Vector3d w = nrm.cross(fn(a[0]) * g[0] + fn(a[1]) * g[1] + fn(a[2]) * g[2]);
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) t.emplace_back(a[r], a[c], N.norm() / 6.0 * w.dot(g[c]));
    }
    Eigen::SparseMatrix<double> K(p.V.rows(), p.V.rows());
    K.setFromTriplets(t.begin(), t.end());
    const Eigen::MatrixXd phi = p.basis.eigenvectors.leftCols(k);
    reference.push_back(phi.transpose() * (K * phi));
  }
  for (int threads : {1, 2}) {
    const auto got = OrientationOperators(p.V, p.F, fs, p.basis, k, false, threads);
    ASSERT_EQ(got.size(), fs.size());
    for (size_t i = 0; i < fs.size(); ++i) {
      ASSERT_EQ(got[i].rows(), k);
      EXPECT_LT((got[i] - reference[i]).norm(), 1e-10 * reference[i].norm()) << i;
      EXPECT_NEAR(OrientationOperator(p.V, p.F, fs[i], p.basis, k).norm(), 1.0, 1e-12);
      EXPECT_LT(
          (OrientationOperator(p.V, p.F, fs[i], p.basis, k) * reference[i].norm() - reference[i])
              .norm(),
          1e-10 * reference[i].norm());
    }
  }
}

TEST(SampledZoomOut, UpsamplesATruncatedTrueMap) {
  const Fixture& f = Animal();
  const PreparedShape& p = f.prepared;
  const int n = static_cast<int>(p.V.rows());
  const std::vector<int> truth = TruthInWorkNumbering(f);
  const Eigen::MatrixXd C60 =
      PointwiseToFunctional(truth, p.basis.eigenvectors, p.basis.weights, 60);
  SampledZoomOutOptions zo;
  zo.num_samples = 1500;
  const Eigen::MatrixXd C = SampledZoomOut(C60.topLeftCorner(15, 15), p.basis, 60, zo);
  ASSERT_EQ(C.rows(), 60);
  // Close to the true map's functional map on the leading block.
  EXPECT_LT((C.topLeftCorner(30, 30) - C60.topLeftCorner(30, 30)).norm() /
                C60.topLeftCorner(30, 30).norm(),
            0.35);
  const std::vector<int> T = ConvertMap(C, p.basis, p.F, {});
  int good = 0;
  for (int v = 0; v < n; ++v)
    if ((p.V.row(T[v]) - p.V.row(truth[v])).norm() < 0.03 * p.max_geodesic_distance) ++good;
  EXPECT_GT(static_cast<double>(good) / n, 0.9);
}

TEST(DetectSymmetry, DeterministicAcrossThreadCounts) {
  const Fixture& f = Animal();
  DetectOptions one = SmallOptions(), two = SmallOptions();
  one.num_threads = 1;
  two.num_threads = 2;
  const SymmetryResult a = DetectSymmetry(f.bent, one);
  const SymmetryResult b = DetectSymmetry(f.bent, two);
  EXPECT_EQ(a.vertex_map, b.vertex_map);
  EXPECT_EQ(a.C2, b.C2);
}

}  // namespace
}  // namespace pcofm
