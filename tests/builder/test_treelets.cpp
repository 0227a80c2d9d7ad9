// Treelet restructuring inside the reinsertion optimiser (opt_treelet): on a tree small enough to
// be one treelet it finds the best tree over the input's triangles, leaves collapsed, opened and
// regrouped, as brute force over every such tree finds it; elsewhere its trees are valid, never
// worse than their input, its bookkeeping is the exact SAH and EPO, and the tree is the same for
// any thread count.

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "epobvh/builder/build.h"
#include "epobvh/builder/reinsertion.h"
#include "epobvh/core/builtin_scenes.h"
#include "epobvh/core/error.h"
#include "epobvh/core/parallel.h"
#include "epobvh/core/splitmix.h"
#include "epobvh/core/validate.h"
#include "epobvh/metrics/epo.h"
#include "epobvh/metrics/sah.h"

namespace epobvh {
namespace {

double exact_p(const Bvh& bvh, const std::vector<Triangle>& t, double alpha) {
  return (1 - alpha) * sah(bvh, {}) + alpha * epo(bvh, t).epo;
}

bool near(double a, double b, double rel = 1e-9) {
  return std::abs(a - b) <= rel * std::max(std::abs(a), std::abs(b));
}

// Reinsertion to where it settles (every node in one slice), with treelet rounds between.
ReinsertionOptions with_treelets(double alpha, int treelet, int max_leaf = 4) {
  ReinsertionOptions o;
  o.alpha = alpha;
  o.iterations = 40;
  o.treelet = treelet;
  o.max_leaf = max_leaf;
  o.batch = 1;
  return o;
}

// Two rounds of reinsertion at the default slices, then a treelet round, the last.
ReinsertionOptions in_the_last_round(double alpha) {
  ReinsertionOptions o;
  o.alpha = alpha;
  o.iterations = 3;
  o.treelet = 7;
  return o;
}

bool ran_treelets(const ReinsertionResult& r) {
  return std::ranges::any_of(r.rounds, [](const ReinsertionRound& x) { return x.treelets; });
}

// A tree over single-triangle leaves as tokens in preorder: (mask << 1) | 1 for a leaf holding
// the triangles of mask, mask << 1 for an inner node, followed by its two subtrees.
using Tokens = std::vector<std::uint32_t>;

// Every tree over the triangles of s whose leaves hold at most max_leaf of them.
std::vector<Tokens> every_tree(std::uint32_t s, int max_leaf) {
  std::vector<Tokens> r;
  if (std::popcount(s) <= max_leaf) r.push_back({(s << 1) | 1});
  const std::uint32_t low = s & (~s + 1);
  for (std::uint32_t sub = (s - 1) & s; sub; sub = (sub - 1) & s) {
    if (!(sub & low)) continue;
    for (const Tokens& a : every_tree(sub, max_leaf))
      for (const Tokens& b : every_tree(s ^ sub, max_leaf)) {
        Tokens v = {s << 1};
        v.insert(v.end(), a.begin(), a.end());
        v.insert(v.end(), b.begin(), b.end());
        r.push_back(v);
      }
  }
  return r;
}

Bvh to_bvh(const Tokens& tokens, const std::vector<Triangle>& t) {
  Bvh bvh;
  bvh.triangle_count = std::uint32_t(t.size());
  bvh.nodes.resize(1);
  std::size_t pos = 0;
  const auto place = [&](const auto& self, std::uint32_t slot) -> void {
    const std::uint32_t token = tokens[pos++], mask = token >> 1;
    Boxf box;
    for (std::uint32_t m = mask; m; m &= m - 1) box = join(box, t[std::countr_zero(m)].bounds());
    if (token & 1) {
      bvh.nodes[slot] = {box, std::uint32_t(bvh.refs.size()), std::uint32_t(std::popcount(mask))};
      for (std::uint32_t m = mask; m; m &= m - 1) bvh.refs.push_back(std::countr_zero(m));
      return;
    }
    const std::uint32_t c = std::uint32_t(bvh.nodes.size());
    bvh.nodes.resize(c + 2);
    bvh.nodes[slot] = {box, c, 0};
    self(self, c);
    self(self, c + 1);
  };
  place(place, 0);
  return bvh;
}

// Six overlapping triangles in the unit cube, from a fixed seed.
std::vector<Triangle> six_triangles(std::uint64_t seed) {
  std::uint64_t state = seed;
  const auto u = [&] { return float(splitmix_next(state) >> 40) / float(1 << 24); };
  std::vector<Triangle> t;
  for (int i = 0; i < 6; ++i) {
    const Vec3f c(u(), u(), u());
    const auto near_c = [&] { return c + Vec3f(u() - 0.5f, u() - 0.5f, u() - 0.5f) * 0.6f; };
    t.push_back({near_c(), near_c(), near_c()});
  }
  return t;
}

// The whole tree is one treelet: restructuring it at the root finds the best tree over its six
// triangles with leaves of at most two, as brute force over every such tree does, so nothing is
// left for reinsertion to gain. From single-triangle leaves the treelet collapses them; from
// leaves of two it opens them into their triangles and regroups those.
TEST(Treelets, OneTreeletFindsTheBestTreeAsBruteForce) {
  // A caterpillar of single-triangle leaves, far from the best; and three leaves of two.
  const Tokens caterpillar = every_tree(0b111111, 1).back();
  const Tokens pairs = {0b111111 << 1, (0b000011 << 1) | 1, 0b111100 << 1, (0b001100 << 1) | 1,
                        (0b110000 << 1) | 1};
  for (std::uint64_t seed : {1, 2, 3})
    for (double alpha : {0.0, 0.5}) {
      const std::vector<Triangle> t = six_triangles(seed);
      double best = std::numeric_limits<double>::infinity();
      for (const Tokens& tree : every_tree(0b111111, 2))
        best = std::min(best, exact_p(to_bvh(tree, t), t, alpha));
      for (const Tokens& input : {caterpillar, pairs}) {
        const Bvh in = to_bvh(input, t);
        ASSERT_TRUE(validate(in, t).empty());
        const ReinsertionResult r = optimize_reinsertion(in, t, with_treelets(alpha, 8, 2));
        const std::string what =
            std::to_string(seed) + " " + std::to_string(alpha) + " " + std::to_string(input.size());
        EXPECT_TRUE(ran_treelets(r)) << what;
        EXPECT_TRUE(validate(r.bvh, t).empty()) << what;
        EXPECT_TRUE(near(exact_p(r.bvh, t, alpha), best))
            << what << ": " << exact_p(r.bvh, t, alpha) << " against " << best;
      }
    }
}

// Where every triangle lies whole in its one leaf, the terms kept through the treelets and the
// collapsed leaves are the exact ones; p never rises from round to round.
TEST(Treelets, ValidNeverWorseAndBookkeepingExact) {
  for (const std::string kind : {"room", "tilted", "foliage"}) {
    const auto t = make_builtin({kind, 1500, 3});
    for (const std::string builder : {"median", "sah", "epo"}) {
      const Bvh in = build(t, builder, {});
      for (double alpha : {0.0, 0.5}) {
        const ReinsertionResult r = optimize_reinsertion(in, t, in_the_last_round(alpha));
        const std::string what = kind + " " + builder + " " + std::to_string(alpha);
        EXPECT_TRUE(ran_treelets(r)) << what;
        EXPECT_EQ(validate(r.bvh, t), std::vector<std::string>{}) << what;
        EXPECT_LE(exact_p(r.bvh, t, alpha), exact_p(in, t, alpha) * (1 + 1e-12)) << what;
        EXPECT_TRUE(near(r.tracked.sah, sah(r.bvh, {}))) << what;
        if (alpha > 0) EXPECT_TRUE(near(r.tracked.epo, epo(r.bvh, t).epo)) << what;
        double p = r.input.p;
        for (const ReinsertionRound& round : r.rounds) {
          EXPECT_LE(round.objective.p, p * (1 + 1e-9)) << what << " " << round.round;
          p = round.objective.p;
        }
      }
    }
  }
}

// A treelet size the dynamic programme cannot hold is refused, not run.
TEST(Treelets, SizeOutOfRangeIsRefused) {
  const auto t = make_builtin({"room", 500, 1});
  const Bvh in = build(t, "sah", {});
  for (int leaves : {1, 2, 9})
    EXPECT_THROW(optimize_reinsertion(in, t, with_treelets(0.5, leaves)), InputError) << leaves;
  EXPECT_THROW(optimize_reinsertion(in, t, with_treelets(0.5, 7, 0)), InputError);
}

// Treelets find what reinsertion alone does not: the same rounds end lower with them.
TEST(Treelets, GainOverReinsertionAlone) {
  const auto t = make_builtin({"room", 2000, 1});
  const Bvh in = build(t, "sbvh", {});
  ReinsertionOptions alone = with_treelets(0.5, 0);
  const ReinsertionResult r = optimize_reinsertion(in, t, with_treelets(0.5, 7));
  const ReinsertionResult r0 = optimize_reinsertion(in, t, alone);
  EXPECT_TRUE(ran_treelets(r));
  EXPECT_FALSE(ran_treelets(r0));
  EXPECT_TRUE(validate(r.bvh, t).empty());
  EXPECT_LT(r.output.p, r0.output.p);
}

// Collapsing leaves merges the pieces of one triangle that spatial splits put into two leaves,
// so references can only go down, and opened leaves of clipped references keep every triangle
// covered; the tree is the same for any thread count.
TEST(Treelets, SameTreeForAnyThreadCountAndNoMoreReferences) {
  const auto t = make_builtin({"tilted", 3000, 2});
  const Bvh in = build(t, "sbvh", {});
  for (double alpha : {0.0, 0.5}) {
    const ReinsertionOptions o = in_the_last_round(alpha);
    Bvh one;
    {
      ThreadLimit limit(1);
      one = optimize_reinsertion(in, t, o).bvh;
    }
    ThreadLimit limit(2);
    const ReinsertionResult two = optimize_reinsertion(in, t, o);
    EXPECT_TRUE(ran_treelets(two)) << alpha;
    EXPECT_TRUE(one == two.bvh) << alpha;
    EXPECT_LE(two.bvh.refs.size(), in.refs.size()) << alpha;
    EXPECT_EQ(validate(two.bvh, t), std::vector<std::string>{}) << alpha;
  }
}

// The spatial builders end with one treelet round under the SAH: build() gives the recursion's
// tree through final_treelet_round, which lowers the SAH (measured, not tracked) and drops no
// triangle; without spatial splits the option changes nothing.
TEST(FinalTreelet, SpatialBuildersEndWithOneSahTreeletRound) {
  const auto t = make_builtin({"tilted", 3000, 3});
  BuildOptions o;
  o.spatial_splits = true;
  BuildOptions none = o;
  none.final_treelet = 0;
  for (const char* builder : {"sbvh", "epo", "lookahead"}) {
    const Bvh recursion = build(t, builder, none);
    const Bvh last = build(t, builder, o);
    EXPECT_TRUE(last == final_treelet_round(recursion, t, o.cost, o.final_treelet, o.max_leaf))
        << builder;
    EXPECT_LT(sah(last, o.cost), 0.995 * sah(recursion, o.cost)) << builder;
    EXPECT_LE(last.refs.size(), recursion.refs.size()) << builder;
    EXPECT_EQ(validate(last, t), std::vector<std::string>{}) << builder;
  }
  BuildOptions object;
  BuildOptions object_none = object;
  object_none.final_treelet = 0;
  EXPECT_TRUE(build(t, "epo", object) == build(t, "epo", object_none));
}

}  // namespace
}  // namespace epobvh
