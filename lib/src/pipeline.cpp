#include "pcofm/pipeline.h"

#include <glog/logging.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <numeric>
#include <thread>
#include <tuple>
#include <unordered_map>

#include "pcofm/convert_map.h"
#include "pcofm/error.h"
#include "pcofm/functional_map.h"
#include "pcofm/geodesics.h"
#include "pcofm/laplacian.h"
#include "pcofm/options.h"
#include "pcofm/orientation.h"
#include "pcofm/pointwise_map.h"

namespace pcofm {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

// Records stage times and reports them as they end.
class StageClock {
 public:
  StageClock(std::vector<StageTime>* out, const std::function<void(const std::string&, double)>* cb)
      : out_(out), cb_(cb) {}
  void Start() { start_ = Clock::now(); }
  void End(const std::string& name) { Add(name, Seconds(start_)); }
  void Add(const std::string& name, double seconds) {
    out_->push_back({name, seconds});
    if (*cb_) (*cb_)(name, seconds);
    start_ = Clock::now();
  }

 private:
  std::vector<StageTime>* out_;
  const std::function<void(const std::string&, double)>* cb_;
  Clock::time_point start_ = Clock::now();
};

// One symmetry hypothesis over the invariant set and what it leads to.
struct Hypothesis {
  std::vector<std::pair<int, int>> pairs;  // vertex ids (cleaned numbering)
  std::vector<int> stationary;
  std::vector<RegionPair> regions;
  ConstraintColumns region_columns;
  Eigen::MatrixXd C1;
  double score = std::numeric_limits<double>::infinity();
};

// T on the AGD sources only, by brute-force nearest neighbours (|S| queries).
std::vector<int> MapSources(const Eigen::MatrixXd& C, const Eigen::MatrixXd& phi,
                            const std::vector<int>& sources) {
  const int k = static_cast<int>(C.rows());
  Eigen::MatrixXd q(static_cast<Eigen::Index>(sources.size()), k);
  for (size_t i = 0; i < sources.size(); ++i)
    q.row(static_cast<Eigen::Index>(i)) = phi.row(sources[i]).leftCols(k) * C.transpose();
  return NearestRows(phi.leftCols(k), q);
}

// Mean over source pairs (s, t) of |d(s, T t) - d(T s, t)| / D: zero for any
// isometric involution, large for a map that mixes a symmetry on one part with
// the identity on another. image[i] = T(sources[i]).
double SourceDistortion(const AgdResult& agd, const std::vector<int>& image, double D) {
  const int m = static_cast<int>(agd.sources.size());
  double sum = 0;
  long long count = 0;
  for (int s = 0; s < m; ++s)
    for (int t = s + 1; t < m; ++t) {
      const double a = agd.source_distances(image[t], s);
      const double b = agd.source_distances(image[s], t);
      if (!std::isfinite(a) || !std::isfinite(b)) continue;
      sum += std::abs(a - b);
      ++count;
    }
  return count ? sum / count / D : 1.0;
}

// Mean d(s, T s) / D over the sources: how far the map moves points.
double SourceDisplacement(const AgdResult& agd, const std::vector<int>& image, double D) {
  double sum = 0;
  int count = 0;
  for (size_t s = 0; s < agd.sources.size(); ++s) {
    const double d = agd.source_distances(image[s], static_cast<Eigen::Index>(s));
    if (std::isfinite(d)) {
      sum += d;
      ++count;
    }
  }
  return count ? sum / count / D : 0.0;
}

// Orientation-reversing terms ||C O_f + O_f C||^2 for a few symmetric
// functions f (AGD, some HKS scales and WKS energies), on the leading block.
std::vector<Eigen::MatrixXd> OrientationOperators(const PreparedShape& ctx,
                                                  const DetectOptions& o) {
  std::vector<Eigen::MatrixXd> ops;
  if (!(o.orientation_weight > 0)) return ops;
  const int k = ctx.basis.k();
  const int ko = std::min(k, std::max(2, o.orientation_k));
  std::vector<Eigen::VectorXd> fs;
  fs.push_back(ctx.agd.agd);
  for (double q : {0.15, 0.5, 0.85}) {
    fs.push_back(ctx.hks.col(
        std::min<Eigen::Index>(ctx.hks.cols() - 1, static_cast<Eigen::Index>(q * ctx.hks.cols()))));
    fs.push_back(ctx.wks.col(
        std::min<Eigen::Index>(ctx.wks.cols() - 1, static_cast<Eigen::Index>(q * ctx.wks.cols()))));
  }
  for (const auto& f : fs) {
    Eigen::MatrixXd O = Eigen::MatrixXd::Zero(k, k);
    O.topLeftCorner(ko, ko) = OrientationOperator(ctx.V, ctx.F, f, ctx.basis, ko);
    ops.push_back(std::move(O));
  }
  return ops;
}

// The HKS and WKS preservation columns (step 1.3).
ConstraintColumns DescriptorColumns(const PreparedShape& ctx) {
  ConstraintColumns c = DescriptorConstraints(ctx.basis, ctx.hks);
  c.Append(DescriptorConstraints(ctx.basis, ctx.wks));
  return c;
}

FunctionalMapProblem MakeProblem(const PreparedShape& ctx, const DetectOptions& o,
                                 const ConstraintColumns& descriptors,
                                 const ConstraintColumns& regions,
                                 const std::vector<Eigen::MatrixXd>& orientation) {
  FunctionalMapProblem problem(ctx.basis.k());
  for (size_t i = 0; i < orientation.size(); ++i)
    problem.AddOperatorCommutativity("orientation_" + std::to_string(i), orientation[i],
                                     -orientation[i], o.orientation_weight);
  problem.AddDescriptorTerm("descriptors", descriptors.A, descriptors.B, o.descriptor_weight);
  if (regions.size() > 0) problem.AddRegionTerm("regions", regions.A, regions.B, o.region_weight);
  // The commutativity term scaled so that lambda is relative to the descriptor
  // columns' unit norms: eigenvalues divided by the largest one.
  problem.AddLaplacianCommutativity(
      "laplacian", ctx.basis.eigenvalues / ctx.basis.eigenvalues.maxCoeff(), o.lambda);
  return problem;
}

// Pairs and stationary points of an involution over the invariant set.
void InvolutionPairs(const std::vector<int>& points, std::vector<int> inv,
                     const Eigen::MatrixXd& geodesic, double tolerance,
                     const Eigen::MatrixXd& wks_difference, const EstablishPairsOptions& options,
                     std::vector<std::pair<int, int>>* pairs, std::vector<int>* stationary) {
  const int n = static_cast<int>(points.size());
  for (int i = 0; i < n; ++i) {
    const int j = inv[i];
    if (j <= i) continue;
    if (!SimilarPair(wks_difference, i, j, options)) {
      inv[i] = inv[j] = -1;  // dissimilar: neither paired nor stationary
      continue;
    }
    pairs->emplace_back(points[i], points[j]);
  }
  for (int i = 0; i < n; ++i) {
    if (inv[i] != i) continue;
    bool ok = true;
    for (int a = 0; a < n && ok; ++a)
      if (inv[a] > a && std::abs(geodesic(i, a) - geodesic(i, inv[a])) > tolerance) ok = false;
    if (ok) stationary->push_back(points[i]);
  }
}

double InvolutionRate(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, const std::vector<int>& T,
                      double tolerance) {
  // Euclidean distance bounds the geodesic one from below: a point with
  // |T(T(v)) - v| >= tol is certainly not an involution point; those within are
  // counted as such (the tolerance, eps, is a small fraction of the diameter).
  (void)F;
  int good = 0;
  for (size_t v = 0; v < T.size(); ++v)
    if ((V.row(T[T[v]]) - V.row(static_cast<Eigen::Index>(v))).norm() < tolerance) ++good;
  return T.empty() ? 0.0 : static_cast<double>(good) / static_cast<double>(T.size());
}

// Of the faces (a, b, c) with (T a, T b, T c) a face of the mesh, the fraction
// mapped with the opposite orientation; 1 when fewer than 10 faces map onto faces
// (a map too noisy to tell).
double OrientationReversal(const Eigen::MatrixXi& F, const std::vector<int>& T) {
  // (a, b, c) rotated to start at the smallest, packed 21 bits per index (exact up
  // to 2^21 vertices; beyond, unsigned arithmetic wraps and distinct faces may
  // rarely share a key, which only blurs the fraction).
  std::unordered_map<unsigned long long, int> faces;
  auto key = [](int a, int b, int c) {
    if (b < a && b < c)
      std::tie(a, b, c) = std::make_tuple(b, c, a);
    else if (c < a && c < b)
      std::tie(a, b, c) = std::make_tuple(c, a, b);
    const auto u = [](int x) { return static_cast<unsigned long long>(x); };
    return (u(a) << 42) ^ (u(b) << 21) ^ u(c);
  };
  faces.reserve(static_cast<size_t>(F.rows()));
  for (Eigen::Index f = 0; f < F.rows(); ++f) faces.emplace(key(F(f, 0), F(f, 1), F(f, 2)), 1);
  long long kept = 0, reversed = 0;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const int a = T[F(f, 0)], b = T[F(f, 1)], c = T[F(f, 2)];
    if (a == b || b == c || a == c) continue;
    kept += faces.count(key(a, b, c));
    reversed += faces.count(key(c, b, a));
  }
  if (kept + reversed < 10) return 1.0;
  return static_cast<double>(reversed) / static_cast<double>(kept + reversed);
}

