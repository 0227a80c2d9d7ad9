#pragma once
// Clipping a triangle against an axis-aligned box (Sutherland-Hodgman against the six slabs). It is
// the geometric kernel of exact EPO, of Embree's splitPrimitive callback and of spatial splits. It
// runs in double precision: clipping float data in float loses the 1e-6 relative accuracy that the
// EPO tests demand on sliver triangles.

#include <bit>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "epobvh/core/triangle.h"

namespace epobvh {

// A convex polygon; a triangle clipped by six planes has at most 9 corners.
struct Polygon {
  static constexpr int kMaxCorners = 9;
  // The corners beyond n are never read, so they are left uninitialised: clipping makes and
  // copies polygons in the builders' inner loops, where zeroing 9 corners each time showed.
  struct Corners {
    Corners() {}  // NOLINT: leaves `c` uninitialised on purpose
    Vec3d& operator[](int i) { return c[i]; }
    const Vec3d& operator[](int i) const { return c[i]; }
    static constexpr std::size_t size() { return kMaxCorners; }
    union {
      Vec3d c[kMaxCorners];
    };
  } v;
  int n = 0;

  Boxd bounds() const;
  double area() const;
};

Polygon to_polygon(const Triangle& t);

// The part of `p` with sign * (x[axis] - pos) >= 0 (sign is +1 or -1): one plane of clip(), for
// callers that know which planes cut the polygon (the EPO walk skips the others).
Polygon clip_half(const Polygon& p, int axis, double pos, double sign);
// The same into `out` (which must not be `p`), without copying the result.
void clip_half(const Polygon& p, int axis, double pos, double sign, Polygon& out);

// The part of polygon `p` inside the closed box `b` (n == 0 when they do not meet).
Polygon clip(const Polygon& p, const Boxd& b);
inline Polygon clip(const Triangle& t, const Boxd& b) { return clip(to_polygon(t), b); }

// Area of triangle t inside box b: Area(t ∩ B) of the EPO definition.
inline double clipped_area(const Triangle& t, const Boxd& b) { return clip(t, b).area(); }

namespace detail {

// std::nextafter(f, +-INFINITY) for a finite f, inline: the spatial binning rounds every piece's
// bounds, and the library call cost a tenth of it. Stepping the bits moves away from zero for
// the sign's direction and toward it against; from a zero both ways start at the smallest
// subnormal.
inline float next_float(float f, bool up) {
  if (f == 0.0f)
    return up ? std::numeric_limits<float>::denorm_min()
              : -std::numeric_limits<float>::denorm_min();
  const auto u = std::bit_cast<std::uint32_t>(f);
  return std::bit_cast<float>((f > 0.0f) == up ? u + 1 : u - 1);
}

}  // namespace detail

// The smallest float box that contains a double box. Inline: the spatial binning calls it for
// every piece of every chopped reference.
inline Boxf round_outward(const Boxd& b) {
  if (b.empty()) return {};
  Boxf r;
  for (int a = 0; a < 3; ++a) {
    float lo = float(b.lo[a]), hi = float(b.hi[a]);
    if (double(lo) > b.lo[a]) lo = detail::next_float(lo, false);
    if (double(hi) < b.hi[a]) hi = detail::next_float(hi, true);
    r.lo[a] = lo;
    r.hi[a] = hi;
  }
  return r;
}

// The two pieces of `p` on either side of the plane x[axis] = pos.
struct PolygonSplit {
  Polygon left, right;
};
PolygonSplit split(const Polygon& p, int axis, double pos);
// The same into `left` and `right` (neither may be `p`) in one pass over p's corners: the same
// corners, bit for bit, as clip_half on either side.
void split(const Polygon& p, int axis, double pos, Polygon& left, Polygon& right);

// Bounds of the piece of triangle t inside box b, then split at the plane: what Embree's
// splitPrimitive and an SBVH reference split need. Both boxes lie inside b.
struct BoxSplit {
  Boxf left, right;
};
BoxSplit split_reference(const Triangle& t, const Boxf& b, int axis, float pos);

}  // namespace epobvh
