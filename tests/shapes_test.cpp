#include "pcofm/shapes.h"

#include <gtest/gtest.h>

namespace pcofm {
namespace {

TEST(Icosphere, CountsAndRadius) {
  for (int level = 0; level <= 3; ++level) {
    const Mesh m = MakeIcosphere(level, 2.0);
    const int p = 1 << (2 * level);
    EXPECT_EQ(m.num_vertices(), 10 * p + 2);
    EXPECT_EQ(m.num_faces(), 20 * p);
    EXPECT_NEAR(m.V.rowwise().norm().maxCoeff(), 2.0, 1e-12);
    EXPECT_NEAR(m.V.rowwise().norm().minCoeff(), 2.0, 1e-12);
  }
}

}  // namespace
}  // namespace pcofm
