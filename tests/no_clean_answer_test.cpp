// Shapes without a clean answer (issue 6): a sphere (a continuum of mirrors), a
// vase (a surface of revolution: every plane through the axis), a random blob
// (no mirror at all) and a table (two mirrors, x and y). `pcofm detect` must
// return (ctest's TIMEOUT bounds the time). The sphere and the vase may answer with
// one of their mirrors (any plane through the centre, or the axis), which the test
// then checks, or exit 3; the blob, exit 3 or a near-mirror (below). The
// table (two mirrors) must exit 3 or answer with one of its mirrors (checked
// against both, with the fraction of faces whose orientation the map reverses:
// ~1 for a reflection, ~0 for a rotation); see docs/reliability.md. The mirror-built animal and
// humanoid, slightly bent, must still be found (exit 0). docs/reliability.md lists the confidences
// measured.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "pcofm/mesh/mesh_io.h"
#include "support/mesh_fixtures.h"
#include "support/testing.h"

namespace pcofm {
namespace {

struct Shape {
  std::string kind;
  std::string extra;    // make-shape arguments
  int expected_status;  // -1: 0 or 3, but a map found must be a true symmetry
};

std::vector<int> ReadMap(const std::string& path) {
  std::vector<int> map;
  std::istringstream in(testing::ReadFile(path));
  for (int v; in >> v;) map.push_back(v);
  return map;
}

// Fraction of the faces mapped onto faces whose orientation the map reverses.
double OrientationReversal(const Mesh& m, const std::vector<int>& map) {
  std::set<std::array<int, 3>> faces;
  auto canonical = [](int a, int b, int c) {  // the rotation starting at the smallest
    if (b < a && b < c) return std::array<int, 3>{b, c, a};
    if (c < a && c < b) return std::array<int, 3>{c, a, b};
    return std::array<int, 3>{a, b, c};
  };
  for (Eigen::Index f = 0; f < m.F.rows(); ++f)
    faces.insert(canonical(m.F(f, 0), m.F(f, 1), m.F(f, 2)));
  int kept = 0, reversed = 0;
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    const int a = map[m.F(f, 0)], b = map[m.F(f, 1)], c = map[m.F(f, 2)];
    kept += faces.count(canonical(a, b, c)) > 0;
    reversed += faces.count(canonical(c, b, a)) > 0;
  }
  return kept + reversed > 0 ? static_cast<double>(reversed) / (kept + reversed) : 0;
}

// Fraction of vertices whose image lies within 2% of the bounding-box diagonal
// of their image under `truth`.
double Agreement(const Mesh& m, const std::vector<int>& map, const std::vector<int>& truth) {
  const double tol = 0.02 * (m.V.colwise().maxCoeff() - m.V.colwise().minCoeff()).norm();
  if (map.size() != truth.size() || static_cast<int>(map.size()) != m.num_vertices()) return 0;
  int good = 0;
  for (size_t v = 0; v < map.size(); ++v)
    good += (m.V.row(map[v]) - m.V.row(truth[v])).norm() < tol;
  return static_cast<double>(good) / static_cast<double>(map.size());
}

// A mirror of the vase (axis y) through the plane at angle t0 keeps y and the radius
// and sends the angle t to 2 t0 - t, so t(T v) + t(v) is the same angle for every
// vertex. kept: the fraction of vertices whose height and radius the map keeps (2% of
// the diagonal); coherence: |mean of exp(i (t(T v) + t(v)))| (1: one mirror), and
// two_t0 its angle.
struct VaseMirror {
  double kept = 0, coherence = 0, two_t0 = 0;
};

VaseMirror FitVaseMirror(const Mesh& m, const std::vector<int>& map) {
  const double diag = (m.V.colwise().maxCoeff() - m.V.colwise().minCoeff()).norm();
  double cs = 0, sn = 0;
  int kept = 0, counted = 0;
  for (int v = 0; v < m.num_vertices(); ++v) {
    const Eigen::RowVector3d p = m.V.row(v), q = m.V.row(map[v]);
    const double rp = std::hypot(p(0), p(2)), rq = std::hypot(q(0), q(2));
    kept += std::abs(p(1) - q(1)) < 0.02 * diag && std::abs(rp - rq) < 0.02 * diag;
    if (rp < 0.05 * diag) continue;  // the angle is noisy near the axis
    const double a = std::atan2(p(2), p(0)) + std::atan2(q(2), q(0));
    cs += std::cos(a);
    sn += std::sin(a);
    ++counted;
  }
  VaseMirror f;
  f.kept = static_cast<double>(kept) / m.num_vertices();
  if (counted > 0) f.coherence = std::hypot(cs, sn) / counted;
  f.two_t0 = std::atan2(sn, cs);
  return f;
}

// The icosphere (centre 0): a mirror through a plane with unit normal n sends v to
// v - 2 (n.v) n. n is the main direction of the displacements T v - v; the result is
// the fraction of vertices the map sends there (2% of the diagonal).
double SphereMirrorFit(const Mesh& m, const std::vector<int>& map) {
  const double diag = (m.V.colwise().maxCoeff() - m.V.colwise().minCoeff()).norm();
  Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
  for (int v = 0; v < m.num_vertices(); ++v) {
    const Eigen::RowVector3d d = m.V.row(map[v]) - m.V.row(v);
    S += d.transpose() * d;
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(S);
  const Eigen::RowVector3d n = eig.eigenvectors().col(2).transpose();
  int good = 0;
  for (int v = 0; v < m.num_vertices(); ++v) {
    const Eigen::RowVector3d p = m.V.row(v);
    const Eigen::RowVector3d q = p - 2.0 * p.dot(n) * n;
    good += (m.V.row(map[v]) - q).norm() < 0.02 * diag;
  }
  return static_cast<double>(good) / m.num_vertices();
}

// Mean | |T u - T v| - |u - v| | over vertex pairs, in units of eps on the unit-area
// shape: how far the map is from a rigid motion. For a closed star-shaped blob an
// intrinsic near-isometry is close to a rigid one, so this is what a trusted map of
// the blob must keep small. Pairs: a fixed subsample.
double ChordDistortion(const Mesh& m, const std::vector<int>& map) {
  double area = 0;
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    const Eigen::RowVector3d a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), c = m.V.row(m.F(f, 2));
    area += 0.5 * (b - a).cross(c - a).norm();
  }
  const double eps = std::sqrt(area / (20.0 * M_PI));
  const int n = m.num_vertices();
  double sum = 0;
  int count = 0;
  for (int u = 0; u < n; u += 7)
    for (int v = u + 1; v < n; v += 11) {
      const double d0 = (m.V.row(u) - m.V.row(v)).norm();
      const double d1 = (m.V.row(map[u]) - m.V.row(map[v])).norm();
      sum += std::abs(d1 - d0);
      ++count;
    }
  return count ? sum / count / eps : 0.0;
}

