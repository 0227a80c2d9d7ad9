#pragma once
// Area histograms: the surface of a set of triangles cut into equal slabs of a node's box along
// one axis, each slab holding the exact area of the set's part inside it. They are the area CDFs
// behind the `epo` cost's overlap estimate: the area of a set inside any interval of the axis is
// read off them, interpolating linearly inside the two partial slabs.
//
// A triangle needs no clipping for this. On a planar triangle a coordinate is an affine function,
// so the area with x in [a, b] is the triangle's area times the probability that a uniform point of
// a triangle with corner coordinates x0 <= x1 <= x2 lands in [a, b]: the triangular distribution,
// whose CDF is quadratic on [x0, x1] and on [x1, x2]. A clipped piece is a convex polygon, a fan of
// such triangles; where a piece's exact spread would take another clip, its area can be spread
// evenly over its box instead (interval_slabs).

#include <algorithm>
#include <array>
#include <span>

#include "epobvh/core/clip.h"

namespace epobvh {

// H equal slabs of [x0, x0 + H * width] on one axis (width 0: a flat node, one slab).
struct SlabGrid {
  double x0 = 0, width = 0, inv_width = 0;
  int slabs = 1;

  SlabGrid() = default;
  SlabGrid(double lo, double hi, int slabs);

  int slab(double x) const {
    // Clamped first: the conversion of a value beyond int's range is undefined.
    return int(std::clamp((x - x0) * inv_width, 0.0, double(slabs - 1)));
  }
  double plane(int s) const { return x0 + double(s) * width; }  // the low plane of slab s
};

// The fraction of a triangle's area with coordinate <= x, its corners' coordinates x0 <= x1 <= x2.
inline double triangle_cdf(double x0, double x1, double x2, double x) {
  if (x <= x0) return 0.0;
  if (x >= x2) return 1.0;
  if (x <= x1) return (x - x0) * (x - x0) / ((x2 - x0) * (x1 - x0));
  return 1.0 - (x2 - x) * (x2 - x) / ((x2 - x0) * (x2 - x1));
}

// Calls add(slab, area) for the area of a triangle in every slab of `grid` it reaches; `x` are
// its corners' coordinates on the grid's axis, `area` its area.
template <typename Add>
void triangle_slabs(double xa, double xb, double xc, double area, const SlabGrid& grid, Add&& add) {
  const double x0 = std::min({xa, xb, xc}), x2 = std::max({xa, xb, xc});
  const int s0 = grid.slab(x0), s1 = grid.slab(x2);
  if (s0 == s1) return add(s0, area);
  const double x1 = std::max(std::min(xa, xb), std::min(std::max(xa, xb), xc));  // the median
  double below = 0;  // the fraction under the current slab's low plane
  for (int s = s0; s < s1; ++s) {
    const double f = triangle_cdf(x0, x1, x2, grid.plane(s + 1));
    add(s, area * (f - below));
    below = f;
  }
  add(s1, area * (1.0 - below));
}

// Calls add(slab, area) for `area` spread evenly over [lo, hi] (lo < hi), on every slab of `grid`
// the interval reaches: the histogram of a piece whose exact one would take a clip.
template <typename Add>
void interval_slabs(double lo, double hi, double area, const SlabGrid& grid, Add&& add) {
  const int s0 = grid.slab(lo), s1 = grid.slab(hi);
  if (s0 == s1) return add(s0, area);
  const double per_length = area / (hi - lo);
  double x = lo;
  for (int s = s0; s < s1; ++s) {
    const double next = grid.plane(s + 1);
    add(s, per_length * (next - x));
    x = next;
  }
  add(s1, per_length * (hi - x));
}

// A convex polygon (a triangle clipped to a box) as the fan of triangles from its first corner,
// with their areas, computed once for the three axes.
struct PolygonFan {
  const Polygon& p;
  std::array<double, Polygon::kMaxCorners - 2> area{};

  explicit PolygonFan(const Polygon& poly) : p(poly) {
    for (int i = 1; i + 1 < p.n; ++i)
      area[std::size_t(i - 1)] = 0.5 * length(cross(p.v[i] - p.v[0], p.v[i + 1] - p.v[0]));
  }
};

// The same as triangle_slabs for a convex polygon.
template <typename Add>
void polygon_slabs(const PolygonFan& f, int axis, const SlabGrid& grid, Add&& add) {
  const Polygon& p = f.p;
  for (int i = 1; i + 1 < p.n; ++i) {
    const double area = f.area[std::size_t(i - 1)];
    if (area > 0) triangle_slabs(p.v[0][axis], p.v[i][axis], p.v[i + 1][axis], area, grid, add);
  }
}
template <typename Add>
void polygon_slabs(const Polygon& p, int axis, const SlabGrid& grid, Add&& add) {
  polygon_slabs(PolygonFan(p), axis, grid, add);
}

// Area of histogram `h` (over `grid`) inside [lo, hi], the partial slabs linearly interpolated.
double slab_range(std::span<const double> h, const SlabGrid& grid, double lo, double hi);

}  // namespace epobvh
