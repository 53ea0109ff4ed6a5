// pcofm/symmetry/pipeline.h - Algorithm 1 end to end: DetectSymmetry(mesh, options).
//
// Input: a triangle mesh of a nearly self-isometric shape. Output: its global
// intrinsic reflectional symmetry as a vertex map T (T[v] = the mirror vertex
// of v, in the input numbering), the functional maps C1 and C2 it came from,
// the intermediate point sets, the thresholds chosen, per-stage seconds and a
// confidence figure.
//
// The stages (each a public function in its own header; SymmetryDetector in
// detector.h is the object with one method per stage that DetectSymmetry calls):
//   prepare       CleanMesh (largest component), scale to unit area
//   basis         ComputeEigenbasis, k = 100                         (eigenbasis.h)
//   descriptors   HKS, WKS; AGD from 150 sources; SDF                (descriptors.h, agd.h, sdf.h)
//   1.1 ExtractInvariantSet                                           (invariant_set.h)
//   1.2 EstablishPairs -> P1, stationary points                      (establish_pairs.h)
//   1.3 BuildConstraints: disks by the SDF rule, strips, HKS/WKS     (constraints.h, detector.h)
//   1.4 OptimizeMap -> C1                                             (solvers.h)
//   1.5 SelectElectors -> P_V                                         (electors.h)
//   2.1 ElectorsVoting -> P2                                          (electors.h)
//   2.2 fixed disks around P2 (detector.h); 2.3 OptimizeMap -> C2
//   refine        optional ZoomOut of C2, symmetric steps             (zoomout.h)
//   3.1 ConvertMap: C2 -> T, parts searched in their partner part     (convert_map.h)
//   verify        involution rate, distortion, orientation of T -> confidence (map_verification.h)
//   separate parts  the pieces CleanMesh dropped (eyes, teeth, isolated
//                 vertices) mapped by the local mirror of T in space   (separate_parts.h)
//
// Beyond the paper (each switchable, see DetectOptions):
//   - hypotheses: EstablishPairs' union of ambiguous maps may be wrong (a hand
//     paired with a foot). The best few candidate involutions of the invariant set
//     are each solved for C1 and scored by the geodesic distortion of the map they
//     induce on the AGD sources (cheap); the best one continues.
//   - fallback: when the invariant set yields no symmetric pair (a vase) or too
//     few reliable parts, C is started from the sign pattern of the first
//     eigenfunctions that induces the least distorted non-trivial involution, and
//     refined by ZoomOut. The report says which path ran.
//   - ZoomOut refinement of C2.
//   - retry: a map that fails its own check (confidence < min_confidence) is computed again
//     with a relaxed D_iso bound; the more confident map is returned.
//   - separate parts: pieces the clean-up dropped get the local mirror (separate_parts.h).
//   - the invariant set: 24 farthest-point samples climb (the paper: 9); EstablishPairs
//     searches its maps by branch and bound (establish_pairs.h).
//   - several symmetries (max_symmetries > 1): more candidates run to the end and up to
//     max_symmetries distinct reflections come back, most confident first.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "pcofm/fmap/solvers.h"
#include "pcofm/geometry/agd.h"
#include "pcofm/geometry/descriptors.h"
#include "pcofm/geometry/eigenbasis.h"
#include "pcofm/geometry/geodesics.h"
#include "pcofm/geometry/sdf.h"
#include "pcofm/mesh/mesh.h"
#include "pcofm/mesh/mesh_validation.h"
#include "pcofm/option_fields.h"
#include "pcofm/symmetry/constraints.h"
#include "pcofm/symmetry/electors.h"
#include "pcofm/symmetry/establish_pairs.h"
#include "pcofm/symmetry/invariant_set.h"
#include "pcofm/symmetry/separate_parts.h"

