#include "pcofm/symmetry/pipeline.h"

#include <glog/logging.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <functional>
#include <limits>
#include <numeric>
#include <optional>
#include <tuple>
#include <unordered_map>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include "pcofm/error.h"
#include "pcofm/fmap/convert_map.h"
#include "pcofm/fmap/functional_map.h"
#include "pcofm/fmap/pointwise_map.h"
#include "pcofm/geometry/geodesics.h"
#include "pcofm/geometry/laplacian.h"
#include "pcofm/geometry/orientation.h"
#include "pcofm/parallel.h"
#include "pcofm/symmetry/detector.h"
#include "pcofm/symmetry/map_verification.h"
#include "pcofm/symmetry/options.h"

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

}  // namespace

PreparedShape::PreparedShape() = default;
PreparedShape::~PreparedShape() = default;
PreparedShape::PreparedShape(PreparedShape&&) noexcept = default;
PreparedShape& PreparedShape::operator=(PreparedShape&&) noexcept = default;

PreparedShape PrepareShape(const Mesh& mesh, const DetectOptions& o) {
  CheckDetectOptions(o);
  const ScopedThreads threads(o.num_threads);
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

  // --- basis + HKS/WKS as one task; AGD, the heat solver and SDF beside it. Each
  // task keeps its own error, so the basis's is reported first whatever the timing.
  struct Stage {
    const char* name;
    std::function<void()> run;
  };
  const std::vector<Stage> tasks[2] = {
      {{"basis", [&] { ctx.basis = ComputeEigenbasis(ctx.V, ctx.F, o.basis); }},
       {"hks_wks",
        [&] {
          ctx.hks = HeatKernelSignature(ctx.basis, o.hks);
          ctx.wks = WaveKernelSignature(ctx.basis, o.wks);
        }}},
      {{"agd", [&] { ctx.agd = AverageGeodesicDistance(ctx.V, ctx.F, o.agd); }},
       {"heat_factorization", [&] { ctx.heat = std::make_unique<HeatGeodesics>(ctx.V, ctx.F); }},
       {"sdf", [&] {
          SdfOptions sdf = o.sdf;
          sdf.zero_without_hits = true;  // a flat sheet: regions without the SDF bound
          ctx.sdf = ShapeDiameterFunction(ctx.V, ctx.F, sdf);
          ctx.sdf_defined = ctx.sdf.maxCoeff() > 0;
        }}}};
  std::vector<StageTime> times[2];
  std::exception_ptr errors[2];
  ParallelFor(
      2,
      [&](int task) {
        try {
          for (const Stage& stage : tasks[task]) {
            const auto t = Clock::now();
            stage.run();
            times[task].push_back({stage.name, Seconds(t)});
          }
        } catch (...) {
          errors[task] = std::current_exception();
        }
      },
      o.num_threads > 1 ? 2 : 1);
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
#if defined(__GLIBC__)
  // The tasks' temporaries are freed by now, but glibc keeps much of them in its
  // arenas (the dynamic mmap threshold sends blocks of several MB to the heap): hand
  // them back, or they count towards the peak of every later stage (michael0: peak
  // RSS 385 -> 350 MB; a few ms).
  malloc_trim(0);
#endif
  for (const auto& task_times : times)
    for (const StageTime& st : task_times) clock.Add(st.name, st.seconds);
  ctx.max_geodesic_distance = ctx.agd.max_geodesic_distance;
  if (!(ctx.max_geodesic_distance > 0)) throw Error("mesh", "has no extent");
  return ctx;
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

// A map below this is doubtful: the unrefined map competes with it, the retry runs
// (and, in DetectSymmetry, below compete_below the other candidates compete).
double DoubtfulBelow(const DetectOptions& o) { return std::max(o.compete_below, o.min_confidence); }

// A candidate's map C2 (and its unrefined rival, if not empty) cannot beat prune_below:
// the upper bound of each one's confidence, estimated on a sample of faces, is below it.
// Then *result gets the better estimate. The rival's estimate, if made, goes to
// *rival_bound (its confidence bound) for the rival's own test after the conversion.
bool Prune(const SymmetryDetector& d, const Eigen::MatrixXd& C2, const Eigen::MatrixXd& unrefined,
           const std::vector<RegionPair>& reliable, double prune_below, SymmetryResult* result,
           std::optional<double>* rival_bound) {
  SampledVerification sampled = d.EstimateVerification(C2, reliable);
  if (!(sampled.confidence_bound < prune_below)) return false;
  if (unrefined.size() > 0) {
    const SampledVerification rival = d.EstimateVerification(unrefined, reliable);
    *rival_bound = rival.confidence_bound;
    if (!(rival.confidence_bound < prune_below)) return false;
    if (rival.estimate.confidence > sampled.estimate.confidence) sampled = rival;
  }
  result->confidence = sampled.estimate.confidence;
  result->involution_rate = sampled.estimate.involution_rate;
  result->distortion = sampled.estimate.distortion;
  result->worst_distortion = sampled.estimate.worst_distortion;
  result->orientation_reversal = sampled.estimate.orientation_reversal;
  return true;
}

// Algorithm 1 from step 1.3 on, for the hypotheses given (pair sets in the prepared
// numbering, best first); P1 is the report's step 1.2. The script of detector.h with
// the hypotheses, the fallback and the verification; the result is in the input
// numbering.
// fallback_start: the fallback's C if the path gets there (default: FallbackStart).
// prune_below > 0: the confidence to beat. The candidate's confidence is first estimated
// on a sample (EstimateVerification); if even its upper bound is below prune_below, the
// run ends there, before ConvertMap, with an empty vertex map, and *pruned is set.
SymmetryResult DetectFromPairs(const SymmetryDetector& d, SymmetricPairs P1,
                               const std::vector<SymmetricPairs>& hypotheses, double pairs_seconds,
                               const Eigen::MatrixXd* fallback_start = nullptr,
                               double prune_below = 0, bool* pruned = nullptr) {
  const PreparedShape& ctx = d.shape();
  const DetectOptions& o = d.options();
  SymmetryResult result;
  StageClock clock(&result.timings, &o.progress);
  const auto t_total = Clock::now();
  result.repairs = ctx.cleaned.repairs;
  if (!ctx.sdf_defined)
    result.warnings.push_back(
        "sdf: no ray hit the surface (a flat or open sheet); the regions grow without the SDF "
        "bound");
  result.num_vertices = static_cast<int>(ctx.V.rows());
  result.num_faces = static_cast<int>(ctx.F.rows());
  result.basis_method = ctx.basis.coarse_size > 0 ? "coarse-to-fine" : "exact";
  result.basis_coarse_size = ctx.basis.coarse_size;
  result.basis_residual = ctx.basis.max_residual;
  result.max_geodesic_distance = ctx.max_geodesic_distance / ctx.scale;
  result.eps_sdf = d.eps_sdf();
  result.invariant_set = d.invariant_set();
  clock.Add("shared_terms", d.shared_times().terms);
  clock.Add("extract_invariant_set", d.shared_times().invariant_set);
  clock.Add("establish_pairs", d.shared_times().fields + pairs_seconds);

  // --- 1.3 BuildConstraints per hypothesis.
  clock.Start();
  std::vector<InitialConstraints> constraints;
  for (const SymmetricPairs& h : hypotheses)
    if (static_cast<int>(h.pairs.size()) >= o.min_pairs)
      constraints.push_back(d.BuildConstraints(h));
  clock.End("build_constraints");

  // Several hypotheses: each is solved on the leading block of the basis (cheap) and
  // scored by the distortion of the map it induces on the AGD sources; the winner
  // alone is solved at full size.
  if (constraints.size() > 1) {
    std::vector<double> scores;
    for (const auto& c : constraints) {
      SolveRecord record;
      scores.push_back(d.ScoreHypothesis(c, &record));
      record.name = "hypothesis_" + std::to_string(result.solves.size());
      result.solves.push_back(std::move(record));
    }
    result.hypothesis_scores = scores;
    result.hypothesis =
        static_cast<int>(std::min_element(scores.begin(), scores.end()) - scores.begin());
    clock.End("score_hypotheses");
  }

  Eigen::MatrixXd C2;
  std::vector<RegionPair> reliable;
  if (!constraints.empty()) {
    // --- 1.4 C1, 1.5 SelectElectors, 2.1-2.2 ElectorsVoting, 2.3 C2.
    const InitialConstraints& c = constraints[static_cast<size_t>(result.hypothesis)];
    result.path = "pairs";
    SolveRecord c1 = d.OptimizeC1(c);
    result.C1 = c1.result.C;
    result.solves.push_back(std::move(c1));
    clock.End("optimize_c1");
    reliable = c.regions;
    P1.pairs = c.pairs;
    P1.stationary = c.stationary;
    VotedConstraints voted;
    if (o.use_voting) {
      result.electors = d.SelectElectors(result.C1, c);
      clock.End("select_electors");
      voted = d.ElectorsVoting(result.electors, c);
      result.voted_pairs = voted.pairs;
      clock.End("electors_voting");
    }
    SolveRecord c2 = d.OptimizeC2(c, voted, result.C1);
    C2 = c2.result.C;
    result.objective = c2.result.objective;
    result.orthogonality_error = c2.result.orthogonality_error;
    result.solves.push_back(std::move(c2));
    clock.End("optimize_c2");
  } else if (o.use_fallback) {
    // --- fallback: no symmetric pair in the invariant set.
    result.path = "fallback";
    double score = 0;
    C2 = fallback_start != nullptr ? *fallback_start : d.FallbackStart(&score);
    if (fallback_start == nullptr) result.hypothesis_scores.push_back(score);
    if (C2.size() == 0) throw Error("mesh", "no non-trivial symmetry candidate found");
    result.C1 = C2;
    clock.End("fallback_start");
  } else {
    throw Error("mesh", "the invariant set holds no symmetric pair and the fallback is disabled");
  }

  // --- refine: ZoomOut from the leading block of C2 up to k; with zoomout_competes the
  // unrefined C2 is kept as the rival map.
  Eigen::MatrixXd unrefined;
  if (o.refine_zoomout && o.zoomout_start_k < ctx.basis.k()) {
    if (o.zoomout_competes) unrefined = C2;
    C2 = d.RefineZoomOut(C2);
    result.refined = true;
    clock.End("zoomout");
  }
  result.C2 = C2;

  if (pruned != nullptr) *pruned = false;
  std::optional<double> rival_bound;  // the unrefined map's sampled confidence bound
  if (prune_below > 0) {
    const bool cut = Prune(d, C2, unrefined, reliable, prune_below, &result, &rival_bound);
    clock.End("estimate_verification");
    if (cut) {
      if (pruned != nullptr) *pruned = true;
      result.timings.push_back({"total", Seconds(t_total)});
      return result;
    }
  }

  // --- 3.1 ConvertMap.
  std::vector<int> T = d.ConvertMap(C2, reliable);
  clock.End("convert_map");

  // --- verify.
  MapVerification check = d.Verify(T);
  clock.End("verify");

  // --- the unrefined map against a doubtful ZoomOut map: converted only if its estimated
  // confidence can beat the refined map's; kept only if it verifies better.
  const bool has_rival = unrefined.size() > 0;
  if (has_rival && check.confidence < DoubtfulBelow(o) &&
      (rival_bound ? *rival_bound : d.EstimateVerification(unrefined, reliable).confidence_bound) >
          check.confidence) {
    std::vector<int> T_unrefined = d.ConvertMap(unrefined, reliable);
    const MapVerification check_unrefined = d.Verify(T_unrefined);
    if (check_unrefined.confidence > check.confidence) {
      T = std::move(T_unrefined);
      check = check_unrefined;
      result.C2 = std::move(unrefined);
      result.refined = false;
    }
  }
  if (has_rival) clock.End("unrefined_map");
  result.involution_rate = check.involution_rate;
  result.distortion = check.distortion;
  result.worst_distortion = check.worst_distortion;
  result.orientation_reversal = check.orientation_reversal;
  result.confidence = check.confidence;
  result.reliable = check.reliable;
  result.regions = reliable;
  result.vertex_map = T;
  result.pairs = std::move(P1);

  // --- back to the input numbering (and the pieces clean-up dropped).
  const bool mapped_separate = ToInputNumbering(ctx, o, &result);
  if (mapped_separate) clock.End("separate_parts");
  result.timings.push_back({"total", Seconds(t_total)});
  return result;
}

// The paper's union first, then the best other involutions (num_hypotheses).
std::vector<SymmetricPairs> Hypotheses(const SymmetryDetector& d, const SymmetricPairs& P1) {
  std::vector<SymmetricPairs> out;
  for (const auto& inv : d.CandidateInvolutions(P1)) out.push_back(d.PairsOf(P1, inv));
  return out;
}

// Algorithm 1 from step 1.3 on, for the P1 that EstablishPairs gave in pairs_seconds.
SymmetryResult DetectOnce(const SymmetryDetector& d, SymmetricPairs P1, double pairs_seconds) {
  const std::vector<SymmetricPairs> hypotheses = Hypotheses(d, P1);
  return DetectFromPairs(d, std::move(P1), hypotheses, pairs_seconds);
}

// The fraction of the body's vertices (those CleanMesh kept) whose images under two
// maps (input numbering) lie within eps = 1 / sqrt(20 pi) of each other on the
// prepared, unit-area shape; `b` empty: the identity.
double Agreement(const PreparedShape& ctx, const std::vector<int>& a, const std::vector<int>& b) {
  const std::vector<int>& to_work = ctx.cleaned.old_to_new;
  const double eps = 1.0 / std::sqrt(20.0 * M_PI);
  int body = 0, agree = 0;
  for (size_t v = 0; v < a.size(); ++v) {
    if (to_work[v] < 0) continue;
    ++body;
    const int x = to_work[static_cast<size_t>(a[v])];
    const int y = to_work[b.empty() ? v : static_cast<size_t>(b[v])];
    if (x >= 0 && y >= 0 && (ctx.V.row(x) - ctx.V.row(y)).norm() < eps) ++agree;
  }
  return body ? static_cast<double>(agree) / body : 0.0;
}

FoundSymmetry Summary(const SymmetryResult& r, std::string source) {
  FoundSymmetry f;
  f.source = std::move(source);
  f.vertex_map = r.vertex_map;
  f.C = r.C2;
  if (r.path == "pairs") f.pairs = r.pairs.pairs;
  f.involution_rate = r.involution_rate;
  f.distortion = r.distortion;
  f.worst_distortion = r.worst_distortion;
  f.orientation_reversal = r.orientation_reversal;
  f.confidence = r.confidence;
  f.reliable = r.reliable;
  return f;
}

// max_symmetries > 1, or a map less confident than compete_below: with
// m = max(max_symmetries, 2), the candidate involutions of the invariant set (up to
// kCandidates, the best m + 1 of them by ScoreHypothesis) and the candidate_starts best
// sign-pattern starts run the rest of Algorithm 1 (a candidate that is the chosen
// map's own hypothesis or start is not run twice); the maps are ranked by confidence.
// A candidate competes if it reverses orientation (a reflection, not a rotation), is
// not half the identity and keeps a stationary set (see `competes`); `chosen` (the usual answer) is
// candidate 0, always competes and wins ties. The most confident becomes the result; after it, a
// map is listed if it is reliable and agrees with no map already listed (agreement < 1/2, Agreement
// above). With max_symmetries = 1 (compete_below), the candidates run in that order until one
// competes at confidence >= compete_below.
SymmetryResult WithOtherCandidates(const SymmetryDetector& d0, SymmetryResult chosen) {
  constexpr int kCandidates = 8;
  const auto t = Clock::now();
  const DetectOptions& o = d0.options();
  const int m = std::max(o.max_symmetries, 2);
  // The chosen map came from P1's own involution (or the first start) if no retry
  // replaced it and it was the only hypothesis: that candidate is the same run.
  const bool chosen_is_first = !chosen.retry_kept && o.num_hypotheses == 1;
  const bool skip_pairs_0 = chosen_is_first && chosen.path == "pairs";
  const bool skip_start_0 = chosen_is_first && chosen.path == "fallback";
  DetectOptions wide = o;
  wide.num_hypotheses = kCandidates;
  wide.progress = nullptr;
  wide.zoomout_symmetric = o.candidates_zoomout_symmetric;  // plain steps by default
  const SymmetryDetector d = d0.WithOptions(wide);
  std::vector<SymmetryResult> found;
  std::vector<std::string> sources;
  std::vector<char> pruned;  // per found: estimated only (no vertex map), cannot win
  found.push_back(std::move(chosen));
  sources.push_back(found[0].path + ":chosen");
  pruned.push_back(0);
  const SymmetricPairs P1 = d.EstablishPairs();
  const std::vector<SymmetricPairs> hypotheses = Hypotheses(d, P1);
  // Runs one candidate to the end (or until it is pruned below `below`).
  auto run = [&](const std::vector<SymmetricPairs>& pairs, const Eigen::MatrixXd* start,
                 double below, std::string source) {
    bool cut = false;
    found.push_back(DetectFromPairs(d, P1, pairs, 0.0, start, below, &cut));
    sources.push_back(std::move(source));
    pruned.push_back(cut ? 1 : 0);
  };
  // Pruned early: every candidate is scored on the leading block of the basis (as
  // num_hypotheses does), and only the m + 1 best run to the end.
  std::vector<std::pair<double, size_t>> scored;
  for (size_t i = 0; i < hypotheses.size(); ++i) {
    if (static_cast<int>(hypotheses[i].pairs.size()) < o.min_pairs) continue;
    SolveRecord record;
    scored.emplace_back(d.ScoreHypothesis(d.BuildConstraints(hypotheses[i]), &record), i);
  }
  std::sort(scored.begin(), scored.end());
  if (static_cast<int>(scored.size()) > m + 1) scored.resize(m + 1);
  const PreparedShape& ctx = d.shape();
  // Every map but the chosen one must be a reflection to compete at all: it reverses
  // orientation (a rotation does not), it is not half the identity (which can score a
  // high confidence on a part), and it has a stationary set: at least kMinStationary
  // of the vertices stay within eps. An intrinsic reflection fixes the curve its
  // mirror cuts; the orientation-reversing involution without fixed points, the
  // antipodal map of a near-spherical shape, which a sign-pattern start finds from
  // the odd eigenfunctions, does not, and the verification (distortion, involution,
  // orientation) cannot tell it from a mirror.
  constexpr double kMinStationary = 0.01;
  auto competes = [&](size_t i) {
    const SymmetryResult& r = found[i];
    if (i == 0) return true;
    if (pruned[i]) return false;
    const double stationary = Agreement(ctx, r.vertex_map, {});
    return r.orientation_reversal >= 0.5 && stationary >= kMinStationary && stationary < 0.5;
  };
  // One answer wanted (compete_below): the first competing map at or above the bar
  // ends the search; the candidates after it are not run.
  auto done = [&] {
    return o.max_symmetries == 1 && found.size() > 1 &&
           found.back().confidence >= o.compete_below && competes(found.size() - 1);
  };
  // With one answer wanted, a candidate that cannot beat the best map so far is pruned
  // before its full conversion (DetectFromPairs).
  auto prune_below = [&] {
    if (o.max_symmetries != 1 || !o.prune_candidates) return 0.0;
    double best = 0;
    for (size_t i = 0; i < found.size(); ++i)
      if (competes(i)) best = std::max(best, found[i].confidence);
    return best;
  };
  for (const auto& [score, i] : scored) {
    if (done()) break;
    if (i == 0 && skip_pairs_0 && !P1.pairs.empty()) continue;
    run({hypotheses[i]}, nullptr, prune_below(), "pairs:" + std::to_string(i));
  }
  if (o.use_fallback && !done()) {
    // Until a reliable map is found, a start whose map keeps orientation (a rotation, in
    // the full check or in the sampled estimate of a pruned candidate) does not count
    // towards candidate_starts. Once one is, the usual candidates only: a body has a
    // second near-isometric reflection (front to back) that can verify as well as the
    // mirror, and a longer search would let it replace a reliable answer.
    auto reliable_found = [&] {
      for (size_t i = 0; i < found.size(); ++i)
        if (competes(i) && found[i].confidence >= o.min_confidence) return true;
      return false;
    };
    const int limit = std::max(o.candidate_starts, o.candidate_starts_limit);
    const std::vector<Eigen::MatrixXd> starts = d.FallbackStarts(limit, nullptr);
    int counted = skip_start_0 ? 1 : 0;
    for (size_t i = skip_start_0 ? 1 : 0;
         i < starts.size() && counted < o.candidate_starts && !done(); ++i) {
      const bool exempt = !reliable_found();
      run({}, &starts[i], prune_below(), "fallback:" + std::to_string(i));
      if (!exempt || found.back().orientation_reversal >= 0.5) ++counted;
    }
  }
  std::vector<size_t> order(found.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return found[a].confidence > found[b].confidence; });
  std::vector<size_t> kept;
  for (size_t i : order) {
    if (static_cast<int>(kept.size()) >= o.max_symmetries) break;
    // After the first, a map must be reliable to be listed.
    if (!competes(i) || (!kept.empty() && !found[i].reliable)) continue;
    bool seen = false;
    for (size_t j : kept)
      seen = seen || Agreement(ctx, found[i].vertex_map, found[j].vertex_map) >= 0.5;
    if (!seen) kept.push_back(i);
  }
  std::vector<FoundSymmetry> list;
  if (o.max_symmetries > 1)
    for (size_t i : kept) list.push_back(Summary(found[i], sources[i]));
  std::vector<StageTime> timings = std::move(found[0].timings);
  SymmetryResult best = std::move(found[kept[0]]);
  best.timings = std::move(timings);
  best.symmetries = std::move(list);
  best.candidates_tried = static_cast<int>(found.size());
  best.candidates_pruned = static_cast<int>(std::count(pruned.begin(), pruned.end(), 1));
  best.winner = sources[kept[0]];
  auto total = std::find_if(best.timings.begin(), best.timings.end(),
                            [](const StageTime& s) { return s.name == "total"; });
  const double seconds = Seconds(t);
  best.timings.insert(total, {"candidates", seconds});
  for (auto& s : best.timings)
    if (s.name == "total") s.seconds += seconds;
  if (o.progress) o.progress("candidates", seconds);
  return best;
}

