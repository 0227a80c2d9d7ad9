#include "epobvh/metrics/timed_trace.h"

#include <tbb/task_arena.h>

#include <algorithm>
#include <bit>
#include <cassert>
#include <chrono>

#include "epobvh/core/parallel.h"

namespace epobvh {

namespace {

void trace_range(const FastTraverser& tree, const RaySet& rays, bool any, std::size_t b,
                 std::size_t e, TraceTiming& out) {
  for (std::size_t i = b; i < e; ++i) {
    const Ray& r = rays.rays[i];
    const Hit h = any ? tree.occluded(r) : tree.intersect(r);
    out.t[i] = h.t;
    out.triangle[i] = h.triangle;
  }
}

template <typename F>
double seconds_of(F&& f) {
  const auto start = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

TraceTiming time_trace(const FastTraverser& tree, const RaySet& rays, int repeats) {
  assert(repeats >= 1);
  const std::size_t n = rays.rays.size();
  const bool any = any_hit(rays.kind);
  TraceTiming out;
  out.t.assign(n, 0.0f);
  out.triangle.assign(n, UINT32_MAX);
  out.repeats = repeats;
  out.threads = tbb::this_task_arena::max_concurrency();
  const auto serial = [&] { trace_range(tree, rays, any, 0, n, out); };
  const auto parallel = [&] {
    parallel_chunks(n, 1024,
                    [&](std::size_t b, std::size_t e) { trace_range(tree, rays, any, b, e, out); });
  };
  serial();  // warms the caches
  std::vector<double> one, all;
  for (int r = 0; r < repeats; ++r) one.push_back(seconds_of(serial));
  for (int r = 0; r < repeats; ++r) all.push_back(seconds_of(parallel));
  const double per_ray = n ? 1e9 / double(n) : 0;
  out.ns_per_ray_1t = median(one) * per_ray;
  out.ns_per_ray = median(all) * per_ray;
  return out;
}

std::size_t first_disagreement(const TraceTiming& timed, const TraceCounts& counted) {
  const std::size_t n = std::min(timed.t.size(), counted.t.size());
  for (std::size_t i = 0; i < n; ++i)
    if (std::bit_cast<std::uint32_t>(timed.t[i]) != std::bit_cast<std::uint32_t>(counted.t[i]) ||
        timed.triangle[i] != counted.triangle[i])
      return i;
  return n;
}

}  // namespace epobvh
