#include "trace_print.h"

#include <fmt/format.h>

#include <cmath>

namespace epobvh::cli {

void print_ray_stats(const std::vector<RayTypeStats>& sets) {
  fmt::print(
      "| rays | count | m mean | m std | m p50 | m p90 | m p99 | inner | leaves | tris | LCV "
      "| Embree agreement | Mrays/s | Embree Mrays/s |\n");
  fmt::print("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const RayTypeStats& s : sets) {
    const std::string agree =
        std::isnan(s.embree_agreement) ? "-" : fmt::format("{:.6f}", s.embree_agreement);
    fmt::print(
        "| {} | {} | {:.3f} | {:.3f} | {:.2f} | {:.2f} | {:.2f} | {:.3f} | {:.3f} | {:.3f} | "
        "{:.3f} | {} | {:.2f} | {:.2f} |\n",
        to_string(s.kind), s.rays, s.mean_cost, s.stddev_cost, s.p50_cost, s.p90_cost, s.p99_cost,
        s.mean_inner, s.mean_leaves, s.mean_tris, s.lcv, agree, s.mrays_per_second,
        s.embree_mrays_per_second);
  }
  if (sets.empty() || sets.front().timed_repeats == 0) return;
  fmt::print("\ntiming kernel, median of {} runs:\n\n", sets.front().timed_repeats);
  fmt::print("| rays | ns/ray, 1 thread | ns/ray, {} threads |\n|---|---:|---:|\n",
             sets.front().timed_threads);
  for (const RayTypeStats& s : sets)
    fmt::print("| {} | {:.1f} | {:.1f} |\n", to_string(s.kind), s.timed_ns_per_ray_1t,
               s.timed_ns_per_ray);
}

}  // namespace epobvh::cli
