#pragma once
// The watertight ray-triangle test of Woop, Benthin and Wald, "Watertight Ray/Triangle
// Intersection", JCGT 2013: the ray is sheared so that it runs along +z from the origin, the
// triangle is projected into that frame and the three 2D edge functions decide the hit. Rays
// through a shared edge or vertex hit at least one of the triangles sharing it, and a triangle
// whose projected area is exactly zero (e.g. two identical corners) is never hit.
//
// The hit distance departs from the paper: its t = (U Az + V Bz + W Cz) / det loses most digits
// when the triangle is large and the hit is close to the origin (the float errors of U, V, W are
// relative to the products of far corner coordinates), up to 8% on Sponza's arches for diffuse
// rays. Once the edge test has decided a hit, t comes from the plane equation in double precision
// instead, which costs a few operations per hit, not per test.

#include <cmath>
#include <cstdint>
#include <limits>

#include "epobvh/core/triangle.h"
#include "epobvh/metrics/rays.h"

namespace epobvh {

// The per-ray part of the test: the dominant axis kz, the other two (kx, ky: swapped when the
// direction along kz is negative, to keep the winding) and the shear.
struct WatertightRay {
  Vec3f org, dir;
  int kx = 0, ky = 1, kz = 2;
  float sx = 0, sy = 0;

  explicit WatertightRay(const Ray& r);
};

namespace detail {
inline float at(const Vec3f& v, int k) { return (&v.x)[k]; }
}  // namespace detail

// The hit distance t of the ray with `tri` if tmin <= t <= tmax, else +inf. The closed interval
// is what Embree 3 does in practice (its manual leaves hits at exactly tnear or tfar open): a
// camera placed on a wall sees the wall at t = 0 in both.
// Inline: it is the innermost call of the traversal kernel.
inline float watertight_hit(const WatertightRay& r, const Triangle& tri, float tmin, float tmax) {
  using detail::at;
  const Vec3f a = tri.v0 - r.org, b = tri.v1 - r.org, c = tri.v2 - r.org;
  const float az = at(a, r.kz), bz = at(b, r.kz), cz = at(c, r.kz);
  const float ax = at(a, r.kx) - r.sx * az, ay = at(a, r.ky) - r.sy * az;
  const float bx = at(b, r.kx) - r.sx * bz, by = at(b, r.ky) - r.sy * bz;
  const float cx = at(c, r.kx) - r.sx * cz, cy = at(c, r.ky) - r.sy * cz;
  float u = cx * by - cy * bx, v = ax * cy - ay * cx, w = bx * ay - by * ax;
  // On an edge in float: decide in double, which is exact for these products (the paper's
  // fallback), so that neighbouring triangles agree about the shared edge.
  if (u == 0.0f || v == 0.0f || w == 0.0f) {
    u = float(double(cx) * double(by) - double(cy) * double(bx));
    v = float(double(ax) * double(cy) - double(ay) * double(cx));
    w = float(double(bx) * double(ay) - double(by) * double(ax));
  }
  constexpr float inf = std::numeric_limits<float>::infinity();
  if ((u < 0 || v < 0 || w < 0) && (u > 0 || v > 0 || w > 0)) return inf;
  if (u + v + w == 0.0f) return inf;
  const Vec3d p0(tri.v0), n = cross(Vec3d(tri.v1) - p0, Vec3d(tri.v2) - p0);
  const double den = dot(n, Vec3d(r.dir));
  if (den == 0.0) return inf;
  const float t = float(dot(n, p0 - Vec3d(r.org)) / den);
  return t >= tmin && t <= tmax ? t : inf;
}

}  // namespace epobvh
