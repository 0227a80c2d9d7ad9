#include "epobvh/metrics/ray_stats.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "epobvh/core/parallel.h"
#include "epobvh/metrics/embree_reference.h"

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
  std::uint64_t inner = 0, leaves = 0, tris = 0;
  std::vector<double> m(s.rays);
  double sum_m = 0;
  for (std::size_t i = 0; i < s.rays; ++i) {
    const RayCounts& r = c.counts[i];
    inner += r.inner, leaves += r.leaves, tris += r.tris;
    s.hits += std::isfinite(c.t[i]);
    m[i] = r.cost(cost);
    sum_m += m[i];
  }
  const double n = double(s.rays);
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
