// Our top-down builders (sah, sweep, median): valid trees, the termination rule, determinism over
// thread counts, and the sweep's splits against a brute-force search.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "epobvh/builder/build.h"
#include "epobvh/core/builtin_scenes.h"
#include "epobvh/core/scene_io.h"
#include "epobvh/core/validate.h"
#include "epobvh/metrics/sah.h"
#include "test_support.h"

namespace epobvh {
namespace {

const char* const kBuilders[] = {"sah", "sweep", "median"};

// A small integer PRNG (splitmix64) so the scenes are the same on every platform.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : s_(seed) {}
  double uniform() {
    std::uint64_t z = (s_ += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return double((z ^ (z >> 31)) >> 11) * 0x1p-53;
  }
  float in(double lo, double hi) { return float(lo + (hi - lo) * uniform()); }

 private:
  std::uint64_t s_;
};

// Random triangles of random sizes in the unit cube.
std::vector<Triangle> soup(std::size_t n, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<Triangle> t(n);
  for (Triangle& tri : t) {
    const Vec3f c(rng.in(0, 1), rng.in(0, 1), rng.in(0, 1));
    const float s = rng.in(0.001, 0.1);
    auto corner = [&] { return c + Vec3f(rng.in(-s, s), rng.in(-s, s), rng.in(-s, s)); };
    tri = {corner(), corner(), corner()};
  }
  return t;
}

// Two triangles per cell of an n x n grid over an axis-aligned rectangle.
void add_quad(std::vector<Triangle>& out, Vec3f o, Vec3f u, Vec3f v, int n) {
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const Vec3f p = o + u * (float(i) / n) + v * (float(j) / n);
      const Vec3f du = u * (1.0f / n), dv = v * (1.0f / n);
      out.push_back({p, p + du, p + du + dv});
      out.push_back({p, p + du + dv, p + dv});
    }
}

void add_box(std::vector<Triangle>& out, Vec3f lo, Vec3f e, int n) {
  const Vec3f x(e.x, 0, 0), y(0, e.y, 0), z(0, 0, e.z);
  add_quad(out, lo, x, y, n);
  add_quad(out, lo + z, x, y, n);
  add_quad(out, lo, x, z, n);
  add_quad(out, lo + y, x, z, n);
  add_quad(out, lo, y, z, n);
  add_quad(out, lo + x, y, z, n);
}

// A room: finely tessellated walls around furniture-like boxes of very different sizes; the
// built-in generator's when it exists, else this file's own.
std::vector<Triangle> room() {
  const auto& kinds = builtin_scene_kinds();
  if (std::find(kinds.begin(), kinds.end(), "room") != kinds.end())
    return make_builtin({"room", 20000, 3});
  std::vector<Triangle> t;
  add_box(t, {0, 0, 0}, {10, 3, 8}, 24);
  Rng rng(7);
  for (int k = 0; k < 40; ++k) {
    const Vec3f e(rng.in(0.05, 2), rng.in(0.05, 1.5), rng.in(0.05, 2));
    add_box(t, {rng.in(0, 10 - e.x), rng.in(0, 3 - e.y), rng.in(0, 8 - e.z)}, e, 1 + k % 6);
  }
  return t;
}

BuildOptions options(int threads = 0) {
  BuildOptions o;
  o.threads = threads;
  return o;
}

void expect_valid(const Bvh& bvh, const std::vector<Triangle>& t, const std::string& what,
                  int max_leaf) {
  const std::vector<std::string> problems = validate(bvh, t);
  EXPECT_TRUE(problems.empty()) << what << ": " << (problems.empty() ? "" : problems.front());
  EXPECT_EQ(bvh.refs.size(), t.size()) << what << ": object splits reference each triangle once";
  for (const BvhNode& n : bvh.nodes) {
    if (n.is_leaf()) {
      ASSERT_LE(n.count, std::uint32_t(max_leaf)) << what;
    }
  }
}

TEST(SahBuilders, TreesAreValidWithDefaultAndOtherOptions) {
  const std::vector<Triangle> scenes[] = {soup(3000, 1), room()};
  BuildOptions other;
  other.max_leaf = 8;
  other.min_leaf = 2;
  other.bins = 7;
  for (const auto& t : scenes)
    for (const char* b : kBuilders)
      for (const BuildOptions& o : {options(), other})
        expect_valid(build(t, b, o), t, b, o.max_leaf);
}

TEST(SahBuilders, CoincidentTrianglesStillSplitToMaxLeaf) {
  // 300 copies of one triangle plus 300 of another: every centre sits on one of two points, and
  // 300 on the same point cannot be separated by any plane.
  const Triangle a{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, b{{5, 5, 5}, {6, 5, 5}, {5, 6, 5}};
  std::vector<Triangle> t(300, a);
  t.insert(t.end(), 300, b);
  for (const char* name : kBuilders) {
    const Bvh bvh = build(t, name, options());
    expect_valid(bvh, t, name, 4);
    // Median splits of the coincident groups keep the depth logarithmic.
    const std::vector<std::uint32_t> d = depths(bvh);
    EXPECT_LE(*std::max_element(d.begin(), d.end()), 12u) << name;
  }
}

TEST(SahBuilders, SahOrderOnRoom) {
  const std::vector<Triangle> t = room();
  const BuildOptions o = options();
  const double sweep = sah(build(t, "sweep", o), o.cost);
  const double binned = sah(build(t, "sah", o), o.cost);
  const double median = sah(build(t, "median", o), o.cost);
  EXPECT_LE(sweep, binned);
  EXPECT_LE(binned, median);
  // The room is far from uniform: SAH splits must beat the median clearly.
  EXPECT_LT(binned, 0.8 * median);
}

TEST(SahBuilders, SameTreeForOneAndTwoThreads) {
  // Large enough for parallel subtrees (nodes of >= 1024 references) and, for sah, parallel
  // binning (> 32768 references); the sweep is O(n log^2 n) and needs no more.
  const std::vector<Triangle> big = soup(34000, 5), small = soup(5000, 6);
  for (const char* b : kBuilders) {
    const std::vector<Triangle>& t = std::string(b) == "sah" ? big : small;
    const Bvh one = build(t, b, options(1));
    const Bvh two = build(t, b, options(2));
    EXPECT_TRUE(one == two) << b;
    EXPECT_EQ(topology_hash(one), topology_hash(two)) << b;
  }
}

// The termination rule, checked on the output: a node of at most max_leaf references is split only
// if the split is cheaper than a leaf (SAH builders), and never (median).
TEST(SahBuilders, LeavesFollowTheTerminationRule) {
  const std::vector<Triangle> t = room();
  const BuildOptions o = options();
  for (const char* name : kBuilders) {
    const Bvh bvh = build(t, name, o);
    const std::vector<std::uint32_t> count = subtree_sizes(bvh);
    for (std::size_t i = 0; i < bvh.nodes.size(); ++i) {
      const BvhNode& n = bvh.nodes[i];
      if (n.is_leaf() || count[i] > std::uint32_t(o.max_leaf)) continue;
      ASSERT_NE(std::string(name), "median") << "median split a node of " << count[i];
      const double a = n.bounds.area();
      const double split =
          o.cost.c_t * a +
          o.cost.c_i * (count[n.left()] * double(bvh.nodes[n.left()].bounds.area()) +
                        count[n.right()] * double(bvh.nodes[n.right()].bounds.area()));
      EXPECT_LT(split, o.cost.c_i * double(count[i]) * a) << name << " node " << i;
    }
  }
}

// Brute force: the greedy SAH tree with every split found by enumerating all partitions by centre
// order on every axis, and its unnormalised SAH (c_t sum_inner A + c_i sum_leaves |n| A).
struct Brute {
  const std::vector<Triangle>& tris;
  CostConstants c;
  int max_leaf;

  static Boxd box(const std::vector<Triangle>& t, const std::vector<int>& ids) {
    Boxd b;
    for (int i : ids) b.extend(Boxd(t[std::size_t(i)].bounds()));
    return b;
  }
  // Box areas in float, as the tree stores them.
  static double area(const Boxd& b) { return Boxf(b).area(); }

  // The cheapest split of `ids`: its cost and its left side.
  std::pair<double, std::vector<int>> best_split(const std::vector<int>& ids) const {
    const double a = area(box(tris, ids));
    std::pair<double, std::vector<int>> best{std::numeric_limits<double>::infinity(), {}};
    for (int axis = 0; axis < 3; ++axis) {
      std::vector<int> o = ids;
      std::sort(o.begin(), o.end(), [&](int x, int y) {
        const Boxd bx(tris[std::size_t(x)].bounds()), by(tris[std::size_t(y)].bounds());
        return bx.center()[axis] < by.center()[axis];
      });
      for (std::size_t k = 1; k < o.size(); ++k) {
        const std::vector<int> l(o.begin(), o.begin() + std::ptrdiff_t(k)),
            r(o.begin() + std::ptrdiff_t(k), o.end());
        const double cost = c.c_t * a + c.c_i * (area(box(tris, l)) * double(l.size()) +
                                                 area(box(tris, r)) * double(r.size()));
        if (cost < best.first) best = {cost, l};
      }
    }
    return best;
  }

  double tree_sah(const std::vector<int>& ids) const {
    const double a = area(box(tris, ids));
    const double leaf = c.c_i * double(ids.size()) * a;
    if (ids.size() == 1) return leaf;
    const auto [cost, left] = best_split(ids);
    if (int(ids.size()) <= max_leaf && leaf <= cost) return leaf;
    std::vector<int> right;
    for (int i : ids)
      if (std::find(left.begin(), left.end(), i) == left.end()) right.push_back(i);
    return c.c_t * a + tree_sah(left) + tree_sah(right);
  }
};

TEST(SahBuilders, SweepMatchesBruteForceOnTinyScenes) {
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    const std::size_t n = 2 + seed % 7;  // 2..8 triangles
    const std::vector<Triangle> t = soup(n, seed * 101);
    BuildOptions o = options();
    o.max_leaf = 3;
    const Bvh bvh = build(t, "sweep", o);
    std::vector<int> ids(n);
    for (std::size_t i = 0; i < n; ++i) ids[i] = int(i);
    const Brute brute{t, o.cost, o.max_leaf};
    const double root_area = bvh.root().bounds.area();
    EXPECT_NEAR(sah(bvh, o.cost), brute.tree_sah(ids) / root_area, 1e-9 * sah(bvh, o.cost))
        << "seed " << seed << ", " << n << " triangles";
    if (!bvh.root().is_leaf()) {
      const std::vector<std::uint32_t> count = subtree_sizes(bvh);
      const BvhNode& l = bvh.nodes[bvh.root().left()];
      const BvhNode& r = bvh.nodes[bvh.root().right()];
      const double root_split = o.cost.c_t * root_area +
                                o.cost.c_i * (double(l.bounds.area()) * count[bvh.root().left()] +
                                              double(r.bounds.area()) * count[bvh.root().right()]);
      EXPECT_NEAR(root_split, brute.best_split(ids).first, 1e-9 * root_split) << "seed " << seed;
    }
  }
}

void shared_scene_builds(const std::string& path) {
  const Scene scene = load_scene(path);
  for (const char* b : kBuilders)
    expect_valid(build(scene.triangles, b, options()), scene.triangles, b, 4);
}

TEST(SahBuilders, BunnyTreesAreValid) {
  EPOBVH_REQUIRE_SHARED_SCENE(path, "bunny.ply.gz");
  shared_scene_builds(path);
}

TEST(SahBuilders, SponzaTreesAreValid) {
  EPOBVH_REQUIRE_SHARED_SCENE(path, "sponza_dabrovic.ply.gz");
  shared_scene_builds(path);
}

}  // namespace
}  // namespace epobvh
