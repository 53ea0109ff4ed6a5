// Internal: ConvertMap's search structures, built once and kept.
//
// ConvertMap (pcofm/fmap/convert_map.h) searches nearest neighbours in the spectral
// embedding, restricted by the reliable regions. What it builds before the first query
// depends only on the basis's first k functions, the faces and the regions, not on C:
//  - a SpectralSearch: the embedding as a row-major copy (#V x k doubles) and the mesh's
//    edge graph;
//  - a MapConversion: that search plus one kd-tree per run of SearchRuns (the rest ->
//    the rest, each disk -> its partner and back).
// A caller that converts several maps with the same k and the same regions (a
// candidate's sampled estimate and then its full map, or fallback starts, which have no
// regions) builds them once. The maps are those of ConvertMap / ConvertMapAt, entry for
// entry: the searches and their order are the same. Convert is const and may run
// concurrently.
#pragma once

#include <memory>
#include <vector>

#include <Eigen/Core>

#include "fmap/spectral_search.h"
#include "pcofm/fmap/convert_map.h"
#include "pcofm/geometry/eigenbasis.h"
#include "pcofm/symmetry/constraints.h"

namespace pcofm::internal {

// C's size k. \throw pcofm::Error("C", ...) unless C is square.
int SquareSize(const Eigen::MatrixXd& C);

// The search over basis.eigenvectors' first k columns (k <= basis.k()).
std::shared_ptr<const SpectralSearch> MakeSpectralSearch(const Eigenbasis& basis, int k,
                                                         const Eigen::MatrixXi& F,
                                                         const ConvertMapOptions& options);

// The same regions as far as ConvertMap's searches go: the same vertex lists and centres.
bool SameSearchRegions(const std::vector<RegionPair>& a, const std::vector<RegionPair>& b);

class MapConversion {
 public:
  MapConversion(std::shared_ptr<const SpectralSearch> search,
                const std::vector<RegionPair>& regions, bool restrict_to_parts);

  // ConvertMap(C, ...) (wanted empty) or ConvertMapAt at the vertices with wanted[v]
  // (with `images`, also at their images). C: k x k, k = the search's dimension.
  std::vector<int> Convert(const Eigen::MatrixXd& C, std::vector<char> wanted, bool images) const;

  int k() const { return static_cast<int>(search_->points().cols()); }
  const std::shared_ptr<const SpectralSearch>& search() const { return search_; }
  const std::vector<RegionPair>& regions() const { return regions_; }
  bool restrict_to_parts() const { return restrict_to_parts_; }

 private:
  struct Run {
    std::vector<int> sources, targets;
    SpectralSearch::TargetIndex index;
    bool indexed = false;
  };
  std::shared_ptr<const SpectralSearch> search_;
  std::vector<RegionPair> regions_;
  bool restrict_to_parts_;
  std::vector<Run> runs_;
};

}  // namespace pcofm::internal
