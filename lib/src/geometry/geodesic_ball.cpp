#include "geometry/geodesic_ball.h"

#include <algorithm>
#include <functional>
#include <limits>
#include <queue>

namespace pcofm::internal {

BallSearch::BallSearch(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F)
    : graph_(BuildEdgeGraph(V, F)),
      dist_(static_cast<size_t>(V.rows()), std::numeric_limits<double>::infinity()) {}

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
    for (int e = graph_.offset[v]; e < graph_.offset[v + 1]; ++e) {
      const int w = graph_.nbr[e];
      const double nd = d + graph_.len[e];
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
