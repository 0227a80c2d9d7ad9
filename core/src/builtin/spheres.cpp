// `spheres`: a grid of tessellated spheres, the scanned-object case: small, uniform, well-shaped
// triangles and little empty space inside each object.

#include <algorithm>
#include <cmath>

#include "common.h"

namespace epobvh::builtin {

namespace {

constexpr double kSpacing = 2.5;  // between sphere centres on the grid

// The cube [-1,1]^3 mapped onto the unit sphere by the area-balanced map
// x sqrt(1 - y^2/2 - z^2/2 + y^2 z^2 / 3) (and cyclically), which keeps cells within a factor of
// about 1.5 of each other, where plain normalisation varies by 5x, and needs only sqrt.
Vec3d cube_to_sphere(const Vec3d& p) {
  const double x2 = p.x * p.x, y2 = p.y * p.y, z2 = p.z * p.z;
  return {p.x * std::sqrt(1 - y2 / 2 - z2 / 2 + y2 * z2 / 3),
          p.y * std::sqrt(1 - z2 / 2 - x2 / 2 + z2 * x2 / 3),
          p.z * std::sqrt(1 - x2 / 2 - y2 / 2 + x2 * y2 / 3)};
}

// A cube sphere: each of the six faces an n x n grid, 12 n^2 triangles, wound outward.
void sphere(Mesh& mesh, const Vec3d& centre, double radius, int n) {
  for (int a = 0; a < 3; ++a) {
    const int u = (a + 1) % 3, v = (a + 2) % 3;
    for (int side = 0; side < 2; ++side) {
      auto at = [&](int i, int j) {
        Vec3d p;
        p[a] = side ? 1.0 : -1.0;
        p[u] = -1.0 + 2.0 * i / n;
        p[v] = -1.0 + 2.0 * j / n;
        return centre + cube_to_sphere(p) * radius;
      };
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
          if (side)
            mesh.quad(at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
          else
            mesh.quad(at(i, j), at(i, j + 1), at(i + 1, j + 1), at(i + 1, j));
        }
    }
  }
}

// Resolutions n_i proportional to the radii (so that all triangles have about the same size)
// with 12 sum n_i^2 close to `tris`: each sphere takes its share of what is left, and the last
// two are chosen together, which lands within a few triangles of the target.
std::vector<int> resolutions(const std::vector<double>& radius, std::size_t tris) {
  const std::size_t s = radius.size();
  std::vector<int> n(s, 1);
  double left = double(tris) / 12, weight = 0;
  for (double r : radius) weight += r * r;
  auto share = [&](std::size_t i) {
    return std::max(1.0, std::sqrt(left * radius[i] * radius[i] / weight));
  };
  for (std::size_t i = 0; i + 2 < s; ++i) {
    n[i] = int(std::round(share(i)));
    left -= double(n[i]) * n[i];
    weight -= radius[i] * radius[i];
  }
  if (s == 1) {
    n[0] = int(std::max(1.0, std::round(std::sqrt(left))));
    return n;
  }
  // Both stay within 30% of their share, so that no sphere gets much coarser triangles.
  const double ideal_a = share(s - 2), ideal_b = share(s - 1);
  auto near = [](int n, double ideal) { return n >= 0.7 * ideal && n <= 1.3 * ideal + 1; };
  n[s - 2] = int(std::round(ideal_a));
  n[s - 1] = int(std::round(ideal_b));
  double best = std::abs(double(n[s - 2]) * n[s - 2] + double(n[s - 1]) * n[s - 1] - left);
  for (int a = std::max(1, int(0.7 * ideal_a)); a <= int(1.3 * ideal_a) + 1; ++a) {
    const int b = int(std::max(1.0, std::round(std::sqrt(std::max(0.0, left - double(a) * a)))));
    const double err = std::abs(double(a) * a + double(b) * b - left);
    if (err < best && near(b, ideal_b)) {
      best = err;
      n[s - 2] = a;
      n[s - 1] = b;
    }
  }
  return n;
}

}  // namespace

std::vector<Triangle> spheres(std::size_t tris, std::uint64_t seed) {
  // About n^2 spheres of 12 n^2 triangles: resolution and count grow together.
  const double n_mean = std::max(1.0, std::round(std::sqrt(std::sqrt(double(tris) / 12))));
  const std::size_t count =
      std::max<std::size_t>(1, std::size_t(std::round(double(tris) / (12 * n_mean * n_mean))));
  std::size_t row = 1;
  while (row * row < count) ++row;

  Rng rng(seed, 0);
  std::vector<double> radius(count);
  std::vector<Vec3d> centre(count);
  for (std::size_t i = 0; i < count; ++i) {
    radius[i] = rng.uniform(0.6, 1.1);
    // Jitter within the grid cell so that spheres never touch.
    const double room = kSpacing / 2 - radius[i] - 0.05;
    centre[i] = {kSpacing * double(i % row) + rng.uniform(-room, room), radius[i],
                 kSpacing * double(i / row) + rng.uniform(-room, room)};
  }
  const std::vector<int> n = resolutions(radius, tris);
  Mesh mesh;
  mesh.tris.reserve(tris + tris / 20);
  for (std::size_t i = 0; i < count; ++i) sphere(mesh, centre[i], radius[i], n[i]);
  return std::move(mesh.tris);
}

}  // namespace epobvh::builtin