// The fallback start: the sign pattern s of the first m non-constant
// eigenfunctions (C0 = diag(1, s)) whose induced map, refined by a small ZoomOut
// on the AGD sources, is the least distorted non-trivial involution.
Eigen::MatrixXd SignPatternStart(const PreparedShape& ctx, int m, int k_end, double* best_score) {
  const std::vector<int>& S = ctx.agd.sources;
  const int ns = static_cast<int>(S.size());
  const int kmax = std::min({k_end, ctx.basis.k(), ns});
  Eigen::MatrixXd phiS(ns, kmax);
  for (int i = 0; i < ns; ++i) phiS.row(i) = ctx.basis.eigenvectors.row(S[i]).leftCols(kmax);
  m = std::min(m, kmax - 1);
  Eigen::MatrixXd best;
  *best_score = std::numeric_limits<double>::infinity();
  for (int pattern = 1; pattern < (1 << m); ++pattern) {
    Eigen::MatrixXd C = Eigen::MatrixXd::Identity(m + 1, m + 1);
    for (int j = 0; j < m; ++j)
      if (pattern & (1 << j)) C(j + 1, j + 1) = -1;
    std::vector<int> image;
    for (int k = m + 1; k <= kmax; ++k) {
      const Eigen::MatrixXd q = phiS.leftCols(C.rows()) * C.transpose();
      image = NearestRows(phiS.leftCols(C.rows()), q);  // indices into S
      if (k == kmax) break;
      // C = argmin ||Phi_S[:, :k] C^T - Phi_S[T(S), :k]||: least squares, then orthogonal.
      Eigen::MatrixXd target(ns, k);
      for (int i = 0; i < ns; ++i) target.row(i) = phiS.row(image[i]).leftCols(k);
      const Eigen::MatrixXd Ct = phiS.leftCols(k).colPivHouseholderQr().solve(target);
      C = ProjectToOrthogonal(Ct.transpose());
    }
    std::vector<int> verts(ns);
    for (int i = 0; i < ns; ++i) verts[i] = S[image[i]];
    if (SourceDisplacement(ctx.agd, verts, ctx.max_geodesic_distance) < 0.05)
      continue;  // ~ the identity
    const double score = SourceDistortion(ctx.agd, verts, ctx.max_geodesic_distance);
    if (score < *best_score) {
      *best_score = score;
      best = C;
    }
  }
  return best;
}

}  // namespace

