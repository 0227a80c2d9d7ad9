#pragma once
// Tracing a whole ray set with the counting kernel, in parallel: every ray's counts and hit land
// in its own slot, so the result is the same for any thread count.

#include <vector>

#include "epobvh/metrics/rays.h"
#include "epobvh/metrics/traversal.h"
#include "epobvh/metrics/wide_traversal.h"

namespace epobvh {

struct TraceCounts {
  std::vector<RayCounts> counts;  // per ray
  // Per ray: the hit distance (closest-hit kinds) or the distance of the hit that stopped the
  // any-hit traversal (ao); +inf for a miss.
  std::vector<float> t;
  std::vector<std::uint32_t> triangle;  // per ray: the hit triangle, UINT32_MAX for a miss
  double seconds = 0;                   // wall time of the traversal alone
};

// Closest-hit for primary and diffuse sets, any-hit for ao. Uses the threads the caller allows
// (ThreadLimit).
TraceCounts trace(const Traverser& tree, const RaySet& rays);
TraceCounts trace(const WideTraverser& tree, const RaySet& rays);

// The mean measured cost of the rays had each known its hit distance from the start: every ray
// traced again with tmax = the distance it stopped at (misses unchanged). What is left is the
// cost of the segment to the hit, which no traversal order avoids; the rest of m is paid for
// visiting nodes beyond the hit before finding it, the order-dependent part EPO is about.
double oracle_cost(const Traverser& tree, const RaySet& rays, const TraceCounts& counts,
                   const CostConstants& cost);
double oracle_cost(const WideTraverser& tree, const RaySet& rays, const TraceCounts& counts,
                   const CostConstants& cost);

// Per-ray measured cost m = c_t * inner + c_i * tris, e.g. for a heat map.
std::vector<float> ray_costs(const TraceCounts& counts, const CostConstants& cost);

}  // namespace epobvh
