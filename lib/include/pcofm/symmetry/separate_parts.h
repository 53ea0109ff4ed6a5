// pcofm/symmetry/separate_parts.h - the map on the parts the pipeline did not see.
//
// DetectSymmetry works on the largest connected component (CleanMesh). Character
// meshes often carry more pieces: eyes, teeth, gums, buttons, and vertices no face
// uses (TOSCA's gorillas: 37 separate shells in the head and 1,328 isolated
// vertices). Nothing intrinsic links such a piece to the body, so its mirror is found
// in space, from the map on the body around it:
//
//   1. Clusters: dropped vertices in the same or adjacent cells of a grid with
//      cells of cluster_radius x eps are linked, transitively (so two vertices closer
//      than cluster_radius x eps are always in one cluster). A cluster is placed as a
//      whole, so that its pieces keep their arrangement (a row of teeth moves as one).
//   2. Local mirror: the body vertices within (extent + anchor_radius x eps) of the
//      cluster's centroid (at least min_anchors of the nearest) and their images
//      under the body map give an orthogonal Procrustes fit  x -> Q (x - p) + q,
//      Q in O(3) (a reflection has det Q = -1; it is not forced), refitted once
//      without the anchors whose residual exceeds 3 x the median.
//   3. ICP: the placed cluster is aligned rigidly (det +1, trimmed at 3 x the median
//      residual) onto the set of all dropped vertices, so the small error of the
//      local fit does not send a tooth onto its neighbour.
//   4. Each dropped vertex goes to the dropped vertex nearest its placed position.
//
// eps is the benchmark's length scale sqrt(area(body) / (20 pi)) in V's units.
// The body map is not changed. The result is a map on every vertex; on the dropped
// vertices it is not forced to be an involution.
#pragma once

#include <vector>

#include <Eigen/Core>
#include "pcofm/option_fields.h"

namespace pcofm {

struct SeparatePartsOptions {
  bool enabled = true;
  double cluster_radius = 0.5;  // x eps: grid cell of the clustering
  double anchor_radius = 1.0;   // x eps: body vertices this far beyond the cluster's extent
  int min_anchors = 50;         // at least this many nearest body vertices
  int icp_iterations = 30;
};

template <class Fields>  // pcofm/option_fields.h
void DeclareFields(Fields& f, SeparatePartsOptions& o) {
  f.Bool("enabled", &o.enabled,
         "map dropped pieces (eyes, teeth, isolated vertices) by the local mirror");
  f.Double("cluster_radius", &o.cluster_radius,
           "x eps: grid cell that links dropped vertices into clusters", Bounds::Positive());
  f.Double("anchor_radius", &o.anchor_radius,
           "x eps: body vertices around a cluster that fit its mirror", Bounds::Positive());
  f.Int("min_anchors", &o.min_anchors, "at least this many body vertices", Bounds::AtLeast(1));
  f.Int("icp_iterations", &o.icp_iterations,
        "rigid ICP steps of a placed cluster onto the dropped vertices", Bounds::AtLeast(0));
}

struct SeparatePartsResult {
  std::vector<int> map;  // #V: the body map, extended to the dropped vertices
  int clusters = 0;      // clusters of dropped vertices placed
  int vertices = 0;      // dropped vertices mapped
};

// V: #V x 3; map: #V, read only where body[v] (an index of a body vertex there);
// body: #V, true for the vertices the map was computed on (at least 4).
// \throw pcofm::Error("map", problem) for wrong sizes or indices.
SeparatePartsResult MapSeparateParts(const Eigen::MatrixXd& V, const std::vector<int>& map,
                                     const std::vector<bool>& body, double eps,
                                     const SeparatePartsOptions& options = {});

}  // namespace pcofm
