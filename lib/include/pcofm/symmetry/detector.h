// pcofm/symmetry/detector.h - Algorithm 1 stage by stage: SymmetryDetector.
//
// A SymmetryDetector is built from a PreparedShape (pipeline.h: the cleaned unit-area
// mesh, its eigenbasis and descriptors) and owns the work every later stage shares:
// the HKS/WKS columns and orientation operators of Eq. 6, step 1.1 (the invariant set),
// the heat-method distance fields from its points and the SDF threshold eps_SDF. It has
// one method per stage; each returns a typed result that the next one takes, so a
// caller can stop after any stage, replace its result (their own pairs, constraints,
// terms, start or solver) and go on. DetectSymmetry (pipeline.h) is the script
//
//   SymmetryDetector d(shape, options);
//   SymmetricPairs P1 = d.EstablishPairs();                          1.1 - 1.2
//   InitialConstraints c = d.BuildConstraints(P1);                   1.3
//   SolveRecord c1 = d.OptimizeC1(c);                                1.4
//   std::vector<ElectorGroup> e = d.SelectElectors(c1.result.C, c);  1.5
//   VotedConstraints v = d.ElectorsVoting(e, c);                     2.1 - 2.2
//   SolveRecord c2 = d.OptimizeC2(c, v, c1.result.C);                2.3
//   Eigen::MatrixXd C2 = d.RefineZoomOut(c2.result.C);               ZoomOut (beyond the paper)
//   std::vector<int> T = d.ConvertMap(C2, c.regions);                3.1
//   MapVerification check = d.Verify(T);                             confidence
//
// plus what goes beyond the paper (several hypotheses, the fallback start, the retry;
// pipeline.h). Every vertex id a stage takes or returns is in the prepared shape's
// numbering (PreparedShape::cleaned maps it to the input's; ToInputNumbering in
// pipeline.h converts a whole result). The detector keeps references to the shape,
// which must outlive it; its methods are const and may run concurrently.
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "pcofm/fmap/functional_map.h"
#include "pcofm/symmetry/constraints.h"
#include "pcofm/symmetry/electors.h"
#include "pcofm/symmetry/establish_pairs.h"
#include "pcofm/symmetry/invariant_set.h"
#include "pcofm/symmetry/map_verification.h"
#include "pcofm/symmetry/pipeline.h"

namespace pcofm {

namespace internal {
class MapConversion;
}  // namespace internal

// Step 1.3 for one set of symmetric pairs: the reliable parts and their columns.
struct InitialConstraints {
  std::vector<std::pair<int, int>> pairs;  // P1: (a, b), a != b
  std::vector<int> stationary;             // T(v) = v
  std::vector<RegionPair> regions;         // a disk pair per pair, a disk per stationary point
  ConstraintColumns columns;               // k x 2 num_strips per region pair (RegionalConstraints)
};

// Steps 2.1-2.2: the voted pairs P2 and the fixed disks around them.
struct VotedConstraints {
  std::vector<VotedPair> pairs;  // P2
  ConstraintColumns columns;     // k x 2 voted_disk_strips per pair
};

class SymmetryDetector {
 public:
  // Computes the shared work (above). \throw pcofm::Error(option, problem) for bad
  // options (DetectOptions::IsValid).
  explicit SymmetryDetector(const PreparedShape& shape, const DetectOptions& options = {});
  // The same shape and shared work with other options for steps 1.2 on (the retry
  // relaxes pairs.max_mean_distortion). Options that the shared work depends on
  // (invariant_set, orientation_weight, orientation_k, sdf_threshold) are taken from
  // this detector.
  SymmetryDetector WithOptions(const DetectOptions& options) const;

  const PreparedShape& shape() const { return *shape_; }
  const DetectOptions& options() const { return options_; }

  // 1.1 (computed by the constructor).
  const InvariantSet& invariant_set() const;
  // 1.2: P1 over the invariant set, with the candidate involutions ranked.
  SymmetricPairs EstablishPairs() const;
  // 1.2 for one involution of the invariant set (indices into its points): its pairs
  // that pass the WKS test and its stationary points (PairsOfInvolution).
  SymmetricPairs PairsOf(const SymmetricPairs& P1, const std::vector<int>& involution) const;
  // The involutions DetectSymmetry tries, best first: P1's own (if it has pairs), then
  // P1.best_involutions, num_hypotheses at most (at least one if there is any).
  std::vector<std::vector<int>> CandidateInvolutions(const SymmetricPairs& P1) const;