void PrintTo(const Shape& s, std::ostream* os) { *os << s.kind; }

class NoCleanAnswer : public ::testing::TestWithParam<Shape> {};

TEST_P(NoCleanAnswer, ExitStatusAndConfidence) {
  const Shape& s = GetParam();
  testing::TempDir dir;
  const std::string mesh = dir.File(s.kind + ".off"), report = dir.File("r.json");
  const std::string truth_x = dir.File("x.map"), truth_y = dir.File("y.map"),
                    found = dir.File("found.map");
  const std::string cli = PCOFM_CLI;
  std::string err;
  ASSERT_EQ(testing::RunCommand(cli + " make-shape " + s.kind + " --quiet --vertices 1500 --out " +
                                    mesh + (s.kind == "blob" ? "" : " --out-map " + truth_x) +
                                    (s.kind == "table" ? " --out-map-y " + truth_y : "") + s.extra,
                                nullptr, &err),
            0)
      << err;
  const auto t0 = std::chrono::steady_clock::now();
  const int status = testing::RunCommand(
      cli + " detect " + mesh + " --quiet --report " + report + " --out-map " + found, nullptr,
      &err);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_TRUE(status == 0 || status == 3) << status << ": " << err;
  const nlohmann::json r = nlohmann::json::parse(testing::ReadFile(report));
  const double confidence = r.at("confidence").get<double>();
  std::printf("%-9s exit %d confidence %.3f path %s involution %.3f distortion %.4f %.1f s\n",
              s.kind.c_str(), status, confidence, r.value("path", "?").c_str(),
              r.value("involution_rate", -1.0), r.value("distortion", -1.0), seconds);
  EXPECT_EQ(status == 0, confidence >= 0.5);
  // Bounded time is ctest's TIMEOUT (tests/CMakeLists.txt): a wall-clock assertion here
  // failed under ASan on a loaded machine (123 s), and speed belongs in benchmarks.
  const Mesh m = LoadMesh(mesh);
  const std::vector<int> map = ReadMap(found);
  const double reversal = OrientationReversal(m, map);
  std::printf("%-9s faces whose orientation the map reverses: %.3f\n", s.kind.c_str(), reversal);
  if (s.kind == "blob") {
    // No exact mirror, but random smooth bumps leave near-mirrors at the scale of eps
    // (measured: the maps of seeds 1-4 move chords by 0.05-0.11 eps on average).
    // Exit 3, or a trusted map that is such a near-mirror: a reflection whose chord
    // distortion stays below a quarter of eps.
    const double chord = ChordDistortion(m, map);
    std::printf("%-9s chord distortion %.3f eps\n", s.kind.c_str(), chord);
    if (status == 0) {
      EXPECT_GT(reversal, 0.9);
      EXPECT_LT(chord, 0.25) << "a trusted map of the blob must be a near-mirror";
    }
    return;
  }
  if (s.kind == "sphere") {
    // Every plane through the centre is a mirror: exit 3, or one of those mirrors (the
    // candidates that compete with a doubtful map, compete_below, can find one).
    if (status == 0) {
      EXPECT_GT(reversal, 0.9);
      EXPECT_GT(SphereMirrorFit(m, map), 0.9) << "a trusted map must be a mirror";
    }
    return;
  }
  if (s.kind == "vase") {
    // Every plane through the axis (y) is a mirror: exit 3, or one of those mirrors.
    // A mirror through the plane at angle t0 keeps y and the radius and sends the
    // angle t to 2 t0 - t, so t(T v) + t(v) is the same angle for every vertex.
    if (status == 0) {
      EXPECT_GT(reversal, 0.9);
      const VaseMirror fit = FitVaseMirror(m, map);
      EXPECT_GT(fit.kept, 0.9);
      EXPECT_GT(fit.coherence, 0.9) << "the angles do not fit one mirror";
    }
    return;
  }
  if (s.expected_status >= 0) {
    EXPECT_EQ(status, s.expected_status) << "confidence " << confidence;
    if (status == 0) {
      EXPECT_GT(reversal, 0.9);  // a reflection
    }
    return;
  }
  // The table: the map is one of its isometries, x, y or both (the half-turn).
  const std::vector<int> x = ReadMap(truth_x), y = ReadMap(truth_y);
  std::vector<int> xy(x.size());
  for (size_t v = 0; v < x.size(); ++v) xy[v] = x[y[v]];
  const double ax = Agreement(m, map, x), ay = Agreement(m, map, y), axy = Agreement(m, map, xy);
  std::printf("%-9s agreement with the x mirror %.3f, the y mirror %.3f, the half-turn %.3f\n",
              s.kind.c_str(), ax, ay, axy);
  // Two mirrors: the pairs of P1 may come from both, and then no single reflection
  // satisfies Eq. 6's constraints. Detect must then say so (exit 3); a map it trusts
  // must be one of the two mirrors. (With ceres-lbfgs stopped at 300 iterations the map
  // was the half-turn, the composition of the two mirrors, orientation-preserving; the
  // converged trust region ends in a lower minimum of C1 whose map reverses
  // orientation but is no involution. Both exit 3; docs/reliability.md.)
  if (status == 0) {
    EXPECT_GT(std::max(ax, ay), 0.85) << "a trusted map must be a mirror";
    EXPECT_GT(reversal, 0.9);
  } else {
    EXPECT_LT(confidence, 0.5);
  }
}

