#pragma once
// Timing a ray set through the timing kernel (fast_traversal.h): the trace time per ray, on one
// thread and on every thread the caller allows, as the median of repeated runs after one run
// that warms the caches. Times differ from run to run; the hits are the same bits every time.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "epobvh/metrics/fast_traversal.h"
#include "epobvh/metrics/rays.h"
#include "epobvh/metrics/trace.h"

namespace epobvh {

struct TraceTiming {
  std::vector<float> t;                 // per ray, as TraceCounts::t
  std::vector<std::uint32_t> triangle;  // per ray, as TraceCounts::triangle
  int repeats = 0;
  int threads = 0;           // of the parallel runs
  double ns_per_ray_1t = 0;  // median over the repeats, one thread
  double ns_per_ray = 0;     // median over the repeats, `threads` threads
};

// Closest-hit for primary and diffuse sets, any-hit for ao, like trace(). `repeats` >= 1.
TraceTiming time_trace(const FastTraverser& tree, const RaySet& rays, int repeats);

// The first ray whose hit (distance and triangle) differs between the two kernels, or
// rays.size() when they agree on every ray: the check that both trace the same tree.
std::size_t first_disagreement(const TraceTiming& timed, const TraceCounts& counted);

}  // namespace epobvh
