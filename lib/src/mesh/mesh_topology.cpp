#include "mesh/mesh_topology.h"

#include <algorithm>
#include <cstdint>

#include <Eigen/Geometry>

namespace pcofm::internal {

namespace {

int Pos(const Tri& t, int v) { return t[0] == v ? 0 : (t[1] == v ? 1 : 2); }

// Across each edge: nb[3f + e], the face across edge e of face f (-1 boundary, -2
// non-manifold), and nbe[3f + e], that edge's index in the face across.
struct Adjacency {
  std::vector<int> nb;
  std::vector<std::int8_t> nbe;
};

// Edges (boundary, manifold, non-manifold; inconsistent pairs) and fans.
Adjacency MatchEdges(int nv, const std::vector<Tri>& T, Topology* topo) {
  const int nf = static_cast<int>(T.size());
  struct EdgeRec {
    std::uint64_t key;
    int face;
    int local;
    bool operator<(const EdgeRec& o) const {
      return key != o.key ? key < o.key : (face != o.face ? face < o.face : local < o.local);
    }
  };
  std::vector<EdgeRec> edges;
  edges.reserve(3 * static_cast<size_t>(nf));
  for (int f = 0; f < nf; ++f)
    for (int e = 0; e < 3; ++e) {
      const std::uint64_t a = static_cast<std::uint32_t>(T[f][e]);
      const std::uint64_t b = static_cast<std::uint32_t>(T[f][(e + 1) % 3]);
      edges.push_back({std::min(a, b) << 32 | std::max(a, b), f, e});
    }
  std::sort(edges.begin(), edges.end());
  Adjacency adj;
  adj.nb.assign(3 * static_cast<size_t>(nf), -1);
  adj.nbe.assign(3 * static_cast<size_t>(nf), 0);
  UnionFind corners(3 * static_cast<size_t>(nf));
  for (size_t s = 0; s < edges.size();) {
    size_t t = s + 1;
    while (t < edges.size() && edges[t].key == edges[s].key) ++t;
    ++topo->num_edges;
    const size_t count = t - s;
    if (count == 1) {
      ++topo->num_boundary_edges;
    } else if (count == 2) {
      const int f = edges[s].face, e = edges[s].local;
      const int g = edges[s + 1].face, h = edges[s + 1].local;
      adj.nb[3 * f + e] = g;
      adj.nb[3 * g + h] = f;
      adj.nbe[3 * f + e] = static_cast<std::int8_t>(h);
      adj.nbe[3 * g + h] = static_cast<std::int8_t>(e);
      const bool dir_f = T[f][e] < T[f][(e + 1) % 3];
      const bool dir_g = T[g][h] < T[g][(h + 1) % 3];
      if (dir_f == dir_g) ++topo->num_inconsistent_edges;
      for (int x : {T[f][e], T[f][(e + 1) % 3]})
        corners.Union(3 * f + Pos(T[f], x), 3 * g + Pos(T[g], x));
    } else {
      ++topo->num_nonmanifold_edges;
      for (size_t i = s; i < t; ++i) adj.nb[3 * edges[i].face + edges[i].local] = -2;
    }
    s = t;
  }
  // Fans: one root corner per fan.
  std::vector<int> fans(nv, 0);
  topo->corner_fan.resize(3 * static_cast<size_t>(nf));
  for (int c = 0; c < 3 * nf; ++c) {
    topo->corner_fan[c] = corners.Find(c);
    if (topo->corner_fan[c] == c) ++fans[T[c / 3][c % 3]];
  }
  for (int v = 0; v < nv; ++v) topo->num_nonmanifold_vertices += fans[v] > 1;

  return adj;
}

// Components through shared vertices, numbered by their smallest vertex; areas.
void LabelComponents(const Eigen::MatrixXd& V, int nv, const std::vector<Tri>& T, Topology* topo) {
  UnionFind verts(nv);
  std::vector<char> referenced(nv, 0);
  for (const Tri& t : T) {
    verts.Union(t[0], t[1]);
    verts.Union(t[1], t[2]);
    referenced[t[0]] = referenced[t[1]] = referenced[t[2]] = 1;
  }
  topo->component.assign(nv, -1);
  std::vector<int> label(nv, -1);
  for (int v = 0; v < nv; ++v) {
    if (!referenced[v]) continue;
    ++topo->num_referenced;
    const int r = verts.Find(v);
    if (label[r] < 0) label[r] = topo->num_components++;
    topo->component[v] = label[r];
  }
  topo->component_area.assign(topo->num_components, 0.0);
  for (const Tri& t : T) {
    const double a = 0.5 * TwiceArea(V, t);
    topo->component_area[topo->component[t[0]]] += a;
    topo->area += a;
  }
}

// Breadth-first over each patch of faces linked by manifold edges: the minority of a
// consistent patch turns, a patch with a conflict stays. Returns the components with
// a conflict (non-orientable).
std::vector<char> OrientPatches(const std::vector<Tri>& T, const Adjacency& adj, Topology* topo) {
  const int nf = static_cast<int>(T.size());
  topo->flip.assign(nf, 0);
  std::vector<char> comp_conflict(topo->num_components, 0);
  {
    std::vector<char> seen(nf, 0);
    std::vector<int> patch, queue;
    for (int f0 = 0; f0 < nf; ++f0) {
      if (seen[f0]) continue;
      patch.clear();
      queue.assign(1, f0);
      seen[f0] = 1;
      bool conflict = false;
      for (size_t q = 0; q < queue.size(); ++q) {
        const int f = queue[q];
        patch.push_back(f);
        for (int e = 0; e < 3; ++e) {
          const int g = adj.nb[3 * f + e];
          if (g < 0) continue;
          const int h = adj.nbe[3 * f + e];
          const bool same = (T[f][e] < T[f][(e + 1) % 3]) == (T[g][h] < T[g][(h + 1) % 3]);
          const char want = static_cast<char>(topo->flip[f] ^ (same ? 1 : 0));
          if (!seen[g]) {
            seen[g] = 1;
            topo->flip[g] = want;
            queue.push_back(g);
          } else if (topo->flip[g] != want) {
            conflict = true;
          }
        }
      }
      size_t flipped = 0;
      for (int f : patch) flipped += topo->flip[f];
      const bool invert = 2 * flipped > patch.size();
      for (int f : patch) {
        if (conflict)
          topo->flip[f] = 0;  // non-orientable: leave it as it is
        else if (invert)
          topo->flip[f] ^= 1;
        topo->num_consistency_flips += topo->flip[f];
      }
      if (conflict) {
        topo->orientable = false;
        comp_conflict[topo->component[T[f0][0]]] = 1;
      }
    }
  }
  return comp_conflict;
}

// Closed components with a negative enclosed volume are turned outwards.
void TurnClosedComponentsOutwards(const Eigen::MatrixXd& V, const std::vector<Tri>& T,
                                  const Adjacency& adj, const std::vector<char>& comp_conflict,
                                  Topology* topo) {
  const int nf = static_cast<int>(T.size());
  {
    std::vector<char> open(topo->num_components, 0);
    for (int he = 0; he < 3 * nf; ++he)
      if (adj.nb[he] < 0) open[topo->component[T[he / 3][0]]] = 1;  // boundary or non-manifold
    std::vector<double> volume(topo->num_components, 0.0);
    for (int f = 0; f < nf; ++f) {
      const Eigen::Vector3d a = V.row(T[f][0]).transpose(), b = V.row(T[f][1]).transpose(),
                            c = V.row(T[f][2]).transpose();
      const double v = a.dot(b.cross(c)) / 6.0;
      volume[topo->component[T[f][0]]] += topo->flip[f] ? -v : v;
    }
    topo->component_open = open;
    for (int k = 0; k < topo->num_components; ++k)
      if (!open[k] && !comp_conflict[k] && volume[k] < 0) {
        open[k] = 2;  // to turn
        ++topo->num_inward_components;
      }
    if (topo->num_inward_components > 0)
      for (int f = 0; f < nf; ++f)
        if (open[topo->component[T[f][0]]] == 2) topo->flip[f] ^= 1;
  }
}

void CountBoundaryLoops(int nv, const std::vector<Tri>& T, const Adjacency& adj, Topology* topo) {
  const int nf = static_cast<int>(T.size());
  // Boundary loops: walk each loop, rotating around its vertices. In a mesh
  // with manifold edges and distinct corners every rotation ends within its fan,
  // so the walk is O(#F); the budget only guards against malformed input, for
  // which (as for non-manifold edges) the connected pieces of the boundary are
  // counted instead.
  bool walked = topo->num_nonmanifold_edges == 0;
  if (walked) {
    std::int64_t budget = 12 * static_cast<std::int64_t>(nf) + 16;
    std::vector<char> visited(3 * static_cast<size_t>(nf), 0);
    for (int he0 = 0; he0 < 3 * nf && walked; ++he0) {
      if (adj.nb[he0] != -1 || visited[he0]) continue;
      ++topo->num_boundary_loops;
      int he = he0;
      int to = T[he0 / 3][(he0 % 3 + 1) % 3];
      for (;;) {
        visited[he] = 1;
        // Rotate around `to`, from edge he through interior edges, to the next boundary edge.
        int g = he / 3, ge = he % 3, next = -1;
        while (--budget > 0) {
          const int p = Pos(T[g], to);
          const int other = ge == p ? (p + 2) % 3 : p;
          const int n = adj.nb[3 * g + other];
          if (n == -1) {
            next = 3 * g + other;
            break;
          }
          if (n < 0) break;
          const int w = T[g][other] == to ? T[g][(other + 1) % 3] : T[g][other];
          const int pn = Pos(T[n], to);
          const bool first_has_w = T[n][pn] == w || T[n][(pn + 1) % 3] == w;
          g = n;
          ge = first_has_w ? pn : (pn + 2) % 3;
        }
        if (budget <= 0) {
          walked = false;
          break;
        }
        if (next < 0 || next == he0 || visited[next]) break;
        const Tri& tn = T[next / 3];
        const int ne = next % 3;
        to = tn[ne] == to ? tn[(ne + 1) % 3] : tn[ne];
        he = next;
      }
    }
  }
  if (!walked) {
    topo->num_boundary_loops = 0;
    UnionFind bverts(nv);
    std::vector<char> on_boundary(nv, 0);
    for (int he = 0; he < 3 * nf; ++he)
      if (adj.nb[he] == -1) {
        const int a = T[he / 3][he % 3], b = T[he / 3][(he % 3 + 1) % 3];
        bverts.Union(a, b);
        on_boundary[a] = on_boundary[b] = 1;
      }
    for (int v = 0; v < nv; ++v) topo->num_boundary_loops += on_boundary[v] && bverts.Find(v) == v;
  }
}

}  // namespace

Topology AnalyzeTopology(const Eigen::MatrixXd& V, int nv, const std::vector<Tri>& T) {
  Topology topo;
  const Adjacency adj = MatchEdges(nv, T, &topo);
  LabelComponents(V, nv, T, &topo);
  const std::vector<char> conflict = OrientPatches(T, adj, &topo);
  TurnClosedComponentsOutwards(V, T, adj, conflict, &topo);
  CountBoundaryLoops(nv, T, adj, &topo);
  return topo;
}
std::vector<Tri> SplitFans(const std::vector<Tri>& T, const Topology& topo,
                           std::vector<int>* source) {
  const size_t nv = source->size();
  std::vector<int> fan_vertex(3 * T.size(), -1);
  std::vector<char> taken(nv, 0);
  std::vector<Tri> split = T;
  for (size_t c = 0; c < 3 * T.size(); ++c) {
    const int v = T[c / 3][c % 3];
    const int r = topo.corner_fan[c];
    if (fan_vertex[r] < 0) {
      if (!taken[v]) {
        taken[v] = 1;
        fan_vertex[r] = v;
      } else {
        fan_vertex[r] = static_cast<int>(source->size());
        source->push_back(v);
      }
    }
    split[c / 3][c % 3] = fan_vertex[r];
  }
  return split;
}

}  // namespace pcofm::internal
