#include "pcofm/symmetry/separate_parts.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <string>
#include <unordered_map>

#include <Eigen/LU>
#include <Eigen/SVD>
#include <nanoflann.hpp>

#include "pcofm/error.h"

namespace pcofm {
namespace {

using Points = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
using Tree = nanoflann::KDTreeEigenMatrixAdaptor<Points, 3, nanoflann::metric_L2_Simple>;

// x -> Q x + t.
struct Affine {
  Eigen::Matrix3d Q = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  Eigen::Vector3d operator()(const Eigen::Vector3d& x) const { return Q * x + t; }
};

// Least-squares x -> Q x + t taking the rows of P onto the rows of R (same count)
// over the rows with keep[i]. proper: det Q = +1 (a rotation), else any Q in O(3).
Affine FitOrthogonal(const Points& P, const Points& R, const std::vector<bool>& keep, bool proper) {
  Eigen::Vector3d p = Eigen::Vector3d::Zero(), r = Eigen::Vector3d::Zero();
  int m = 0;
  for (Eigen::Index i = 0; i < P.rows(); ++i)
    if (keep[static_cast<size_t>(i)]) p += P.row(i).transpose(), r += R.row(i).transpose(), ++m;
  Affine a;
  if (m == 0) return a;
  p /= m;
  r /= m;
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
  for (Eigen::Index i = 0; i < P.rows(); ++i)
    if (keep[static_cast<size_t>(i)])
      H += (P.row(i).transpose() - p) * (R.row(i).transpose() - r).transpose();
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  if (proper && (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0) D(2, 2) = -1;
  a.Q = svd.matrixV() * D * svd.matrixU().transpose();
  a.t = r - a.Q * p;
  return a;
}

// keep[i] = residual[i] <= 3 x median (all, if the median is 0).
std::vector<bool> Trim(const Eigen::VectorXd& residual) {
  std::vector<double> s(residual.data(), residual.data() + residual.size());
  std::nth_element(s.begin(), s.begin() + static_cast<long>(s.size() / 2), s.end());
  const double bound = 3.0 * s[s.size() / 2];
  std::vector<bool> keep(static_cast<size_t>(residual.size()));
  for (Eigen::Index i = 0; i < residual.size(); ++i)
    keep[static_cast<size_t>(i)] = bound <= 0 || residual(i) <= bound;
  return keep;
}

int Find(std::vector<int>& parent, int x) {
  while (parent[static_cast<size_t>(x)] != x) {
    parent[static_cast<size_t>(x)] = parent[static_cast<size_t>(parent[static_cast<size_t>(x)])];
    x = parent[static_cast<size_t>(x)];
  }
  return x;
}

// Joins the sets of a and b; the smaller root index stays the root.
void Union(std::vector<int>& parent, int a, int b) {
  a = Find(parent, a);
  b = Find(parent, b);
  if (a != b) parent[static_cast<size_t>(std::max(a, b))] = std::min(a, b);
}

}  // namespace

SeparatePartsResult MapSeparateParts(const Eigen::MatrixXd& V, const std::vector<int>& map,
                                     const std::vector<bool>& body, double eps,
                                     const SeparatePartsOptions& options) {
  const int n = static_cast<int>(V.rows());
  if (V.cols() != 3) throw Error("map", "vertices must be #V x 3");
  if (static_cast<int>(map.size()) != n || static_cast<int>(body.size()) != n)
    throw Error("map", "map and body mask must have one entry per vertex");
  if (!(options.cluster_radius > 0) || !std::isfinite(options.cluster_radius))
    throw Error("separate_parts.cluster_radius", "must be positive");
  if (!(options.anchor_radius >= 0) || !std::isfinite(options.anchor_radius))
    throw Error("separate_parts.anchor_radius", "must be at least 0");
  if (options.min_anchors < 1) throw Error("separate_parts.min_anchors", "must be at least 1");
  if (options.icp_iterations < 0)
    throw Error("separate_parts.icp_iterations", "must be at least 0");
  SeparatePartsResult result;
  result.map = map;
  std::vector<int> inside, dropped;
  for (int v = 0; v < n; ++v) (body[static_cast<size_t>(v)] ? inside : dropped).push_back(v);
  for (int v : inside) {
    const int t = map[static_cast<size_t>(v)];
    if (t < 0 || t >= n || !body[static_cast<size_t>(t)])
      throw Error("map", "body vertex " + std::to_string(v) + " maps outside the body");
  }
  if (!options.enabled || dropped.empty()) return result;
  if (inside.size() < 4) throw Error("map", "fewer than 4 body vertices");
  if (!(eps > 0)) throw Error("map", "eps must be positive");

  Points body_pts(static_cast<Eigen::Index>(inside.size()), 3);
  for (size_t i = 0; i < inside.size(); ++i)
    body_pts.row(static_cast<Eigen::Index>(i)) = V.row(inside[i]);
  Points drop_pts(static_cast<Eigen::Index>(dropped.size()), 3);
  for (size_t i = 0; i < dropped.size(); ++i)
    drop_pts.row(static_cast<Eigen::Index>(i)) = V.row(dropped[i]);
  const Tree body_tree(3, std::cref(body_pts));
  const Tree drop_tree(3, std::cref(drop_pts));

  // 1. Clusters: vertices in the same or in adjacent cells of a grid with cells of
  // cluster_radius x eps are linked (so any two closer than that are; O(#dropped)).
  const int m = static_cast<int>(dropped.size());
  std::vector<int> parent(static_cast<size_t>(m));
  std::iota(parent.begin(), parent.end(), 0);
  {
    const Eigen::RowVector3d lo = drop_pts.colwise().minCoeff();
    const double range = (drop_pts.colwise().maxCoeff() - lo).maxCoeff();
    const double cell = std::max(options.cluster_radius * eps, range / double(1 << 20));
    auto key = [](std::int64_t x, std::int64_t y, std::int64_t z) {
      return (x << 42) | (y << 21) | z;
    };
    std::unordered_map<std::int64_t, int> first;  // cell -> a vertex in it
    std::vector<std::array<std::int64_t, 3>> coord(static_cast<size_t>(m));
    for (int i = 0; i < m; ++i) {
      for (int d = 0; d < 3; ++d)
        coord[static_cast<size_t>(i)][static_cast<size_t>(d)] =
            1 + static_cast<std::int64_t>((drop_pts(i, d) - lo(d)) / cell);
      const auto& q = coord[static_cast<size_t>(i)];
      auto [it, fresh] = first.emplace(key(q[0], q[1], q[2]), i);
      if (!fresh) Union(parent, i, it->second);
    }
    for (const auto& [k, i] : first) {
      const auto& q = coord[static_cast<size_t>(i)];
      for (int dx = -1; dx <= 1; ++dx)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dz = -1; dz <= 1; ++dz) {
            auto it = first.find(key(q[0] + dx, q[1] + dy, q[2] + dz));
            if (it != first.end()) Union(parent, i, it->second);
          }
    }
  }
  std::vector<std::vector<int>> clusters;  // indices into dropped
  {
    std::vector<int> slot(static_cast<size_t>(m), -1);
    for (int i = 0; i < m; ++i) {
      const int root = Find(parent, i);
      if (slot[static_cast<size_t>(root)] < 0) {
        slot[static_cast<size_t>(root)] = static_cast<int>(clusters.size());
        clusters.emplace_back();
      }
      clusters[static_cast<size_t>(slot[static_cast<size_t>(root)])].push_back(i);
    }
  }

