#pragma once
// Per-ray-type statistics of the measured traversal cost, and the one call that traces a tree
// with a list of ray sets and cross-checks it with Embree (what `epobvh trace` reports).

#include <string>
#include <vector>

#include "epobvh/core/bvh.h"
#include "epobvh/core/cost.h"
#include "epobvh/core/wide_bvh.h"
#include "epobvh/metrics/rays.h"
#include "epobvh/metrics/trace.h"

namespace epobvh {

struct RayTypeStats {
  RayKind kind = RayKind::diffuse;
  std::uint64_t rays = 0, hits = 0;
  // The measured cost per ray m = c_t * inner + c_i * tris: mean, population standard deviation
  // and nearest-rank percentiles.
  double mean_cost = 0, stddev_cost = 0, p50_cost = 0, p90_cost = 0, p99_cost = 0;
  double mean_inner = 0, mean_leaves = 0, mean_tris = 0;  // per ray
  // The same over the rays that hit and over those that miss (NaN for an empty group): misses
  // traverse to the end, hits stop early, and EPO acts on both differently.
  double mean_leaves_hit = 0, mean_leaves_miss = 0, mean_tris_hit = 0, mean_tris_miss = 0;
  // LCV, leaf count variability: the population standard deviation of the number of leaves a ray
  // visits, over the rays of the set (docs/traversal.md).
  double lcv = 0;
  // Fraction of rays on which our kernel and Embree agree (embree_reference.h); NaN if not checked.
  double embree_agreement = 0;
  double embree_agreement_strict = 0;              // the same without the float-resolution floor
  double trace_seconds = 0, mrays_per_second = 0;  // our counting kernel
  double embree_seconds = 0,
         embree_mrays_per_second = 0;  // rtcIntersect1/rtcOccluded1; 0 if not run
  // The timing kernel (timed_trace.h): medians of `timed_repeats` runs; 0 repeats: not timed.
  int timed_repeats = 0, timed_threads = 0;
  double timed_ns_per_ray_1t = 0, timed_ns_per_ray = 0;
};

// Statistics of one traced set (deterministic: the sums run in ray order).
RayTypeStats ray_stats(const RaySet& rays, const TraceCounts& counts, const CostConstants& cost);

struct TraceOptions {
  CostConstants cost;
  int threads = 0;  // 0: all cores; the counts are identical for every value
  bool check_embree = true;
  // Also time every set with the timing kernel, median of this many runs (0: not timed); its
  // hits must equal the counting kernel's.
  int timing_repeats = 0;
};

struct TraceReport {
  std::vector<RayTypeStats> sets;   // in the order of the ray sets
  std::vector<TraceCounts> counts;  // per set, per ray (e.g. for heat maps)
};

// Traces every set with the counting kernel and, if asked, with Embree on the same rays and with
// the timing kernel. Throws std::logic_error if the timing kernel's hits differ (a bug).
TraceReport measure_traversal(const Bvh& bvh, const std::vector<Triangle>& triangles,
                              const std::vector<RaySet>& sets, const TraceOptions& options);
// The same with the wide kernel (wide_traversal.h).
TraceReport measure_traversal(const WideBvh& wide, const std::vector<Triangle>& triangles,
                              const std::vector<RaySet>& sets, const TraceOptions& options);

}  // namespace epobvh
