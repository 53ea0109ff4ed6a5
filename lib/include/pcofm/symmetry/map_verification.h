// pcofm/symmetry/map_verification.h - how far a vertex map T: V -> V is from an isometric
// reflection, without ground truth: the detector's confidence.
//
// On a shape V (#V x 3, unit area, so eps = sqrt(area / (20 pi)) = 0.126 is the
// benchmark's threshold) with faces F (#F x 3) and the AGD sources S with their
// distance columns (agd.h), for T (#V, T[v] the image of v):
//   involution_rate       fraction of v with |T(T(v)) - v| < eps (Euclidean, which
//                         bounds the geodesic distance from below)
//   distortion            mean over source pairs (s, t) of |d(s, T t) - d(T s, t)| / D,
//                         zero for any isometric involution, large for a map that
//                         mixes a symmetry on one part with the identity on another
//   worst_distortion      the 90th percentile over the sources s of their own mean
//                         distortion, mean over t of |d(s, T t) - d(T s, t)| / D: a map
//                         wrong on one limb (a knee kept on its side while the feet
//                         swap) is distorted there, and the mean over all pairs dilutes it
//   orientation_reversal  of the faces (a, b, c) that T maps onto faces, the fraction
//                         mapped onto (c, b, a): ~1 for a reflection, ~0 for a rotation
//                         (a table's half-turn) or the identity; 1 when fewer than 10
//                         faces map onto faces (too noisy to tell)
//   confidence = involution_rate x clamp(1.5 - distortion D / eps, 0, 1)
//                x clamp((orientation_reversal - 0.5) / 0.4, 0, 1)
//                [x clamp(2 - worst_distortion D / eps, 0, 1) with worst_sources], in [0, 1];
//   reliable = confidence >= min_confidence (DetectOptions::min_confidence, 0.7).
// A correct map is noisy at the eps scale (TOSCA wolf2 and dog5, 99.5-100% of the
// benchmark points right: T(T(v)) within eps for 96-97% of v, distortion 0.33-0.39
// eps), while a map that swaps a limb wrongly is off by a limb's length, many eps.
// The worst decile of a correct map's sources stays below 1 eps (SCAPE remeshed to
// 7k vertices: at most 0.91 eps on the 60 maps above 90% of the benchmark points);
// the two maps there that were right on most of the body but wrong on a part (the
// knees, the head) reach 1.17-1.24 eps while their mean is 0.67-0.74 eps
// (docs/pipeline.md, section 3, "The worst sources").
#pragma once

#include <vector>

#include <Eigen/Core>

#include "pcofm/geometry/agd.h"

namespace pcofm {

struct MapVerification {
  double involution_rate = 0;
  double distortion = 0;        // / D, the maximum geodesic distance
  double worst_distortion = 0;  // / D: the 90th percentile of the sources' own distortion
  double orientation_reversal = 0;
  double confidence = 0;
  bool reliable = false;  // confidence >= min_confidence
};

// V: #V x 3 at unit area; D: the maximum geodesic distance of V (agd.max_geodesic_distance).
// worst_sources: the worst_distortion factor is part of the confidence.
MapVerification VerifyMap(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, const AgdResult& agd,
                          double D, const std::vector<int>& T, double min_confidence = 0.7,
                          bool worst_sources = true);

// The same measures estimated on a sample, for T known (>= 0) only on the AGD sources,
// on the vertices of `faces` (rows of F) and on those vertices' images (-1 elsewhere,
// e.g. from ConvertMapAt): the involution rate over the sampled faces' vertices, the
// orientation over the sampled faces that T maps onto faces, the distortion exactly
// (it needs only the sources). The orientation is the noisy one: a reflection maps
// only ~5% of a 50k-vertex mesh's faces exactly onto faces, ~100 of 2,000 sampled.
// confidence_bound: the confidence with the involution rate and the orientation
// fraction each raised by three binomial standard errors (sqrt(max(p(1-p), 1/n) / n);
// the orientation term is 1 when fewer than 10 sampled faces map onto faces): a map
// whose bound is below a rival's confidence is very unlikely to beat it.
// \throw pcofm::Error("map", ...) if T is -1 where the sample needs it.
struct SampledVerification {
  MapVerification estimate;
  double confidence_bound = 1;
  int faces_mapped = 0;  // sampled faces T maps onto faces
};
SampledVerification VerifyMapOnSample(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                                      const AgdResult& agd, double D, const std::vector<int>& T,
                                      const std::vector<int>& faces, double min_confidence = 0.7,
                                      bool worst_sources = true);
// The vertices VerifyMapOnSample needs T at, before their images: the sources and the
// vertices of `faces`, sorted, without repeats.
std::vector<int> SampleVertices(const Eigen::MatrixXi& F, const AgdResult& agd,
                                const std::vector<int>& faces);

// The measures one by one. tolerance: eps in V's units.
double InvolutionRate(const Eigen::MatrixXd& V, const std::vector<int>& T, double tolerance);
double OrientationReversal(const Eigen::MatrixXi& F, const std::vector<int>& T);
// image[i] = T(agd.sources[i]).
double SourceDistortion(const AgdResult& agd, const std::vector<int>& image, double D);
// The 90th percentile over the sources of their own mean distortion (worst_distortion).
double WorstSourceDistortion(const AgdResult& agd, const std::vector<int>& image, double D);
// Mean d(s, T s) / D over the sources: how far the map moves points (~0: the identity).
double SourceDisplacement(const AgdResult& agd, const std::vector<int>& image, double D);

}  // namespace pcofm