  for (const auto& cluster : clusters) {
    const Eigen::Index c = static_cast<Eigen::Index>(cluster.size());
    Points X(c, 3);
    for (Eigen::Index i = 0; i < c; ++i) X.row(i) = drop_pts.row(cluster[static_cast<size_t>(i)]);
    const Eigen::RowVector3d centre = X.colwise().mean();
    const double extent = (X.rowwise() - centre).rowwise().norm().maxCoeff();

    // 2. The local mirror from the body map around the cluster.
    std::vector<std::pair<Eigen::Index, double>> hits;
    const double ra = extent + options.anchor_radius * eps;
    body_tree.index->radiusSearch(centre.data(), ra * ra, hits, nanoflann::SearchParams());
    const size_t want =
        std::min(inside.size(), static_cast<size_t>(std::max(options.min_anchors, 4)));
    if (hits.size() < want) {
      std::vector<Eigen::Index> idx(want);
      std::vector<double> d2(want);
      body_tree.query(centre.data(), want, idx.data(), d2.data());
      hits.clear();
      for (size_t i = 0; i < want; ++i) hits.emplace_back(idx[i], d2[i]);
    }
    const Eigen::Index na = static_cast<Eigen::Index>(hits.size());
    Points P(na, 3), R(na, 3);
    for (Eigen::Index i = 0; i < na; ++i) {
      const int v = inside[static_cast<size_t>(hits[static_cast<size_t>(i)].first)];
      P.row(i) = V.row(v);
      R.row(i) = V.row(map[static_cast<size_t>(v)]);
    }
    std::vector<bool> keep(static_cast<size_t>(na), true);
    Affine mirror = FitOrthogonal(P, R, keep, false);
    Eigen::VectorXd res(na);
    for (Eigen::Index i = 0; i < na; ++i)
      res(i) = (mirror(P.row(i).transpose()) - R.row(i).transpose()).norm();
    mirror = FitOrthogonal(P, R, Trim(res), false);

    Points Y(c, 3);
    for (Eigen::Index i = 0; i < c; ++i) Y.row(i) = mirror(X.row(i).transpose()).transpose();

    // 3. Rigid ICP of the placed cluster onto all dropped vertices.
    Points Z(c, 3);
    Eigen::VectorXd dist(c);
    auto nearest = [&](std::vector<int>* out) {
      for (Eigen::Index i = 0; i < c; ++i) {
        Eigen::Index j = 0;
        double d2 = 0;
        drop_tree.query(Y.row(i).data(), 1, &j, &d2);
        Z.row(i) = drop_pts.row(j);
        dist(i) = std::sqrt(d2);
        if (out) (*out)[static_cast<size_t>(i)] = static_cast<int>(j);
      }
    };
    for (int it = 0; it < options.icp_iterations && c >= 3; ++it) {
      nearest(nullptr);
      const Affine step = FitOrthogonal(Y, Z, Trim(dist), true);
      double moved = 0;
      for (Eigen::Index i = 0; i < c; ++i) {
        const Eigen::Vector3d y = step(Y.row(i).transpose());
        moved = std::max(moved, (y - Y.row(i).transpose()).norm());
        Y.row(i) = y.transpose();
      }
      if (moved < 1e-9 * eps) break;
    }

    // 4. Nearest dropped vertex of each placed position.
    std::vector<int> target(static_cast<size_t>(c));
    nearest(&target);
    for (Eigen::Index i = 0; i < c; ++i)
      result
          .map[static_cast<size_t>(dropped[static_cast<size_t>(cluster[static_cast<size_t>(i)])])] =
          dropped[static_cast<size_t>(target[static_cast<size_t>(i)])];
  }
  result.clusters = static_cast<int>(clusters.size());
  result.vertices = m;
  return result;
}

}  // namespace pcofm
