// pcofm/geometry/agd.h - Average Geodesic Distance (Zhang et al. 2005 / Kim et al. 2010).
//
//   AGD(x) = (1/|S|) sum_{s in S} d_g(x, s),  S = geodesic farthest-point samples
// AGD is large at the extremities of a shape (finger tips, tail, ears) and
// smallest near its "centre". The per-source distances are kept: the later
// stages reuse them (max geodesic distance, distortion checks).
//
// S is chosen by pruned-Dijkstra farthest-point sampling (first sample: the
// vertex farthest from vertex 0), whatever `method`; `method` sets how the
// distance columns are measured (kDijkstra: edge paths, on up to 2 threads;
// kHeat: one batched HeatGeodesics::DistanceMatrix; kExact: CGAL, slow).
// A vertex averages over the sources it can reach (other components: +inf
// distances are skipped). Columns are stored as float (#V x 150 x 4 bytes =
// 31.5 MB on a 52k-vertex mesh); the sums are in double.
// \throw pcofm::Error("num_sources", ...) unless 1 <= num_sources <= number of
// vertices in faces. Vertices in no face get AGD 0 and are never sources.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "pcofm/geometry/geodesics.h"
#include "pcofm/option_fields.h"

namespace pcofm {

struct AgdOptions {
  int num_sources = 150;
  GeodesicMethod method = GeodesicMethod::kDijkstra;
  bool normalize = true;  // divide by the maximum, so AGD is in (0, 1]
};

template <class Fields>  // pcofm/option_fields.h
void DeclareFields(Fields& f, AgdOptions& o) {
  f.Int("num_sources", &o.num_sources, "AGD farthest-point sources", Bounds::AtLeast(1));
  f.Choice("method", &o.method, "how AGD measures distances",
           {{"dijkstra", GeodesicMethod::kDijkstra},
            {"heat", GeodesicMethod::kHeat},
            {"exact", GeodesicMethod::kExact}});
  f.Bool("normalize", &o.normalize, "divide by the maximum, so AGD is in (0, 1]");
}

struct AgdResult {
  Eigen::VectorXd agd;               // #V
  std::vector<int> sources;          // the farthest-point samples used
  Eigen::MatrixXf source_distances;  // #V x sources.size(), distance from each sample
  double max_geodesic_distance = 0;  // max finite entry of source_distances: the diameter estimate
};

// V: #V x 3, F: #F x 3.
AgdResult AverageGeodesicDistance(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                                  const AgdOptions& options = {});

}  // namespace pcofm