PreparedShape::PreparedShape() = default;
PreparedShape::~PreparedShape() = default;
PreparedShape::PreparedShape(PreparedShape&&) noexcept = default;
PreparedShape& PreparedShape::operator=(PreparedShape&&) noexcept = default;

PreparedShape PrepareShape(const Mesh& mesh, const DetectOptions& o) {
  CheckDetectOptions(o);
  PreparedShape ctx;
  StageClock clock(&ctx.timings, &o.progress);

  // --- prepare: clean, unit area.
  clock.Start();
  ctx.input_vertices = mesh.num_vertices();
  ctx.cleaned = CleanMesh(mesh, "mesh", o.clean);
  // Kept only when clean-up dropped vertices: MapSeparateParts needs their positions.
  if (std::find(ctx.cleaned.old_to_new.begin(), ctx.cleaned.old_to_new.end(), -1) !=
      ctx.cleaned.old_to_new.end())
    ctx.input_V = mesh.V;
  ctx.F = ctx.cleaned.mesh.F;
  const Eigen::RowVector3d centroid = ctx.cleaned.mesh.V.colwise().mean();
  const double area = SurfaceArea(ctx.cleaned.mesh.V, ctx.F);
  if (!(area > 0)) throw Error("mesh", "has zero surface area");
  ctx.scale = 1.0 / std::sqrt(area);
  ctx.V = (ctx.cleaned.mesh.V.rowwise() - centroid) * ctx.scale;
  const int n = static_cast<int>(ctx.V.rows());
  if (o.basis.k + 1 >= n)
    throw Error("mesh", "too small: " + std::to_string(n) + " vertices, basis.k " +
                            std::to_string(o.basis.k) + " needs at least " +
                            std::to_string(o.basis.k + 2));
  clock.End("prepare");

  // --- basis + HKS/WKS on this thread; AGD, the heat solver and SDF beside it.
  double t_agd = 0, t_sdf = 0, t_heat = 0;
  std::exception_ptr side_error;
  auto side = [&] {
    try {
      auto t = Clock::now();
      ctx.agd = AverageGeodesicDistance(ctx.V, ctx.F, o.agd);
      t_agd = Seconds(t);
      t = Clock::now();
      ctx.heat = std::make_unique<HeatGeodesics>(ctx.V, ctx.F);
      t_heat = Seconds(t);
      t = Clock::now();
      ctx.sdf = ShapeDiameterFunction(ctx.V, ctx.F, o.sdf);
      t_sdf = Seconds(t);
    } catch (...) {
      side_error = std::current_exception();
    }
  };
  std::thread worker;
  if (o.num_threads > 1) worker = std::thread(side);
  std::exception_ptr main_error;
  double t_basis = 0, t_desc = 0;
  try {
    auto t = Clock::now();
    ctx.basis = ComputeEigenbasis(ctx.V, ctx.F, o.basis);
    t_basis = Seconds(t);
    t = Clock::now();
    ctx.hks = HeatKernelSignature(ctx.basis, o.hks);
    ctx.wks = WaveKernelSignature(ctx.basis, o.wks);
    t_desc = Seconds(t);
  } catch (...) {
    main_error = std::current_exception();
  }
  if (worker.joinable())
    worker.join();
  else
    side();
  if (main_error) std::rethrow_exception(main_error);
  if (side_error) std::rethrow_exception(side_error);
  clock.Add("basis", t_basis);
  clock.Add("hks_wks", t_desc);
  clock.Add("agd", t_agd);
  clock.Add("heat_factorization", t_heat);
  clock.Add("sdf", t_sdf);
  ctx.max_geodesic_distance = ctx.agd.max_geodesic_distance;
  if (!(ctx.max_geodesic_distance > 0)) throw Error("mesh", "has no extent");
  return ctx;
}