SymmetryResult DetectWithRetry(const SymmetryDetector& d) {
  const DetectOptions& o = d.options();
  const auto t_total = Clock::now();
  SymmetricPairs P1 = d.EstablishPairs();
  const std::vector<std::pair<int, int>> first_pairs = P1.pairs;
  const std::vector<int> first_stationary = P1.stationary;
  SymmetryResult first = DetectOnce(d, std::move(P1), Seconds(t_total));
  if (!o.retry_unreliable || first.confidence >= DoubtfulBelow(o) || first.path != "pairs" ||
      o.pairs.selection != PairSelection::kLargestInvolution)
    return first;
  // The map is doubtful. The usual cause is a D_iso bound that rejected the full
  // reflection of a deformed pose (docs/pipeline.md, "Where it fails"): run again from
  // step 1.2 with the bound relaxed and keep the more confident map. The same pairs
  // would give the same map.
  DetectOptions relaxed = o;
  relaxed.pairs.max_mean_distortion *= o.retry_distortion_factor;
  relaxed.progress = nullptr;
  const auto t_retry = Clock::now();
  const SymmetryDetector d_relaxed = d.WithOptions(relaxed);
  P1 = d_relaxed.EstablishPairs();
  if (P1.pairs == first_pairs && P1.stationary == first_stationary) return first;
  SymmetryResult second = DetectOnce(d_relaxed, std::move(P1), Seconds(t_retry));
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

}  // namespace

