#include "epobvh/builder/epo_slabs.h"

#include <cmath>

namespace epobvh {

SlabGrid::SlabGrid(double lo, double hi, int slabs_) : x0(lo), slabs(slabs_) {
  width = hi > lo ? (hi - lo) / double(slabs) : 0.0;
  if (width == 0.0) slabs = 1;
  inv_width = width > 0.0 ? 1.0 / width : 0.0;
}

double slab_range(std::span<const double> h, const SlabGrid& grid, double lo, double hi) {
  if (grid.width == 0.0) return lo <= grid.x0 && grid.x0 <= hi ? h[0] : 0.0;
  const double u0 = std::max(0.0, (lo - grid.x0) * grid.inv_width);
  const double u1 = std::min(double(grid.slabs), (hi - grid.x0) * grid.inv_width);
  if (!(u1 > u0)) return 0.0;
  // u0 and u1 are in [0, slabs]: the conversions truncate, which is floor there.
  const int s0 = std::min(grid.slabs - 1, int(u0)), s1 = std::min(grid.slabs - 1, int(u1));
  if (s0 == s1) return h[std::size_t(s0)] * (u1 - u0);
  double sum = h[std::size_t(s0)] * (double(s0 + 1) - u0);
  for (int s = s0 + 1; s < s1; ++s) sum += h[std::size_t(s)];
  return sum + h[std::size_t(s1)] * (u1 - double(s1));
}

}  // namespace epobvh
