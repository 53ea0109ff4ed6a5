// pcofm/symmetry/establish_pairs.h - Algorithm 1, step 1.2: P1 <- EstablishPairs(V, HKS, WKS, AGD).
//
// Section 4.1.2 of the paper. Every map T: V -> V of the invariant set (all n!
// permutations; n = |V| <= 9 in practice) is scored by
//   d_iso(T) = max_{i != s} |d(v_i, v_s) - d(T v_i, T v_s)|                (Eq. 7, 9)
//   D_iso(T) = mean_{i != s} |d(v_i, v_s) - d(T v_i, T v_s)|               (Eq. 8, 9)
// with geodesics normalised by the maximum geodesic distance, and by the mean
// descriptor differences mean_i delta(x(v_i), x(T v_i)) for x = AGD, HKS, WKS,
// delta(a, b) = ||a - b|| / max(||a||, ||b||). A map is bad if d_iso or D_iso
// exceeds its threshold, or if all three descriptor differences exceed theirs.
// The surviving maps are "ambiguous" (the identity, the symmetry, and partial
// symmetries like swapping only the front legs of a horse, Fig. 5). Their
// non-fixed points give the symmetric pairs P1, their fixed points the
// stationary points; a point claimed by two different partners keeps the one
// of the lowest-distortion map. The identity is left out of the threshold
// curves (its exact zeros would be the first jump).
//
// Thresholds are automatic (Fig. 6): sort the values of all maps, smooth the
// sorted curve, and take the value at the first maximum of its gradient
// (AutomaticThreshold). Enumerating only involutions (T o T = id, which every
// reflection restricted to V is) is an option: it scores 2,620 maps instead of
// 362,880 for n = 9 and changes the thresholds' statistics, so it is off by
// default; above max_points points it is the rule.
//
// The search scales with the set (beyond the paper). The maps the selection needs
// (those within the D_iso bound, and the eight least distorted involutions) are
// found by a depth-first branch and bound: a partial map's distortion sum over the
// point pairs already assigned, plus each unassigned point's cheapest image against
// them, is a lower bound of the full map's, so a branch whose bound exceeds the D_iso
// bound (or the current eighth best) is cut. Its cost follows the number of maps
// within the bound. Only the
// threshold curve needs every map: it is enumerated while there are at most
// curve_enumeration_limit maps (n <= 9 for permutations, as in the paper; n <= 12
// for involutions); beyond, it is a fixed random sample of curve_samples maps plus
// the low end the search found, and the ambiguous maps are searched below the
// thresholds it gives. On sets small enough to enumerate, the result is the
// enumeration's, field for field (tests/establish_pairs_test.cpp). Times in
// docs/pipeline.md (tests/bench/establish_pairs_bench.cpp): 0.025 s for the generated
// insect's 10 points (10! = 4.2 s to enumerate), 0.13 s for 24 mirrored points with
// thousands of partial symmetries within the bound.
#pragma once

#include <utility>
#include <vector>

#include <Eigen/Core>
#include "pcofm/option_fields.h"

