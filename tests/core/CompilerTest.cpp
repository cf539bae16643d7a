// Guards a compiler defect that would corrupt warpvis's numbers silently: GCC 12.2 at -O2
// drops the rounding of a double -> float -> double round trip once the SLP vectoriser pairs two
// struct members (docs/compiler.md). The build turns that pass off when a configure probe sees
// the defect; this test fails if the flag is ever lost.

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace {

struct Triple {
  double x, y, z;
};

__attribute__((noinline)) std::vector<Triple> makeTriples() {
  std::vector<Triple> v;
  for (int i = 0; i < 8; ++i) v.push_back({std::sin(0.35 + i), 0.0, std::cos(0.35 + i)});
  return v;
}

TEST(CompilerTest, FloatRoundTripKeepsItsRounding) {
  std::vector<Triple> c = makeTriples();
  for (Triple& n : c) {
    const float fx = static_cast<float>(n.x), fy = static_cast<float>(n.y), fz = static_cast<float>(n.z);
    n = Triple{fx, fy, fz};
  }
  for (int i = 0; i < 8; ++i) {
    EXPECT_EQ(c[size_t(i)].x, static_cast<double>(static_cast<float>(std::sin(0.35 + i)))) << i;
    EXPECT_EQ(c[size_t(i)].z, static_cast<double>(static_cast<float>(std::cos(0.35 + i)))) << i;
  }
}

}  // namespace
