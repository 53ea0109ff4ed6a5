#include "support/test_shapes.h"

#include <gtest/gtest.h>

#include "pcofm/tools/shapes.h"

namespace pcofm::testing {

Mesh MirrorSymmetricBlob(int level, std::vector<int>* mirror) {
  Mesh m = MakeIcosphere(level, 1.0);
  const int n = m.num_vertices();
  if (mirror) {
    mirror->assign(n, -1);
    for (int i = 0; i < n; ++i) {
      const Eigen::RowVector3d target(-m.V(i, 0), m.V(i, 1), m.V(i, 2));
      for (int j = 0; j < n; ++j)
        if ((m.V.row(j) - target).norm() < 1e-9) (*mirror)[i] = j;
      EXPECT_GE((*mirror)[i], 0) << "no mirror vertex for " << i;
    }
  }
  for (int i = 0; i < n; ++i) {
    const double x = m.V(i, 0), y = m.V(i, 1), z = m.V(i, 2);
    m.V.row(i) *= 1.0 + 0.3 * x * x + 0.2 * y + 0.15 * y * z;
  }
  return m;
}

Mesh Ellipsoid(int level, double a, double b, double c) {
  Mesh m = MakeIcosphere(level, 1.0);
  m.V.col(0) *= a;
  m.V.col(1) *= b;
  m.V.col(2) *= c;
  return m;
}

Mesh PlanarGrid(int n) {
  Mesh m;
  m.V.resize(n * n, 3);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) m.V.row(j * n + i) << double(i) / (n - 1), double(j) / (n - 1), 0;
  m.F.resize(2 * (n - 1) * (n - 1), 3);
  int f = 0;
  for (int j = 0; j + 1 < n; ++j)
    for (int i = 0; i + 1 < n; ++i) {
      const int a = j * n + i, b = a + 1, c = a + n, d = c + 1;
      m.F.row(f++) << a, b, d;
      m.F.row(f++) << a, d, c;
    }
  return m;
}

int NearestVertex(const Mesh& m, double x, double y, double z) {
  Eigen::Index best;
  (m.V.rowwise() - Eigen::RowVector3d(x, y, z)).rowwise().squaredNorm().minCoeff(&best);
  return static_cast<int>(best);
}

}  // namespace pcofm::testing
