#include "geodesic_ball.h"

#include <algorithm>
#include <functional>
#include <queue>

namespace pcofm::internal {

BallSearch::BallSearch(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F) {
  const int n = static_cast<int>(V.rows());
  std::vector<std::pair<int, int>> edges;
  edges.reserve(static_cast<size_t>(F.rows()) * 6);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    for (int c = 0; c < 3; ++c) {
      const int a = F(f, c), b = F(f, (c + 1) % 3);
      edges.emplace_back(a, b);
      edges.emplace_back(b, a);
    }
  }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  offsets_.assign(static_cast<size_t>(n) + 1, 0);
  for (const auto& e : edges) ++offsets_[static_cast<size_t>(e.first) + 1];
  for (int i = 0; i < n; ++i) offsets_[i + 1] += offsets_[i];
  neighbors_.resize(edges.size());
  lengths_.resize(edges.size());
  for (size_t i = 0; i < edges.size(); ++i) {
    neighbors_[i] = edges[i].second;
    lengths_[i] = (V.row(edges[i].first) - V.row(edges[i].second)).norm();
  }
  dist_.assign(static_cast<size_t>(n), std::numeric_limits<double>::infinity());
}

const std::vector<std::pair<int, double>>& BallSearch::Ball(const std::vector<int>& sources,
                                                            double radius) const {
  // Reset only what the previous query touched.
  for (const auto& [v, d] : ball_) dist_[v] = std::numeric_limits<double>::infinity();
  ball_.clear();
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> heap;
  for (int s : sources) {
    if (dist_[s] > 0) {
      dist_[s] = 0;
      heap.emplace(0.0, s);
    }
  }
  while (!heap.empty()) {
    const auto [d, v] = heap.top();
    heap.pop();
    if (d > dist_[v]) continue;
    ball_.emplace_back(v, d);
    for (int e = offsets_[v]; e < offsets_[v + 1]; ++e) {
      const int w = neighbors_[e];
      const double nd = d + lengths_[e];
      if (nd < radius && nd < dist_[w]) {
        dist_[w] = nd;
        heap.emplace(nd, w);
      }
    }
  }
  // Every vertex whose distance was lowered below radius is popped once at its
  // final distance, so ball_ lists exactly the vertices to reset next time.
  return ball_;
}

}  // namespace pcofm::internal