FunctionalMapProblem BuildSymmetryProblem(const PreparedShape& ctx,
                                          const std::vector<RegionPair>& regions,
                                          const DetectOptions& o) {
  return MakeProblem(ctx, o, DescriptorColumns(ctx),
                     RegionalConstraints(ctx.basis, regions, o.num_strips),
                     OrientationOperators(ctx, o));
}

SymmetryResult DetectSymmetry(const Mesh& mesh, const DetectOptions& o) {
  const auto t = Clock::now();
  PreparedShape shape = PrepareShape(mesh, o);
  SymmetryResult r = DetectSymmetry(shape, o);
  r.timings.insert(r.timings.begin(), shape.timings.begin(), shape.timings.end());
  for (auto& s : r.timings)
    if (s.name == "total") s.seconds = Seconds(t);
  return r;
}

namespace {

// What every run of Algorithm 1 on a shape shares, independent of the pairs
// options, so the retry of DetectSymmetry reuses it: the Eq. 6 terms of every
// hypothesis (HKS/WKS columns, orientation operators), step 1.1 and what step 1.2
// reads (the heat-method distances from the invariant set's points and the
// descriptors at them).
struct SharedWork {
  ConstraintColumns descriptors;
  std::vector<Eigen::MatrixXd> orientation;
  InvariantSet set;          // cleaned numbering
  Eigen::MatrixXd fields;    // #V x n: distance from each point of set.points
  Eigen::MatrixXd G;         // n x n, symmetrised, / D
  Eigen::VectorXd agd;       // n
  Eigen::MatrixXd hks, wks;  // n x 10, n x 100
  double term_seconds = 0;   // descriptors and orientation
  double set_seconds = 0;    // ExtractInvariantSet
  double field_seconds = 0;  // the distance fields and descriptor rows (part of step 1.2)
};

SharedWork ComputeSharedWork(const PreparedShape& ctx, const DetectOptions& o) {
  SharedWork sw;
  const double D = ctx.max_geodesic_distance;
  auto t = Clock::now();
  sw.descriptors = DescriptorColumns(ctx);
  sw.orientation = OrientationOperators(ctx, o);
  sw.term_seconds = Seconds(t);
  t = Clock::now();
  sw.set = ExtractInvariantSet(ctx.V, ctx.F, ctx.agd.agd, D, o.invariant_set);
  sw.set_seconds = Seconds(t);
  const auto t_fields = Clock::now();
  const std::vector<int>& pts = sw.set.points;
  const int np = static_cast<int>(pts.size());
  sw.fields = ctx.heat->DistanceMatrix(pts);
  sw.G.resize(np, np);
  for (int i = 0; i < np; ++i)
    for (int j = 0; j < np; ++j)
      sw.G(i, j) = 0.5 * (sw.fields(pts[j], i) + sw.fields(pts[i], j)) / D;
  sw.agd.resize(np);
  sw.hks.resize(np, ctx.hks.cols());
  sw.wks.resize(np, ctx.wks.cols());
  for (int i = 0; i < np; ++i) {
    sw.agd(i) = ctx.agd.agd(pts[i]);
    sw.hks.row(i) = ctx.hks.row(pts[i]);
    sw.wks.row(i) = ctx.wks.row(pts[i]);
  }
  sw.field_seconds = Seconds(t_fields);
  return sw;
}

// Algorithm 1 once from step 1.2, with the options as given (DetectSymmetry adds
// the retry).
SymmetryResult DetectOnce(const PreparedShape& ctx, const DetectOptions& o, const SharedWork& sw) {
  SymmetryResult result;
  StageClock clock(&result.timings, &o.progress);
  const auto t_total = Clock::now();
  const int n = static_cast<int>(ctx.V.rows());
  const HeatGeodesics* heat = ctx.heat.get();
  const CleanedMesh& cleaned = ctx.cleaned;
  result.repairs = cleaned.repairs;
  result.num_vertices = n;
  result.num_faces = static_cast<int>(ctx.F.rows());
  const double D = ctx.max_geodesic_distance;
  result.max_geodesic_distance = D / ctx.scale;
  const int k = ctx.basis.k();
  SolverOptions solver = o.solver;
  solver.basis = &ctx.basis;
  // The shared terms and step 1.1 were computed once by the caller.
  const ConstraintColumns& descriptors = sw.descriptors;
  const std::vector<Eigen::MatrixXd>& orientation = sw.orientation;
  clock.Add("shared_terms", sw.term_seconds);
  // --- 1.1 ExtractInvariantSet.
  clock.Add("extract_invariant_set", sw.set_seconds);
  InvariantSet vset = sw.set;

  // --- 1.2 EstablishPairs.
  const std::vector<int>& pts = sw.set.points;
  const Eigen::MatrixXd& dpts = sw.fields;  // #V x np
  const Eigen::MatrixXd& G = sw.G;
  const auto t_pairs = Clock::now();
  SymmetricPairs P1 = EstablishPairs(pts, G, sw.agd, sw.hks, sw.wks, o.pairs);
  clock.Add("establish_pairs", sw.field_seconds + Seconds(t_pairs));

  // --- hypotheses: the paper's union first, then the best other involutions.
  std::vector<std::vector<int>> involutions;
  if (!P1.pairs.empty()) involutions.push_back(P1.involution);
  for (const auto& s : P1.best_involutions) {
    if (static_cast<int>(involutions.size()) >= std::max(1, o.num_hypotheses)) break;
    if (std::find(involutions.begin(), involutions.end(), s.image) == involutions.end())
      involutions.push_back(s.image);
  }
  if (o.num_hypotheses <= 1 && involutions.size() > 1) involutions.resize(1);

  // --- 1.3 BuildConstraints and 1.4 OptimizeMap per hypothesis.
  result.eps_sdf = SdfThreshold(ctx.sdf, o.sdf_threshold);
  auto column_of = [&](int v) {
    const int i = static_cast<int>(std::find(pts.begin(), pts.end(), v) - pts.begin());
    return Eigen::VectorXd(dpts.col(i));
  };
  std::vector<Hypothesis> hyps;
  for (const auto& inv : involutions) {
    Hypothesis h;
    InvolutionPairs(pts, inv, G, P1.thresholds.max_distortion, P1.wks_difference, o.pairs, &h.pairs,
                    &h.stationary);
    if (static_cast<int>(h.pairs.size()) < o.min_pairs) continue;
    for (const auto& [a, b] : h.pairs)
      h.regions.push_back(
          GrowRegionPair(a, b, column_of(a), column_of(b), ctx.sdf, result.eps_sdf, D, o.regions));
    for (int v : h.stationary) {
      const Eigen::VectorXd d = column_of(v);
      h.regions.push_back(GrowRegionPair(v, v, d, d, ctx.sdf, result.eps_sdf, D, o.regions));
    }
    h.region_columns = RegionalConstraints(ctx.basis, h.regions, o.num_strips);
    hyps.push_back(std::move(h));
  }
  clock.End("build_constraints");

  const std::vector<int>& S = ctx.agd.sources;
  // Several hypotheses: each is solved on the leading block of the basis
  // (cheap) and scored by the distortion of the map it induces on the AGD
  // sources; the winner alone is solved at full size.
  if (hyps.size() > 1) {
    const int kh = std::min(k, std::max(2, o.hypothesis_k));
    for (auto& h : hyps) {
      auto problem = std::make_shared<const FunctionalMapProblem>(
          MakeProblem(ctx, o, descriptors, h.region_columns, orientation).Truncated(kh));
      SolverResult r = OptimizeMap(*problem, solver);
      const Eigen::MatrixXd C = r.C;
      result.solves.push_back({"hypothesis_" + std::to_string(result.solves.size()),
                               std::move(problem), Eigen::MatrixXd(), std::move(r)});
      h.score = SourceDistortion(ctx.agd, MapSources(C, ctx.basis.eigenvectors, S), D);
      result.hypothesis_scores.push_back(h.score);
    }
    clock.End("score_hypotheses");
  }
  if (!hyps.empty()) {
    auto best = std::min_element(
        hyps.begin(), hyps.end(),
        [](const Hypothesis& a, const Hypothesis& b) { return a.score < b.score; });
    result.hypothesis = static_cast<int>(best - hyps.begin());
    std::iter_swap(hyps.begin(), best);
    hyps.resize(1);
    auto problem = std::make_shared<const FunctionalMapProblem>(
        MakeProblem(ctx, o, descriptors, hyps[0].region_columns, orientation));
    SolverResult r1 = OptimizeMap(*problem, solver);
    hyps[0].C1 = r1.C;
    result.solves.push_back({"c1", std::move(problem), Eigen::MatrixXd(), std::move(r1)});
    clock.End("optimize_c1");
  }

  Eigen::MatrixXd C2;
  std::vector<RegionPair> reliable;
  if (!hyps.empty()) {
    result.path = "pairs";
    Hypothesis& h = hyps[0];
    reliable = h.regions;
    result.C1 = h.C1;
    P1.pairs = h.pairs;
    P1.stationary = h.stationary;

    // --- 1.5 SelectElectors, 2.1 ElectorsVoting, 2.2-2.3 C2.
    ConstraintColumns voted_columns;
    if (o.use_voting) {
      result.electors = SelectElectors(h.C1, ctx.basis, h.regions, o.electors);
      clock.End("select_electors");
      std::vector<bool> excluded(n, false);
      for (const auto& r : h.regions) {
        for (int v : r.source.vertices) excluded[v] = true;
        for (int v : r.target.vertices) excluded[v] = true;
      }
      const std::vector<int> cand =
          VotingCandidates(ctx.V, ctx.F, ctx.wks, excluded, D, o.candidates);
      const Eigen::MatrixXd dc = heat->DistanceMatrix(cand);
      std::vector<Eigen::VectorXd> fields(cand.size());
      for (size_t i = 0; i < cand.size(); ++i) fields[i] = dc.col(static_cast<Eigen::Index>(i));
      result.voted_pairs = ElectorsVoting(
          cand, [&](int i) -> const Eigen::VectorXd& { return fields[i]; }, result.electors,
          ctx.wks, D, o.voting);
      std::vector<RegionPair> voted;
      auto field_of = [&](int v) -> const Eigen::VectorXd& {
        return fields[std::find(cand.begin(), cand.end(), v) - cand.begin()];
      };
      for (const auto& p : result.voted_pairs)
        voted.push_back(FixedRegionPair(p.source, p.target, field_of(p.source), field_of(p.target),
                                        o.voted_disk_radius * D));
      voted_columns = RegionalConstraints(ctx.basis, voted, o.voted_disk_strips);
      clock.End("electors_voting");
    }
    FunctionalMapProblem problem = MakeProblem(ctx, o, descriptors, h.region_columns, orientation);
    if (voted_columns.size() > 0)
      problem.AddRegionTerm("voted_regions", voted_columns.A, voted_columns.B,
                            o.voted_region_weight);
    SolverResult r2 = OptimizeMap(problem, solver, h.C1);
    C2 = r2.C;
    result.objective = r2.objective;
    result.orthogonality_error = r2.orthogonality_error;
    result.solves.push_back({"c2", std::make_shared<const FunctionalMapProblem>(std::move(problem)),
                             h.C1, std::move(r2)});
    clock.End("optimize_c2");
  } else if (o.use_fallback) {
    // --- fallback: no symmetric pair in the invariant set.
    result.path = "fallback";
    double score = 0;
    const Eigen::MatrixXd C0 = SignPatternStart(ctx, 8, 20, &score);
    result.hypothesis_scores.push_back(score);
    if (C0.size() == 0) throw Error("mesh", "no non-trivial symmetry candidate found");
    SampledZoomOutOptions zo;
    zo.step = o.zoomout_step;
    zo.num_samples = o.zoomout_samples;
    zo.num_threads = o.num_threads;
    C2 = SampledZoomOut(C0, ctx.basis,
                        std::min(k, std::max(o.zoomout_start_k, static_cast<int>(C0.rows()))), zo);
    result.C1 = C2;
    clock.End("fallback_start");
  } else {
    throw Error("mesh", "the invariant set holds no symmetric pair and the fallback is disabled");
  }

  // --- refine: ZoomOut from the leading block of C2 up to k.
  if (o.refine_zoomout && o.zoomout_start_k < k) {
    SampledZoomOutOptions zo;
    zo.step = o.zoomout_step;
    zo.num_samples = o.zoomout_samples;
    zo.num_threads = o.num_threads;
    const int k0 = std::min<int>(o.zoomout_start_k, static_cast<int>(C2.rows()));
    C2 = SampledZoomOut(C2.topLeftCorner(k0, k0), ctx.basis, k, zo);
    clock.End("zoomout");
  }
  result.C2 = C2;

  // --- 3.1 ConvertMap.
  ConvertMapOptions co;
  co.restrict_to_parts = o.restrict_to_parts;
  co.num_threads = o.num_threads;
  std::vector<int> T = ConvertMap(C2, ctx.basis, ctx.F, reliable, co);
  clock.End("convert_map");

  // --- verify.
  std::vector<int> imageS(S.size());
  for (size_t i = 0; i < S.size(); ++i) imageS[i] = T[S[i]];
  result.distortion = SourceDistortion(ctx.agd, imageS, D);
  // Both measures in units of the benchmark's eps = sqrt(area / (20 pi)) (V has unit
  // area): a correct vertex map is noisy at that scale (on TOSCA wolf2 and dog5,
  // maps with 99.5-100% of the benchmark points right, T(T(v)) is within eps of v
  // for 96-97% of v, and the source distortion is 0.33-0.39 eps), while a map that
  // swaps a limb wrongly is off by a limb's length, many eps.
  const double eps = 1.0 / std::sqrt(20.0 * M_PI);
  result.involution_rate = InvolutionRate(ctx.V, ctx.F, T, eps);
  const double distortion_eps = result.distortion * D / eps;
  const double dist_conf = std::clamp(1.0 - (distortion_eps - 0.5) / 1.0, 0.0, 1.0);
  // A reflection reverses orientation: of the faces T maps onto faces, it maps
  // (a, b, c) onto (c, b, a). A half-turn (a table's other symmetry) or a
  // near-identity map preserves it; both are isometric involutions, so the two
  // measures above cannot see them.
  result.orientation_reversal = OrientationReversal(ctx.F, T);
  const double orient_conf = std::clamp((result.orientation_reversal - 0.5) / 0.4, 0.0, 1.0);
  result.confidence = dist_conf * result.involution_rate * orient_conf;
  result.reliable = result.confidence >= 0.5;
  result.regions = reliable;
  clock.End("verify");

  // --- back to the input numbering.
  const int n_in = ctx.input_vertices;
  result.vertex_map.resize(n_in);
  std::vector<bool> body(static_cast<size_t>(n_in));
  bool any_dropped = false;
  for (int v = 0; v < n_in; ++v) {
    const int c = cleaned.old_to_new[v];
    body[static_cast<size_t>(v)] = c >= 0;
    any_dropped = any_dropped || c < 0;
    result.vertex_map[v] = c < 0 ? v : cleaned.new_to_old[T[c]];
  }
  if (o.separate_parts.enabled && any_dropped && ctx.input_V.rows() == n_in) {
    // eps of the body in input units (V has unit area, V = (V_in - c) * scale).
    const double eps_in = 1.0 / (std::sqrt(20.0 * M_PI) * ctx.scale);
    // A split non-manifold vertex maps through its first copy; its other copies'
    // images are the same input vertex, so the body map stays in the body.
    SeparatePartsResult sp =
        MapSeparateParts(ctx.input_V, result.vertex_map, body, eps_in, o.separate_parts);
    result.vertex_map = std::move(sp.map);
    result.separate_vertices = sp.vertices;
    result.separate_clusters = sp.clusters;
    clock.End("separate_parts");
  }
  auto to_input = [&](int v) { return cleaned.new_to_old[v]; };
  vset.points.clear();
  for (int v : pts) vset.points.push_back(to_input(v));
  for (int& v : vset.samples) v = to_input(v);
  for (auto& path : vset.paths)
    for (int& v : path) v = to_input(v);
  result.invariant_set = std::move(vset);
  for (auto& [a, b] : P1.pairs) a = to_input(a), b = to_input(b);
  for (int& v : P1.stationary) v = to_input(v);
  result.pairs = std::move(P1);
  for (auto& g : result.electors) {
    g.source = to_input(g.source);
    g.target = to_input(g.target);
    for (auto& [a, b] : g.electors) a = to_input(a), b = to_input(b);
  }
  for (auto& p : result.voted_pairs) p.source = to_input(p.source), p.target = to_input(p.target);
  result.timings.push_back({"total", Seconds(t_total)});
  return result;
}

}  // namespace

