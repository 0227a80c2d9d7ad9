#pragma once
// Chopped area histograms: the surface of a set of triangles cut into equal slabs of a node's box
// along one axis, each slab holding the exact area of the pieces that fall into it (Sutherland-
// Hodgman splits at the slab planes). They are the area CDFs behind the `epo` builder's overlap
// estimate: the area of a set inside any interval of the axis is read off them, interpolating
// linearly inside the two partial slabs.

#include <span>

#include "epobvh/core/clip.h"

namespace epobvh {

// H equal slabs of [x0, x0 + H * width] on one axis (width 0: a flat node, one slab).
struct SlabGrid {
  double x0 = 0, width = 0;
  int slabs = 1;

  SlabGrid() = default;
  SlabGrid(double lo, double hi, int slabs);

  int slab(double x) const;
  double plane(int s) const { return x0 + double(s) * width; }  // the low plane of slab s
};

// Calls add(slab, area) for the pieces of a polygon (of area `area`, bounds [lo, hi] on `axis`)
// in the slabs of `grid`. A polygon inside one slab costs no clipping: `polygon()` is only called
// when the polygon crosses a slab plane.
template <typename GetPolygon, typename Add>
void chop(GetPolygon&& polygon, double area, double lo, double hi, int axis, const SlabGrid& grid,
          Add&& add) {
  const int s0 = grid.slab(lo), s1 = grid.slab(hi);
  if (s0 == s1) return add(s0, area);
  Polygon cur = polygon(), left, right;
  for (int s = s0; s < s1; ++s) {
    const double x = grid.plane(s + 1);
    clip_half(cur, axis, x, -1.0, left);
    clip_half(cur, axis, x, +1.0, right);
    add(s, left.area());
    cur = right;
  }
  add(s1, cur.area());
}

// Area of histogram `h` (over `grid`) inside [lo, hi], the partial slabs linearly interpolated.
double slab_range(std::span<const double> h, const SlabGrid& grid, double lo, double hi);

}  // namespace epobvh
