// Configure-time probe (see cmake/WarpvisOptions.cmake and docs/compiler.md): GCC 12.2's
// basic-block SLP vectoriser at -O2 drops the rounding in a double -> float -> double round trip
// of a struct's first two members. Exit 1 when this compiler does that.
#include <cmath>
#include <vector>

struct V {
  double x, y, z;
};

__attribute__((noinline)) std::vector<V> make() {
  std::vector<V> v;
  for (int i = 0; i < 8; ++i) v.push_back({std::sin(0.35 + i), 0.0, std::cos(0.35 + i)});
  return v;
}

int main() {
  std::vector<V> c = make();
  for (V& n : c) {
    const float fx = static_cast<float>(n.x), fy = static_cast<float>(n.y), fz = static_cast<float>(n.z);
    n = V{fx, fy, fz};
  }
  return c[0].x == static_cast<double>(static_cast<float>(std::sin(0.35))) ? 0 : 1;
}
