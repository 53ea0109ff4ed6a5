#include "pcofm/symmetry/map_verification.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <tuple>
#include <unordered_map>

#include "pcofm/error.h"

namespace pcofm {

namespace {

// The benchmark's threshold at unit area, sqrt(1 / (20 pi)).
const double kEps = 1.0 / std::sqrt(20.0 * M_PI);

// Over the vertices `vertices` (all when null).
double InvolutionRateOn(const Eigen::MatrixXd& V, const std::vector<int>& T, double tolerance,
                        const std::vector<int>* vertices) {
  const size_t count = vertices ? vertices->size() : T.size();
  int good = 0;
  for (size_t i = 0; i < count; ++i) {
    const int v = vertices ? (*vertices)[i] : static_cast<int>(i);
    if ((V.row(T[T[v]]) - V.row(v)).norm() < tolerance) ++good;
  }
  return count == 0 ? 0.0 : static_cast<double>(good) / static_cast<double>(count);
}

// Over the faces `subset` (rows of F; all when null). *mapped: how many of them T maps
// onto faces (either orientation).
double OrientationReversalOn(const Eigen::MatrixXi& F, const std::vector<int>& T,
                             const std::vector<int>* subset, long long* mapped = nullptr) {
  // (a, b, c) rotated to start at the smallest, packed 21 bits per index (exact up
  // to 2^21 vertices; beyond, unsigned arithmetic wraps and distinct faces may
  // rarely share a key, which only blurs the fraction).
  std::unordered_map<unsigned long long, int> faces;
  auto key = [](int a, int b, int c) {
    if (b < a && b < c)
      std::tie(a, b, c) = std::make_tuple(b, c, a);
    else if (c < a && c < b)
      std::tie(a, b, c) = std::make_tuple(c, a, b);
    const auto u = [](int x) { return static_cast<unsigned long long>(x); };
    return (u(a) << 42) ^ (u(b) << 21) ^ u(c);
  };
  faces.reserve(static_cast<size_t>(F.rows()));
  for (Eigen::Index f = 0; f < F.rows(); ++f) faces.emplace(key(F(f, 0), F(f, 1), F(f, 2)), 1);
  long long kept = 0, reversed = 0;
  const Eigen::Index count = subset ? static_cast<Eigen::Index>(subset->size()) : F.rows();
  for (Eigen::Index i = 0; i < count; ++i) {
    const Eigen::Index f = subset ? (*subset)[static_cast<size_t>(i)] : i;
    const int a = T[F(f, 0)], b = T[F(f, 1)], c = T[F(f, 2)];
    if (a == b || b == c || a == c) continue;
    kept += faces.count(key(a, b, c));
    reversed += faces.count(key(c, b, a));
  }
  if (mapped != nullptr) *mapped = kept + reversed;
  if (kept + reversed < 10) return 1.0;
  return static_cast<double>(reversed) / static_cast<double>(kept + reversed);
}

double DistortionConfidence(double distortion, double D) {
  return std::clamp(1.0 - (distortion * D / kEps - 0.5) / 1.0, 0.0, 1.0);
}
double WorstSourceConfidence(double worst_distortion, double D) {
  return std::clamp(2.0 - worst_distortion * D / kEps, 0.0, 1.0);
}
double OrientationConfidence(double orientation_reversal) {
  return std::clamp((orientation_reversal - 0.5) / 0.4, 0.0, 1.0);
}

// The distortion factors of the confidence.
double DistortionFactors(double distortion, double worst_distortion, double D, bool worst_sources) {
  return DistortionConfidence(distortion, D) *
         (worst_sources ? WorstSourceConfidence(worst_distortion, D) : 1.0);
}

MapVerification Combine(double distortion, double worst_distortion, double involution_rate,
                        double orientation_reversal, double D, double min_confidence,
                        bool worst_sources) {
  MapVerification r;
  r.distortion = distortion;
  r.worst_distortion = worst_distortion;
  r.involution_rate = involution_rate;
  r.orientation_reversal = orientation_reversal;
  r.confidence = DistortionFactors(distortion, worst_distortion, D, worst_sources) *
                 r.involution_rate * OrientationConfidence(orientation_reversal);
  r.reliable = r.confidence >= min_confidence;
  return r;
}

std::vector<int> SourceImages(const AgdResult& agd, const std::vector<int>& T) {
  std::vector<int> image(agd.sources.size());
  for (size_t i = 0; i < agd.sources.size(); ++i) image[i] = T[agd.sources[i]];
  return image;
}

// The vertices of the faces, and `extra`, sorted without repeats.
std::vector<int> FaceVertices(const Eigen::MatrixXi& F, const std::vector<int>& faces,
                              const std::vector<int>& extra) {
  std::vector<int> v(extra.begin(), extra.end());
  for (int f : faces)
    for (int c = 0; c < 3; ++c) v.push_back(F(f, c));
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  return v;
}

}  // namespace

double InvolutionRate(const Eigen::MatrixXd& V, const std::vector<int>& T, double tolerance) {
  return InvolutionRateOn(V, T, tolerance, nullptr);
}

double OrientationReversal(const Eigen::MatrixXi& F, const std::vector<int>& T) {
  return OrientationReversalOn(F, T, nullptr);
}

namespace {

struct SourceDistortions {
  double mean = 1.0;   // over the source pairs with finite distances (1 if none)
  double worst = 0.0;  // 90th percentile of the sources' own means (0 below 2 sources)
};

// One pass over the source pairs (s < t): |d(s, T t) - d(T s, t)| goes into the mean and
// into both sources' own means (each source's terms arrive in increasing t).
SourceDistortions MeasureSourceDistortions(const AgdResult& agd, const std::vector<int>& image,
                                           double D) {
  const int m = static_cast<int>(agd.sources.size());
  std::vector<double> own_sum(static_cast<size_t>(m), 0.0);
  std::vector<int> own_count(static_cast<size_t>(m), 0);
  double sum = 0;
  long long count = 0;
  for (int s = 0; s < m; ++s)
    for (int t = s + 1; t < m; ++t) {
      const double a = agd.source_distances(image[t], s);
      const double b = agd.source_distances(image[s], t);
      if (!std::isfinite(a) || !std::isfinite(b)) continue;
      const double e = std::abs(a - b);
      sum += e;
      ++count;
      own_sum[static_cast<size_t>(s)] += e;
      own_sum[static_cast<size_t>(t)] += e;
      ++own_count[static_cast<size_t>(s)];
      ++own_count[static_cast<size_t>(t)];
    }
  SourceDistortions out;
  if (count) out.mean = sum / count / D;
  if (m < 2) return out;
  for (int s = 0; s < m; ++s) {
    const size_t i = static_cast<size_t>(s);
    own_sum[i] = own_count[i] ? own_sum[i] / own_count[i] / D : 1.0;
  }
  const auto at = own_sum.begin() + (9 * m) / 10;
  std::nth_element(own_sum.begin(), at, own_sum.end());
  out.worst = *at;
  return out;
}

}  // namespace

double SourceDistortion(const AgdResult& agd, const std::vector<int>& image, double D) {
  return MeasureSourceDistortions(agd, image, D).mean;
}

double WorstSourceDistortion(const AgdResult& agd, const std::vector<int>& image, double D) {
  return MeasureSourceDistortions(agd, image, D).worst;
}

double SourceDisplacement(const AgdResult& agd, const std::vector<int>& image, double D) {
  double sum = 0;
  int count = 0;
  for (size_t s = 0; s < agd.sources.size(); ++s) {
    const double d = agd.source_distances(image[s], static_cast<Eigen::Index>(s));
    if (std::isfinite(d)) {
      sum += d;
      ++count;
    }
  }
  return count ? sum / count / D : 0.0;
}

MapVerification VerifyMap(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, const AgdResult& agd,
                          double D, const std::vector<int>& T, double min_confidence,
                          bool worst_sources) {
  const SourceDistortions d = MeasureSourceDistortions(agd, SourceImages(agd, T), D);
  return Combine(d.mean, d.worst, InvolutionRate(V, T, kEps), OrientationReversal(F, T), D,
                 min_confidence, worst_sources);
}

std::vector<int> SampleVertices(const Eigen::MatrixXi& F, const AgdResult& agd,
                                const std::vector<int>& faces) {
  return FaceVertices(F, faces, agd.sources);
}

SampledVerification VerifyMapOnSample(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                                      const AgdResult& agd, double D, const std::vector<int>& T,
                                      const std::vector<int>& faces, double min_confidence,
                                      bool worst_sources) {
  if (static_cast<Eigen::Index>(T.size()) != V.rows())
    throw Error("map", "has " + std::to_string(T.size()) + " entries, the shape " +
                           std::to_string(V.rows()) + " vertices");
  const std::vector<int> vertices = FaceVertices(F, faces, {});
  auto known = [&](int v) { return v >= 0 && v < V.rows() && T[v] >= 0 && T[v] < V.rows(); };
  for (int s : agd.sources)
    if (!known(s)) throw Error("map", "unknown at AGD source " + std::to_string(s));
  for (int v : vertices)
    if (!known(v) || !known(T[v]))
      throw Error("map", "unknown at sampled vertex " + std::to_string(v) + " or its image");
  long long mapped = 0;
  SampledVerification out;
  const SourceDistortions d = MeasureSourceDistortions(agd, SourceImages(agd, T), D);
  out.estimate =
      Combine(d.mean, d.worst, InvolutionRateOn(V, T, kEps, &vertices),
              OrientationReversalOn(F, T, &faces, &mapped), D, min_confidence, worst_sources);
  out.faces_mapped = static_cast<int>(mapped);
  // Binomial bounds, three standard errors up (the variance floored at 1/n).
  auto upper = [](double p, double n) {
    if (n <= 0) return 1.0;
    return std::min(1.0, p + 3.0 * std::sqrt(std::max(p * (1.0 - p), 1.0 / n) / n));
  };
  const double inv_upper =
      upper(out.estimate.involution_rate, static_cast<double>(vertices.size()));
  const double orient_upper =
      mapped < 10 ? 1.0 : upper(out.estimate.orientation_reversal, static_cast<double>(mapped));
  out.confidence_bound =
      DistortionFactors(out.estimate.distortion, out.estimate.worst_distortion, D, worst_sources) *
      inv_upper * OrientationConfidence(orient_upper);
  return out;
}

}  // namespace pcofm
