// `slivers` and `soup`: unstructured triangles that break the assumptions of axis-aligned boxes.

#include <cmath>

#include "common.h"

namespace epobvh::builtin {

namespace {

constexpr double kSide = 10.0;  // both scenes centre their triangles in the cube [0, kSide]^3

Vec3d in_cube(Rng& r) { return {r.uniform(0, kSide), r.uniform(0, kSide), r.uniform(0, kSide)}; }

// A direction at least 17 degrees away from every coordinate plane, so that a long edge along it
// spans all three axes of its box.
Vec3d diagonal(Rng& r) {
  for (;;) {
    const Vec3d d = r.unit_vector();
    if (std::abs(d.x) >= 0.3 && std::abs(d.y) >= 0.3 && std::abs(d.z) >= 0.3) return d;
  }
}

// Newton's method from above with a fixed number of steps: std::cbrt is not correctly rounded on
// every platform, and the scene must not depend on the platform.
double cube_root(double x) {
  double c = 1;
  while (c * c * c < x) c *= 2;
  for (int i = 0; i < 64; ++i) c = (2 * c + x / (c * c)) / 3;
  return c;
}

}  // namespace

// Each sliver is an edge of length L = 3 to 9 (in the cube of side 10) within about 10 degrees of
// one diagonal direction, plus an apex at distance w = L/500 to L/100 from it. Near-parallel
// slivers hardly meet in space, but their boxes, of volume of order L^3 for an area of L w / 2,
// overlap everywhere: object splits cannot separate them, spatial splits can.
std::vector<Triangle> slivers(std::size_t tris, std::uint64_t seed) {
  Rng r(seed, 0);
  Mesh mesh;
  mesh.tris.reserve(tris);
  const Vec3d main = diagonal(r);
  for (std::size_t i = 0; i < tris; ++i) {
    Vec3d d;
    do d = normalize(main + r.in_ball() * 0.2);
    while (std::abs(d.x) < 0.3 || std::abs(d.y) < 0.3 || std::abs(d.z) < 0.3);
    const Vec3d mid = in_cube(r);
    const double len = r.uniform(3, 9), w = len * r.uniform(0.002, 0.01);
    const Vec3d p = mid - d * (len / 2);
    Vec3d e;
    do e = cross(d, r.unit_vector());
    while (dot(e, e) < 0.01);
    const Vec3d apex = p + d * (len * r.uniform(0.2, 0.8)) + normalize(e) * w;
    mesh.triangle(p, p + d * len, apex);
  }
  return std::move(mesh.tris);
}

// Triangles with corners in a ball of radius 2 to 6 times the mean spacing of their centres, so
// that every box overlaps dozens of others.
std::vector<Triangle> soup(std::size_t tris, std::uint64_t seed) {
  Rng r(seed, 0);
  Mesh mesh;
  mesh.tris.reserve(tris);
  const double spacing = kSide / cube_root(double(tris));
  for (std::size_t i = 0; i < tris; ++i) {
    const Vec3d c = in_cube(r);
    const double radius = spacing * r.uniform(2, 6);
    for (;;) {
      const Vec3d a = c + r.in_ball() * radius, b = c + r.in_ball() * radius,
                  d = c + r.in_ball() * radius;
      // Redraw needles: a soup of overlapping triangles, not of slivers.
      if (length(cross(b - a, d - a)) < 0.1 * radius * radius) continue;
      mesh.triangle(a, b, d);
      break;
    }
  }
  return std::move(mesh.tris);
}

}  // namespace epobvh::builtin
