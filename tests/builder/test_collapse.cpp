// The collapse into BVH4 and BVH8 (collapse.h) against hand-derived trees, an exhaustive search
// over every collapse of small trees, and an independent greedy collapse it may never lose to.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <vector>

#include "epobvh/builder/build.h"
#include "epobvh/builder/collapse.h"
#include "epobvh/core/builtin_scenes.h"
#include "epobvh/core/error.h"
#include "epobvh/core/parallel.h"
#include "epobvh/core/validate.h"
#include "epobvh/core/wide_bvh.h"
#include "epobvh/metrics/wide_metrics.h"

namespace epobvh {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The references under binary node n.
std::uint32_t subtree_refs(const Bvh& b, std::uint32_t n) {
  const BvhNode& x = b.nodes[n];
  return x.is_leaf() ? x.count : subtree_refs(b, x.left()) + subtree_refs(b, x.right());
}

// Every set of at most W nodes at or below n whose subtrees hold all of n's leaves.
std::vector<std::vector<std::uint32_t>> cuts(const Bvh& b, std::uint32_t n, std::uint32_t W) {
  std::vector<std::vector<std::uint32_t>> out{{n}};
  if (b.nodes[n].is_leaf()) return out;
  for (const auto& l : cuts(b, b.nodes[n].left(), W))
    for (const auto& r : cuts(b, b.nodes[n].right(), W))
      if (l.size() + r.size() <= W) {
        out.push_back(l);
        out.back().insert(out.back().end(), r.begin(), r.end());
      }
  return out;
}

// The least wide SAH cost (times A(root)) of any collapse, by trying every cut at every node.
struct Exhaustive {
  const Bvh& b;
  CollapseOptions o;
  std::map<std::uint32_t, double> memo = {};

