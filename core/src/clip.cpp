#include "epobvh/core/clip.h"

#include <cmath>
#include <utility>

namespace epobvh {

Boxd Polygon::bounds() const {
  Boxd b;
  for (int i = 0; i < n; ++i) b.extend(v[i]);
  return b;
}

double Polygon::area() const {
  if (n < 3) return 0.0;
  Vec3d sum{};
  for (int i = 1; i + 1 < n; ++i) sum += cross(v[i] - v[0], v[i + 1] - v[0]);
  return 0.5 * length(sum);
}

Polygon to_polygon(const Triangle& t) {
  Polygon p;
  p.v[0] = Vec3d(t.v0);
  p.v[1] = Vec3d(t.v1);
  p.v[2] = Vec3d(t.v2);
  p.n = 3;
  return p;
}

// One Sutherland-Hodgman step: keep the part of p with sign * (x[axis] - pos) >= 0. Crossing
// points get their axis coordinate set to exactly `pos`, so repeated clipping does not drift
// off the plane and a polygon lying in the plane is kept whole.
void clip_half(const Polygon& p, int axis, double pos, double sign, Polygon& out) {
  out.n = 0;
  // A convex polygon gains at most one corner per plane, but rounding can make a polygon lying
  // within an ulp of the plane zigzag across it; drop corners beyond the capacity rather than
  // overrun it (such a polygon has no measurable area).
  const auto push = [&out](const Vec3d& x) {
    if (out.n < int(out.v.size())) out.v[out.n++] = x;
  };
  for (int i = 0; i < p.n; ++i) {
    const Vec3d& a = p.v[i];
    const Vec3d& b = p.v[i + 1 == p.n ? 0 : i + 1];
    const double da = sign * (a[axis] - pos);
    const double db = sign * (b[axis] - pos);
    if (da >= 0) push(a);
    if ((da < 0 && db > 0) || (da > 0 && db < 0)) {
      const double t = da / (da - db);
      Vec3d x = a + (b - a) * t;
      x[axis] = pos;
      push(x);
    }
  }
}

Polygon clip_half(const Polygon& p, int axis, double pos, double sign) {
  Polygon out;
  clip_half(p, axis, pos, sign, out);
  return out;
}

namespace {

bool all_inside(const Polygon& p, int axis, double pos, double sign) {
  for (int i = 0; i < p.n; ++i)
    if (sign * (p.v[i][axis] - pos) < 0) return false;
  return true;
}

}  // namespace

// The hot path of exact EPO and of Embree's splitPrimitive: most planes of a node box cut nothing,
// so they are skipped without a copy, and two buffers take turns instead of returning by value.
Polygon clip(const Polygon& p, const Boxd& b) {
  Polygon buf[2];
  buf[0] = p;
  int cur = 0;
  for (int axis = 0; axis < 3; ++axis) {
    for (const auto& [pos, sign] : {std::pair{b.lo[axis], 1.0}, std::pair{b.hi[axis], -1.0}}) {
      if (all_inside(buf[cur], axis, pos, sign)) continue;
      clip_half(buf[cur], axis, pos, sign, buf[1 - cur]);
      cur = 1 - cur;
      if (buf[cur].n == 0) return buf[cur];
    }
  }
  return buf[cur];
}

PolygonSplit split(const Polygon& p, int axis, double pos) {
  PolygonSplit s;
  split(p, axis, pos, s.left, s.right);
  return s;
}

// clip_half's step on both sides at once. A crossing point is computed once: clip_half's t on the
// low side, (-da) / ((-da) - (-db)), equals da / (da - db) exactly, negation being exact.
void split(const Polygon& p, int axis, double pos, Polygon& left, Polygon& right) {
  left.n = right.n = 0;
  const auto push = [](Polygon& out, const Vec3d& x) {
    if (out.n < int(out.v.size())) out.v[out.n++] = x;
  };
  for (int i = 0; i < p.n; ++i) {
    const Vec3d& a = p.v[i];
    const Vec3d& b = p.v[i + 1 == p.n ? 0 : i + 1];
    const double da = a[axis] - pos, db = b[axis] - pos;
    if (da <= 0) push(left, a);
    if (da >= 0) push(right, a);
    if ((da < 0 && db > 0) || (da > 0 && db < 0)) {
      const double t = da / (da - db);
      Vec3d x = a + (b - a) * t;
      x[axis] = pos;
      push(left, x);
      push(right, x);
    }
  }
}

BoxSplit split_reference(const Triangle& t, const Boxf& b, int axis, float pos) {
  const PolygonSplit s = split(clip(t, Boxd(b)), axis, pos);
  BoxSplit r{intersect(round_outward(s.left.bounds()), b),
             intersect(round_outward(s.right.bounds()), b)};
  // Keep the halves on their side of the plane even where rounding crossed it.
  r.left.hi[axis] = std::min(r.left.hi[axis], pos);
  r.right.lo[axis] = std::max(r.right.lo[axis], pos);
  return r;
}

}  // namespace epobvh