namespace pcofm {

struct DetectOptions {
  CleanOptions clean;
  EigenbasisOptions basis;  // k = 100
  HksOptions hks;           // 10 scales
  WksOptions wks;           // 100 energies
  AgdOptions agd;           // 150 sources
  SdfOptions sdf;
  InvariantSetOptions invariant_set;  // 9 samples, radius 0.2
  EstablishPairsOptions pairs;
  SdfThresholdOptions sdf_threshold;  // 4 clusters
  RegionGrowingOptions regions;
  int num_strips = 4;
  double voted_disk_radius = 0.03;  // x max geodesic distance
  int voted_disk_strips = 1;
  ElectorOptions electors;
  CandidateOptions candidates;
  VotingOptions voting;  // 0.07, 1/2, 0.15
  bool use_voting = true;

  // Eq. 6: weights of the terms.
  double lambda = 0.1;  // commutativity weight (the paper: 0.1)
  double descriptor_weight = 1.0;
  double region_weight = 1.0;
  double voted_region_weight = 1.0;
  // Beyond the paper: orientation-reversing terms ||C O_f + O_f C||^2 (orientation.h)
  // for AGD and three HKS and WKS columns, on the leading orientation_k block, in C1
  // and C2 (0 switches them off, as in the paper); docs/pipeline.md measures them
  // against 0.
  double orientation_weight = 10.0;
  int orientation_k = 40;
  // Eq. 6 solver: riemannian-trust-region to convergence (relative Riemannian gradient
  // 1e-8; docs/solvers.md). Until December 2026 the pipeline ran ceres-lbfgs stopped at
  // 300 iterations, which never converged at k = 100 (RESULTS.md compares the two).
  SolverOptions solver = [] {
    SolverOptions s;
    s.icp.num_samples = 2000;  // ir: the ICP on a vertex sample, like ZoomOut's
    return s;
  }();

