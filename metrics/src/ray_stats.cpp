#include "epobvh/metrics/ray_stats.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>

#include "epobvh/core/error.h"
#include "epobvh/core/parallel.h"
#include "epobvh/metrics/embree_reference.h"
#include "epobvh/metrics/timed_trace.h"

namespace epobvh {

namespace {

// Nearest rank: the smallest value with at least a fraction q of the values at or below it.
double percentile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return 0;
  const std::size_t rank = std::size_t(std::ceil(q * double(sorted.size())));
  return sorted[std::clamp<std::size_t>(rank, 1, sorted.size()) - 1];
}

}  // namespace

RayTypeStats ray_stats(const RaySet& rays, const TraceCounts& c, const CostConstants& cost) {
  RayTypeStats s;
  s.kind = rays.kind;
  s.rays = c.counts.size();
  s.trace_seconds = c.seconds;
  s.mrays_per_second = c.seconds > 0 ? double(s.rays) / c.seconds * 1e-6 : 0;
  s.embree_agreement = s.embree_agreement_strict = std::numeric_limits<double>::quiet_NaN();
  if (s.rays == 0) return s;
  std::uint64_t inner = 0, leaves = 0, tris = 0, leaves_hit = 0, tris_hit = 0;
  std::vector<double> m(s.rays);
  double sum_m = 0;
  for (std::size_t i = 0; i < s.rays; ++i) {
    const RayCounts& r = c.counts[i];
    inner += r.inner, leaves += r.leaves, tris += r.tris;
    const bool hit = std::isfinite(c.t[i]);
    s.hits += hit;
    leaves_hit += hit ? r.leaves : 0;
    tris_hit += hit ? r.tris : 0;
    m[i] = r.cost(cost);
    sum_m += m[i];
  }
  const double n = double(s.rays), hits = double(s.hits), misses = n - hits;
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  s.mean_leaves_hit = s.hits ? double(leaves_hit) / hits : nan;
  s.mean_tris_hit = s.hits ? double(tris_hit) / hits : nan;
  s.mean_leaves_miss = misses > 0 ? double(leaves - leaves_hit) / misses : nan;
  s.mean_tris_miss = misses > 0 ? double(tris - tris_hit) / misses : nan;
  s.mean_inner = double(inner) / n;
  s.mean_leaves = double(leaves) / n;
  s.mean_tris = double(tris) / n;
  s.mean_cost = sum_m / n;
  // Two passes (deviations from the mean) rather than sums of squares, which cancel badly.
  double var_m = 0, var_leaves = 0;
  for (std::size_t i = 0; i < s.rays; ++i) {
    var_m += (m[i] - s.mean_cost) * (m[i] - s.mean_cost);
    const double dl = double(c.counts[i].leaves) - s.mean_leaves;
    var_leaves += dl * dl;
  }
  s.stddev_cost = std::sqrt(var_m / n);
  s.lcv = std::sqrt(var_leaves / n);
  std::sort(m.begin(), m.end());
  s.p50_cost = percentile(m, 0.50);
  s.p90_cost = percentile(m, 0.90);
  s.p99_cost = percentile(m, 0.99);
  return s;
}

namespace {

void add_timing(RayTypeStats& s, const TraceTiming& timed, const TraceCounts& counted) {
  const std::size_t bad = first_disagreement(timed, counted);
  if (bad != counted.t.size())
    throw std::logic_error(
        fmt::format("the timing kernel's hit of {} ray {} differs from the counting kernel's",
                    to_string(s.kind), bad));
  s.timed_repeats = timed.repeats;
  s.timed_threads = timed.threads;
  s.timed_ns_per_ray_1t = timed.ns_per_ray_1t;
  s.timed_ns_per_ray = timed.ns_per_ray;
}

// The timing kernel of a layout: binary trees only.
std::optional<FastTraverser> timing_kernel(const Bvh& bvh, const std::vector<Triangle>& triangles,
                                           int repeats) {
  if (repeats == 0) return std::nullopt;
  return std::optional<FastTraverser>(std::in_place, bvh, triangles);
}
std::optional<FastTraverser> timing_kernel(const WideBvh&, const std::vector<Triangle>&,
                                           int repeats) {
  if (repeats > 0)
    throw InputError(
        "the timing kernel traces binary trees only: time a wide tree's binary "
        "tree (without --width)");
  return std::nullopt;
}

template <typename Tree, typename Layout>
TraceReport measure_with(const Layout& layout, const std::vector<Triangle>& triangles,
                         const std::vector<RaySet>& sets, const TraceOptions& options) {
  ThreadLimit limit(options.threads);
  // Before any work and with or without Embree: a ray that cannot be traced is an error, never
  // a count of zero or Embree's assertion.
  for (const RaySet& set : sets) check_rays(set, fmt::format("the {} rays", to_string(set.kind)));
  const Tree tree(layout, triangles);
  std::optional<EmbreeReference> embree;
  if (options.check_embree) embree.emplace(triangles);
  const std::optional<FastTraverser> fast =
      timing_kernel(layout, triangles, options.timing_repeats);
  TraceReport report;
  for (const RaySet& set : sets) {
    report.counts.push_back(trace(tree, set));
    RayTypeStats s = ray_stats(set, report.counts.back(), options.cost);
    if (embree) {
      const EmbreeReference::Result ref = embree->trace(set);
      s.embree_agreement = agreement(set, report.counts.back(), ref);
      s.embree_agreement_strict = agreement(set, report.counts.back(), ref, true);
      s.embree_seconds = ref.seconds;
      s.embree_mrays_per_second =
          ref.seconds > 0 ? double(set.rays.size()) / ref.seconds * 1e-6 : 0;
    }
    if (fast) add_timing(s, time_trace(*fast, set, options.timing_repeats), report.counts.back());
    report.sets.push_back(s);
  }
  return report;
}

}  // namespace

TraceReport measure_traversal(const Bvh& bvh, const std::vector<Triangle>& triangles,
                              const std::vector<RaySet>& sets, const TraceOptions& options) {
  return measure_with<Traverser>(bvh, triangles, sets, options);
}

TraceReport measure_traversal(const WideBvh& wide, const std::vector<Triangle>& triangles,
                              const std::vector<RaySet>& sets, const TraceOptions& options) {
  return measure_with<WideTraverser>(wide, triangles, sets, options);
}

}  // namespace epobvh
