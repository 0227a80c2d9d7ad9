// The `epo` builder: alpha 0 gives the `sah` tree, trees are valid and the same for any
// thread count, the closed-form area histograms against clipping, and the overlap the builder
// handed down against metrics/epo.h's exact EPO.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "epobvh/builder/build.h"
#include "epobvh/builder/epo_builder.h"
#include "epobvh/builder/epo_cost.h"
#include "epobvh/builder/epo_presplit.h"
#include "epobvh/builder/epo_slabs.h"
#include "epobvh/builder/spatial_search.h"
#include "epobvh/builder/top_down.h"
#include "epobvh/core/builtin_scenes.h"
#include "epobvh/core/error.h"
#include "epobvh/core/parallel.h"
#include "epobvh/core/scene.h"
#include "epobvh/core/validate.h"
#include "epobvh/metrics/epo.h"
#include "test_support.h"

namespace epobvh {
namespace {

std::vector<Triangle> scene(const std::string& kind, std::size_t tris = 2000) {
  return make_builtin({kind, tris, 7});
}

BuildOptions epo_options(double alpha) {
  BuildOptions o;
  o.alpha = alpha;
  return o;
}

TEST(EpoBuilder, AlphaZeroIsTheSahTree) {
  for (const char* kind : {"room", "soup", "foliage", "slivers"}) {
    const auto t = scene(kind);
    BuildOptions o = epo_options(0.0);
    EXPECT_TRUE(build(t, "epo", o) == build(t, "sah", o)) << kind;
    o.bins = 8;
    o.max_leaf = 8;
    o.min_leaf = 2;
    EXPECT_TRUE(build(t, "epo", o) == build(t, "sah", o)) << kind << " (8 bins, leaves 2..8)";
  }
}

TEST(EpoBuilder, PositiveAlphaChangesTheTree) {
  const auto t = scene("room");
  EXPECT_FALSE(build(t, "epo", epo_options(0.9)) == build(t, "sah", epo_options(0.9)));
}

// The modes of the builder: object splits, spatial splits, pre-splits, both; and spatial splits
// without reference unsplitting, with the other overlap weight.
std::vector<BuildOptions> modes(double alpha) {
  std::vector<BuildOptions> m(5, epo_options(alpha));
  m[1].spatial_splits = m[3].spatial_splits = m[4].spatial_splits = true;
  m[2].presplit_budget = m[3].presplit_budget = 0.3;
  m[4].spatial_unsplit = false;
  m[4].epo_depth_weight = true;
  return m;
}

// Whether some leaf lists one triangle twice (pieces of it that met there).
bool leaf_repeats_a_triangle(const Bvh& bvh) {
  for (const BvhNode& n : bvh.nodes) {
    if (!n.is_leaf()) continue;
    std::vector<std::uint32_t> tris(bvh.refs.begin() + n.index,
                                    bvh.refs.begin() + n.index + n.count);
    std::sort(tris.begin(), tris.end());
    if (std::adjacent_find(tris.begin(), tris.end()) != tris.end()) return true;
  }
  return false;
}

TEST(EpoBuilder, ValidOnEveryBuiltinSceneInEveryMode) {
  for (const std::string& kind : builtin_scene_kinds()) {
    const auto t = scene(kind, 800);
    for (const BuildOptions& o : modes(kind == "room" ? 1.0 : 0.5)) {
      const Bvh bvh = build(t, "epo", o);
      EXPECT_EQ(validate(bvh, t), std::vector<std::string>{})
          << kind << " spatial " << o.spatial_splits << " presplit " << o.presplit_budget;
      const double cap = o.spatial_splits ? o.max_refs : 1 + o.presplit_budget;
      EXPECT_LE(double(bvh.refs.size()), cap * double(t.size())) << kind;
      EXPECT_FALSE(leaf_repeats_a_triangle(bvh)) << kind;
    }
  }
}

TEST(EpoBuilder, SameTreeForAnyThreadCount) {
  // Large enough for the chunked parallel loops (over 32768 references) in object mode.
  for (const BuildOptions& mode : {modes(0.7)[0], modes(0.7)[3]}) {
    const auto t = scene("room", mode.spatial_splits ? 8000 : 34000);
    BuildOptions o = mode;
    o.threads = 1;
    const Bvh one = build(t, "epo", o);
    o.threads = 2;
    EXPECT_TRUE(one == build(t, "epo", o)) << o.spatial_splits;
  }
}

// The price of a reference rations the spatial splits: an infinite price gives the object-split
// tree, a lower price spends more references.
TEST(EpoBuilder, SpatialPriceRationsTheReferences) {
  const auto t = scene("tilted", 4000);
  BuildOptions o = epo_options(0.5);
  o.spatial_splits = true;
  o.final_treelet = 0;  // the recursion's tree
  o.max_refs = 0;
  o.epo_depth_weight = true;  // the object-split defaults
  o.epo_min_refs = resolved_epo_min_refs(epo_options(0.5));
  o.spatial_price = 1e6;
  BuildOptions object = epo_options(0.5);
  object.epo_max_refs = 0;  // spatial splits score every node from epo_min_refs up
  EXPECT_TRUE(build(t, "epo", o) == build(t, "epo", object));
  std::size_t last = t.size();
  for (double price : {100.0, 10.0, 1.0, 0.0}) {
    o.spatial_price = price;
    const Bvh b = build(t, "epo", o);
    EXPECT_GE(b.refs.size(), last) << price;
    last = b.refs.size();
  }
  EXPECT_GT(double(last), 1.05 * double(t.size()));
}

// --max-refs holds whatever the price: a tree over the cap is built again at a higher price.
TEST(EpoBuilder, MaxRefsCapsTheReferences) {
  const auto t = scene("tilted", 4000);
  BuildOptions o = epo_options(0.25);
  o.spatial_splits = true;
  o.final_treelet = 0;  // the recursion's references
  o.spatial_price = 0;
  o.max_refs = 0;
  const Bvh free = build(t, "epo", o);
  ASSERT_GT(double(free.refs.size()), 1.1 * double(t.size()));
  for (double cap : {1.1, 1.02}) {
    o.max_refs = cap;
    EpoBuildStats stats;
    const Bvh capped = build_epo(t, o, stats);
    EXPECT_LE(double(capped.refs.size()), cap * double(t.size())) << cap;
    EXPECT_GT(capped.refs.size(), t.size()) << cap;
    EXPECT_GT(stats.builds, 1) << cap;
    EXPECT_GT(stats.spatial_price, 0) << cap;
    EXPECT_EQ(validate(capped, t), std::vector<std::string>{}) << cap;
  }
  o.max_refs = double(free.refs.size()) / double(t.size());  // not exceeded: the same tree
  EXPECT_TRUE(build(t, "epo", o) == free);
}

// Unsplitting keeps a straddling reference whole where that costs less SAH: fewer references
// for the same budget, and a valid tree either way.
TEST(EpoBuilder, UnsplittingSavesReferences) {
  const auto t = scene("tilted", 4000);
  BuildOptions o = epo_options(0.25);
  o.spatial_splits = true;
  o.max_refs = 0;  // the same budget for both
  const Bvh with = build(t, "epo", o);
  o.spatial_unsplit = false;
  const Bvh without = build(t, "epo", o);
  EXPECT_LT(with.refs.size(), without.refs.size());
  EXPECT_GT(with.refs.size(), t.size());
  EXPECT_EQ(validate(without, t), std::vector<std::string>{});
}

// Two clusters (tessellated unit cubes, 8 units apart) and one large slanted triangle
// reaching from inside one into the other, its box holding a face of each. Every object split
// leaves it overlapping: on its own, it lies in the box of both clusters; with one cluster, that
// side's box reaches into the other. A spatial split between the clusters cuts it, and both sides'
// boxes stay tight.
std::vector<Triangle> two_clusters() {
  std::vector<Triangle> t;
  auto quad = [&](Vec3f o, Vec3f u, Vec3f v) {
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) {
        const Vec3f p = o + u * (0.25f * float(i)) + v * (0.25f * float(j));
        const Vec3f du = u * 0.25f, dv = v * 0.25f;
        t.push_back({p, p + du, p + du + dv});
        t.push_back({p, p + du + dv, p + dv});
      }
  };
  const Vec3f x(1, 0, 0), y(0, 1, 0), z(0, 0, 1);
  for (float x0 : {0.0f, 9.0f}) {
    const Vec3f o(x0, 0, 0);
    quad(o, x, y), quad(o + z, x, y), quad(o, x, z), quad(o + y, x, z), quad(o, y, z),
        quad(o + x, y, z);
  }
  t.push_back({{0.2f, 0.2f, 0.3f}, {9.8f, 0.2f, 0.7f}, {5.0f, 0.8f, 0.5f}});
  return t;
}

TEST(EpoBuilder, SpatialSplitsRemoveTheSpanningTrianglesOverlap) {
  const auto t = two_clusters();
  const std::uint32_t big = std::uint32_t(t.size() - 1);
  const double sah_epo = epo(build(t, "sah", epo_options(0)), t).epo;
  const double object_epo = epo(build(t, "epo", epo_options(0.5)), t).epo;
  BuildOptions o = epo_options(0.5);
  o.spatial_splits = true;
  o.final_treelet = 0;  // the splits' tree: the final round weighs the SAH alone
  const Bvh split = build(t, "epo", o);
  EXPECT_EQ(validate(split, t), std::vector<std::string>{});
  EXPECT_GT(std::count(split.refs.begin(), split.refs.end(), big), 1);
  const double split_epo = epo(split, t).epo;
  RecordProperty("epo_sah_object_spatial",
                 fmt::format("{:.4f} {:.4f} {:.4f}", sah_epo, object_epo, split_epo));
  EXPECT_GT(sah_epo, 0.1);
  EXPECT_LT(split_epo, 0.5 * sah_epo);
  EXPECT_LT(split_epo, 0.5 * object_epo);
}

TEST(EpoPresplit, OverlapPriorityIsTheForeignSurfaceInTheBox) {
  const auto t = scene("soup", 300);
  const std::vector<double> p = presplit_priorities(t, PresplitPriority::overlap);
  for (std::size_t i = 0; i < t.size(); ++i) {
    double brute = 0;
    for (std::size_t u = 0; u < t.size(); ++u)
      if (u != i) brute += clipped_area(t[u], Boxd(t[i].bounds()));
    ASSERT_NEAR(p[i], brute, 1e-9 * (1 + brute)) << i;
  }
}

TEST(EpoPresplit, CutsTheSpanningTriangleAndLowersEpo) {
  const auto t = two_clusters();
  const std::uint32_t big = std::uint32_t(t.size() - 1);
  const std::vector<double> p = presplit_priorities(t, PresplitPriority::overlap);
  EXPECT_EQ(std::max_element(p.begin(), p.end()) - p.begin(), std::ptrdiff_t(big));
  BuildOptions o = epo_options(0.5);
  o.presplit_budget = 0.02;
  const Bvh bvh = build(t, "epo", o);
  EXPECT_EQ(validate(bvh, t), std::vector<std::string>{});
  EXPECT_GT(std::count(bvh.refs.begin(), bvh.refs.end(), big), 2);
  EXPECT_LE(bvh.refs.size(), t.size() + std::size_t(0.02 * double(t.size())));
  EXPECT_LT(epo(bvh, t).epo, 0.5 * epo(build(t, "epo", epo_options(0.5)), t).epo);
}

// The foreign lists make each node's overlap exact: per node and summed, against the EPO walk of
// metrics/epo.h, which shares no code with the builder beyond the clipping kernel. With
// epo_min_refs 1 every node has its list; the nodes of epo_max_refs and more keep theirs without
// histograms.
TEST(EpoBuilder, HandedDownOverlapIsTheExactEpo) {
  BuildOptions every = epo_options(0.5);
  every.epo_min_refs = 1;
  every.epo_max_refs = 0;
  BuildOptions presplit = every;
  presplit.presplit_budget = 0.3;  // pieces that meet in a leaf are merged after the build
  BuildOptions small = every;
  small.epo_max_refs = 40;
  for (const auto& [kind, o] : {std::pair{"room", every},
                                {"soup", every},
                                {"tilted", every},
                                {"room", presplit},
                                {"tilted", small}}) {
    const auto t = scene(kind);
    EpoBuildStats stats;
    const Bvh bvh = build_epo(t, o, stats);
    const EpoResult exact = epo(bvh, t);
    ASSERT_EQ(stats.node_area.size(), bvh.nodes.size());
    for (std::size_t i = 0; i < bvh.nodes.size(); ++i)
      ASSERT_NEAR(stats.node_area[i], exact.node_area[i], 1e-9 * (1 + exact.node_area[i]))
          << kind << " node " << i;
    EXPECT_NEAR(stats.exact_epo, exact.epo, 1e-9 * exact.epo) << kind;
    EXPECT_GT(exact.epo, 0) << kind;
    // The estimate is an estimate, but of the right size.
    EXPECT_GT(stats.estimated_epo, 0.2 * exact.epo) << kind;
    EXPECT_LT(stats.estimated_epo, 5.0 * exact.epo) << kind;
  }
}

// Nodes of epo_max_refs and more are split by the SAH term alone: with no node between
// epo_min_refs and epo_max_refs the tree is the `sah` tree, and in between the EPO term steers.
TEST(EpoBuilder, NodesOfEpoMaxRefsAndMoreSplitByTheSahAlone) {
  for (const char* kind : {"room", "soup", "tilted"}) {
    const auto t = scene(kind);
    BuildOptions o = epo_options(0.5);
    o.epo_min_refs = o.epo_max_refs = 32;
    EXPECT_TRUE(build(t, "epo", o) == build(t, "sah", o)) << kind;
    o.epo_max_refs = 0;
    EXPECT_FALSE(build(t, "epo", o) == build(t, "sah", o)) << kind;
  }
}

// An object search that cannot rebind to another cost, so the recursion cannot hand off.
template <SplitCost C>
struct NoHandoffSearch : BinnedSearch<C> {
  template <SplitCost F>
  void rebind() const = delete;
};

template <typename Object>
Bvh epo_top_down(const std::vector<Triangle>& t, const std::vector<double>& areas, bool spatial,
                 std::size_t min_refs) {
  const std::vector<Reference> refs = make_references(t);
  const double root_area = double(bounds_of(refs).area()), a_p = total_area(t);
  EpoCost cost;
  cost.sah = SahCost{CostConstants{}};
  cost.alpha = 0.5;
  cost.scale = root_area / a_p;
  cost.depth_weight = !spatial;
  cost.min_refs = min_refs;
  cost.unique_refs = !spatial;
  cost.triangles = &t;
  cost.areas = &areas;
  const LeafLimits leaves{1, 4};
  if (!spatial)
    return TopDown<EpoCost, Object>(cost, Object{{32}}, leaves)
        .build(refs, std::uint32_t(t.size()));
  const double price = 1.0 * root_area / double(t.size());
  using Spatial = SpatialSearch<EpoCost, Object>;
  const Spatial search{Object{{32}}, {1e-5, price, true}, root_area, &t, nullptr};
  return TopDown<EpoCost, Spatial>(cost, search, leaves).build(refs, std::uint32_t(t.size()));
}

// The handoff of small nodes to the SAH term alone changes no bit of any tree.
TEST(EpoBuilder, TheHandoffToTheSahTermChangesNoTree) {
  static_assert(HandsOff<EpoCost, BinnedSearch<EpoCost>>);
  static_assert(!HandsOff<EpoCost, NoHandoffSearch<EpoCost>>);
  static_assert(!HandsOff<EpoCost, SpatialSearch<EpoCost, NoHandoffSearch<EpoCost>>>);
  for (const char* kind : {"room", "soup", "tilted"}) {
    const auto t = scene(kind);
    std::vector<double> areas;
    for (const Triangle& x : t) areas.push_back(x.area());
    for (const bool spatial : {false, true})
      for (const std::size_t min_refs : {std::size_t(8), std::size_t(32)}) {
        const Bvh with = epo_top_down<BinnedSearch<EpoCost>>(t, areas, spatial, min_refs);
        const Bvh without = epo_top_down<NoHandoffSearch<EpoCost>>(t, areas, spatial, min_refs);
        EXPECT_TRUE(with == without) << kind << (spatial ? " spatial" : "") << " " << min_refs;
        EXPECT_GT(with.nodes.size(), 2 * t.size() / min_refs) << kind;  // nodes were handed off
      }
  }
}

// A triangle's area per slab in closed form, and a clipped piece's by its fan, against the
// triangle clipped to each slab's box.
TEST(EpoSlabs, ClosedFormMatchesClipping) {
  const Triangle t{{0.1f, 0.0f, 0.0f}, {2.9f, 0.5f, 1.0f}, {1.3f, 2.0f, -0.5f}};
  const SlabGrid grid(0.0, 3.0, 7);
  for (int axis = 0; axis < 3; ++axis) {
    const SlabGrid g = axis == 0 ? grid : SlabGrid(t.bounds().lo[axis], t.bounds().hi[axis], 5);
    std::vector<double> h(std::size_t(g.slabs), 0.0);
    triangle_slabs(t.v0[axis], t.v1[axis], t.v2[axis], t.area(), g,
                   [&](int s, double a) { h[std::size_t(s)] += a; });
    double sum = 0;
    for (int s = 0; s < g.slabs; ++s) {
      Boxd slab({-10, -10, -10}, {10, 10, 10});
      slab.lo[axis] = g.plane(s);
      slab.hi[axis] = g.plane(s + 1);
      EXPECT_NEAR(h[std::size_t(s)], clipped_area(t, slab), 1e-12) << axis << " " << s;
      sum += h[std::size_t(s)];
    }
    EXPECT_NEAR(sum, t.area(), 1e-12);
  }
  // A piece of the triangle (clipped to a box) by its fan.
  const Boxd piece({0.5, 0.2, -1}, {2.5, 1.5, 0.6});
  const Polygon p = clip(t, piece);
  std::vector<double> h(7, 0.0);
  polygon_slabs(p, 0, grid, [&](int s, double a) { h[std::size_t(s)] += a; });
  for (int s = 0; s < 7; ++s) {
    Boxd slab = piece;
    slab.lo.x = std::max(piece.lo.x, grid.plane(s));
    slab.hi.x = std::min(piece.hi.x, grid.plane(s + 1));
    const double want = slab.lo.x < slab.hi.x ? clipped_area(t, slab) : 0.0;
    EXPECT_NEAR(h[std::size_t(s)], want, 1e-12) << s;
  }
  std::vector<double> whole(7, 0.0);
  triangle_slabs(t.v0.x, t.v1.x, t.v2.x, t.area(), grid,
                 [&](int s, double a) { whole[std::size_t(s)] += a; });
  // A range of whole slabs is exact; inside a slab the area is taken as uniform.
  EXPECT_NEAR(slab_range(whole, grid, grid.plane(2), grid.plane(5)), whole[2] + whole[3] + whole[4],
              1e-12);
  EXPECT_NEAR(slab_range(whole, grid, grid.plane(1) + 0.25 * grid.width, grid.plane(2)),
              0.75 * whole[1], 1e-12);
  EXPECT_EQ(slab_range(whole, grid, 5.0, 6.0), 0.0);
}

// A piece's area spread evenly over an interval: each slab holds the area times the fraction of
// the interval inside it (hand-derived: [0.5, 2.5] on slabs of width 1 from 0).
TEST(EpoSlabs, IntervalSpreadsTheAreaByLength) {
  const SlabGrid grid(0.0, 4.0, 4);
  std::vector<double> h(4, 0.0);
  interval_slabs(0.5, 2.5, 2.0, grid, [&](int s, double a) { h[std::size_t(s)] += a; });
  EXPECT_EQ(h, (std::vector<double>{0.5, 1.0, 0.5, 0.0}));
  std::vector<double> one(4, 0.0);
  interval_slabs(1.25, 1.75, 3.0, grid, [&](int s, double a) { one[std::size_t(s)] += a; });
  EXPECT_EQ(one, (std::vector<double>{0.0, 3.0, 0.0, 0.0}));
}

TEST(EpoSlabs, FlatAxisHasOneSlab) {
  const SlabGrid grid(1.0, 1.0, 8);
  EXPECT_EQ(grid.slabs, 1);
  const std::vector<double> h = {2.5};
  EXPECT_EQ(slab_range(h, grid, 0.0, 1.0), 2.5);
  EXPECT_EQ(slab_range(h, grid, 1.5, 2.0), 0.0);
}

TEST(EpoBuilder, RejectsBadBudgets) {
  const auto t = scene("room", 500);
  BuildOptions o;
  o.spatial_price = -1;
  EXPECT_THROW(build(t, "epo", o), InputError);
  o = {};
  o.presplit_budget = NAN;
  EXPECT_THROW(build(t, "epo", o), InputError);
  o = {};
  o.max_refs = 0.5;  // fewer references than triangles
  EXPECT_THROW(build(t, "epo", o), InputError);
}

}  // namespace
}  // namespace epobvh