namespace pcofm {

struct ThresholdOptions {
  // Smoothing of the sorted curve: a Gaussian (three box passes) with this
  // sigma, in samples.
  double smoothing = 1.0;
  // Only a gradient peak at least this fraction of the curve's largest
  // gradient counts as "the first maximum" (noise on the flat part is skipped).
  double min_peak_fraction = 0.05;
};

template <class Fields>  // pcofm/option_fields.h
void DeclareFields(Fields& f, ThresholdOptions& o) {
  f.Double("smoothing", &o.smoothing, "sorted-curve smoothing (samples)", Bounds::AtLeast(0));
  f.Double("min_peak_fraction", &o.min_peak_fraction,
           "gradient peak needed, as a fraction of the largest", Bounds::Between(0, 1));
}

// Sorted-curve threshold of Fig. 6. Returns the value at the first local
// maximum of the smoothed gradient (values need not be sorted).
double AutomaticThreshold(std::vector<double> values, const ThresholdOptions& options = {});

enum class MapSearchMethod {
  kBranchAndBound,  // search the bounded maps; enumerate only for a small set's curve
  kEnumerate,       // score every map (the paper; at most 16 points)
};

enum class PairSelection {
  kUnionOfAmbiguous,   // the paper: union of the pairs of every ambiguous map
  kLargestInvolution,  // the involution with the most similar pairs within a distortion bound
};

struct EstablishPairsOptions {
  PairSelection selection = PairSelection::kLargestInvolution;
  // kLargestInvolution: bound on the involution's mean distortion D_iso (a
  // fraction of the maximum geodesic distance). Deformation distorts a true
  // symmetry by ~0.01-0.02; pairing a hand with a foot by ~0.1.
  double max_mean_distortion = 0.04;
  // kLargestInvolution: pairs of other bounded involutions join the selected one
  // while the combined map's D_iso stays below this factor x max_mean_distortion
  // (0: no extension). Under deformation the full reflection can exceed the bound
  // while each partial one stays below it (TOSCA cat3; the measurement of 1.5
  // against 0 is in docs/pipeline.md).
  double union_distortion_factor = 1.5;
  bool involutions_only = false;
  int max_points = 10;  // more points than this: involutions only (n! explodes)
  MapSearchMethod search = MapSearchMethod::kBranchAndBound;
  // The threshold curve enumerates every map while there are at most this many,
  // else it samples curve_samples random maps (see the top of this file).
  int curve_enumeration_limit = 362880;  // 9!
  int curve_samples = 50000;
  // Each branch-and-bound search stops after this many nodes (SymmetricPairs::
  // search_truncated says so, and a warning is logged): a bound on the time a set
  // of near-identical points can take.
  int search_node_limit = 5000000;
  ThresholdOptions threshold;
  // Beyond the paper: a pair (a, b) enters P1 only if its points look alike:
  // delta(WKS(a), WKS(b)) below pair_wks_threshold (0.15, the WKS filter the
  // paper applies to the voted pairs), or below pair_wks_max with a and b each
  // other's most similar point of the set (limbs in different poses - an open
  // and a closed hand - differ more than 0.15, yet still match each other
  // best). A map-level average would let one dissimilar pair pass when the
  // map's other points agree. pair_wks_threshold <= 0 disables the check.
  double pair_wks_threshold = 0.15;
  double pair_wks_max = 0.5;
  // A mutual best WKS match at or above pair_wks_max still enters when its HKS
  // difference delta(HKS(a), HKS(b)) is below pair_hks_max (<= 0: never). Two sides
  // triangulated differently disagree at the WKS's fine energies (a remeshed human's
  // hands: 0.50-0.70), while the HKS, dominated by the coarse scales, still agrees. On
  // TOSCA at four triangulations (docs/benchmark.md, "Another triangulation") the
  // mutual best pairs above 0.5 that are true mirror pairs have HKS differences up to
  // 0.12, and the false ones (a dog's snout and ear) from 0.15.
  double pair_hks_max = 0.13;
  // Two unpaired points that would both be stationary but pass the pair test above
  // (they look alike) are neither: they may be a mirror pair whose swap exceeds the
  // distortion bound (remeshed TOSCA cat10's front paws), and a stationary point's
  // region is constrained onto itself. Off with the pair test (pair_wks_threshold <= 0,
  // as in DetectOptions::Paper()).
  bool free_look_alikes = true;
};

template <class Fields>  // pcofm/option_fields.h
void DeclareFields(Fields& f, EstablishPairsOptions& o) {
  f.Bool("involutions_only", &o.involutions_only, "score involutions only, not all n! maps");
  f.Int("max_points", &o.max_points, "above this many points, involutions only (n! maps)",
        Bounds::Between(1, 12));
  f.Choice(
      "search", &o.search, "branch: branch and bound; enumerate: every map (<= 16 points)",
      {{"branch", MapSearchMethod::kBranchAndBound}, {"enumerate", MapSearchMethod::kEnumerate}});
  f.Int("curve_enumeration_limit", &o.curve_enumeration_limit,
        "threshold curve: enumerate up to this many maps, else sample", Bounds::AtLeast(1));
  f.Int("curve_samples", &o.curve_samples, "threshold curve: random maps when not enumerated",
        Bounds::AtLeast(1));
  f.Int("search_node_limit", &o.search_node_limit, "branch-and-bound nodes per search at most",
        Bounds::AtLeast(1));
  f.Group("threshold", &o.threshold);
  f.Choice("selection", &o.selection,
           "largest: the largest similar involution; union: the paper's union of ambiguous maps",
           {{"largest", PairSelection::kLargestInvolution},
            {"union", PairSelection::kUnionOfAmbiguous}});
  f.Double("max_mean_distortion", &o.max_mean_distortion,
           "largest: bound on the involution's D_iso", Bounds::Positive());
  f.Double("union_distortion_factor", &o.union_distortion_factor,
           "largest: other pairs join while D_iso <= factor x bound (0: off)", Bounds::AtLeast(0));
  f.Double("pair_wks_max", &o.pair_wks_max,
           "P1 pairs between the threshold and this must be mutual best WKS matches",
           Bounds::AtLeast(0));
  f.Bool("free_look_alikes", &o.free_look_alikes,
         "unpaired look-alike points (pair test) are not stationary");
  f.Double("pair_hks_max", &o.pair_hks_max,
           "mutual best P1 pairs above pair_wks_max enter below this HKS difference (<= 0: "
           "never)",
           Bounds::Any());
  f.Double("pair_wks_threshold", &o.pair_wks_threshold,
           "max WKS difference of a P1 pair (<= 0: off)", Bounds::Any());
}

struct PointMapScore {
  std::vector<int> image;      // image[i] = index (into V) of T(v_i)
  double max_distortion = 0;   // d_iso
  double mean_distortion = 0;  // D_iso
  double agd_difference = 0;
  double hks_difference = 0;
  double wks_difference = 0;
  bool is_identity() const;
  bool is_involution() const;
};

struct PairThresholds {
  double max_distortion = 0, mean_distortion = 0;
  double agd = 0, hks = 0, wks = 0;
};

struct SymmetricPairs {
  std::vector<std::pair<int, int>>
      pairs;                    // P1 as vertex ids (a, b), a != b, each unordered pair once
  std::vector<int> stationary;  // vertex ids with T(v) = v
  std::vector<int> involution;  // over V (indices into V): the union as one map
  std::vector<PointMapScore> ambiguous;  // the surviving maps, best (lowest D_iso) first
  PointMapScore selected;  // kLargestInvolution: the chosen involution (empty image if none)
  std::vector<PointMapScore> best_involutions;  // lowest-D_iso non-identity involutions (for
                                                // hypotheses), best first
  PairThresholds thresholds;
  long long maps_scored = 0;      // maps on the threshold curve
  long long search_nodes = 0;     // branch-and-bound nodes visited
  bool search_truncated = false;  // a search stopped at search_node_limit
  // n x n over the invariant set: descriptor differences delta and normalised
  // geodesic distances, for inspection.
  Eigen::MatrixXd hks_difference, wks_difference, geodesic;
};

// points: the invariant set (vertex ids, n); geodesic: n x n distances between
// them divided by the maximum geodesic distance; agd: n; hks: n x s; wks: n x e
// (rows are the descriptors at the points).
SymmetricPairs EstablishPairs(const std::vector<int>& points, const Eigen::MatrixXd& geodesic,
                              const Eigen::VectorXd& agd, const Eigen::MatrixXd& hks,
                              const Eigen::MatrixXd& wks,
                              const EstablishPairsOptions& options = {});

// Scores one map over V (image[i] = index of T(v_i)), as above.
PointMapScore ScorePointMap(const std::vector<int>& image, const Eigen::MatrixXd& geodesic,
                            const Eigen::VectorXd& agd, const Eigen::MatrixXd& hks,
                            const Eigen::MatrixXd& wks);

// The pairs and stationary points of one involution of the invariant set (inv[i]: the
// index of the image of points[i]), as vertex ids in SymmetricPairs::pairs and
// ::stationary (the other fields are left empty). A pair enters if SimilarPair accepts
// it; a dissimilar pair is dropped and its points are not stationary either. A fixed
// point is stationary if it is equidistant (within tolerance, in the units of the n x n
// `geodesic`) from the two points of every accepted pair and (free_look_alikes) no other
// such point passes the pair test with it.
SymmetricPairs PairsOfInvolution(const std::vector<int>& points, std::vector<int> inv,
                                 const Eigen::MatrixXd& geodesic, double tolerance,
                                 const Eigen::MatrixXd& wks_difference,
                                 const EstablishPairsOptions& options = {},
                                 const Eigen::MatrixXd& hks_difference = Eigen::MatrixXd());

// The pair test above, on the n x n WKS and HKS differences of the invariant set
// (SymmetricPairs::wks_difference, ::hks_difference). Without the HKS differences
// (an empty matrix) a pair at or above pair_wks_max never enters.
bool SimilarPair(const Eigen::MatrixXd& wks_difference, int i, int j,
                 const EstablishPairsOptions& options,
                 const Eigen::MatrixXd& hks_difference = Eigen::MatrixXd());

// delta(a, b) = ||a - b|| / max(||a||, ||b||), 0 if both are zero.
double DescriptorDifference(const Eigen::VectorXd& a, const Eigen::VectorXd& b);

}  // namespace pcofm
