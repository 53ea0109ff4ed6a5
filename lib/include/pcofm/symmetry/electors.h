// pcofm/symmetry/electors.h - Algorithm 1, steps 1.5 and 2.1: symmetry electors and voting.
//
// SelectElectors (Section 4.1.3, last paragraph): the disks of the initial
// pairs are the reliable parts of C1. Inside each pair's disks C1 is turned into
// point pairs with the search limited to the partner disk: for a sample x of
// the source disk, x' = argmin_{y in target disk} ||Phi_y - (Phi C1^T)_x||, and
// likewise from the target disk back. Group i (P_V^i) holds the pairs of
// initial pair i.
//
// ElectorsVoting (Section 4.2): candidates are local maxima of the WKS outside
// the reliable parts. A candidate pair (v_s, v_t) (v_s = v_t allowed: a point on
// the symmetry plane) with WKS difference < wks_threshold is judged by the
// nearest elector group (smallest mean of d(v_s, s_i) and d(v_t, s'_i)); elector
// (s_ij, s'_ij) votes for it when
//   asym = max(|d(v_s, s_ij) - d(v_t, s'_ij)|, |d(v_s, s'_ij) - d(v_t, s_ij)|)   (Eq. 10)
// is below asym_factor (0.07) x the maximum geodesic distance. Pairs with at
// least vote_fraction (1/2) of their group's votes survive; a candidate keeps
// only its best-voted partner. The survivors are P2.
#pragma once

#include <functional>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "pcofm/geometry/eigenbasis.h"
#include "pcofm/option_fields.h"
#include "pcofm/symmetry/constraints.h"

namespace pcofm {

struct ElectorOptions {
  int max_electors_per_group = 40;  // samples per disk (evenly spread over the disk)
};

template <class Fields>  // pcofm/option_fields.h
void DeclareFields(Fields& f, ElectorOptions& o) {
  f.Int("max_electors_per_group", &o.max_electors_per_group, "electors per initial pair",
        Bounds::AtLeast(1));
}

struct ElectorGroup {
  int source = -1, target = -1;               // the initial pair (s_i, s'_i)
  std::vector<std::pair<int, int>> electors;  // (s_ij, s'_ij)
};

// C: k x k functional map, basis: the eigenbasis it is expressed in, regions:
// the reliable disk pairs (stationary regions give no electors).
std::vector<ElectorGroup> SelectElectors(const Eigen::MatrixXd& C, const Eigenbasis& basis,
                                         const std::vector<RegionPair>& regions,
                                         const ElectorOptions& options = {});

struct CandidateOptions {
  int num_energies = 5;      // WKS energies whose local maxima are taken (evenly spread)
  double nms_radius = 0.05;  // x D: a local maximum is the largest value in this ball
  int max_candidates = 200;
};

template <class Fields>  // pcofm/option_fields.h
void DeclareFields(Fields& f, CandidateOptions& o) {
  f.Int("num_energies", &o.num_energies, "WKS energies giving candidates", Bounds::AtLeast(1));
  f.Double("nms_radius", &o.nms_radius, "local-maximum ball / max geodesic", Bounds::Above(0, 1));
  f.Int("max_candidates", &o.max_candidates, "candidate points at most", Bounds::AtLeast(1));
}

// Local maxima of WKS columns outside `excluded` vertices (the reliable parts).
// V, F: the mesh (for geodesic balls along edges); wks: #V x e.
std::vector<int> VotingCandidates(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                                  const Eigen::MatrixXd& wks, const std::vector<bool>& excluded,
                                  double max_geodesic_distance,
                                  const CandidateOptions& options = {});

struct VotingOptions {
  double asym_factor = 0.07;    // delta_1 / max geodesic distance
  double vote_fraction = 0.5;   // votes needed / group size
  double wks_threshold = 0.15;  // max DescriptorDifference of the pair's WKS
};

template <class Fields>  // pcofm/option_fields.h
void DeclareFields(Fields& f, VotingOptions& o) {
  f.Double("asym_factor", &o.asym_factor, "vote if asym < this x max geodesic (0.07)",
           Bounds::Positive());
  f.Double("vote_fraction", &o.vote_fraction, "votes needed / group size (0.5)",
           Bounds::Between(0, 1));
  f.Double("wks_threshold", &o.wks_threshold, "max WKS difference of a pair (0.15)",
           Bounds::Positive());
}

struct VotedPair {
  int source = -1, target = -1;
  int group = -1;
  int votes = 0;
  int group_size = 0;
};

// candidates: vertex ids; distance(candidate_index) must return the #V distance
// field from candidates[candidate_index]; groups from SelectElectors; wks #V x e.
std::vector<VotedPair> ElectorsVoting(const std::vector<int>& candidates,
                                      const std::function<const Eigen::VectorXd&(int)>& distance,
                                      const std::vector<ElectorGroup>& groups,
                                      const Eigen::MatrixXd& wks, double max_geodesic_distance,
                                      const VotingOptions& options = {});

}  // namespace pcofm
