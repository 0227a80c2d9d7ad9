#pragma once
// What the built-in scene generators share: a PRNG whose output is fixed by its definition, and a
// mesh writer that tessellates boxes and rectangles. Everything runs in double precision and is
// rounded to float once per corner, using only +, -, *, / and sqrt (IEEE-754 rounds those exactly
// the same everywhere; sin, cos and the std:: distributions would not be reproducible).

#include <cstdint>
#include <vector>

#include "epobvh/core/splitmix.h"
#include "epobvh/core/triangle.h"

namespace epobvh::builtin {

// splitmix64 (core/splitmix.h): one 64-bit state, passes BigCrush, and every draw is a
// few integer operations. `stream` separates independent sequences of one seed, so that e.g. one
// room bay's furniture does not depend on how many triangles the previous bays were allowed.
class Rng {
 public:
  Rng(std::uint64_t seed, std::uint64_t stream)
      : s_(splitmix_mix(seed + splitmix_mix(stream + 0x632be59bd9b4e019))) {}

  std::uint64_t next() { return splitmix_next(s_); }
  double uniform() { return double(next() >> 11) * 0x1.0p-53; }  // [0, 1)
  double uniform(double a, double b) { return a + (b - a) * uniform(); }
  bool chance(double p) { return uniform() < p; }
  std::uint64_t below(std::uint64_t n) { return next() % n; }  // the bias is below 2^-40 here
  // Uniform in the unit ball, by rejection from the cube.
  Vec3d in_ball() {
    for (;;) {
      const Vec3d p(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1));
      if (dot(p, p) <= 1.0 && dot(p, p) > 1e-6) return p;
    }
  }
  Vec3d unit_vector() { return normalize(in_ball()); }

 private:
  std::uint64_t s_;
};

class Mesh {
 public:
  std::vector<Triangle> tris;

  std::size_t size() const { return tris.size(); }
  void triangle(const Vec3d& a, const Vec3d& b, const Vec3d& c) {
    tris.push_back({Vec3f(a), Vec3f(b), Vec3f(c)});
  }
  // Two triangles; a, b, c, d in order around the quad.
  void quad(const Vec3d& a, const Vec3d& b, const Vec3d& c, const Vec3d& d) {
    triangle(a, b, c);
    triangle(a, c, d);
  }
  // The parallelogram origin + [0,1] u + [0,1] v as an nu x nv grid of quads: 2 nu nv triangles.
  void grid(const Vec3d& origin, const Vec3d& u, const Vec3d& v, int nu, int nv);
  // The six faces of an axis-aligned box, two triangles each, wound outward.
  void box(const Boxd& b);
};

constexpr std::size_t kBoxTris = 12;

std::vector<Triangle> room(std::size_t tris, std::uint64_t seed);
std::vector<Triangle> tilted(std::size_t tris, std::uint64_t seed);
std::vector<Triangle> spheres(std::size_t tris, std::uint64_t seed);
std::vector<Triangle> slivers(std::size_t tris, std::uint64_t seed);
std::vector<Triangle> soup(std::size_t tris, std::uint64_t seed);
std::vector<Triangle> foliage(std::size_t tris, std::uint64_t seed);

}  // namespace epobvh::builtin
