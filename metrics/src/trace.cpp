#include "epobvh/metrics/trace.h"

#include <chrono>
#include <cmath>

#include "epobvh/core/parallel.h"

namespace epobvh {

namespace {

template <typename Tree>
TraceCounts trace_with(const Tree& tree, const RaySet& rays) {
  const std::size_t n = rays.rays.size();
  TraceCounts out;
  out.counts.assign(n, RayCounts{});
  out.t.assign(n, 0.0f);
  out.triangle.assign(n, UINT32_MAX);
  const bool occlusion = any_hit(rays.kind);
  const auto start = std::chrono::steady_clock::now();
  parallel_chunks(n, 1024, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) {
      const Ray& r = rays.rays[i];
      const Hit h = occlusion ? tree.occluded(r, out.counts[i]) : tree.intersect(r, out.counts[i]);
      out.t[i] = h.t;
      out.triangle[i] = h.triangle;
    }
  });
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace

TraceCounts trace(const Traverser& tree, const RaySet& rays) { return trace_with(tree, rays); }
TraceCounts trace(const WideTraverser& tree, const RaySet& rays) { return trace_with(tree, rays); }

namespace {

template <typename Tree>
double oracle_with(const Tree& tree, const RaySet& rays, const TraceCounts& counts,
                   const CostConstants& cost) {
  const std::size_t n = rays.rays.size();
  const bool occlusion = any_hit(rays.kind);
  std::vector<double> m(n);
  parallel_chunks(n, 1024, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) {
      Ray r = rays.rays[i];
      if (std::isfinite(counts.t[i])) r.tmax = counts.t[i];
      RayCounts c;
      if (occlusion)
        tree.occluded(r, c);
      else
        tree.intersect(r, c);
      m[i] = c.cost(cost);
    }
  });
  double sum = 0;  // in ray order: the same bits for any thread count
  for (double x : m) sum += x;
  return n ? sum / double(n) : 0;
}

}  // namespace

double oracle_cost(const Traverser& tree, const RaySet& rays, const TraceCounts& counts,
                   const CostConstants& cost) {
  return oracle_with(tree, rays, counts, cost);
}
double oracle_cost(const WideTraverser& tree, const RaySet& rays, const TraceCounts& counts,
                   const CostConstants& cost) {
  return oracle_with(tree, rays, counts, cost);
}

std::vector<float> ray_costs(const TraceCounts& counts, const CostConstants& cost) {
  std::vector<float> m(counts.counts.size());
  for (std::size_t i = 0; i < m.size(); ++i) m[i] = float(counts.counts[i].cost(cost));
  return m;
}

}  // namespace epobvh
