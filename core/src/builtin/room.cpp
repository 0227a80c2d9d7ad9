// `room` and `tilted`: a furnished hall, the architectural case. Large axis-aligned triangles
// (floor, walls, ceiling, partitions, pillars) sit next to tiny ones (pencils, books), which is
// what makes spatial splits and EPO matter on real interiors such as Sponza or Conference.

#include <algorithm>
#include <cmath>
#include <utility>

#include "common.h"

namespace epobvh::builtin {

namespace {

constexpr double kBay = 4.0;     // side of one furnished bay of the hall (metres)
constexpr double kHeight = 3.5;  // floor to ceiling
constexpr double kFurnitureShare =
    0.7;  // of the triangles; the shell's tessellation takes the rest
constexpr std::uint64_t kShellStream = ~0ull;  // the bays use streams 0, 1, 2, ...

// A quarter-turn frame: local (x, z) -> parent (x, z); y stays up. Quarter turns keep boxes
// axis-aligned, so a piece of furniture is written once and turned to face any side.
struct Frame {
  double ox = 0, oz = 0;  // the local origin in the parent
  int turns = 0;          // quarter turns about +y

  Vec3d map(const Vec3d& p) const {
    double x = p.x, z = p.z;
    for (int i = 0; i < turns; ++i) x = -std::exchange(z, x);
    return {ox + x, p.y, oz + z};
  }
  Boxd map(const Boxd& b) const { return Boxd{}.extend(map(b.lo)).extend(map(b.hi)); }
  // The frame `child`, given in this frame's coordinates, expressed in the parent's.
  Frame then(const Frame& child) const {
    const Vec3d o = map({child.ox, 0, child.oz});
    return {o.x, o.z, (turns + child.turns) % 4};
  }
};

// Emits boxes until the budget is spent. The generators keep drawing random numbers after that,
// so the layout never depends on the budget, only how much of it is emitted.
class Furnisher {
 public:
  Furnisher(Mesh& mesh, std::size_t budget) : mesh_(mesh), budget_(budget) {}
  bool full() const { return mesh_.size() + kBoxTris > budget_; }
  void box(const Frame& f, const Vec3d& lo, const Vec3d& hi) {
    if (!full()) mesh_.box(f.map(Boxd(lo, hi)));
  }