SymmetryResult DetectSymmetry(const PreparedShape& ctx, const DetectOptions& o) {
  CheckDetectOptions(o);
  const auto t_total = Clock::now();
  const SharedWork sw = ComputeSharedWork(ctx, o);
  SymmetryResult first = DetectOnce(ctx, o, sw);
  if (!o.retry_unreliable || first.reliable || first.path != "pairs" ||
      o.pairs.selection != PairSelection::kLargestInvolution)
    return first;
  // The map failed its own check. The usual cause is a D_iso bound that rejected the
  // full reflection of a deformed pose (docs/pipeline.md, "Where it fails"): run
  // again from step 1.2 with the bound relaxed and keep the more confident map.
  DetectOptions relaxed = o;
  relaxed.pairs.max_mean_distortion *= o.retry_distortion_factor;
  relaxed.progress = nullptr;
  const auto t_retry = Clock::now();
  SymmetryResult second = DetectOnce(ctx, relaxed, sw);
  const double retry_seconds = Seconds(t_retry);
  if (o.progress) o.progress("retry", retry_seconds);
  const bool keep_second = second.confidence > first.confidence;
  SymmetryResult kept = keep_second ? std::move(second) : std::move(first);
  if (keep_second) kept.timings = first.timings;
  kept.timings.erase(std::remove_if(kept.timings.begin(), kept.timings.end(),
                                    [](const StageTime& t) { return t.name == "total"; }),
                     kept.timings.end());
  kept.timings.push_back({"retry", retry_seconds});
  kept.timings.push_back({"total", Seconds(t_total)});
  kept.retried = true;
  kept.retry_kept = keep_second;
  return kept;
}

}  // namespace pcofm