  // 1.3: a disk pair grown by the SDF rule for every pair and stationary point.
  InitialConstraints BuildConstraints(const SymmetricPairs& pairs) const;
  // Eq. 6 with the descriptor, initial regional, Laplacian and orientation terms, and the
  // voted regional term if `voted` has columns. A caller can add terms before solving.
  FunctionalMapProblem MakeProblem(const InitialConstraints& constraints,
                                   const VotedConstraints* voted = nullptr) const;
  // 1.4: C1, the solve of MakeProblem(constraints) from the default start.
  SolveRecord OptimizeC1(const InitialConstraints& constraints) const;
  // The cheap score of a hypothesis: C1 on the leading hypothesis_k block, and the
  // geodesic distortion of the map it induces on the AGD sources (lower is better).
  double ScoreHypothesis(const InitialConstraints& constraints, SolveRecord* record) const;
  // 1.5: P_V, electors sampled in the disks, mapped by C1.
  std::vector<ElectorGroup> SelectElectors(const Eigen::MatrixXd& C1,
                                           const InitialConstraints& constraints) const;
  // 2.1-2.2: WKS-extremum candidates outside the disks vote (ElectorsVoting); the pairs
  // that win become fixed disks. The candidates' heat-method distance fields (#V x
  // about 40 doubles) are kept by the detector and its WithOptions copies, and reused
  // when a later call has exactly the same candidates (competing hypotheses usually do).
  VotedConstraints ElectorsVoting(const std::vector<ElectorGroup>& electors,
                                  const InitialConstraints& constraints) const;
  // 2.3: C2, the solve of MakeProblem(constraints, &voted) from C1.
  SolveRecord OptimizeC2(const InitialConstraints& constraints, const VotedConstraints& voted,
                         const Eigen::MatrixXd& C1) const;
  // The fallback start (no pair): the sign pattern of the first eigenfunctions whose map
  // is the least distorted non-trivial involution, refined by ZoomOut to basis.k.
  // *score: that distortion. Empty if every pattern is near the identity.
  Eigen::MatrixXd FallbackStart(double* score) const;
  // The `count` least distorted sign-pattern starts, best first (FallbackStart is the
  // first), each refined as above; *scores (if given) their distortions. Several
  // starts are different mirrors of a shape with several (max_symmetries).
  std::vector<Eigen::MatrixXd> FallbackStarts(int count, std::vector<double>* scores) const;
  // ZoomOut of the leading zoomout_start_k block of C up to basis.k (refine_zoomout).
  Eigen::MatrixXd RefineZoomOut(const Eigen::MatrixXd& C) const;
  // 3.1: the vertex map of C; with restrict_to_parts, the vertices of a region search
  // the partner region only. The search structures (the embedding's row-major copy,
  // #V x k doubles, and one kd-tree per region run) are kept by the detector and its
  // WithOptions copies for the next conversion, or EstimateVerification, with the same
  // k and regions; the maps are pcofm::ConvertMap's.
  std::vector<int> ConvertMap(const Eigen::MatrixXd& C,
                              const std::vector<RegionPair>& regions) const;
  // The self-check of T (map_verification.h) on this shape.
  MapVerification Verify(const std::vector<int>& T) const;
  // Verify(ConvertMap(C, regions)) estimated on num_faces faces drawn by a fixed hash of
  // their index (VerifyMapOnSample; all faces if there are fewer): the map is converted
  // at the sampled faces' vertices, their images and the AGD sources only, about a
  // quarter of ConvertMap's cost on a 50k-vertex shape.
  // \throw pcofm::Error("num_faces", ...) unless num_faces >= 1.
  SampledVerification EstimateVerification(const Eigen::MatrixXd& C,
                                           const std::vector<RegionPair>& regions,
                                           int num_faces = 2000) const;

  // eps_SDF, the SDF threshold the disks grow by (step 1.3).
  double eps_sdf() const;
  // Seconds the constructor spent: the Eq. 6 terms every solve shares (and eps_SDF), step 1.1, and
  // the distance fields from the invariant set's points (read by step 1.2).
  struct SharedTimes {
    double terms = 0, invariant_set = 0, fields = 0;
  };
  const SharedTimes& shared_times() const;

 private:
  struct Shared;
  SymmetryDetector(const PreparedShape* shape, DetectOptions options,
                   std::shared_ptr<const Shared> shared);
  // ConvertMap's search structures for k and the regions: the last ones built are kept
  // (and shared with the WithOptions copies) for the next conversion that needs the same.
  std::shared_ptr<const internal::MapConversion> Conversion(
      int k, const std::vector<RegionPair>& regions) const;

  const PreparedShape* shape_;
  DetectOptions options_;
  std::shared_ptr<const Shared> shared_;
};

}  // namespace pcofm
