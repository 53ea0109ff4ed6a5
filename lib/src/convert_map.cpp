#include "pcofm/convert_map.h"

#include "pcofm/error.h"

namespace pcofm {

std::vector<int> ConvertMap(const Eigen::MatrixXd& C, const Eigenbasis& basis,
                            const std::vector<RegionPair>& regions,
                            const ConvertMapOptions& options) {
  const int k = static_cast<int>(C.rows());
  if (C.cols() != k || k > basis.k()) throw Error("C", "must be square and at most the basis size");
  const Eigen::MatrixXd phi = basis.eigenvectors.leftCols(k);
  if (!options.restrict_to_parts || regions.empty())
    return FunctionalToPointwise(C, phi, options.search);
  const int n = static_cast<int>(phi.rows());
  std::vector<bool> in_part(n, false);
  std::vector<SearchGroup> groups;
  for (const auto& p : regions) {
    if (p.source.vertices.empty() || p.target.vertices.empty()) continue;
    for (int v : p.source.vertices) in_part[v] = true;
    for (int v : p.target.vertices) in_part[v] = true;
    groups.push_back({p.source.vertices, p.target.vertices});
    if (p.source.center != p.target.center)
      groups.push_back({p.target.vertices, p.source.vertices});
  }
  SearchGroup rest;
  for (int v = 0; v < n; ++v)
    if (!in_part[v]) rest.sources.push_back(v);
  rest.targets = rest.sources;
  if (!rest.sources.empty()) groups.insert(groups.begin(), std::move(rest));
  return FunctionalToPointwise(C, phi, groups, /*unrestricted_rest=*/true, options.search);
}

}  // namespace pcofm
