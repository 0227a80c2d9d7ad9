#include "common.h"

namespace epobvh::builtin {

void Mesh::grid(const Vec3d& origin, const Vec3d& u, const Vec3d& v, int nu, int nv) {
  // Corners are computed from integer indices, not accumulated, so that neighbouring quads share
  // bit-identical corners (a watertight grid).
  auto at = [&](int i, int j) { return origin + u * (double(i) / nu) + v * (double(j) / nv); };
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) quad(at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
}

void Mesh::box(const Boxd& b) {
  for (int a = 0; a < 3; ++a) {
    // (u, v, a) is a right-handed cycle, so corners in (u, v) counter-clockwise face +a.
    const int u = (a + 1) % 3, v = (a + 2) % 3;
    for (int side = 0; side < 2; ++side) {
      auto corner = [&](bool hu, bool hv) {
        Vec3d p;
        p[a] = side ? b.hi[a] : b.lo[a];
        p[u] = hu ? b.hi[u] : b.lo[u];
        p[v] = hv ? b.hi[v] : b.lo[v];
        return p;
      };
      if (side)
        quad(corner(0, 0), corner(1, 0), corner(1, 1), corner(0, 1));
      else
        quad(corner(0, 0), corner(0, 1), corner(1, 1), corner(1, 0));
    }
  }
}

}  // namespace epobvh::builtin