  int num_hypotheses = 1;  // 1 = the paper's single union of ambiguous maps
  int hypothesis_k = 30;   // basis size used to score the hypotheses
  // Beyond the paper: C1 and C2 (steps 1.4 and 2.3) solved on the leading solve_k block
  // of Eq. 6 (FunctionalMapProblem::Truncated); 0 = basis.k, the paper (Paper()).
  // ZoomOut grows C2's leading block to basis.k afterwards either way. 50 solves ~6x
  // faster than 100, with benchmark rates within 0.15 points of it (docs/pipeline.md,
  // section 1.4).
  int solve_k = 50;
  bool use_fallback = true;
  int min_pairs = 1;  // fewer pairs than this: fallback path
  bool refine_zoomout = true;
  int zoomout_start_k = 10;  // ZoomOut of C2 from this size up to basis.k
  // C2's own map competes with its ZoomOut refinement: when the refined map is doubtful
  // (confidence below max(compete_below, min_confidence)), the unrefined C2 is converted
  // too (if its confidence, estimated on a sample, can beat the refined one's), and the
  // more confident map is kept (ties keep ZoomOut's). ZoomOut restarts from C2's leading
  // 10 x 10 block, which on a part that lies on the mirror (a tail, an abdomen, a torso)
  // cannot tell a point from its image: the refined map can keep the identity there,
  // and the verification sees it.
  bool zoomout_competes = true;
  int zoomout_step = 5;
  // Symmetric ZoomOut steps: each step's C is replaced by its symmetric part
  // (C + C^T) / 2, since the functional map of an area-preserving involution is
  // symmetric (C_ij = <phi_i, phi_j o T> = C_ji). For the detector's own hypothesis (the
  // first run and the retry). The competing candidates (compete_below, max_symmetries)
  // take plain steps unless candidates_zoomout_symmetric: a symmetric fit makes any
  // hypothesis' map more self-consistent, so its involution rate no longer tells a wrong
  // hypothesis from a right one as well, and a wrong candidate could outscore the right
  // map (docs/pipeline.md, "Symmetric ZoomOut").
  bool zoomout_symmetric = true;
  bool candidates_zoomout_symmetric = false;
  int zoomout_samples = 2000;           // vertices the ZoomOut refinement works on
  bool restrict_to_parts = true;        // ConvertMap searches parts in their partner part
  SeparatePartsOptions separate_parts;  // the dropped pieces (separate_parts.enabled)
  // A map whose confidence is below min_confidence is unreliable: SymmetryResult::
  // reliable is false and `pcofm detect` exits 3. docs/RESULTS.md tabulates the
  // fraction of correct maps per confidence bin on TOSCA and SCAPE, to choose it by;
  // docs/pipeline.md ("A confidence you can act on") how 0.7 was chosen.
  double min_confidence = 0.7;
  // The confidence also falls with the worst decile of the AGD sources' own distortion
  // (MapVerification::worst_distortion, map_verification.h): a map right on most of the
  // shape but wrong on one limb is doubtful, not confident.
  bool verify_worst_sources = true;
  // An unreliable or doubtful map (path "pairs", selection "largest", confidence below
  // max(min_confidence, compete_below)) is computed again from step 1.2 with
  // pairs.max_mean_distortion x retry_distortion_factor, unless the relaxed bound gives
  // the same P1; the more confident of the two is returned (SymmetryResult::retried /
  // retry_kept).
  bool retry_unreliable = true;
  double retry_distortion_factor = 1.5;
  // Several symmetries: up to this many distinct intrinsic reflections, most confident
  // first (SymmetryResult::symmetries); 1 = the one answer above. The candidates: the
  // invariant set's involutions (eight at most, scored on the leading block like
  // num_hypotheses; the best max_symmetries + 1 continue) and candidate_starts sign-pattern
  // starts; each continuing one runs steps 1.3-3.1 and the verification.
  int max_symmetries = 1;
  // Sign-pattern starts among the candidates (the best by the fallback's score on the
  // AGD sources), whether one answer is wanted or several. Under a new triangulation
  // the P1 of a doubtful map can lose a limb pair, and the start that finds the whole
  // reflection need not be among the two best-scored (docs/pipeline.md, "Another
  // triangulation").
  int candidate_starts = 4;
  // Above candidate_starts (off by default): until a reliable map is found, a start whose
  // map keeps orientation (a rotation, which the sources' distortion scores as well as a
  // mirror: the half-turns of a torus or of a vase) does not count towards
  // candidate_starts, and up to this many starts are tried in all. Off because on bodies
  // the longer search also finds the front-to-back reflection, which can verify well
  // enough to be a confident wrong answer (docs/pipeline.md, "Rotations among the starts").
  int candidate_starts_limit = 0;
  // Candidates compete (beyond the paper): a map whose confidence is below this runs
  // the candidates of max_symmetries = 2 as well, in their order, until one reaches
  // this confidence, and the most confident map is returned (SymmetryResult::winner;
  // docs/pipeline.md measures it). 0: never (Paper()).
  double compete_below = 0.95;
  // With one answer wanted, a candidate is pruned before its full vertex map when its
  // confidence, estimated on 2,000 sampled faces, cannot reach the best map's so far:
  // its upper bound (three standard errors, SymmetryDetector::EstimateVerification) is
  // below it. The answer is the same either way unless an estimate is off by more than
  // that bound (none in TOSCA's candidate runs; docs/pipeline.md).
  bool prune_candidates = true;
  int num_threads = 2;  // stages run concurrently where independent
  // Called at the end of every stage with its name and seconds.
  std::function<void(const std::string& stage, double seconds)> progress;

