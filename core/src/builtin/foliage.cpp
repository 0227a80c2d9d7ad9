// `foliage`: trees whose crowns are clouds of small, randomly oriented leaf quads over a ground
// plane: the heavy-overlap case of vegetation (San Miguel's courtyard), where leaves' boxes
// overlap everywhere inside a crown and empty space separates the crowns.

#include <algorithm>
#include <cmath>

#include "common.h"

namespace epobvh::builtin {

namespace {

constexpr double kTreeSpacing = 6.0;     // metres between the trees' grid cells
constexpr double kTrisPerTree = 2500.0;  // sets how many trees a budget buys
constexpr double kGroundShare = 0.02;    // of the triangles
constexpr int kTrunkSides = 8;           // an octagonal prism without caps: 16 triangles

// A tapered octagonal trunk from the ground to `height`.
void trunk(Mesh& mesh, const Vec3d& base, double radius, double height) {
  const double h = std::sqrt(0.5);
  const double ring[kTrunkSides][2] = {{1, 0},  {h, h},   {0, 1},  {-h, h},
                                       {-1, 0}, {-h, -h}, {0, -1}, {h, -h}};
  auto at = [&](int k, double y, double r) {
    const double* c = ring[k % kTrunkSides];
    return base + Vec3d(c[0] * r, y, c[1] * r);
  };
  for (int k = 0; k < kTrunkSides; ++k)
    mesh.quad(at(k, 0, radius), at(k, height, 0.7 * radius), at(k + 1, height, 0.7 * radius),
              at(k + 1, 0, radius));
}

// A leaf: a quad of random orientation, about twice as long as wide.
void leaf(Rng& r, Mesh& mesh, const Vec3d& centre) {
  const Vec3d n = r.unit_vector();
  Vec3d t;
  do t = cross(n, r.unit_vector());
  while (dot(t, t) < 0.01);
  t = normalize(t);
  const Vec3d b = cross(n, t);
  const double len = r.uniform(0.08, 0.16);
  const Vec3d l = t * (len / 2), w = b * (len * r.uniform(0.2, 0.3));
  mesh.quad(centre - l - w, centre + l - w, centre + l + w, centre - l + w);
}

void tree(Rng& r, Mesh& mesh, const Vec3d& cell, std::size_t leaves) {
  const Vec3d base = cell + Vec3d(r.uniform(-1.5, 1.5), 0, r.uniform(-1.5, 1.5));
  const double radius = r.uniform(0.12, 0.25), height = r.uniform(1.5, 3.0);
  const Vec3d crown(r.uniform(1.6, 2.4), r.uniform(1.3, 2.2), r.uniform(1.6, 2.4));
  const Vec3d centre = base + Vec3d(0, height + 0.7 * crown.y, 0);
  trunk(mesh, base, radius, height + 0.5 * crown.y);
  for (std::size_t k = 0; k < leaves; ++k) leaf(r, mesh, centre + r.in_ball() * crown);
}

}  // namespace

std::vector<Triangle> foliage(std::size_t tris, std::uint64_t seed) {
  const std::size_t trees = std::max<std::size_t>(1, std::size_t(std::round(tris / kTrisPerTree)));
  std::size_t row = 1;
  while (row * row < trees) ++row;
  const std::size_t rows = (trees + row - 1) / row;
  const int ground = std::max(1, int(std::sqrt(double(tris) * kGroundShare / 2)));

  Mesh mesh;
  mesh.tris.reserve(tris);
  mesh.grid({0, 0, 0}, {0, 0, kTreeSpacing * double(rows)}, {kTreeSpacing * double(row), 0, 0},
            ground, ground);
  const std::size_t fixed = mesh.size() + trees * 2 * kTrunkSides;
  const std::size_t quads = tris > fixed ? (tris - fixed) / 2 : 0;
  for (std::size_t i = 0; i < trees; ++i) {
    Rng r(seed, i);
    const Vec3d cell(kTreeSpacing * (double(i % row) + 0.5), 0,
                     kTreeSpacing * (double(i / row) + 0.5));
    tree(r, mesh, cell, quads / trees + (i < quads % trees ? 1 : 0));
  }
  return std::move(mesh.tris);
}

}  // namespace epobvh::builtin
