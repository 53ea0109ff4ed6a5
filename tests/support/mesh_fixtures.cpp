#include "support/mesh_fixtures.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <fstream>
#include <sstream>
#include <vector>

namespace pcofm::testing {
namespace {

constexpr double kPi = 3.14159265358979323846;

Mesh FromLists(const std::vector<Eigen::Vector3d>& v, const std::vector<Eigen::Vector3i>& f) {
  Mesh m;
  m.V.resize(static_cast<Eigen::Index>(v.size()), 3);
  for (size_t i = 0; i < v.size(); ++i) m.V.row(static_cast<Eigen::Index>(i)) = v[i].transpose();
  m.F.resize(static_cast<Eigen::Index>(f.size()), 3);
  for (size_t i = 0; i < f.size(); ++i) m.F.row(static_cast<Eigen::Index>(i)) = f[i].transpose();
  return m;
}

}  // namespace

Mesh UnitCube() {
  std::vector<Eigen::Vector3d> v;
  for (int i = 0; i < 8; ++i) v.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  const std::vector<Eigen::Vector3i> f = {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6},
                                          {0, 1, 5}, {0, 5, 4}, {2, 6, 7}, {2, 7, 3},
                                          {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};
  return FromLists(v, f);
}

Mesh Tetrahedron(double s, const Eigen::Vector3d& offset) {
  const std::vector<Eigen::Vector3d> v = {offset, offset + Eigen::Vector3d(s, 0, 0),
                                          offset + Eigen::Vector3d(0, s, 0),
                                          offset + Eigen::Vector3d(0, 0, s)};
  return FromLists(v, {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}});
}

Mesh OpenCylinder(int around, int rings, double radius, double height) {
  std::vector<Eigen::Vector3d> v;
  std::vector<Eigen::Vector3i> f;
  for (int k = 0; k < rings; ++k)
    for (int i = 0; i < around; ++i) {
      const double t = 2 * kPi * i / around;
      v.emplace_back(radius * std::cos(t), radius * std::sin(t), height * k / (rings - 1));
    }
  for (int k = 0; k + 1 < rings; ++k)
    for (int i = 0; i < around; ++i) {
      const int a = k * around + i, b = k * around + (i + 1) % around;
      const int c = b + around, d = a + around;
      f.emplace_back(a, b, c);
      f.emplace_back(a, c, d);
    }
  return FromLists(v, f);
}

Mesh Torus(int n, int m, double R, double r) {
  std::vector<Eigen::Vector3d> v;
  std::vector<Eigen::Vector3i> f;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      const double u = 2 * kPi * i / n, w = 2 * kPi * j / m;
      v.emplace_back((R + r * std::cos(w)) * std::cos(u), (R + r * std::cos(w)) * std::sin(u),
                     r * std::sin(w));
    }
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      const int a = i * m + j, b = ((i + 1) % n) * m + j;
      const int c = ((i + 1) % n) * m + (j + 1) % m, d = i * m + (j + 1) % m;
      f.emplace_back(a, b, c);
      f.emplace_back(a, c, d);
    }
  return FromLists(v, f);
}

Mesh MoebiusStrip(int segments) {
  std::vector<Eigen::Vector3d> v;
  std::vector<Eigen::Vector3i> f;
  for (int i = 0; i < segments; ++i) {
    const double t = 2 * kPi * i / segments;
    const Eigen::Vector3d c(2 * std::cos(t), 2 * std::sin(t), 0);
    const Eigen::Vector3d radial(std::cos(t), std::sin(t), 0);
    const Eigen::Vector3d d = std::cos(t / 2) * radial + std::sin(t / 2) * Eigen::Vector3d::UnitZ();
    v.push_back(c - 0.5 * d);  // 2i: side 0
    v.push_back(c + 0.5 * d);  // 2i + 1: side 1
  }
  for (int i = 0; i < segments; ++i) {
    const int a0 = 2 * i, a1 = 2 * i + 1;
    int b0 = 2 * ((i + 1) % segments), b1 = b0 + 1;
    if (i + 1 == segments) std::swap(b0, b1);  // the half twist
    f.emplace_back(a0, b0, b1);
    f.emplace_back(a0, b1, a1);
  }
  return FromLists(v, f);
}

Mesh Book() {
  const std::vector<Eigen::Vector3d> v = {
      {0, 0, 0}, {1, 0, 0}, {0.5, 1, 0}, {0.5, -0.5, 0.8}, {0.5, -0.5, -0.8}};
  return FromLists(v, {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}});
}

Mesh Concat(const Mesh& a, const Mesh& b) {
  Mesh m;
  m.V.resize(a.V.rows() + b.V.rows(), 3);
  m.V << a.V, b.V;
  m.F.resize(a.F.rows() + b.F.rows(), 3);
  m.F << a.F, (b.F.array() + static_cast<int>(a.V.rows())).matrix();
  return m;
}

double SignedVolume(const Mesh& m) {
  double vol = 0;
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    const Eigen::Vector3d a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), c = m.V.row(m.F(f, 2));
    vol += a.dot(b.cross(c)) / 6.0;
  }
  return vol;
}

std::string ReadFile(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  EXPECT_TRUE(f.good()) << path;
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

}  // namespace pcofm::testing