  // Algorithm 1 as published: nine farthest-point samples, the union of ambiguous maps,
  // no WKS check of the pairs, no orientation terms, no ZoomOut, no part restriction,
  // retry or separate parts;
  // Eq. 6 solved to convergence as in every configuration. `pcofm bench --methods
  // paper` and the tests use it.
  static DetectOptions Paper();
  // True if every declared field (DeclareFields below) is within its Bounds or
  // choices and the fields agree with each other (basis.ncv > basis.k unless 0,
  // regions.min_radius <= regions.max_radius). Otherwise false, and *error (if
  // given) is "<dotted name>: <problem>", e.g. "basis.k: must be in [1, 100000], got 0".
  // PrepareShape and DetectSymmetry throw pcofm::Error(<dotted name>, <problem>).
  bool IsValid(std::string* error = nullptr) const;
};

// Every option of the detector, by name (pcofm/option_fields.h, options.h). Not
// declared: progress (a callback) and the stages' thread counts, which follow
// num_threads.
template <class Fields>
void DeclareFields(Fields& f, DetectOptions& o) {
  f.Group("clean", &o.clean);
  f.Group("basis", &o.basis);
  f.Group("hks", &o.hks);
  f.Group("wks", &o.wks);
  f.Group("agd", &o.agd);
  f.Group("sdf", &o.sdf);
  f.Group("invariant_set", &o.invariant_set);  // 1.1
  f.Group("pairs", &o.pairs);                  // 1.2
  f.Group("sdf_threshold", &o.sdf_threshold);  // 1.3
  f.Group("regions", &o.regions);
  f.Int("num_strips", &o.num_strips, "rings per disk", Bounds::Between(1, 1000));
  f.Double("voted_disk_radius", &o.voted_disk_radius, "disk radius of voted pairs / max geodesic",
           Bounds::Above(0, 1));
  f.Int("voted_disk_strips", &o.voted_disk_strips, "rings per voted disk",
        Bounds::Between(1, 1000));
  f.Group("electors", &o.electors);  // 1.5
  f.Group("candidates", &o.candidates);
  f.Group("voting", &o.voting);  // 2.1
  f.Bool("use_voting", &o.use_voting, "run the voting stage (2.1-2.3)");
  f.Double("lambda", &o.lambda, "weight of ||CR - RC||^2 (the paper: 0.1)", Bounds::AtLeast(0));
  f.Double("descriptor_weight", &o.descriptor_weight, "weight of the HKS/WKS columns",
           Bounds::AtLeast(0));
  f.Double("region_weight", &o.region_weight, "weight of the initial regional columns",
           Bounds::AtLeast(0));
  f.Double("voted_region_weight", &o.voted_region_weight, "weight of the voted regional columns",
           Bounds::AtLeast(0));
  f.Double("orientation_weight", &o.orientation_weight,
           "weight of each orientation-reversing term (0: off)", Bounds::AtLeast(0));
  f.Int("orientation_k", &o.orientation_k, "leading block the orientation terms constrain",
        Bounds::AtLeast(2));
  f.Group("solver", &o.solver);  // Eq. 6
  f.Int("num_hypotheses", &o.num_hypotheses, "invariant-set involutions tried (1: the paper)",
        Bounds::AtLeast(1));
  f.Int("hypothesis_k", &o.hypothesis_k, "basis size used to score hypotheses", Bounds::AtLeast(2));
  f.Int("solve_k", &o.solve_k, "C1 and C2 on this leading block (0: basis.k)", Bounds::AtLeast(0));
  f.Bool("use_fallback", &o.use_fallback, "sign-pattern start when no pair is found");
  f.Int("min_pairs", &o.min_pairs, "fewer symmetric pairs: fallback", Bounds::AtLeast(0));
  f.Bool("refine_zoomout", &o.refine_zoomout, "ZoomOut refinement of C2");
  f.Bool("zoomout_competes", &o.zoomout_competes,
         "the unrefined C2's map competes with ZoomOut's; the more confident is kept");
  f.Int("zoomout_start_k", &o.zoomout_start_k, "ZoomOut starts from this leading block",
        Bounds::AtLeast(1));
  f.Int("zoomout_step", &o.zoomout_step, "basis functions added per ZoomOut step",
        Bounds::AtLeast(1));
  f.Bool("zoomout_symmetric", &o.zoomout_symmetric,
         "ZoomOut steps keep the symmetric part (C + C^T) / 2 of each C (own hypothesis)");
  f.Bool("candidates_zoomout_symmetric", &o.candidates_zoomout_symmetric,
         "the competing candidates' ZoomOut steps are symmetric too");
  f.Int("zoomout_samples", &o.zoomout_samples, "vertices ZoomOut works on", Bounds::AtLeast(1));
  f.Bool("restrict_to_parts", &o.restrict_to_parts,
         "ConvertMap searches parts in their partner part");
  f.Group("separate_parts", &o.separate_parts);
  f.Double("min_confidence", &o.min_confidence,
           "a map below this confidence is unreliable (exit 3; retried)", Bounds::Between(0, 1));
  f.Bool("verify_worst_sources", &o.verify_worst_sources,
         "the confidence also falls with the worst decile of the sources' distortion");
  f.Bool("retry_unreliable", &o.retry_unreliable,
         "an unreliable or doubtful map: run again with a relaxed D_iso bound, keep the better");
  f.Double("retry_distortion_factor", &o.retry_distortion_factor,
           "the retry's pairs.max_mean_distortion factor", Bounds::Positive());
  f.Double("compete_below", &o.compete_below,
           "a map less confident than this competes with the other candidates (0: never)",
           Bounds::Between(0, 1));
  f.Bool("prune_candidates", &o.prune_candidates,
         "skip the full map of a candidate whose sampled confidence bound cannot win");
  f.Int("candidate_starts", &o.candidate_starts,
        "sign-pattern starts among the competing candidates", Bounds::Between(0, 16));
  f.Int("candidate_starts_limit", &o.candidate_starts_limit,
        "sign-pattern starts tried in all, above candidate_starts (0: off): until a reliable "
        "map is found, those whose map keeps orientation do not count",
        Bounds::Between(0, 64));
  f.Int("max_symmetries", &o.max_symmetries,
        "distinct reflections returned, most confident first (1: one answer)",
        Bounds::Between(1, 16));
  f.Int("num_threads", &o.num_threads, "threads of every stage (results do not depend on it)",
        Bounds::Between(1, 1024));
}

struct StageTime {
  std::string name;
  double seconds = 0;
};

// One Eq. 6 solve of a run: "c1" (step 1.4), "c2" (step 2.3), and "hypothesis_<i>"
// when several hypotheses are scored. The problem is kept (its terms are shared, so
// this is cheap): a caller can re-solve it with another solver, change a weight, or
// save it (problem_io.h).
struct SolveRecord {
  std::string name;
  std::shared_ptr<const FunctionalMapProblem> problem;
  Eigen::MatrixXd start;  // the start it was given; empty: DefaultStart(problem)
  SolverResult result;    // result.C is the solution; converged, termination, gradient_norm
};

// One of several symmetries (DetectOptions::max_symmetries > 1).
struct FoundSymmetry {
  // Where it came from: "pairs:chosen" / "fallback:chosen" (the one-answer run),
  // "pairs:<i>" (candidate involution i of the invariant set), "fallback:<i>"
  // (sign-pattern start i).
  std::string source;
  std::vector<int> vertex_map;             // #V (input numbering)
  Eigen::MatrixXd C;                       // k x k, its C2
  std::vector<std::pair<int, int>> pairs;  // its P1 (input numbering; empty: fallback)
  double involution_rate = 0, distortion = 0, worst_distortion = 0, orientation_reversal = 0,
         confidence = 0;
  bool reliable = false;
};

struct SymmetryResult {
  std::vector<int> vertex_map;  // #V (input numbering): T[v]
  // C1: min(solve_k, k) square on the "pairs" path (the fallback start on "fallback");
  // C2: k x k after ZoomOut (without it, or if the unrefined map verified better, the
  // size Eq. 6 was solved at: refined is false).
  Eigen::MatrixXd C1, C2;
  bool refined = false;                // the map returned is ZoomOut's
  InvariantSet invariant_set;          // vertex ids in the input numbering
  SymmetricPairs pairs;                // P1 (input numbering)
  std::vector<ElectorGroup> electors;  // P_V (input numbering)
  std::vector<VotedPair> voted_pairs;  // P2 (input numbering)
  // The reliable parts of step 1.3, in the prepared shape's numbering: they are
  // functions on its basis (BuildSymmetryProblem takes them). region_of_vertex labels
  // the input's vertices with them: the index of the region pair a vertex lies in, -1
  // outside all (#V, input numbering).
  std::vector<RegionPair> regions;
  std::vector<int> region_of_vertex;
  double eps_sdf = 0;
  double max_geodesic_distance = 0;  // input units
  std::string path;                  // "pairs" or "fallback"
  int hypothesis = 0;                // which hypothesis won (0 = the paper's union)
  std::vector<double> hypothesis_scores;
  double objective = 0;  // Eq. 6 at C2 (before refinement)
  double orthogonality_error = 0;
  // eps = sqrt(area / (20 pi)), the benchmark's threshold (0.126 at unit area).
  double involution_rate = 0;  // fraction of v with |T(T(v)) - v| < eps (Euclidean)
  double distortion = 0;       // mean |d(s, t) - d(T s, T t)| / D over AGD sources
  // The 90th percentile over the AGD sources of their own mean distortion (/ D).
  double worst_distortion = 0;
  // Of the faces T maps onto faces, the fraction it maps with reversed
  // orientation: ~1 for a reflection, ~0 for a rotation or the identity.
  double orientation_reversal = 0;
  // involution_rate x clamp(1.5 - distortion x D / eps, 0, 1)
  //   x clamp((orientation_reversal - 0.5) / 0.4, 0, 1)
  //   x clamp(2 - worst_distortion x D / eps, 0, 1) (verify_worst_sources), in [0, 1];
  // below DetectOptions::min_confidence (0.7): do not trust the map.
  double confidence = 0;
  bool reliable = false;
  std::vector<std::string> repairs;  // what CleanMesh did
  // What the input lacked that a stage needed, and what ran instead (e.g. no SDF ray
  // hit a flat sheet); one line each, as `pcofm detect` prints them.
  std::vector<std::string> warnings;
  // Dropped vertices (other components, isolated vertices) given a mirror by
  // MapSeparateParts, and in how many clusters; 0 when disabled or none.
  int separate_vertices = 0, separate_clusters = 0;
  // retried: the first map was unreliable and a run with a relaxed D_iso bound
  // followed; retry_kept: that run's map is the one returned.
  bool retried = false, retry_kept = false;
  // max_symmetries > 1: the distinct reflections found, most confident first (at most
  // max_symmetries); symmetries[0] is this result's own map. Two maps are the same
  // symmetry if half of the vertices' images agree within eps. A candidate that keeps
  // orientation (a rotation), is half the identity or fixes fewer than 1% of the
  // vertices (an antipodal map) never competes (the one-answer map always does); after
  // the first, unreliable maps are not listed.
  // Empty when max_symmetries is 1.
  std::vector<FoundSymmetry> symmetries;
  // Candidates ran (max_symmetries > 1, or a map less confident than compete_below):
  // how many maps competed (the chosen one included; with compete_below, those run
  // until one reached the bar), and the source (as FoundSymmetry::source) of the one
  // returned; 0 and "" otherwise.
  int candidates_tried = 0;
  // Of those, how many were pruned: with one answer wanted, a candidate whose
  // confidence, estimated on a sample of faces before its full vertex map, cannot reach
  // the best map so far even at its upper bound (SymmetryDetector::EstimateVerification)
  // is not converted.
  int candidates_pruned = 0;
  std::string winner;
  std::vector<StageTime> timings;
  std::vector<SolveRecord> solves;      // in the order they ran
  int num_vertices = 0, num_faces = 0;  // of the cleaned mesh the work ran on
  // The eigenbasis the run used (basis.method): "exact" or "coarse-to-fine", the coarse
  // problem's size and the largest relative residual of its pairs (0 for exact).
  std::string basis_method;
  int basis_coarse_size = 0;
  double basis_residual = 0;
};

// The per-shape data every later stage reads: the cleaned mesh scaled to unit
// area, its eigenbasis, HKS, WKS, AGD (with the per-source distances), SDF and a
// factorised heat-method solver. Computing it is most of the work; runs that
// differ only in the later stages' options (solvers, weights, voting on or off)
// can share one PreparedShape.
struct PreparedShape {
  PreparedShape();
  ~PreparedShape();
  PreparedShape(PreparedShape&&) noexcept;
  PreparedShape& operator=(PreparedShape&&) noexcept;