 private:
  Mesh& mesh_;
  std::size_t budget_;
};

// Faces +z: the back rest is on the -z side.
void chair(Furnisher& out, const Frame& f) {
  constexpr double s = 0.22, seat = 0.45, leg = 0.035;
  out.box(f, {-s, seat - 0.04, -s}, {s, seat, s});
  for (double x : {-s, s - leg})
    for (double z : {-s, s - leg}) out.box(f, {x, 0, z}, {x + leg, seat - 0.04, z + leg});
  out.box(f, {-s, seat, -s}, {s, seat + 0.45, -s + 0.03});
}

// A book, a cup, a pencil or a phone on a table top of half-sizes hw, hd at height y.
void small_object(Rng& r, Furnisher& out, const Frame& f, double hw, double hd, double y) {
  const double x = r.uniform(-hw + 0.1, hw - 0.1), z = r.uniform(-hd + 0.1, hd - 0.1);
  Vec3d size;
  switch (r.below(4)) {
    case 0:
      size = {r.uniform(0.15, 0.25), r.uniform(0.02, 0.05), r.uniform(0.2, 0.3)};
      break;
    case 1:
      size = Vec3d(r.uniform(0.06, 0.09)) + Vec3d(0, 0.02, 0);
      break;
    case 2:
      size = r.chance(0.5) ? Vec3d(0.15, 0.008, 0.008) : Vec3d(0.008, 0.008, 0.15);
      break;
    default:
      size = {0.07, 0.01, 0.14};
      break;
  }
  out.box(f, {x - size.x / 2, y, z - size.z / 2}, {x + size.x / 2, y + size.y, z + size.z / 2});
}

// A table with chairs on up to four sides and small objects on it.
void table_group(Rng& r, Furnisher& out, const Frame& f) {
  const double hw = r.uniform(0.6, 0.9), hd = r.uniform(0.35, 0.45), h = r.uniform(0.72, 0.76);
  const Frame t = f.then({r.uniform(-0.3, 0.3), r.uniform(-0.6, 0.0), 0});
  constexpr double top = 0.04, leg = 0.05;
  out.box(t, {-hw, h - top, -hd}, {hw, h, hd});
  for (double x : {-hw + leg, hw - 2 * leg})
    for (double z : {-hd + leg, hd - 2 * leg}) out.box(t, {x, 0, z}, {x + leg, h - top, z + leg});
  constexpr double seat_chance[4] = {0.9, 0.6, 0.4, 0.4};
  for (int side = 0; side < 4; ++side) {
    if (!r.chance(seat_chance[side])) continue;
    const double reach = (side % 2 == 0 ? hd : hw) + 0.3;
    chair(out, t.then({0, 0, side}).then({r.uniform(-0.2, 0.2), -reach, 0}));
  }
  const int objects = 2 + int(r.below(7));
  for (int k = 0; k < objects; ++k) small_object(r, out, t, hw, hd, h);
}

// Books standing on a board from x0 to a random fill level short of x1, backs against the panel.
void books(Rng& r, Furnisher& out, const Frame& f, double x0, double x1, double y, double gap,
           double back) {
  const double end = x0 + (x1 - x0) * r.uniform(0.2, 0.8);
  for (double x = x0;;) {
    if (r.chance(0.1)) x += r.uniform(0.05, 0.25);
    const double w = r.uniform(0.015, 0.06);
    if (x + w > end) break;
    const double h = gap * r.uniform(0.55, 0.9), d = r.uniform(0.15, 0.3);
    out.box(f, {x, y, back - d}, {x + w, y + h, back});
    x += w;
  }
}

// A bookshelf against the bay's +z side.
void shelf(Rng& r, Furnisher& out, const Frame& f) {
  const double hw = r.uniform(0.45, 0.9), h = r.uniform(1.6, 2.2);
  constexpr double hd = 0.175, t = 0.02, back = 0.01;
  const Frame s = f.then({r.uniform(-1.9 + hw, 1.9 - hw), kBay / 2 - 0.05 - hd, 0});
  out.box(s, {-hw, 0, -hd}, {-hw + t, h, hd});
  out.box(s, {hw - t, 0, -hd}, {hw, h, hd});
  out.box(s, {-hw + t, 0, hd - back}, {hw - t, h, hd});
  const int boards = 4 + int(r.below(2));
  const double pitch = (h - t) / (boards - 1);
  for (int k = 0; k < boards; ++k) {
    const double y = k * pitch;
    out.box(s, {-hw + t, y, -hd}, {hw - t, y + t, hd - back});
    if (k + 1 < boards) books(r, out, s, -hw + t, hw - t, y + t, pitch - t, hd - back);
  }
}

// One kBay x kBay bay in local coordinates [0, kBay]^2, turned a random quarter.
void bay(Rng& r, Furnisher& out) {
  const Frame f{kBay / 2, kBay / 2, int(r.below(4))};
  if (r.chance(0.3)) out.box(f, {-2, 0, -2}, {-1.6, kHeight, -1.6});  // a pillar
  if (r.chance(0.35)) {                                               // a partition panel
    const double l = r.uniform(0.75, 1.5), h = r.uniform(1.5, 2.5);
    out.box(f, {-1.95, 0, -l}, {-1.9, h, l});
  }
  table_group(r, out, f);
  shelf(r, out, f);
}

struct Rect {
  Vec3d origin, u, v;
};

// The floor takes the cells that are left, nu nv as close to `cells` as cells of aspect at most 4
// allow, so that the room lands within a few triangles of its target at any size.
std::pair<int, int> floor_cells(double lu, double lv, double cells,
                                std::pair<double, double> guess) {
  std::pair<int, int> best{int(guess.first), int(guess.second)};
  double err = std::abs(guess.first * guess.second - cells);
  for (int nv = 1; nv <= 2 * int(std::sqrt(cells * lv / lu)) + 2; ++nv) {
    const int nu = std::max(1, int(std::round(cells / nv)));
    const double aspect = (lu / nu) / (lv / nv);
    if (aspect < 0.25 || aspect > 4 || std::abs(double(nu) * nv - cells) >= err) continue;
    err = std::abs(double(nu) * nv - cells);
    best = {nu, nv};
  }
  return best;
}

// A picture, 3 cm thick, in half of the kBay-wide slots along each wall.
void pictures(Mesh& mesh, Rng& r, const std::vector<Rect>& walls) {
  for (const Rect& wall : walls) {
    const double len = length(wall.u);
    const Vec3d along = wall.u / len, inward = cross(along, wall.v) / kHeight;
    for (int k = 0; k < int(len / kBay); ++k) {
      if (!r.chance(0.5)) continue;
      const double c = (k + 0.5) * kBay, hw = r.uniform(0.3, 0.8), hh = r.uniform(0.25, 0.55),
                   y = r.uniform(1.4, 1.9);
      const Vec3d a = wall.origin + along * (c - hw) + Vec3d(0, y - hh, 0);
      const Vec3d b = wall.origin + along * (c + hw) + Vec3d(0, y + hh, 0) + inward * 0.03;
      mesh.box(Boxd{}.extend(a).extend(b));
    }
  }
}

// Pictures on the walls (when the budget leaves room for them), then the walls, ceiling and floor
// tessellated into square-ish cells whose size brings the scene to `target` triangles.
void shell(Mesh& mesh, std::uint64_t seed, double w, double d, std::size_t target) {
  const Vec3d up(0, kHeight, 0);
  std::vector<Rect> faces = {{{0, 0, 0}, {w, 0, 0}, up},
                             {{w, 0, 0}, {0, 0, d}, up},
                             {{w, 0, d}, {-w, 0, 0}, up},
                             {{0, 0, d}, {0, 0, -d}, up}};
  const std::size_t slots = 2 * std::size_t((w + d) / kBay);
  Rng r(seed, kShellStream);
  if (mesh.size() + 4 * kBoxTris * slots <= target) pictures(mesh, r, faces);
  faces.push_back({{0, kHeight, 0}, {w, 0, 0}, {0, 0, d}});  // ceiling, facing down
  const Rect floor{{0, 0, 0}, {0, 0, d}, {w, 0, 0}};         // facing up
  auto cells = [&](const Rect& f, double s) {
    return std::pair{std::max(1.0, std::round(length(f.u) / s)),
                     std::max(1.0, std::round(length(f.v) / s))};
  };
  auto count = [&](double s) {
    double n = 0;
    for (const Rect& f : faces) n += 2 * cells(f, s).first * cells(f, s).second;
    return n + 2 * cells(floor, s).first * cells(floor, s).second;
  };
  // count() falls in steps as the cell size s grows: bisect (geometrically) for the step that
  // straddles the remaining budget and take the closer side.
  const double want = double(target > mesh.size() ? target - mesh.size() : 0);
  double lo = 1e-4, hi = 1e3;
  for (int i = 0; i < 100; ++i) {
    const double mid = std::sqrt(lo * hi);
    (count(mid) > want ? lo : hi) = mid;
  }
  const double s = std::abs(count(lo) - want) < std::abs(count(hi) - want) ? lo : hi;
  for (const Rect& f : faces) {
    const auto [nu, nv] = cells(f, s);
    mesh.grid(f.origin, f.u, f.v, int(nu), int(nv));
  }
  const double left = double(target > mesh.size() ? target - mesh.size() : 0) / 2;
  const auto [nu, nv] = floor_cells(d, w, left, cells(floor, s));
  mesh.grid(floor.origin, floor.u, floor.v, nu, nv);
}

}  // namespace

std::vector<Triangle> room(std::size_t tris, std::uint64_t seed) {
  Mesh mesh;
  Furnisher out(mesh, std::size_t(double(tris) * kFurnitureShare));
  std::vector<std::size_t> starts;
  for (std::uint64_t k = 0; !out.full(); ++k) {
    starts.push_back(mesh.size());
    Rng r(seed, k);
    bay(r, out);
  }
  starts.push_back(mesh.size());
  // The bays fill a near-square hall row by row.
  const std::size_t bays = std::max<std::size_t>(1, starts.size() - 1);
  std::size_t nx = 1;
  while (nx * nx < bays) ++nx;
  const std::size_t nz = (bays + nx - 1) / nx;
  for (std::size_t k = 0; k + 1 < starts.size(); ++k) {
    const Vec3f offset(float(kBay * double(k % nx)), 0.0f, float(kBay * double(k / nx)));
    for (std::size_t i = starts[k]; i < starts[k + 1]; ++i) {
      Triangle& t = mesh.tris[i];
      t = {t.v0 + offset, t.v1 + offset, t.v2 + offset};
    }
  }
  shell(mesh, seed, kBay * double(nx), kBay * double(nz), tris);
  return std::move(mesh.tris);
}

std::vector<Triangle> tilted(std::size_t tris, std::uint64_t seed) {
  std::vector<Triangle> t = room(tris, seed);
  Boxd b;
  for (const Triangle& x : t) b.extend(Boxd(x.bounds()));
  const Vec3d c = b.center();
  // Rotations by 2 atan(q) from the rational parametrisation of the circle, which needs no sin
  // or cos: 25.0 degrees about x, then 30.0 degrees about z.
  auto turn = [](double q) { return std::pair{(1 - q * q) / (1 + q * q), 2 * q / (1 + q * q)}; };
  const auto [cx, sx] = turn(0.2217);
  const auto [cz, sz] = turn(0.2679);
  // Copied, not captured: clang before 16 cannot capture a structured binding.
  auto rotate = [c, cx = cx, sx = sx, cz = cz, sz = sz](const Vec3f& v) {
    const Vec3d p = Vec3d(v) - c;
    const double y = cx * p.y - sx * p.z, z = sx * p.y + cx * p.z;
    return Vec3f(c + Vec3d(cz * p.x - sz * y, sz * p.x + cz * y, z));
  };
  for (Triangle& x : t) x = {rotate(x.v0), rotate(x.v1), rotate(x.v2)};
  return t;
}

}  // namespace epobvh::builtin