bool ToInputNumbering(const PreparedShape& ctx, const DetectOptions& o, SymmetryResult* result) {
  const CleanedMesh& cleaned = ctx.cleaned;
  const int n_in = ctx.input_vertices;
  const std::vector<int> T = std::move(result->vertex_map);
  result->vertex_map.assign(static_cast<size_t>(n_in), 0);
  std::vector<bool> body(static_cast<size_t>(n_in));
  bool any_dropped = false;
  for (int v = 0; v < n_in; ++v) {
    const int c = cleaned.old_to_new[v];
    body[static_cast<size_t>(v)] = c >= 0;
    any_dropped = any_dropped || c < 0;
    result->vertex_map[v] = c < 0 ? v : cleaned.new_to_old[T[c]];
  }
  bool separate = false;
  if (o.separate_parts.enabled && any_dropped && ctx.input_V.rows() == n_in) {
    // eps of the body in input units (V has unit area, V = (V_in - c) * scale).
    const double eps_in = 1.0 / (std::sqrt(20.0 * M_PI) * ctx.scale);
    // A split non-manifold vertex maps through its first copy; its other copies'
    // images are the same input vertex, so the body map stays in the body.
    SeparatePartsResult sp =
        MapSeparateParts(ctx.input_V, result->vertex_map, body, eps_in, o.separate_parts);
    result->vertex_map = std::move(sp.map);
    result->separate_vertices = sp.vertices;
    result->separate_clusters = sp.clusters;
    separate = true;
  }
  auto to_input = [&](int v) { return cleaned.new_to_old[v]; };
  InvariantSet& vset = result->invariant_set;
  for (int& v : vset.points) v = to_input(v);
  for (int& v : vset.samples) v = to_input(v);
  for (auto& path : vset.paths)
    for (int& v : path) v = to_input(v);
  for (auto& [a, b] : result->pairs.pairs) a = to_input(a), b = to_input(b);
  for (int& v : result->pairs.stationary) v = to_input(v);
  for (auto& g : result->electors) {
    g.source = to_input(g.source);
    g.target = to_input(g.target);
    for (auto& [a, b] : g.electors) a = to_input(a), b = to_input(b);
  }
  for (auto& p : result->voted_pairs) p.source = to_input(p.source), p.target = to_input(p.target);
  // The regions stay in the prepared numbering (they are functions on its basis:
  // BuildSymmetryProblem); their labels per input vertex are for display.
  result->region_of_vertex.assign(static_cast<size_t>(n_in), -1);
  for (size_t p = 0; p < result->regions.size(); ++p)
    for (const Region* side : {&result->regions[p].source, &result->regions[p].target})
      for (int v : side->vertices) {
        int& label = result->region_of_vertex[static_cast<size_t>(to_input(v))];
        if (label < 0) label = static_cast<int>(p);
      }
  return separate;
}

SymmetryResult DetectSymmetry(const PreparedShape& ctx, const DetectOptions& o) {
  const ScopedThreads threads(o.num_threads);
  const SymmetryDetector d(ctx, o);
  SymmetryResult result = DetectWithRetry(d);
  if (o.max_symmetries > 1 || result.confidence < o.compete_below)
    result = WithOtherCandidates(d, std::move(result));
  return result;
}

SymmetryResult DetectSymmetry(const PreparedShape& ctx, const SymmetricPairs& P1,
                              const DetectOptions& o) {
  const ScopedThreads threads(o.num_threads);
  const SymmetryDetector d(ctx, o);
  SymmetricPairs given;
  given.pairs = P1.pairs;
  given.stationary = P1.stationary;
  return DetectFromPairs(d, given, {given}, 0.0);
}

}  // namespace pcofm
