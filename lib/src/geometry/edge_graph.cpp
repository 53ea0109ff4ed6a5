#include "geometry/edge_graph.h"

#include <algorithm>
#include <limits>
#include <utility>

namespace pcofm::internal {

EdgeGraph BuildEdgeAdjacency(int n, const Eigen::MatrixXi& F) {
  // Both directions of every face edge bucketed by their first vertex (counting
  // sort), then each vertex's short list sorted and de-duplicated.
  std::vector<int> start(static_cast<size_t>(n) + 1, 0);
  for (Eigen::Index t = 0; t < F.rows(); ++t)
    for (int c = 0; c < 3; ++c) {
      const int a = F(t, c), b = F(t, (c + 1) % 3);
      if (a == b) continue;
      ++start[static_cast<size_t>(a) + 1];
      ++start[static_cast<size_t>(b) + 1];
    }
  for (int v = 0; v < n; ++v) start[v + 1] += start[v];
  std::vector<int> raw(static_cast<size_t>(start[n]));
  std::vector<int> fill(start.begin(), start.end() - 1);
  for (Eigen::Index t = 0; t < F.rows(); ++t)
    for (int c = 0; c < 3; ++c) {
      const int a = F(t, c), b = F(t, (c + 1) % 3);
      if (a == b) continue;
      raw[fill[a]++] = b;
      raw[fill[b]++] = a;
    }
  EdgeGraph g;
  g.offset.assign(static_cast<size_t>(n) + 1, 0);
  g.nbr.reserve(raw.size() / 2 + 16);
  for (int v = 0; v < n; ++v) {
    auto begin = raw.begin() + start[v], end = raw.begin() + start[v + 1];
    std::sort(begin, end);
    g.nbr.insert(g.nbr.end(), begin, std::unique(begin, end));
    g.offset[v + 1] = static_cast<int>(g.nbr.size());
  }
  return g;
}

EdgeGraph BuildEdgeGraph(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F) {
  EdgeGraph g = BuildEdgeAdjacency(static_cast<int>(V.rows()), F);
  g.len.resize(g.nbr.size());
  for (int v = 0; v < g.num_vertices(); ++v)
    for (int e = g.offset[v]; e < g.offset[v + 1]; ++e)
      g.len[e] = (V.row(v) - V.row(g.nbr[e])).norm();
  return g;
}

namespace {
// Indexed 4-ary min-heap of vertices keyed by dist[], with decrease-key: each
// vertex is in the heap at most once (about twice as fast as a lazy binary heap
// on TOSCA meshes).
class VertexHeap {
 public:
  VertexHeap(int n, const double* key) : pos_(static_cast<size_t>(n), -1), key_(key) {
    heap_.reserve(1024);
  }
  bool empty() const { return heap_.empty(); }
  int Pop() {
    const int top = heap_[0];
    pos_[top] = -2;  // settled
    const int last = heap_.back();
    heap_.pop_back();
    if (!heap_.empty()) {
      heap_[0] = last;
      pos_[last] = 0;
      SiftDown(0);
    }
    return top;
  }
  // Inserts v or moves it up after its key decreased. Settled vertices are skipped.
  void Push(int v) {
    int i = pos_[v];
    if (i == -2) return;
    if (i == -1) {
      i = static_cast<int>(heap_.size());
      heap_.push_back(v);
      pos_[v] = i;
    }
    SiftUp(i);
  }

 private:
  void SiftUp(int i) {
    const int v = heap_[i];
    const double k = key_[v];
    while (i > 0) {
      const int parent = (i - 1) >> 2;
      const int p = heap_[parent];
      if (!(k < key_[p])) break;
      heap_[i] = p;
      pos_[p] = i;
      i = parent;
    }
    heap_[i] = v;
    pos_[v] = i;
  }
  void SiftDown(int i) {
    const int n = static_cast<int>(heap_.size());
    const int v = heap_[i];
    const double k = key_[v];
    for (;;) {
      const int first = 4 * i + 1;
      if (first >= n) break;
      int best = first;
      double best_key = key_[heap_[first]];
      const int end = std::min(first + 4, n);
      for (int c = first + 1; c < end; ++c) {
        const double ck = key_[heap_[c]];
        if (ck < best_key) best = c, best_key = ck;
      }
      if (!(best_key < k)) break;
      heap_[i] = heap_[best];
      pos_[heap_[i]] = i;
      i = best;
    }
    heap_[i] = v;
    pos_[v] = i;
  }
  std::vector<int> heap_;
  std::vector<int> pos_;  // index in heap_, -1 never pushed, -2 settled
  const double* key_;
};

}  // namespace

void Dijkstra(const EdgeGraph& g, const std::vector<int>& sources, double* dist) {
  const int n = g.num_vertices();
  std::fill(dist, dist + n, std::numeric_limits<double>::infinity());
  VertexHeap heap(n, dist);
  for (int s : sources) {
    dist[s] = 0;
    heap.Push(s);
  }
  while (!heap.empty()) {
    const int v = heap.Pop();
    const double d = dist[v];
    for (int e = g.offset[v]; e < g.offset[v + 1]; ++e) {
      const int w = g.nbr[e];
      const double nd = d + g.len[e];
      if (nd < dist[w]) {
        dist[w] = nd;
        heap.Push(w);
      }
    }
  }
}

void DijkstraLowerBound(const EdgeGraph& g, int source, double* bound) {
  VertexHeap heap(g.num_vertices(), bound);
  bound[source] = 0;
  heap.Push(source);
  while (!heap.empty()) {
    const int v = heap.Pop();
    const double d = bound[v];
    for (int e = g.offset[v]; e < g.offset[v + 1]; ++e) {
      const int w = g.nbr[e];
      const double nd = d + g.len[e];
      if (nd < bound[w]) {
        bound[w] = nd;
        heap.Push(w);
      }
    }
  }
}

int ArgMax(const double* d, int n) {
  int best = 0;
  for (int v = 1; v < n; ++v)
    if (d[v] > d[best]) best = v;
  return best;
}

std::vector<int> FarthestPointSamples(const EdgeGraph& g, int count, int first) {
  const int n = g.num_vertices();
  constexpr double kInf = std::numeric_limits<double>::infinity();
  // Vertices in no edge (isolated) are never sampled: -inf keeps them out of ArgMax.
  auto mask_isolated = [&](std::vector<double>& d) {
    for (int v = 0; v < n; ++v)
      if (g.offset[v + 1] == g.offset[v]) d[v] = -kInf;
  };
  std::vector<double> bound(static_cast<size_t>(n));
  if (first < 0) {
    int start = 0;
    while (start + 1 < n && g.offset[start + 1] == g.offset[start]) ++start;
    Dijkstra(g, {start}, bound.data());
    mask_isolated(bound);
    first = ArgMax(bound.data(), n);
  }
  std::fill(bound.begin(), bound.end(), kInf);
  mask_isolated(bound);
  std::vector<int> samples = {first};
  samples.reserve(static_cast<size_t>(count));
  DijkstraLowerBound(g, first, bound.data());
  while (static_cast<int>(samples.size()) < count) {
    const int next = ArgMax(bound.data(), n);
    samples.push_back(next);
    DijkstraLowerBound(g, next, bound.data());
  }
  return samples;
}

}  // namespace pcofm::internal
