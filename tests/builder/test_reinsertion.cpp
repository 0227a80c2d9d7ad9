// The reinsertion optimiser: valid trees never worse than their input in p (by the metrics' exact
// SAH and EPO), better where reinsertion clearly helps, bookkeeping that matches the exact terms,
// the same tree for any thread count, and the "+opt" builders.

#include <gtest/gtest.h>

#include <cmath>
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

ReinsertionOptions options(double alpha, int iterations = 4) {
  ReinsertionOptions o;
  o.alpha = alpha;
  o.iterations = iterations;
  return o;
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

TEST(Reinsertion, SameTreeForAnyThreadCount) {
  const auto t = scene("room", 6000);
  const Bvh in = build(t, "sbvh", {});
  for (double alpha : {0.0, 0.5}) {
    Bvh one;
    {
      ThreadLimit limit(1);
      one = optimize_reinsertion(in, t, options(alpha, 2)).bvh;
    }
    ThreadLimit limit(2);
    EXPECT_TRUE(one == optimize_reinsertion(in, t, options(alpha, 2)).bvh) << alpha;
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
