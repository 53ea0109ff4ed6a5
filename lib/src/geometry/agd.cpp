#include "pcofm/geometry/agd.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "geometry/edge_graph.h"
#include "mesh/mesh_checks.h"
#include "pcofm/error.h"
#include "pcofm/parallel.h"

namespace pcofm {

AgdResult AverageGeodesicDistance(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                                  const AgdOptions& options) {
  internal::CheckTriangleMesh(V, F);
  const int n = static_cast<int>(V.rows());
  std::vector<char> in_face(static_cast<size_t>(n), 0);
  for (Eigen::Index t = 0; t < F.rows(); ++t)
    for (int c = 0; c < 3; ++c) in_face[F(t, c)] = 1;
  const int usable = static_cast<int>(std::count(in_face.begin(), in_face.end(), 1));
  if (options.num_sources < 1 || options.num_sources > usable)
    throw Error("num_sources",
                "source count must be between 1 and the number of vertices in faces");
  internal::CheckAllocation(n, options.num_sources,
                            options.method == GeodesicMethod::kDijkstra ? 4 : 12, "num_sources");
  AgdResult r;
  // The samples always come from (pruned) Dijkstra farthest-point sampling: cheap,
  // and the choice of samples barely depends on the metric. The distance columns
  // use the requested method.
  const auto g = internal::BuildEdgeGraph(V, F);
  r.sources = internal::FarthestPointSamples(g, options.num_sources, -1);
  const int m = static_cast<int>(r.sources.size());
  r.source_distances.resize(n, m);
  if (options.method == GeodesicMethod::kDijkstra) {
    ParallelFor(m, [&](int j) {
      Eigen::VectorXd d(n);
      internal::Dijkstra(g, {r.sources[j]}, d.data());
      r.source_distances.col(j) = d.cast<float>();
    });
  } else if (options.method == GeodesicMethod::kHeat) {
    r.source_distances = HeatGeodesics(V, F).DistanceMatrix(r.sources).cast<float>();
  } else {
    r.source_distances = ExactGeodesicDistances(V, F, r.sources).cast<float>();
  }

  // Mean over the sources each vertex can reach, summed in double in source order.
  r.agd = Eigen::VectorXd::Zero(n);
  double max_d = 0;
  for (int v = 0; v < n; ++v) {
    double sum = 0;
    int reached = 0;
    for (int j = 0; j < m; ++j) {
      const float d = r.source_distances(v, j);
      if (!std::isfinite(d)) continue;
      sum += d;
      ++reached;
      if (d > max_d) max_d = d;
    }
    r.agd(v) = reached > 0 ? sum / reached : 0.0;
  }
  r.max_geodesic_distance = max_d;
  if (options.normalize) {
    const double mx = r.agd.maxCoeff();
    if (mx > 0) r.agd /= mx;
  }
  return r;
}

}  // namespace pcofm
