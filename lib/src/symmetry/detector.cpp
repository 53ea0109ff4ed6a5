#include "pcofm/symmetry/detector.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>

#include "fmap/map_conversion.h"
#include "pcofm/error.h"
#include "pcofm/fmap/convert_map.h"
#include "pcofm/fmap/pointwise_map.h"
#include "pcofm/fmap/solvers.h"
#include "pcofm/fmap/zoomout.h"
#include "pcofm/geometry/geodesics.h"
#include "pcofm/geometry/orientation.h"
#include "pcofm/parallel.h"
#include "pcofm/symmetry/options.h"

namespace pcofm {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

// T on the AGD sources only (|S| queries), by brute force: a kd-tree's principal axes
// and build over all #V points cost more than the |S| x #V products (all the methods
// are exact: the same answer).
std::vector<int> MapSources(const Eigen::MatrixXd& C, const Eigen::MatrixXd& phi,
                            const std::vector<int>& sources, int num_threads) {
  const int k = static_cast<int>(C.rows());
  Eigen::MatrixXd q(static_cast<Eigen::Index>(sources.size()), k);
  for (size_t i = 0; i < sources.size(); ++i)
    q.row(static_cast<Eigen::Index>(i)) = phi.row(sources[i]).leftCols(k) * C.transpose();
  PointwiseMapOptions search;
  search.method = NearestNeighborMethod::kBruteForce;
  search.num_threads = num_threads;
  return NearestRows(phi.leftCols(k), q, search);
}

SampledZoomOutOptions ZoomOutOptionsOf(const DetectOptions& o) {
  SampledZoomOutOptions zo;
  zo.step = o.zoomout_step;
  zo.symmetric = o.zoomout_symmetric;
  zo.num_samples = o.zoomout_samples;
  zo.num_threads = o.num_threads;
  return zo;
}

}  // namespace