// --max-symmetries (issue 15): the table's two mirrors are both returned, each a true
// mirror (the half-turn keeps orientation: never listed); the vase returns several
// mirrors, each a true one, through different planes. The first is --out-map's map.
// (The table at k = 60 with 80 AGD sources, as the other small-shape tests: the runs
// are 8x slower under ASan. The vase's further mirrors come from sign-pattern starts,
// which depend on k: it keeps the default.)
TEST(SeveralSymmetries, TableHasTwoMirrorsAndTheVaseSeveral) {
  const std::string kTableArgs = " --max-symmetries 2 --set basis.k=60 --set agd.num_sources=80";
  const std::string kVaseArgs = " --max-symmetries 3";
  testing::TempDir dir;
  const std::string cli = PCOFM_CLI;
  for (const std::string kind : {"table", "vase"}) {
    const std::string mesh = dir.File(kind + ".off"), report = dir.File(kind + ".json");
    const std::string x_map = dir.File(kind + ".x.map"), y_map = dir.File(kind + ".y.map");
    const std::string all = dir.File(kind + ".all"), first = dir.File(kind + ".map");
    std::string err;
    ASSERT_EQ(testing::RunCommand(cli + " make-shape " + kind + " --quiet --vertices 1500 --out " +
                                      mesh + " --out-map " + x_map +
                                      (kind == "table" ? " --out-map-y " + y_map : ""),
                                  nullptr, &err),
              0)
        << err;
    const int status = testing::RunCommand(cli + " detect " + mesh + " --quiet --report " + report +
                                               " --out-map " + first + " --out-map-all " + all +
                                               (kind == "table" ? kTableArgs : kVaseArgs),
                                           nullptr, &err);
    ASSERT_EQ(status, 0) << err;
    const nlohmann::json r = nlohmann::json::parse(testing::ReadFile(report));
    const nlohmann::json& list = r.at("symmetries");
    const Mesh m = LoadMesh(mesh);
    ASSERT_GE(list.size(), 2u) << kind;
    ASSERT_LE(list.size(), kind == "table" ? 2u : 3u) << kind;
    EXPECT_GE(r.at("candidates_tried").get<int>(), static_cast<int>(list.size()));
    EXPECT_EQ(testing::ReadFile(first), testing::ReadFile(all + "/symmetry_0.map"));
    std::vector<std::vector<int>> maps;
    for (size_t i = 0; i < list.size(); ++i) {
      maps.push_back(ReadMap(all + "/symmetry_" + std::to_string(i) + ".map"));
      EXPECT_TRUE(list[i].at("reliable").get<bool>()) << kind << " " << i;
      if (i > 0) {
        EXPECT_LE(list[i].at("confidence").get<double>(),
                  list[i - 1].at("confidence").get<double>());
      }
      EXPECT_GT(OrientationReversal(m, maps[i]), 0.9) << kind << " " << i;
    }
    if (kind == "table") {
      ASSERT_EQ(list.size(), 2u);  // the half-turn is not a reflection
      const std::vector<int> x = ReadMap(x_map), y = ReadMap(y_map);
      const double a0x = Agreement(m, maps[0], x), a0y = Agreement(m, maps[0], y);
      const double a1x = Agreement(m, maps[1], x), a1y = Agreement(m, maps[1], y);
      std::printf("table: map 0 agrees with x %.3f y %.3f; map 1 with x %.3f y %.3f\n", a0x, a0y,
                  a1x, a1y);
      EXPECT_GT(std::min(std::max(a0x, a1x), std::max(a0y, a1y)), 0.85) << "both mirrors";
      EXPECT_GT(std::max(std::min(a0x, a1y), std::min(a0y, a1x)), 0.85) << "one each";
    } else {
      std::vector<double> angles;
      for (const auto& map : maps) {
        const VaseMirror fit = FitVaseMirror(m, map);
        EXPECT_GT(fit.kept, 0.9);
        EXPECT_GT(fit.coherence, 0.9);
        angles.push_back(fit.two_t0);
      }
      // Different planes: 2 t0 differ (mod 2 pi) by more than 0.2 rad between any two.
      for (size_t i = 0; i < angles.size(); ++i)
        for (size_t j = i + 1; j < angles.size(); ++j)
          EXPECT_GT(std::abs(std::remainder(angles[i] - angles[j], 2 * M_PI)), 0.2)
              << "vase mirrors " << i << " and " << j << " are the same plane";
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    Shapes, NoCleanAnswer,
    ::testing::Values(Shape{"sphere", "", -1}, Shape{"vase", "", -1},
                      Shape{"blob", " --seed 3", -1}, Shape{"table", "", -1},
                      Shape{"animal", " --bend front_left_leg:25 --bend tail:40", 0},
                      Shape{"humanoid", " --bend left_arm:30", 0}),
    [](const ::testing::TestParamInfo<Shape>& info) { return info.param.kind; });

}  // namespace
}  // namespace pcofm
