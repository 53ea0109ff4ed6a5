#include "pcofm/symmetry/constraints.h"

#include <algorithm>
#include <cmath>

#include "pcofm/error.h"

namespace pcofm {

double SdfThreshold(const Eigen::VectorXd& sdf, const SdfThresholdOptions& options) {
  const int n = static_cast<int>(sdf.size());
  if (n == 0) throw Error("sdf", "is empty");
  const int k = std::max(1, std::min(options.clusters, n));
  std::vector<double> x(sdf.data(), sdf.data() + n);
  std::sort(x.begin(), x.end());
  std::vector<double> centre(k);
  for (int c = 0; c < k; ++c) centre[c] = x[static_cast<size_t>((c + 0.5) / k * (n - 1))];
  // Sorted 1-D data: clusters are contiguous runs; Lloyd on the boundaries.
  std::vector<int> start(k + 1);
  for (int it = 0; it < options.iterations; ++it) {
    start[0] = 0;
    start[k] = n;
    for (int c = 1; c < k; ++c) {
      const double mid = 0.5 * (centre[c - 1] + centre[c]);
      start[c] = static_cast<int>(std::lower_bound(x.begin(), x.end(), mid) - x.begin());
      start[c] = std::max(start[c], start[c - 1]);
    }
    bool moved = false;
    for (int c = 0; c < k; ++c) {
      if (start[c + 1] <= start[c]) continue;  // empty cluster keeps its centre
      double s = 0;
      for (int i = start[c]; i < start[c + 1]; ++i) s += x[i];
      const double m = s / (start[c + 1] - start[c]);
      if (m != centre[c]) moved = true;
      centre[c] = m;
    }
    if (!moved) break;
  }
  for (int c = k - 1; c >= 0; --c)
    if (start[c + 1] > start[c]) return x[start[c]];
  return x.front();
}

namespace {

Region MakeRegion(int center, const Eigen::VectorXd& d, double radius) {
  Region r;
  r.center = center;
  r.radius = radius;
  for (Eigen::Index v = 0; v < d.size(); ++v)
    if (d(v) < radius) {
      r.vertices.push_back(static_cast<int>(v));
      r.distance.push_back(d(v));
    }
  return r;
}

double MeanOver(const Eigen::VectorXd& f, const Eigen::VectorXd& d, double radius) {
  double s = 0;
  int c = 0;
  for (Eigen::Index v = 0; v < d.size(); ++v)
    if (d(v) < radius) {
      s += f(v);
      ++c;
    }
  return c ? s / c : 0.0;
}

}  // namespace

RegionPair GrowRegionPair(int source, int target, const Eigen::VectorXd& d_source,
                          const Eigen::VectorXd& d_target, const Eigen::VectorXd& sdf,
                          double eps_sdf, double max_geodesic_distance,
                          const RegionGrowingOptions& options) {
  const double D = max_geodesic_distance;
  double limit = options.max_radius * D;
  if (source != target) limit = std::min(limit, 0.5 * d_source(target));
  double r = std::min(options.min_radius * D, limit);
  if (options.use_sdf) {
    const double step = std::max(options.radius_step * D, 1e-12);
    while (r + step <= limit) {
      const double next = r + step;
      if (MeanOver(sdf, d_source, next) >= eps_sdf || MeanOver(sdf, d_target, next) >= eps_sdf)
        break;
      r = next;
    }
  } else {
    r = limit;
  }
  return {MakeRegion(source, d_source, r), MakeRegion(target, d_target, r)};
}

RegionPair FixedRegionPair(int source, int target, const Eigen::VectorXd& d_source,
                           const Eigen::VectorXd& d_target, double radius) {
  return {MakeRegion(source, d_source, radius), MakeRegion(target, d_target, radius)};
}

void ConstraintColumns::Append(const ConstraintColumns& other) {
  if (other.size() == 0) return;
  if (size() == 0) {
    *this = other;
    return;
  }
  Eigen::MatrixXd a(A.rows(), A.cols() + other.A.cols()), b(B.rows(), B.cols() + other.B.cols());
  a << A, other.A;
  b << B, other.B;
  A.swap(a);
  B.swap(b);
}

ConstraintColumns DescriptorConstraints(const Eigenbasis& basis,
                                        const Eigen::MatrixXd& descriptors) {
  ConstraintColumns c;
  c.A = basis.Project(descriptors);
  for (Eigen::Index j = 0; j < c.A.cols(); ++j) {
    const double s = c.A.col(j).norm();
    if (s > 0) c.A.col(j) /= s;
  }
  c.B = c.A;
  return c;
}

ConstraintColumns RegionalConstraints(const Eigenbasis& basis,
                                      const std::vector<RegionPair>& regions, int num_strips) {
  if (num_strips < 1) throw Error("num_strips", "must be at least 1");
  const Eigen::Index n = basis.eigenvectors.rows();
  auto rings = [&](const Region& r) {
    Eigen::MatrixXd f = Eigen::MatrixXd::Zero(n, num_strips);
    for (size_t i = 0; i < r.vertices.size(); ++i) {
      int s = r.radius > 0 ? static_cast<int>(r.distance[i] / r.radius * num_strips) : 0;
      s = std::clamp(s, 0, num_strips - 1);
      f(r.vertices[i], s) = 1.0;
    }
    return f;
  };
  Eigen::Index cols = 0;
  for (const auto& p : regions) cols += (p.source.center == p.target.center ? 1 : 2) * num_strips;
  ConstraintColumns c;
  c.A.resize(basis.k(), cols);
  c.B.resize(basis.k(), cols);
  Eigen::Index at = 0;
  for (const auto& p : regions) {
    const Eigen::MatrixXd a = basis.Project(rings(p.source));
    const bool stationary = p.source.center == p.target.center;
    const Eigen::MatrixXd b = stationary ? a : basis.Project(rings(p.target));
    for (int dir = 0; dir < (stationary ? 1 : 2); ++dir) {
      const Eigen::MatrixXd& from = dir == 0 ? a : b;
      const Eigen::MatrixXd& to = dir == 0 ? b : a;
      for (int s = 0; s < num_strips; ++s) {
        const double norm = from.col(s).norm();
        const double scale = norm > 0 ? 1.0 / norm : 0.0;
        c.A.col(at) = scale * from.col(s);
        c.B.col(at) = scale * to.col(s);
        ++at;
      }
    }
  }
  return c;
}

}  // namespace pcofm