namespace internal {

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
  for (const Eigen::MatrixXd& block :
       OrientationOperators(ctx.V, ctx.F, fs, ctx.basis, ko, true, o.num_threads)) {
    Eigen::MatrixXd O = Eigen::MatrixXd::Zero(k, k);
    O.topLeftCorner(ko, ko) = block;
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

// Eq. 6 with every built-in term; `regions` and `voted` may be empty.
FunctionalMapProblem SymmetryProblem(const PreparedShape& ctx, const DetectOptions& o,
                                     const ConstraintColumns& descriptors,
                                     const ConstraintColumns& regions,
                                     const std::vector<Eigen::MatrixXd>& orientation,
                                     const ConstraintColumns* voted) {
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
  if (voted != nullptr && voted->size() > 0)
    problem.AddRegionTerm("voted_regions", voted->A, voted->B, o.voted_region_weight);
  return problem;
}

}  // namespace internal

// What every stage shares, independent of the options of steps 1.2 on.
struct SymmetryDetector::Shared {
  ConstraintColumns descriptors;
  std::vector<Eigen::MatrixXd> orientation;
  InvariantSet set;          // 1.1
  Eigen::MatrixXd fields;    // #V x n: heat-method distance from each point of set.points
  Eigen::MatrixXd G;         // n x n, symmetrised, / D
  Eigen::VectorXd agd;       // n
  Eigen::MatrixXd hks, wks;  // n x 10, n x 100
  double eps_sdf = 0;
  SharedTimes times;
  // ElectorsVoting's distance fields, kept for the next call: the candidates of step
  // 2.1 depend only on the vertices the hypothesis' disks cover, so the competing
  // hypotheses usually ask for the same list. Reused only for exactly that list (the
  // fields are then the very values DistanceMatrix returned for it).
  struct VotingFields {
    std::vector<int> candidates;
    std::vector<Eigen::VectorXd> fields;
  };
  // Both read and replaced with std::atomic_load / std::atomic_store.
  mutable std::shared_ptr<const VotingFields> voting_fields;
  // ConvertMap's search structures (fmap/map_conversion.h), the last built at the
  // basis's size ([0], ZoomOut's maps) and at any smaller size ([1], an unrefined C2).
  mutable std::shared_ptr<const internal::MapConversion> conversion[2];
};

SymmetryDetector::SymmetryDetector(const PreparedShape* shape, DetectOptions options,
                                   std::shared_ptr<const Shared> shared)
    : shape_(shape), options_(std::move(options)), shared_(std::move(shared)) {}

SymmetryDetector::SymmetryDetector(const PreparedShape& ctx, const DetectOptions& o)
    : shape_(&ctx), options_(o) {
  CheckDetectOptions(o);
  options_.solver.basis = &ctx.basis;
  auto sw = std::make_shared<Shared>();
  const double D = ctx.max_geodesic_distance;
  auto t = Clock::now();
  sw->descriptors = internal::DescriptorColumns(ctx);
  sw->orientation = internal::OrientationOperators(ctx, o);
  sw->times.terms = Seconds(t);
  t = Clock::now();
  sw->set = pcofm::ExtractInvariantSet(ctx.V, ctx.F, ctx.agd.agd, D, o.invariant_set);
  sw->times.invariant_set = Seconds(t);
  t = Clock::now();
  const std::vector<int>& pts = sw->set.points;
  const int np = static_cast<int>(pts.size());
  sw->fields = ctx.heat->DistanceMatrix(pts);
  sw->G.resize(np, np);
  for (int i = 0; i < np; ++i)
    for (int j = 0; j < np; ++j)
      sw->G(i, j) = 0.5 * (sw->fields(pts[j], i) + sw->fields(pts[i], j)) / D;
  sw->agd.resize(np);
  sw->hks.resize(np, ctx.hks.cols());
  sw->wks.resize(np, ctx.wks.cols());
  for (int i = 0; i < np; ++i) {
    sw->agd(i) = ctx.agd.agd(pts[i]);
    sw->hks.row(i) = ctx.hks.row(pts[i]);
    sw->wks.row(i) = ctx.wks.row(pts[i]);
  }
  sw->times.fields = Seconds(t);
  t = Clock::now();
  sw->eps_sdf = SdfThreshold(ctx.sdf, o.sdf_threshold);
  sw->times.terms += Seconds(t);
  shared_ = std::move(sw);
}

SymmetryDetector SymmetryDetector::WithOptions(const DetectOptions& options) const {
  CheckDetectOptions(options);
  DetectOptions o = options;
  o.invariant_set = options_.invariant_set;
  o.orientation_weight = options_.orientation_weight;
  o.orientation_k = options_.orientation_k;
  o.sdf_threshold = options_.sdf_threshold;
  o.solver.basis = &shape_->basis;
  return SymmetryDetector(shape_, std::move(o), shared_);
}

const InvariantSet& SymmetryDetector::invariant_set() const { return shared_->set; }
const SymmetryDetector::SharedTimes& SymmetryDetector::shared_times() const {
  return shared_->times;
}
double SymmetryDetector::eps_sdf() const { return shared_->eps_sdf; }

SymmetricPairs SymmetryDetector::EstablishPairs() const {
  const Shared& sw = *shared_;
  return pcofm::EstablishPairs(sw.set.points, sw.G, sw.agd, sw.hks, sw.wks, options_.pairs);
}

SymmetricPairs SymmetryDetector::PairsOf(const SymmetricPairs& P1,
                                         const std::vector<int>& involution) const {
  return PairsOfInvolution(shared_->set.points, involution, shared_->G,
                           P1.thresholds.max_distortion, P1.wks_difference, options_.pairs,
                           P1.hks_difference);
}

std::vector<std::vector<int>> SymmetryDetector::CandidateInvolutions(
    const SymmetricPairs& P1) const {
  std::vector<std::vector<int>> involutions;
  if (!P1.pairs.empty()) involutions.push_back(P1.involution);
  const size_t wanted = static_cast<size_t>(std::max(1, options_.num_hypotheses));
  for (const auto& s : P1.best_involutions) {
    if (involutions.size() >= wanted) break;
    if (std::find(involutions.begin(), involutions.end(), s.image) == involutions.end())
      involutions.push_back(s.image);
  }
  return involutions;
}

InitialConstraints SymmetryDetector::BuildConstraints(const SymmetricPairs& P) const {
  const PreparedShape& ctx = *shape_;
  const DetectOptions& o = options_;
  const int n = static_cast<int>(ctx.V.rows());
  const double D = ctx.max_geodesic_distance;
  const std::vector<int>& pts = shared_->set.points;
  // The distance field of every vertex a disk grows around: the invariant set's are
  // shared; a caller's pairs may name other vertices, whose fields are computed here.
  std::vector<int> missing;
  auto need = [&](int v) {
    if (v < 0 || v >= n)
      throw Error("pairs", "vertex " + std::to_string(v) + " is outside the shape's " +
                               std::to_string(n) + " vertices");
    if (std::find(pts.begin(), pts.end(), v) == pts.end() &&
        std::find(missing.begin(), missing.end(), v) == missing.end())
      missing.push_back(v);
  };
  for (const auto& [a, b] : P.pairs) need(a), need(b);
  for (int v : P.stationary) need(v);
  const Eigen::MatrixXd extra =
      missing.empty() ? Eigen::MatrixXd() : ctx.heat->DistanceMatrix(missing);
  auto field = [&](int v) {
    const auto it = std::find(pts.begin(), pts.end(), v);
    if (it != pts.end()) return Eigen::VectorXd(shared_->fields.col(it - pts.begin()));
    return Eigen::VectorXd(
        extra.col(std::find(missing.begin(), missing.end(), v) - missing.begin()));
  };
  InitialConstraints c;
  c.pairs = P.pairs;
  c.stationary = P.stationary;
  const double eps_sdf = shared_->eps_sdf;
  RegionGrowingOptions growing = o.regions;
  if (!ctx.sdf_defined) growing.use_sdf = false;  // no thickness to stop at
  for (const auto& [a, b] : c.pairs)
    c.regions.push_back(GrowRegionPair(a, b, field(a), field(b), ctx.sdf, eps_sdf, D, growing));
  for (int v : c.stationary) {
    const Eigen::VectorXd d = field(v);
    c.regions.push_back(GrowRegionPair(v, v, d, d, ctx.sdf, eps_sdf, D, growing));
  }
  c.columns = RegionalConstraints(ctx.basis, c.regions, o.num_strips);
  return c;
}

FunctionalMapProblem SymmetryDetector::MakeProblem(const InitialConstraints& c,
                                                   const VotedConstraints* voted) const {
  return internal::SymmetryProblem(*shape_, options_, shared_->descriptors, c.columns,
                                   shared_->orientation, voted ? &voted->columns : nullptr);
}

namespace {
// C1 and C2's problem: Eq. 6, on the leading solve_k block when that is smaller.
FunctionalMapProblem SolveProblem(FunctionalMapProblem p, const DetectOptions& o) {
  if (o.solve_k > 0 && o.solve_k < p.k()) return p.Truncated(std::max(2, o.solve_k));
  return p;
}
}  // namespace

SolveRecord SymmetryDetector::OptimizeC1(const InitialConstraints& c) const {
  SolveRecord record;
  record.name = "c1";
  record.problem =
      std::make_shared<const FunctionalMapProblem>(SolveProblem(MakeProblem(c), options_));
  record.result = OptimizeMap(*record.problem, options_.solver);
  return record;
}

double SymmetryDetector::ScoreHypothesis(const InitialConstraints& c, SolveRecord* record) const {
  const PreparedShape& ctx = *shape_;
  const int kh = std::min(ctx.basis.k(), std::max(2, options_.hypothesis_k));
  SolveRecord r;
  r.name = "hypothesis";
  r.problem = std::make_shared<const FunctionalMapProblem>(MakeProblem(c).Truncated(kh));
  r.result = OptimizeMap(*r.problem, options_.solver);
  const double score = SourceDistortion(
      ctx.agd,
      MapSources(r.result.C, ctx.basis.eigenvectors, ctx.agd.sources, options_.num_threads),
      ctx.max_geodesic_distance);
  if (record) *record = std::move(r);
  return score;
}

std::vector<ElectorGroup> SymmetryDetector::SelectElectors(const Eigen::MatrixXd& C1,
                                                           const InitialConstraints& c) const {
  return pcofm::SelectElectors(C1, shape_->basis, c.regions, options_.electors);
}

VotedConstraints SymmetryDetector::ElectorsVoting(const std::vector<ElectorGroup>& electors,
                                                  const InitialConstraints& c) const {
  const PreparedShape& ctx = *shape_;
  const DetectOptions& o = options_;
  const double D = ctx.max_geodesic_distance;
  std::vector<bool> excluded(static_cast<size_t>(ctx.V.rows()), false);
  for (const auto& r : c.regions) {
    for (int v : r.source.vertices) excluded[v] = true;
    for (int v : r.target.vertices) excluded[v] = true;
  }
  const std::vector<int> cand = VotingCandidates(ctx.V, ctx.F, ctx.wks, excluded, D, o.candidates);
  std::shared_ptr<const Shared::VotingFields> kept = std::atomic_load(&shared_->voting_fields);
  if (kept == nullptr || kept->candidates != cand) {
    auto computed = std::make_shared<Shared::VotingFields>();
    computed->candidates = cand;
    {
      const Eigen::MatrixXd dc = ctx.heat->DistanceMatrix(cand);
      computed->fields.resize(cand.size());
      for (size_t i = 0; i < cand.size(); ++i)
        computed->fields[i] = dc.col(static_cast<Eigen::Index>(i));
    }
    kept = std::move(computed);
    std::atomic_store(&shared_->voting_fields, kept);
  }
  const std::vector<Eigen::VectorXd>& fields = kept->fields;
  VotedConstraints voted;
  voted.pairs = pcofm::ElectorsVoting(
      cand, [&](int i) -> const Eigen::VectorXd& { return fields[i]; }, electors, ctx.wks, D,
      o.voting);
  auto field_of = [&](int v) -> const Eigen::VectorXd& {
    return fields[std::find(cand.begin(), cand.end(), v) - cand.begin()];
  };
  std::vector<RegionPair> disks;
  for (const auto& p : voted.pairs)
    disks.push_back(FixedRegionPair(p.source, p.target, field_of(p.source), field_of(p.target),
                                    o.voted_disk_radius * D));
  voted.columns = RegionalConstraints(ctx.basis, disks, o.voted_disk_strips);
  return voted;
}

SolveRecord SymmetryDetector::OptimizeC2(const InitialConstraints& c, const VotedConstraints& voted,
                                         const Eigen::MatrixXd& C1) const {
  SolveRecord record;
  record.name = "c2";
  record.problem =
      std::make_shared<const FunctionalMapProblem>(SolveProblem(MakeProblem(c, &voted), options_));
  const int ks = record.problem->k();
  record.start = C1.rows() > ks ? Eigen::MatrixXd(C1.topLeftCorner(ks, ks)) : C1;
  record.result = OptimizeMap(*record.problem, options_.solver, record.start);
  return record;
}

// The sign pattern s of the first m non-constant eigenfunctions (C0 = diag(1, s))
// whose induced map, refined by a small ZoomOut on the AGD sources, is the least
// distorted non-trivial involution; then SampledZoomOut to basis.k.
Eigen::MatrixXd SymmetryDetector::FallbackStart(double* best_score) const {
  std::vector<double> scores;
  std::vector<Eigen::MatrixXd> starts = FallbackStarts(1, &scores);
  *best_score = scores.empty() ? std::numeric_limits<double>::infinity() : scores[0];
  return starts.empty() ? Eigen::MatrixXd() : std::move(starts[0]);
}

std::vector<Eigen::MatrixXd> SymmetryDetector::FallbackStarts(int count,
                                                              std::vector<double>* scores) const {
  if (scores != nullptr) scores->clear();
  if (count < 1) return {};
  const PreparedShape& ctx = *shape_;
  const int m_patterns = 8, k_end = 20;
  const std::vector<int>& S = ctx.agd.sources;
  const int ns = static_cast<int>(S.size());
  const int kmax = std::min({k_end, ctx.basis.k(), ns});
  Eigen::MatrixXd phiS(ns, kmax);
  for (int i = 0; i < ns; ++i) phiS.row(i) = ctx.basis.eigenvectors.row(S[i]).leftCols(kmax);
  const int m = std::min(m_patterns, kmax - 1);
  struct Candidate {
    double score;
    int pattern;
    Eigen::MatrixXd C;
  };
  // Every pattern is scored on its own (in parallel; each result depends only on its
  // pattern), then the `count` lowest scores are kept, by (score, pattern).
  const int patterns = (1 << m) - 1;  // pattern p + 1: bit j flips eigenfunction j + 1
  std::vector<double> score(static_cast<size_t>(patterns), std::numeric_limits<double>::infinity());
  std::vector<Eigen::MatrixXd> maps(static_cast<size_t>(patterns));
  ParallelFor(
      patterns,
      [&](int p) {
        const int pattern = p + 1;
        Eigen::MatrixXd C = Eigen::MatrixXd::Identity(m + 1, m + 1);
        for (int j = 0; j < m; ++j)
          if (pattern & (1 << j)) C(j + 1, j + 1) = -1;
        if (kmax > m + 1) {
          // One ICP step at size m + 1, then ZoomOut to kmax - 1 on the sources.
          // Brute force: for 150 points in <= 20 dimensions it is cheaper than a
          // kd-tree's principal axes and build at each of the 12 searches (all exact).
          ZoomOutLoopOptions lo;
          lo.iterations_at_start = 1;
          lo.orthogonal = true;
          lo.search.method = NearestNeighborMethod::kBruteForce;
          lo.search.num_threads = 1;
          C = ZoomOutOnSample(C, phiS, Eigen::VectorXd(), kmax - 1, lo).C;
        }
        PointwiseMapOptions search;
        search.method = NearestNeighborMethod::kBruteForce;
        search.num_threads = 1;
        const std::vector<int> image = NearestRows(  // indices into S
            phiS.leftCols(C.rows()), phiS.leftCols(C.rows()) * C.transpose(), search);
        std::vector<int> verts(ns);
        for (int i = 0; i < ns; ++i) verts[i] = S[image[i]];
        if (SourceDisplacement(ctx.agd, verts, ctx.max_geodesic_distance) < 0.05)
          return;  // ~ the identity
        score[p] = SourceDistortion(ctx.agd, verts, ctx.max_geodesic_distance);
        maps[p] = std::move(C);
      },
      options_.num_threads);
  std::vector<Candidate> best;
  for (int p = 0; p < patterns; ++p) {
    if (!(score[p] < std::numeric_limits<double>::infinity())) continue;
    if (static_cast<int>(best.size()) == count && !(score[p] < best.back().score)) continue;
    auto at = std::upper_bound(best.begin(), best.end(), score[p],
                               [](double s, const Candidate& c) { return s < c.score; });
    best.insert(at, Candidate{score[p], p + 1, std::move(maps[p])});
    if (static_cast<int>(best.size()) > count) best.pop_back();
  }
  const int k = ctx.basis.k();
  std::vector<Eigen::MatrixXd> out;
  if (scores != nullptr) scores->clear();
  for (const Candidate& c : best) {
    out.push_back(SampledZoomOut(
        c.C, ctx.basis,
        std::min(k, std::max(options_.zoomout_start_k, static_cast<int>(c.C.rows()))),
        ZoomOutOptionsOf(options_)));
    if (scores != nullptr) scores->push_back(c.score);
  }
  return out;
}

Eigen::MatrixXd SymmetryDetector::RefineZoomOut(const Eigen::MatrixXd& C) const {
  const int k = shape_->basis.k();
  if (!options_.refine_zoomout || options_.zoomout_start_k >= k) return C;
  const int k0 = std::min<int>(options_.zoomout_start_k, static_cast<int>(C.rows()));
  return SampledZoomOut(C.topLeftCorner(k0, k0), shape_->basis, k, ZoomOutOptionsOf(options_));
}

std::shared_ptr<const internal::MapConversion> SymmetryDetector::Conversion(
    int k, const std::vector<RegionPair>& regions) const {
  std::shared_ptr<const internal::MapConversion>& slot =
      shared_->conversion[k == shape_->basis.k() ? 0 : 1];
  const std::shared_ptr<const internal::MapConversion> last = std::atomic_load(&slot);
  if (last != nullptr && last->k() == k &&
      last->restrict_to_parts() == options_.restrict_to_parts &&
      internal::SameSearchRegions(last->regions(), regions))
    return last;
  ConvertMapOptions co;
  co.restrict_to_parts = options_.restrict_to_parts;
  co.num_threads = options_.num_threads;
  auto search = last != nullptr && last->k() == k
                    ? last->search()
                    : internal::MakeSpectralSearch(shape_->basis, k, shape_->F, co);
  auto built = std::make_shared<const internal::MapConversion>(std::move(search), regions,
                                                               options_.restrict_to_parts);
  std::atomic_store(&slot, built);
  return built;
}

std::vector<int> SymmetryDetector::ConvertMap(const Eigen::MatrixXd& C,
                                              const std::vector<RegionPair>& regions) const {
  return Conversion(internal::SquareSize(C), regions)->Convert(C, {}, false);
}

MapVerification SymmetryDetector::Verify(const std::vector<int>& T) const {
  const PreparedShape& ctx = *shape_;
  if (static_cast<Eigen::Index>(T.size()) != ctx.V.rows())
    throw Error("map", "has " + std::to_string(T.size()) + " entries, the shape " +
                           std::to_string(ctx.V.rows()) + " vertices");
  return VerifyMap(ctx.V, ctx.F, ctx.agd, ctx.max_geodesic_distance, T, options_.min_confidence,
                   options_.verify_worst_sources);
}

SampledVerification SymmetryDetector::EstimateVerification(const Eigen::MatrixXd& C,
                                                           const std::vector<RegionPair>& regions,
                                                           int num_faces) const {
  const PreparedShape& ctx = *shape_;
  if (num_faces < 1) throw Error("num_faces", "must be at least 1");
  // Face f is drawn when a fixed 64-bit mix of f falls below the wanted fraction (no
  // aliasing with the order of the faces, the same sample on every platform).
  const double fraction = num_faces / std::max(1.0, static_cast<double>(ctx.F.rows()));
  const bool all = fraction >= 1.0;
  const auto threshold = all ? 0 : static_cast<uint64_t>(fraction * 18446744073709551616.0);
  std::vector<int> faces;
  for (Eigen::Index f = 0; f < ctx.F.rows(); ++f) {
    uint64_t z = static_cast<uint64_t>(f) + 0x9e3779b97f4a7c15ULL;  // splitmix64
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    z ^= z >> 31;
    if (all || z < threshold) faces.push_back(static_cast<int>(f));
  }
  const int k = internal::SquareSize(C);
  std::vector<char> wanted(static_cast<size_t>(ctx.V.rows()), 0);
  for (int v : SampleVertices(ctx.F, ctx.agd, faces)) wanted[static_cast<size_t>(v)] = 1;
  const std::vector<int> T = Conversion(k, regions)->Convert(C, std::move(wanted), true);
  return VerifyMapOnSample(ctx.V, ctx.F, ctx.agd, ctx.max_geodesic_distance, T, faces,
                           options_.min_confidence, options_.verify_worst_sources);
}

FunctionalMapProblem BuildSymmetryProblem(const PreparedShape& ctx,
                                          const std::vector<RegionPair>& regions,
                                          const DetectOptions& o) {
  return SolveProblem(
      internal::SymmetryProblem(ctx, o, internal::DescriptorColumns(ctx),
                                RegionalConstraints(ctx.basis, regions, o.num_strips),
                                internal::OrientationOperators(ctx, o), nullptr),
      o);
}

}  // namespace pcofm
