#include "CgnsAverage.h"

namespace warpvis::grid::cgns::detail {
namespace {

// The (at most two) array positions along one axis of the cells that touch node `p`.
struct AxisCells {
  std::int64_t first = 0;
  int count = 0;
};

// Along an axis of `n` nodes the core cells are 0..n-2; the array holds cells -lo..n-2+hi at
// positions 0..extent-1. Node p touches cells p-1 and p.
std::vector<AxisCells> axisCells(std::int64_t n, std::int64_t lo, std::int64_t hi) {
  const std::int64_t extent = (n - 1) + lo + hi;
  std::vector<AxisCells> out(static_cast<size_t>(n));
  for (std::int64_t p = 0; p < n; ++p) {
    const std::int64_t a = p - 1 + lo;  // position of cell p-1
    const std::int64_t b = p + lo;      // position of cell p
    AxisCells& c = out[static_cast<size_t>(p)];
    if (a >= 0 && a < extent) {
      c.first = a;
      c.count = (b < extent) ? 2 : 1;
    } else if (b < extent) {
      c.first = b;
      c.count = 1;
    }
  }
  return out;
}

}  // namespace

bool hasRind(const Rind& rind) {
  for (std::int64_t r : rind)
    if (r != 0) return true;
  return false;
}

std::string rindText(const Rind& rind) {
  std::string s = "[";
  for (size_t a = 0; a < rind.size(); ++a) s += (a ? "," : "") + std::to_string(rind[a]);
  return s + "]";
}

Dims padded(const Dims& core, const Rind& rind) {
  return Dims{core.ni + rind[0] + rind[1], core.nj + rind[2] + rind[3], core.nk + rind[4] + rind[5]};
}

std::vector<double> stripRind(const Dims& nodes, std::span<const double> data, const Rind& rind) {
  const Dims full = padded(nodes, rind);
  std::vector<double> out(static_cast<size_t>(nodes.nodes()));
  size_t n = 0;
  for (std::int64_t k = 0; k < nodes.nk; ++k)
    for (std::int64_t j = 0; j < nodes.nj; ++j)
      for (std::int64_t i = 0; i < nodes.ni; ++i)
        out[n++] = data[static_cast<size_t>(full.index(i + rind[0], j + rind[2], k + rind[4]))];
  return out;
}

std::vector<double> averageCellsToNodes(const Dims& nodes, std::span<const double> cells, const Rind& rind) {
  const Dims full = padded(Dims{nodes.ni - 1, nodes.nj - 1, nodes.nk - 1}, rind);
  const auto ci = axisCells(nodes.ni, rind[0], rind[1]);
  const auto cj = axisCells(nodes.nj, rind[2], rind[3]);
  const auto ck = axisCells(nodes.nk, rind[4], rind[5]);
  std::vector<double> out(static_cast<size_t>(nodes.nodes()));
  size_t n = 0;
  for (const AxisCells& k : ck) {
    for (const AxisCells& j : cj) {
      for (const AxisCells& i : ci) {
        double sum = 0.0;
        for (int c = 0; c < k.count; ++c)
          for (int b = 0; b < j.count; ++b)
            for (int a = 0; a < i.count; ++a)
              sum += cells[static_cast<size_t>(full.index(i.first + a, j.first + b, k.first + c))];
        out[n++] = sum / static_cast<double>(i.count * j.count * k.count);
      }
    }
  }
  return out;
}

}  // namespace warpvis::grid::cgns::detail