  double as_inner(std::uint32_t n) {
    if (auto it = memo.find(n); it != memo.end()) return it->second;
    double best = kInf;
    for (const auto& cut : cuts(b, n, o.width)) {
      if (cut.size() == 1) continue;  // n itself: not a cut below it
      double c = 0;
      for (std::uint32_t f : cut) c += as_slot(f);
      best = std::min(best, c);
    }
    return memo[n] = o.cost.c_t * b.nodes[n].bounds.area() + best;
  }
  double as_slot(std::uint32_t n) {
    const std::uint32_t refs = subtree_refs(b, n);
    const double leaf = b.nodes[n].is_leaf() || refs <= o.max_leaf
                            ? o.cost.c_i * refs * b.nodes[n].bounds.area()
                            : kInf;
    return b.nodes[n].is_leaf() ? leaf : std::min(leaf, as_inner(n));
  }
};

// A simple greedy collapse (the usual one of wide BVH builders): a node takes its binary
// children, then repeatedly opens the inner child of largest area while slots are left; binary
// leaves stay leaves. Its wide SAH cost times A(root).
double greedy_cost(const Bvh& b, std::uint32_t n, const CollapseOptions& o) {
  std::vector<std::uint32_t> slots{b.nodes[n].left(), b.nodes[n].right()};
  while (slots.size() < o.width) {
    auto open = slots.end();
    for (auto it = slots.begin(); it != slots.end(); ++it)
      if (!b.nodes[*it].is_leaf() &&
          (open == slots.end() || b.nodes[*it].bounds.area() > b.nodes[*open].bounds.area()))
        open = it;
    if (open == slots.end()) break;
    const std::uint32_t x = *open;
    *open = b.nodes[x].left();
    slots.push_back(b.nodes[x].right());
  }
  double c = o.cost.c_t * b.nodes[n].bounds.area();
  for (std::uint32_t s : slots)
    c += b.nodes[s].is_leaf() ? o.cost.c_i * b.nodes[s].count * b.nodes[s].bounds.area()
                              : greedy_cost(b, s, o);
  return c;
}

// A binary tree of random shape over triangles in the unit cube: index ranges cut at random,
// leaves of 1 to 3 references, exact boxes.
Bvh random_tree(std::uint32_t tris, std::uint64_t seed, std::vector<Triangle>& scene) {
  std::uint64_t s = seed;
  auto next = [&s] {
    s = s * 6364136223846793005ull + 1442695040888963407ull;
    return std::uint32_t(s >> 33);
  };
  auto coord = [&] { return float(next() % 1000) / 1000.0f; };
  scene.clear();
  for (std::uint32_t i = 0; i < tris; ++i) {
    const Vec3f c{coord(), coord(), coord()};
    scene.push_back({c, c + Vec3f(0.1f * coord(), 0.05f, 0), c + Vec3f(0, 0.1f * coord(), 0.05f)});
  }
  Bvh b;
  b.triangle_count = tris;
  for (std::uint32_t i = 0; i < tris; ++i) b.refs.push_back(i);
  b.nodes.resize(1);
  std::function<void(std::uint32_t, std::uint32_t, std::uint32_t)> make =
      [&](std::uint32_t node, std::uint32_t lo, std::uint32_t hi) {
        Boxf box;
        for (std::uint32_t i = lo; i < hi; ++i) box.extend(scene[i].bounds());
        b.nodes[node].bounds = box;
        if (hi - lo <= 1 || (hi - lo <= 3 && next() % 2)) {
          b.nodes[node] = {box, lo, hi - lo};
          return;
        }
        const std::uint32_t mid = lo + 1 + next() % (hi - lo - 1);
        const auto c = std::uint32_t(b.nodes.size());
        b.nodes.resize(c + 2);
        b.nodes[node].index = c;
        make(c, lo, mid);
        make(c + 1, mid, hi);
      };
  make(0, 0, tris);
  return b;
}

// What every collapse must be: a proper wide tree of its width; child boxes inside their
// parent's; the references of the binary tree, each as often; leaves within the limit unless a
// single binary leaf; the validator's checks on its binary expansion.
void expect_valid(const WideBvh& w, const Bvh& b, const std::vector<Triangle>& tris,
                  const CollapseOptions& o) {
  ASSERT_FALSE(wide_fault(w).has_value()) << wide_fault(w)->why;
  EXPECT_EQ(w.width, o.width);
  std::vector<Boxf> box(w.nodes.size());
  box[0] = w.bounds;
  std::uint32_t largest_binary_leaf = 0;
  for (const BvhNode& n : b.nodes) largest_binary_leaf = std::max(largest_binary_leaf, n.count);
  for (std::uint32_t i = 0; i < w.nodes.size(); ++i)
    for (std::uint32_t s = 0; s < w.nodes[i].slots(); ++s) {
      EXPECT_TRUE(box[i].contains(w.nodes[i].box(s))) << "node " << i << " slot " << s;
      if (!w.nodes[i].leaf(s))
        box[w.nodes[i].child[s]] = w.nodes[i].box(s);
      else
        EXPECT_LE(w.nodes[i].count[s], std::max(o.max_leaf, largest_binary_leaf));
    }
  std::vector<std::uint32_t> a = w.refs, r;
  for (const BvhNode& n : b.nodes)
    if (n.is_leaf())
      r.insert(r.end(), b.refs.begin() + n.index, b.refs.begin() + n.index + n.count);
  std::sort(a.begin(), a.end());
  std::sort(r.begin(), r.end());
  EXPECT_EQ(a, r);
  EXPECT_EQ(validate(expand_to_binary(w).bvh, tris), std::vector<std::string>{});
}

// Five leaves of one reference with the same box [0,1]^3 (A = 6): every collapse pays 5 A for its
// leaves and 1.2 A per inner node, so the optimum is the root alone when leaves may merge (6.2)
// and needs a second inner node when they may not (7.4): five leaves do not fit in four slots.
//   0 -> (1, 2); 1 -> (3: t0, 4: t1); 2 -> (5, 6: t4); 5 -> (7: t2, 8: t3)
Bvh same_box_tree() {
  const Boxf c({0, 0, 0}, {1, 1, 1});
  Bvh b;
  b.triangle_count = 5;
  b.refs = {0, 1, 4, 2, 3};
  b.nodes = {{c, 1, 0}, {c, 3, 0}, {c, 5, 0}, {c, 0, 1}, {c, 1, 1},
             {c, 7, 0}, {c, 2, 1}, {c, 3, 1}, {c, 4, 1}};
  return b;
}

TEST(Collapse, HandDerivedSameBoxTree) {
  const Bvh b = same_box_tree();
  const std::vector<Triangle> tris(5, Triangle{{0, 0, 0}, {1, 1, 0}, {1, 1, 1}});
  CollapseOptions o{.width = 4, .max_leaf = 4};
  const WideBvh merged = collapse(b, o);
  expect_valid(merged, b, tris, o);
  EXPECT_EQ(merged.nodes.size(), 1u);
  EXPECT_NEAR(wide_sah(merged, o.cost), 6.2, 1e-12);
  o.max_leaf = 1;
  const WideBvh single = collapse(b, o);
  expect_valid(single, b, tris, o);
  EXPECT_EQ(single.nodes.size(), 2u);
  EXPECT_NEAR(wide_sah(single, o.cost), 7.4, 1e-12);
  EXPECT_EQ(wide_tree_stats(single, o.cost).leaf_sizes, (std::vector<std::uint64_t>{0, 5}));
  // Eight slots hold all five leaves.
  o.width = 8;
  const WideBvh eight = collapse(b, o);
  EXPECT_EQ(eight.nodes.size(), 1u);
  EXPECT_EQ(eight.nodes[0].slots(), 5u);
  EXPECT_NEAR(wide_sah(eight, o.cost), 6.2, 1e-12);
}

// The three-triangle tree of the core tests: the root takes its leaf and the inner node's two
// leaves, (c_t 30 + c_i (2 + 6 + 6)) / 30.
TEST(Collapse, HandDerivedThreeTriangleTree) {
  const Boxf root({0, 0, 0}, {3, 3, 1});
  Bvh b;
  b.nodes = {{root, 1, 0},
             {Boxf({0, 0, 0}, {1, 1, 0}), 0, 1},
             {Boxf({2, 0, 0}, {3, 3, 1}), 3, 0},
             {Boxf({2, 0, 0}, {3, 1, 1}), 1, 1},
             {Boxf({2, 2, 0}, {3, 3, 1}), 2, 1}};
  b.refs = {0, 1, 2};
  b.triangle_count = 3;
  const WideBvh w = collapse(b, {.width = 4, .max_leaf = 1});
  ASSERT_EQ(w.nodes.size(), 1u);
  ASSERT_EQ(w.nodes[0].slots(), 3u);
  EXPECT_EQ(w.nodes[0].box(0), b.nodes[1].bounds);
  EXPECT_EQ(w.nodes[0].box(2), b.nodes[4].bounds);
  EXPECT_EQ(w.refs, (std::vector<std::uint32_t>{0, 1, 2}));
  EXPECT_NEAR(wide_sah(w, {}), (1.2 * 30 + 14) / 30, 1e-12);
}

TEST(Collapse, RootLeafBecomesOneSlot) {
  Bvh b;
  b.nodes = {{Boxf({0, 0, 0}, {1, 1, 1}), 0, 3}};
  b.refs = {2, 0, 1};
  b.triangle_count = 3;
  const WideBvh w = collapse(b, {.width = 8, .max_leaf = 1});
  ASSERT_EQ(w.nodes.size(), 1u);
  EXPECT_EQ(w.nodes[0].slots(), 1u);
  EXPECT_EQ(w.nodes[0].count[0], 3u);  // a binary leaf is kept whole over the limit
  EXPECT_EQ(w.refs, b.refs);
  EXPECT_FALSE(wide_fault(w).has_value());
}

TEST(Collapse, OptimalAgainstEveryCollapseOfSmallTrees) {
  for (std::uint64_t seed = 1; seed <= 40; ++seed)
    for (std::uint32_t width : {4u, 8u})
      for (std::uint32_t max_leaf : {1u, 3u, 6u}) {
        std::vector<Triangle> tris;
        const Bvh b = random_tree(8 + std::uint32_t(seed % 7), seed, tris);
        const CollapseOptions o{.width = width, .max_leaf = max_leaf, .cost = {1.2, 1.0}};
        const WideBvh w = collapse(b, o);
        expect_valid(w, b, tris, o);
        const double best = Exhaustive{b, o}.as_inner(0) / b.root().bounds.area();
        EXPECT_NEAR(wide_sah(w, o.cost), best, 1e-9 * best)
            << "seed " << seed << " width " << width << " max_leaf " << max_leaf;
      }
}

TEST(Collapse, NeverWorseThanGreedyOnBuiltTrees) {
  for (const char* spec : {"builtin:room?tris=20000&seed=3", "builtin:foliage?tris=8000"}) {
    const std::vector<Triangle> tris = make_builtin(parse_builtin_spec(spec));
    for (const char* builder : {"sah", "embree-high", "sbvh"}) {
      const Bvh b = build(tris, builder, {});
      for (std::uint32_t width : {4u, 8u}) {
        // max_leaf 1: no merged leaves, the greedy collapse's own rule.
        for (std::uint32_t max_leaf : {1u, 4u}) {
          const CollapseOptions o{.width = width, .max_leaf = max_leaf};
          const WideBvh w = collapse(b, o);
          expect_valid(w, b, tris, o);
          const double greedy = greedy_cost(b, 0, o) / b.root().bounds.area();
          EXPECT_LE(wide_sah(w, o.cost), greedy * (1 + 1e-12))
              << spec << " " << builder << " BVH" << width << " max_leaf " << max_leaf;
        }
      }
    }
  }
}

TEST(Collapse, SameTreeForAnyThreadCount) {
  const std::vector<Triangle> tris =
      make_builtin(parse_builtin_spec("builtin:room?tris=20000&seed=3"));
  BuildOptions bo;
  bo.width = 8;
  std::vector<std::uint64_t> hashes;
  for (int threads : {1, 2, 0}) {
    ThreadLimit limit(threads);
    hashes.push_back(topology_hash(collapse(build(tris, "sah", bo), collapse_options(bo))));
  }
  EXPECT_EQ(hashes[0], hashes[1]);
  EXPECT_EQ(hashes[0], hashes[2]);
}

TEST(Collapse, RefusesBadOptionsAndTrees) {
  const Bvh b = same_box_tree();
  EXPECT_THROW(collapse(b, {.width = 3}), InputError);
  EXPECT_THROW(collapse(b, {.width = 4, .max_leaf = 0}), InputError);
  Bvh broken = b;
  broken.nodes[0].index = 0;  // the root its own child
  EXPECT_THROW(collapse(broken, {.width = 4}), InputError);
}

}  // namespace
}  // namespace epobvh
