#include "geometry/triangulation.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace pcofm::internal {

EdgeLengthTriangulation FromPositions(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F) {
  EdgeLengthTriangulation T;
  T.num_vertices = static_cast<int>(V.rows());
  T.F = F;
  T.L.resize(F.rows(), 3);
  for (Eigen::Index t = 0; t < F.rows(); ++t)
    for (int c = 0; c < 3; ++c)
      T.L(t, c) = (V.row(F(t, (c + 1) % 3)) - V.row(F(t, (c + 2) % 3))).norm();
  return T;
}

double TriangleArea(double a, double b, double c) {
  // Kahan, "Miscalculating area and angles of a needle-like triangle".
  if (a < b) std::swap(a, b);
  if (a < c) std::swap(a, c);
  if (b < c) std::swap(b, c);
  const double q = (a + (b + c)) * (c - (a - b)) * (c + (a - b)) * (a + (b - c));
  return q > 0 ? 0.25 * std::sqrt(q) : 0.0;
}

void CornerCotangents(const EdgeLengthTriangulation& T, Eigen::MatrixXd* cot,
                      Eigen::VectorXd* area) {
  const Eigen::Index nf = T.F.rows();
  cot->resize(nf, 3);
  area->resize(nf);
  for (Eigen::Index t = 0; t < nf; ++t) {
    const double l0 = T.L(t, 0), l1 = T.L(t, 1), l2 = T.L(t, 2);
    const double s0 = l0 * l0, s1 = l1 * l1, s2 = l2 * l2;
    const double A = TriangleArea(l0, l1, l2);
    (*area)(t) = A;
    if (!(A > 1e-14 * (s0 + s1 + s2))) {
      cot->row(t).setZero();
      continue;
    }
    const double inv = 1.0 / (4.0 * A);
    (*cot)(t, 0) = std::clamp((s1 + s2 - s0) * inv, -kMaxCot, kMaxCot);
    (*cot)(t, 1) = std::clamp((s2 + s0 - s1) * inv, -kMaxCot, kMaxCot);
    (*cot)(t, 2) = std::clamp((s0 + s1 - s2) * inv, -kMaxCot, kMaxCot);
  }
}

Eigen::SparseMatrix<double> AssembleStiffness(const Eigen::MatrixXi& F, const Eigen::MatrixXd& cot,
                                              int num_vertices) {
  std::vector<Eigen::Triplet<double>> trip;
  trip.reserve(static_cast<size_t>(F.rows()) * 12);
  for (Eigen::Index t = 0; t < F.rows(); ++t) {
    for (int c = 0; c < 3; ++c) {
      const double w = 0.5 * cot(t, c);
      if (w == 0.0) continue;
      const int i = F(t, (c + 1) % 3), j = F(t, (c + 2) % 3);
      trip.emplace_back(i, j, -w);
      trip.emplace_back(j, i, -w);
      trip.emplace_back(i, i, w);
      trip.emplace_back(j, j, w);
    }
  }
  Eigen::SparseMatrix<double> W(num_vertices, num_vertices);
  W.setFromTriplets(trip.begin(), trip.end());
  W.makeCompressed();
  return W;
}

Eigen::VectorXd AssembleLumpedMass(const Eigen::MatrixXi& F, const Eigen::VectorXd& area,
                                   int num_vertices) {
  Eigen::VectorXd m = Eigen::VectorXd::Zero(num_vertices);
  for (Eigen::Index t = 0; t < F.rows(); ++t)
    for (int c = 0; c < 3; ++c) m(F(t, c)) += area(t) / 3.0;
  return m;
}

namespace {

// Cotangent of the angle opposite side a in a triangle with sides a, b, c.
double CotOpposite(double a, double b, double c) {
  const double A = TriangleArea(a, b, c);
  if (!(A > 0)) return 0.0;
  return (b * b + c * c - a * a) / (4.0 * A);
}

}  // namespace

namespace {

// twin[h] for the halfedges h = 3t + c of F (from F(t, c+1) to F(t, c+2)).
std::vector<int> HalfedgeTwins(const Eigen::MatrixXi& F, int num_vertices) {
  const int nf = static_cast<int>(F.rows());
  // twin[h]: the halfedge b -> a of the same edge when the edge has exactly two
  // halfedges (a -> b and b -> a: manifold, consistently oriented); otherwise -1.
  // Outgoing halfedges per vertex in CSR form; each lookup scans one vertex's fan.
  std::vector<int> twin(3 * static_cast<size_t>(nf), -1);
  const int n = num_vertices;
  auto from = [&](int h) { return F(h / 3, (h % 3 + 1) % 3); };
  auto to = [&](int h) { return F(h / 3, (h % 3 + 2) % 3); };
  std::vector<int> offset(static_cast<size_t>(n) + 1, 0), out(3 * static_cast<size_t>(nf));
  for (int h = 0; h < 3 * nf; ++h) ++offset[static_cast<size_t>(from(h)) + 1];
  for (int v = 0; v < n; ++v) offset[v + 1] += offset[v];
  std::vector<int> fill(offset.begin(), offset.end() - 1);
  for (int h = 0; h < 3 * nf; ++h) out[fill[from(h)]++] = h;  // increasing h per vertex
  for (int h = 0; h < 3 * nf; ++h) {
    const int a = from(h), b = to(h);
    if (a == b) continue;
    int same = 0, reverse = 0, first_reverse = -1;
    for (int e = offset[a]; e < offset[a + 1]; ++e) same += to(out[e]) == b ? 1 : 0;
    for (int e = offset[b]; e < offset[b + 1]; ++e)
      if (to(out[e]) == a && reverse++ == 0) first_reverse = out[e];
    if (same + reverse == 2) twin[h] = first_reverse;
  }
  return twin;
}

}  // namespace

