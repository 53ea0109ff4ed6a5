#include "pcofm/symmetry/map_verification.h"

#include <algorithm>
#include <cmath>
#include <tuple>
#include <unordered_map>

namespace pcofm {

double InvolutionRate(const Eigen::MatrixXd& V, const std::vector<int>& T, double tolerance) {
  int good = 0;
  for (size_t v = 0; v < T.size(); ++v)
    if ((V.row(T[T[v]]) - V.row(static_cast<Eigen::Index>(v))).norm() < tolerance) ++good;
  return T.empty() ? 0.0 : static_cast<double>(good) / static_cast<double>(T.size());
}

double OrientationReversal(const Eigen::MatrixXi& F, const std::vector<int>& T) {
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
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const int a = T[F(f, 0)], b = T[F(f, 1)], c = T[F(f, 2)];
    if (a == b || b == c || a == c) continue;
    kept += faces.count(key(a, b, c));
    reversed += faces.count(key(c, b, a));
  }
  if (kept + reversed < 10) return 1.0;
  return static_cast<double>(reversed) / static_cast<double>(kept + reversed);
}

double SourceDistortion(const AgdResult& agd, const std::vector<int>& image, double D) {
  const int m = static_cast<int>(agd.sources.size());
  double sum = 0;
  long long count = 0;
  for (int s = 0; s < m; ++s)
    for (int t = s + 1; t < m; ++t) {
      const double a = agd.source_distances(image[t], s);
      const double b = agd.source_distances(image[s], t);
      if (!std::isfinite(a) || !std::isfinite(b)) continue;
      sum += std::abs(a - b);
      ++count;
    }
  return count ? sum / count / D : 1.0;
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
                          double D, const std::vector<int>& T, double min_confidence) {
  MapVerification r;
  std::vector<int> image(agd.sources.size());
  for (size_t i = 0; i < agd.sources.size(); ++i) image[i] = T[agd.sources[i]];
  r.distortion = SourceDistortion(agd, image, D);
  const double eps = 1.0 / std::sqrt(20.0 * M_PI);
  r.involution_rate = InvolutionRate(V, T, eps);
  const double distortion_eps = r.distortion * D / eps;
  const double dist_conf = std::clamp(1.0 - (distortion_eps - 0.5) / 1.0, 0.0, 1.0);
  r.orientation_reversal = OrientationReversal(F, T);
  const double orient_conf = std::clamp((r.orientation_reversal - 0.5) / 0.4, 0.0, 1.0);
  r.confidence = dist_conf * r.involution_rate * orient_conf;
  r.reliable = r.confidence >= min_confidence;
  return r;
}

}  // namespace pcofm