  CleanedMesh cleaned;  // input numbering <-> work numbering
  Eigen::MatrixXd V;    // #V x 3, centred, unit area
  Eigen::MatrixXi F;    // #F x 3
  double scale = 1;     // V = (cleaned V - centroid) * scale
  Eigenbasis basis;
  Eigen::MatrixXd hks, wks;  // #V x 10, #V x 100
  AgdResult agd;
  Eigen::VectorXd sdf;  // #V, in [0, 1]
  // false: no SDF ray hit the surface (a flat or open sheet); sdf is then 0, and the
  // regions of step 1.3 grow to their geodesic limit without the SDF bound.
  bool sdf_defined = true;
  double max_geodesic_distance = 0;  // unit-area units
  std::unique_ptr<HeatGeodesics> heat;
  std::vector<StageTime> timings;
  int input_vertices = 0;
  Eigen::MatrixXd input_V;  // #V(input) x 3, input units, if clean-up dropped vertices; else empty
};

// The first stages of DetectSymmetry (prepare, basis, descriptors).
// \throw pcofm::Error("mesh", problem) if the mesh cannot be cleaned into a usable
// surface, pcofm::Error(option, problem) for bad options.
PreparedShape PrepareShape(const Mesh& mesh, const DetectOptions& options = {});

// The rest of Algorithm 1 on a prepared shape. Only options of the later stages
// are read (basis, descriptor and clean-up options were used by PrepareShape).
SymmetryResult DetectSymmetry(const PreparedShape& shape, const DetectOptions& options = {});

// The Eq. 6 instance of step 1.4 (the problem C1 solves), built exactly as
// DetectSymmetry builds it: the HKS and WKS preservation columns (descriptor_weight),
// the regional columns of `regions` cut into num_strips strips (region_weight; none
// if `regions` is empty, as on the fallback path), the Laplacian commutativity with
// the eigenvalues divided by the largest one (lambda) and, if orientation_weight > 0,
// the orientation-reversing terms, on the leading solve_k block (solve_k < basis.k).
// `regions` are in the prepared shape's numbering,
// e.g. SymmetryResult::regions of a run on `shape`; then
// OptimizeMap(BuildSymmetryProblem(shape, result.regions, options), solver) with
// solver = options.solver, solver.basis = &shape.basis, reproduces result.C1 (single
// hypothesis, "pairs" path). Step 2.3 adds the voted regions' columns to this problem.
FunctionalMapProblem BuildSymmetryProblem(const PreparedShape& shape,
                                          const std::vector<RegionPair>& regions,
                                          const DetectOptions& options = {});

// PrepareShape + DetectSymmetry.
SymmetryResult DetectSymmetry(const Mesh& mesh, const DetectOptions& options = {});

// Algorithm 1 from step 1.3 with the caller's P1: P1.pairs and P1.stationary, vertex
// ids in the prepared shape's numbering (any vertices, not only the invariant set's),
// are the only hypothesis; no retry. With fewer than min_pairs pairs the fallback runs.
// SymmetryDetector (detector.h) runs the same stages one by one.
SymmetryResult DetectSymmetry(const PreparedShape& shape, const SymmetricPairs& P1,
                              const DetectOptions& options = {});

// Maps every vertex id of a result computed on `shape` (prepared numbering) to the
// input numbering: vertex_map (dropped vertices map to themselves, or by the local
// mirror with separate_parts.enabled), invariant_set, pairs, electors, voted_pairs,
// and fills region_of_vertex. Returns true if MapSeparateParts ran.
bool ToInputNumbering(const PreparedShape& shape, const DetectOptions& options,
                      SymmetryResult* result);

}  // namespace pcofm