int IntrinsicDelaunayFlips(EdgeLengthTriangulation* T) {
  const int nf = static_cast<int>(T->F.rows());
  auto& F = T->F;
  auto& L = T->L;
  // Halfedge h = 3t + c runs from F(t, c+1) to F(t, c+2), opposite corner c.
  std::vector<int> twin = HalfedgeTwins(F, T->num_vertices);
  auto len = [&](int h) { return L(h / 3, h % 3); };
  auto not_delaunay = [&](int h) {
    const int g = twin[h];
    if (g < 0) return false;
    const int t = h / 3, c = h % 3, s = g / 3, d = g % 3;
    const double ca = CotOpposite(L(t, c), L(t, (c + 1) % 3), L(t, (c + 2) % 3));
    const double cb = CotOpposite(L(s, d), L(s, (d + 1) % 3), L(s, (d + 2) % 3));
    return ca + cb < -1e-12;
  };

  std::vector<int> stack;
  std::vector<char> queued(twin.size(), 0);
  int flips = 0;
  const long long max_flips = 50LL * 3 * nf + 1000;  // never hang on bad input
  // Halfedge ids are reused by flips, so the queue is only a hint: after it
  // empties, a full sweep re-seeds it until no edge is left to flip.
  for (int sweep = 0; sweep < 100 && flips < max_flips; ++sweep) {
    for (int h = 0; h < 3 * nf; ++h)
      if (twin[h] > h && not_delaunay(h)) {
        stack.push_back(h);
        queued[h] = 1;
      }
    if (stack.empty()) break;
    while (!stack.empty() && flips < max_flips) {
      const int h = stack.back();
      stack.pop_back();
      queued[h] = 0;
      if (!not_delaunay(h)) continue;
      const int g = twin[h];
      const int t1 = h / 3, c = h % 3, c1 = (c + 1) % 3, c2 = (c + 2) % 3;
      const int t2 = g / 3, d = g % 3, d1 = (d + 1) % 3, d2 = (d + 2) % 3;
      const int k = F(t1, c), i = F(t1, c1), j = F(t1, c2), l = F(t2, d);
      const int h_jk = 3 * t1 + c1, h_ki = 3 * t1 + c2, h_il = 3 * t2 + d1, h_lj = 3 * t2 + d2;
      const int o_ki = twin[h_ki], o_il = twin[h_il], o_lj = twin[h_lj], o_jk = twin[h_jk];
      bool inner = false;
      for (int o : {o_ki, o_il, o_lj, o_jk})
        if (o >= 0 && (o / 3 == t1 || o / 3 == t2)) inner = true;
      if (inner || k == l) continue;
      const double l_ij = len(h), l_jk = len(h_jk), l_ki = len(h_ki), l_il = len(h_il),
                   l_lj = len(h_lj);
      // Lay the quad out in the plane: i at 0, j on the x axis, k above, l below.
      const double xk = (l_ij * l_ij + l_ki * l_ki - l_jk * l_jk) / (2 * l_ij);
      const double yk = std::sqrt(std::max(0.0, l_ki * l_ki - xk * xk));
      const double xl = (l_ij * l_ij + l_il * l_il - l_lj * l_lj) / (2 * l_ij);
      const double yl = -std::sqrt(std::max(0.0, l_il * l_il - xl * xl));
      const double l_kl = std::hypot(xk - xl, yk - yl);
      if (!(l_kl > 0) || TriangleArea(l_il, l_kl, l_ki) <= 0 || TriangleArea(l_jk, l_kl, l_lj) <= 0)
        continue;
      // New faces t1 = (k, i, l), t2 = (l, j, k).
      F(t1, 0) = k, F(t1, 1) = i, F(t1, 2) = l;
      L(t1, 0) = l_il, L(t1, 1) = l_kl, L(t1, 2) = l_ki;
      F(t2, 0) = l, F(t2, 1) = j, F(t2, 2) = k;
      L(t2, 0) = l_jk, L(t2, 1) = l_kl, L(t2, 2) = l_lj;
      auto link = [&](int a, int b) {
        twin[a] = b;
        if (b >= 0) twin[b] = a;
      };
      link(3 * t1 + 0, o_il);
      link(3 * t1 + 2, o_ki);
      link(3 * t2 + 0, o_jk);
      link(3 * t2 + 2, o_lj);
      link(3 * t1 + 1, 3 * t2 + 1);
      for (int o : {3 * t1 + 0, 3 * t1 + 2, 3 * t2 + 0, 3 * t2 + 2}) {
        if (twin[o] < 0) continue;
        const int key = std::min(o, twin[o]);
        if (!queued[key]) {
          queued[key] = 1;
          stack.push_back(key);
        }
      }
      ++flips;
    }
  }
  return flips;
}

}  // namespace pcofm::internal
