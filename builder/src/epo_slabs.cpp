#include "epobvh/builder/epo_slabs.h"

#include <algorithm>
#include <cmath>

namespace epobvh {

SlabGrid::SlabGrid(double lo, double hi, int slabs_) : x0(lo), slabs(slabs_) {
  width = hi > lo ? (hi - lo) / double(slabs) : 0.0;
  if (width == 0.0) slabs = 1;
}

int SlabGrid::slab(double x) const {
  if (width == 0.0) return 0;
  const double u = (x - x0) / width;
  return int(std::clamp(std::floor(u), 0.0, double(slabs - 1)));
}

double slab_range(std::span<const double> h, const SlabGrid& grid, double lo, double hi) {
  if (grid.width == 0.0) return lo <= grid.x0 && grid.x0 <= hi ? h[0] : 0.0;
  const double u0 = std::max(0.0, (lo - grid.x0) / grid.width);
  const double u1 = std::min(double(grid.slabs), (hi - grid.x0) / grid.width);
  if (!(u1 > u0)) return 0.0;
  double sum = 0;
  const int s1 = std::min(grid.slabs - 1, int(std::floor(u1)));
  for (int s = int(std::floor(u0)); s <= s1; ++s) {
    const double covered = std::min(u1, double(s + 1)) - std::max(u0, double(s));
    if (covered > 0) sum += h[std::size_t(s)] * covered;
  }
  return sum;
}

}  // namespace epobvh
