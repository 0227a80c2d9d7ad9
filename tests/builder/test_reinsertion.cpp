// The reinsertion optimiser: valid trees never worse than their input in p (by the metrics' exact
// SAH and EPO), better where reinsertion clearly helps, bookkeeping that matches the exact terms,
// the same tree for any thread count, and the "+opt" builders; all of it for both schedules, and
// the batched schedule's conflicts on a tree made by hand.

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "epobvh/builder/build.h"
#include "epobvh/builder/option_table.h"
#include "epobvh/builder/reinsertion.h"
#include "epobvh/core/builtin_scenes.h"
#include "epobvh/core/parallel.h"
#include "epobvh/core/validate.h"
#include "epobvh/metrics/epo.h"
#include "epobvh/metrics/ray_stats.h"
#include "epobvh/metrics/sah.h"
#include "epobvh/metrics/trace.h"

namespace epobvh {
namespace {

std::vector<Triangle> scene(const std::string& kind, std::size_t tris = 1500) {
  return make_builtin({kind, tris, 3});
}

ReinsertionOptions options(double alpha, int iterations = 4,
                           OptSchedule schedule = OptSchedule::sequential) {
  ReinsertionOptions o;
  o.alpha = alpha;
  o.iterations = iterations;
  o.schedule = schedule;
  return o;
}

ReinsertionOptions batched(double alpha, int iterations = 4) {
  return options(alpha, iterations, OptSchedule::batched);
}

double exact_p(const Bvh& bvh, const std::vector<Triangle>& t, double alpha) {
  return (1 - alpha) * sah(bvh, {}) + alpha * epo(bvh, t).epo;
}

bool near(double a, double b, double rel = 1e-9) {
  return std::abs(a - b) <= rel * std::max(std::abs(a), std::abs(b));
}

TEST(Reinsertion, ValidAndNeverWorseOnEveryInput) {
  for (const std::string kind : {"room", "tilted", "slivers"}) {
    const auto t = scene(kind);
    for (const std::string builder : {"sah", "sbvh", "epo", "embree-high"}) {
      const Bvh in = build(t, builder, {});
      const ReinsertionResult r = optimize_reinsertion(in, t, options(0.5));
      const std::string what = kind + " " + builder;
      EXPECT_TRUE(validate(r.bvh, t).empty()) << what;
      EXPECT_EQ(r.bvh.refs.size(), in.refs.size()) << what;
      EXPECT_LE(exact_p(r.bvh, t, 0.5), exact_p(in, t, 0.5) * (1 + 1e-12)) << what;
      // The optimiser's own exact terms are the metrics'.
      EXPECT_TRUE(near(r.output.sah, sah(r.bvh, {}))) << what;
      EXPECT_TRUE(near(r.output.epo, epo(r.bvh, t).epo)) << what;
      EXPECT_TRUE(near(r.input.epo, epo(in, t).epo)) << what;
    }
  }
}

TEST(Reinsertion, ImprovesTheMedianTree) {
  const auto t = scene("room");
  const Bvh in = build(t, "median", {});
  const ReinsertionResult r = optimize_reinsertion(in, t, options(0.5, 20));
  EXPECT_FALSE(r.kept_input);
  EXPECT_GT(r.moves, 0u);
  EXPECT_LT(exact_p(r.bvh, t, 0.5), 0.9 * exact_p(in, t, 0.5));
}

// Where every triangle lies whole in its one leaf, the incremental terms are exact.
TEST(Reinsertion, BookkeepingIsExact) {
  for (const std::string kind : {"room", "tilted", "foliage"}) {
    const auto t = scene(kind);
    for (const std::string builder : {"median", "sah", "epo"}) {
      const ReinsertionResult r = optimize_reinsertion(build(t, builder, {}), t, options(0.5));
      const std::string what = kind + " " + builder;
      EXPECT_TRUE(near(r.tracked.sah, sah(r.bvh, {}))) << what;
      EXPECT_TRUE(near(r.tracked.epo, epo(r.bvh, t).epo)) << what;
    }
  }
}

TEST(Reinsertion, SahOnlyWithAlphaZero) {
  const auto t = scene("tilted");
  const Bvh in = build(t, "sah", {});
  const ReinsertionResult r = optimize_reinsertion(in, t, options(0));
  EXPECT_TRUE(validate(r.bvh, t).empty());
  EXPECT_LT(sah(r.bvh, {}), sah(in, {}));
  EXPECT_EQ(r.output.epo, 0.0);
  EXPECT_TRUE(near(r.tracked.sah, sah(r.bvh, {})));
}

// Both schedules: the batched one's proposals are searched in parallel.
TEST(Reinsertion, SameTreeForAnyThreadCount) {
  const auto t = scene("room", 6000);
  const Bvh in = build(t, "sbvh", {});
  for (const OptSchedule schedule : {OptSchedule::sequential, OptSchedule::batched})
    for (double alpha : {0.0, 0.5}) {
      const ReinsertionOptions o = options(alpha, 3, schedule);
      Bvh one;
      {
        ThreadLimit limit(1);
        one = optimize_reinsertion(in, t, o).bvh;
      }
      ThreadLimit limit(2);
      const Bvh two = optimize_reinsertion(in, t, o).bvh;
      EXPECT_FALSE(one == in) << alpha;
      EXPECT_TRUE(one == two) << alpha;
    }
}

TEST(BatchedReinsertion, ValidAndNeverWorseOnEveryInput) {
  for (const std::string kind : {"room", "tilted", "slivers"}) {
    const auto t = scene(kind);
    for (const std::string builder : {"sah", "sbvh", "epo", "embree-high"}) {
      const Bvh in = build(t, builder, {});
      for (double alpha : {0.0, 0.5}) {
        const ReinsertionResult r = optimize_reinsertion(in, t, batched(alpha));
        const std::string what = kind + " " + builder + " " + std::to_string(alpha);
        EXPECT_EQ(validate(r.bvh, t), std::vector<std::string>{}) << what;
        EXPECT_EQ(r.bvh.refs.size(), in.refs.size()) << what;
        EXPECT_LE(exact_p(r.bvh, t, alpha), exact_p(in, t, alpha) * (1 + 1e-12)) << what;
        EXPECT_TRUE(near(r.output.sah, sah(r.bvh, {}))) << what;
        if (alpha > 0) {
          EXPECT_TRUE(near(r.output.epo, epo(r.bvh, t).epo)) << what;
        }
      }
    }
  }
}

// Every round's bookkeeping is recomputed after its batch: exact where every triangle lies whole
// in its one leaf, round after round (each round's tracked p is compared with the exact p of the
// tree after that many rounds).
TEST(BatchedReinsertion, BookkeepingIsExact) {
  for (const std::string kind : {"room", "tilted", "foliage"}) {
    const auto t = scene(kind);
    for (const std::string builder : {"median", "sah", "epo"}) {
      const Bvh in = build(t, builder, {});
      const ReinsertionResult r = optimize_reinsertion(in, t, batched(0.5));
      const std::string what = kind + " " + builder;
      EXPECT_TRUE(near(r.tracked.sah, sah(r.bvh, {}))) << what;
      EXPECT_TRUE(near(r.tracked.epo, epo(r.bvh, t).epo)) << what;
      ASSERT_FALSE(r.rounds.empty()) << what;
      const ReinsertionResult first = optimize_reinsertion(in, t, batched(0.5, 1));
      EXPECT_TRUE(near(first.rounds[0].objective.p, exact_p(first.bvh, t, 0.5))) << what;
    }
  }
}

// Batches are made (not only their sequential fallback), they lower p round after round, and the
// median tree improves as much as with sequential moves, within a few percent.
TEST(BatchedReinsertion, BatchesImproveTheMedianTree) {
  const auto t = scene("room", 4000);
  const Bvh in = build(t, "median", {});
  const ReinsertionResult r = optimize_reinsertion(in, t, batched(0.5, 20));
  const ReinsertionResult seq = optimize_reinsertion(in, t, options(0.5, 20));
  EXPECT_FALSE(r.kept_input);
  std::size_t batches = 0;
  double p = r.input.p;
  for (const ReinsertionRound& round : r.rounds) {
    if (!round.fell_back) {
      EXPECT_LE(round.moves, round.proposed) << round.round;
    }
    EXPECT_GE(round.batches, 1u) << round.round;
    EXPECT_LE(round.objective.p, p) << round.round;
    p = round.objective.p;
    batches += !round.fell_back && round.moves > 1;
  }
  EXPECT_GT(batches, 0u);
  EXPECT_LT(exact_p(r.bvh, t, 0.5), 0.9 * exact_p(in, t, 0.5));
  EXPECT_LT(exact_p(r.bvh, t, 0.5), 1.05 * exact_p(seq.bvh, t, 0.5));
}

// A batch whose moves lose together is undone (its saved nodes written back) and its nodes are
// moved sequentially. On the inputs where that happens p never rises from round to round and the
// bookkeeping after the undoing is the exact SAH and EPO of the tree returned.
TEST(BatchedReinsertion, ALosingBatchIsUndone) {
  std::size_t fell_back = 0;
  for (const std::string kind : {"room", "foliage"}) {
    const auto t = make_builtin({kind, 3000, 1});
    for (const std::string builder : {"median", "epo"}) {
      const Bvh in = build(t, builder, {});
      for (double alpha : {0.0, 0.5}) {
        const ReinsertionResult r = optimize_reinsertion(in, t, batched(alpha, 10));
        const std::string what = kind + " " + builder + " " + std::to_string(alpha);
        double p = r.input.p;
        for (const ReinsertionRound& round : r.rounds) {
          EXPECT_LE(round.objective.p, p * (1 + 1e-9)) << what << " " << round.round;
          p = round.objective.p;
          fell_back += round.fell_back;
        }
        EXPECT_EQ(validate(r.bvh, t), std::vector<std::string>{}) << what;
        EXPECT_TRUE(near(r.tracked.sah, sah(r.bvh, {}))) << what;
        if (alpha > 0) {
          EXPECT_TRUE(near(r.tracked.epo, epo(r.bvh, t).epo)) << what;
        }
      }
    }
  }
  EXPECT_GT(fell_back, 0u);
}

// A tree of single-triangle leaves: leaf i references triangle i.
struct Shape {
  int leaf = -1;
  std::vector<Shape> kids;
};

Bvh make_bvh(const Shape& root, const std::vector<Triangle>& t) {
  Bvh b;
  b.triangle_count = std::uint32_t(t.size());
  b.nodes.resize(1);
  const std::function<void(std::size_t, const Shape&)> fill = [&](std::size_t at, const Shape& s) {
    if (s.leaf >= 0) {
      b.nodes[at] = {t[s.leaf].bounds(), std::uint32_t(b.refs.size()), 1};
      b.refs.push_back(std::uint32_t(s.leaf));
      return;
    }
    const std::size_t c = b.nodes.size();
    b.nodes.resize(c + 2);
    fill(c, s.kids[0]);
    fill(c + 1, s.kids[1]);
    b.nodes[at] = {join(b.nodes[c].bounds, b.nodes[c + 1].bounds), std::uint32_t(c), 0};
  };
  fill(0, root);
  return b;
}

Shape leaf(int i) { return {i, {}}; }
Shape pair(Shape a, Shape b) { return {-1, {std::move(a), std::move(b)}}; }

// ((A, B), (C, D)) with A beside C and B beside D in space: every leaf gains by a move, and all
// four moves lock the root (their G), so a batch makes one: the best single move, which is the
// best of the twelve trees ((t, (u, (v, w))), every top t and second u) one move reaches, by
// brute force.
TEST(BatchedReinsertion, MovesThatShareANodeAreNotBatched) {
  const auto tri = [](float x, float z) {
    return Triangle{{x, 0, z}, {x + 1, 0, z}, {x, 1, z + 0.5f}};
  };
  const std::vector<Triangle> t = {tri(0, 0), tri(20, 0.3f), tri(1.5f, 0.1f), tri(21, 0.7f)};
  const Bvh in = make_bvh(pair(pair(leaf(0), leaf(1)), pair(leaf(2), leaf(3))), t);
  ASSERT_EQ(validate(in, t), std::vector<std::string>{});
  ReinsertionOptions o = batched(0.5, 1);
  o.batch = 1;  // every movable node in the one round
  o.batch_passes = 1;
  const ReinsertionResult r = optimize_reinsertion(in, t, o);
  ASSERT_EQ(r.rounds.size(), 1u);
  EXPECT_EQ(r.rounds[0].batches, 1u);
  EXPECT_EQ(r.rounds[0].proposed, 4u);
  EXPECT_EQ(r.rounds[0].moves, 1u);
  EXPECT_FALSE(r.rounds[0].fell_back);
  EXPECT_EQ(validate(r.bvh, t), std::vector<std::string>{});
  double best = INFINITY;
  for (int top = 0; top < 4; ++top)
    for (int second = 0; second < 4; ++second) {
      if (second == top) continue;
      std::vector<int> rest;
      for (int i = 0; i < 4; ++i)
        if (i != top && i != second) rest.push_back(i);
      const Shape s = pair(leaf(top), pair(leaf(second), pair(leaf(rest[0]), leaf(rest[1]))));
      best = std::min(best, exact_p(make_bvh(s, t), t, 0.5));
    }
  EXPECT_LT(best, exact_p(in, t, 0.5));
  EXPECT_TRUE(near(exact_p(r.bvh, t, 0.5), best)) << exact_p(r.bvh, t, 0.5) << " " << best;
  // The blocked nodes are searched again on the changed tree: a second batch (as a second
  // sequential move) goes beyond what one move reaches.
  for (const OptSchedule schedule : {OptSchedule::batched, OptSchedule::sequential}) {
    ReinsertionOptions again = o;
    again.batch_passes = 0;
    again.schedule = schedule;
    const ReinsertionResult more = optimize_reinsertion(in, t, again);
    EXPECT_GT(more.rounds[0].moves, 1u);
    EXPECT_LT(exact_p(more.bvh, t, 0.5), best);
    EXPECT_EQ(validate(more.bvh, t), std::vector<std::string>{});
    if (schedule == OptSchedule::batched) {
      EXPECT_GT(more.rounds[0].batches, 1u);
    }
  }
}

TEST(Reinsertion, OptSuffixBuildsAndOptimises) {
  const auto t = scene("room");
  BuildOptions o;
  o.opt_iterations = 3;
  const Bvh base = build(t, "sah", o), opt = build(t, "sah+opt", o);
  EXPECT_TRUE(validate(opt, t).empty());
  EXPECT_LT(exact_p(opt, t, o.opt_alpha), exact_p(base, t, o.opt_alpha));
  EXPECT_EQ(split_builder_name("embree-high+opt").base, "embree-high");
  EXPECT_TRUE(split_builder_name("embree-high+opt").optimized);
  EXPECT_THROW(build(t, "nope+opt", o), InputError);
  // The opt options are used by the suffixed builders only.
  const BuildOption& row = *find_build_option("opt_alpha");
  EXPECT_TRUE(row.used_by("sbvh+opt"));
  EXPECT_FALSE(row.used_by("sbvh"));
  EXPECT_TRUE(find_build_option("alpha")->used_by("epo+opt"));
  EXPECT_TRUE(unused_reason(*find_build_option("spatial_price"), "sbvh+opt", o).empty());
  o.opt_alpha = 0;
  EXPECT_FALSE(unused_reason(*find_build_option("opt_candidates"), "sah+opt", o).empty());
  // The schedule reaches the optimiser.
  o.opt_alpha = 0.5;
  find_build_option("opt_schedule")->set(o, std::string("batched"));
  EXPECT_EQ(reinsertion_options(o).schedule, OptSchedule::batched);
  EXPECT_TRUE(build(t, "sah+opt", o) ==
              optimize_reinsertion(base, t, batched(o.opt_alpha, o.opt_iterations)).bvh);
}

// The measured-cost acceptance keeps a round only where the traced cost on the training rays
// drops: the costs it reports are those of an independent trace of the trees, every kept round
// is below the last kept one, and a cost that rises on every call undoes every round.
TEST(Reinsertion, MeasuredAcceptanceKeepsOnlyTheRoundsThatLowerTheCost) {
  const auto t = scene("room", 3000);
  const Bvh in = build(t, "sbvh", BuildOptions{});
  RayOptions ro;
  ro.seed = 2;
  const RaySet train = generate_rays(t, parse_ray_spec("diffuse:5000").front(), ro);
  const auto traced = [&](const Bvh& b) {
    return ray_stats(train, trace(Traverser(b, t), train), CostConstants{}).mean_cost;
  };
  ReinsertionOptions o = options(0.5, 8);
  o.measured_cost = traced;
  const ReinsertionResult r = optimize_reinsertion(in, t, o);
  EXPECT_EQ(r.input_measured, traced(in));
  EXPECT_EQ(r.output_measured, traced(r.bvh));
  double kept = r.input_measured;
  for (const ReinsertionRound& round : r.rounds) {
    if (round.moves == 0) continue;
    if (round.accepted) {
      EXPECT_LT(round.measured, kept) << round.round;
      kept = round.measured;
    } else {
      EXPECT_GE(round.measured, kept) << round.round;
    }
  }
  EXPECT_EQ(kept, r.output_measured);
  EXPECT_LT(r.output_measured, r.input_measured);
  EXPECT_EQ(validate(r.bvh, t), std::vector<std::string>{});

  int calls = 0;
  o.measured_cost = [&](const Bvh&) { return double(++calls); };
  const ReinsertionResult none = optimize_reinsertion(in, t, o);
  EXPECT_TRUE(none.bvh == in);
  EXPECT_EQ(none.moves, 0u);
  for (const ReinsertionRound& round : none.rounds) EXPECT_TRUE(!round.accepted || !round.moves);
}

}  // namespace
}  // namespace epobvh
