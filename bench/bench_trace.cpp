// Throughput of the counting traversal kernel and of the timing kernel (fast_traversal.h) beside
// Embree's rtcIntersect1 on the same rays and threads, and the measured diffuse cost of Embree
// MEDIUM trees (to compare with the reference figures of ../shared/REFERENCES.md). Prints a
// Markdown table for docs/benchmarks.md.
//
//   bench_trace [--threads N] [--rays N] [--repeat R] [SCENE...]
//
// Without scenes: builtin:room and the shared scenes ($EPOBVH_SCENES or ../shared/scenes) except
// sanmiguel_partial (pass it by path).

#include <fmt/format.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench_cli.h"
#include "epobvh/builder/build.h"
#include "epobvh/core/huge_pages.h"
#include "epobvh/core/parallel.h"
#include "epobvh/core/scene_io.h"
#include "epobvh/metrics/embree_reference.h"
#include "epobvh/metrics/ray_stats.h"
#include "epobvh/metrics/sah.h"
#include "epobvh/metrics/timed_trace.h"

using namespace epobvh;

namespace {

struct Args {
  int threads = 0, repeat = 3;
  std::uint64_t rays = 1000000;
  std::vector<std::string> scenes;
};

Args parse(int argc, char** argv) {
  Args a;
  CLI::App app{
      "The counting and the timing traversal beside Embree's rtcIntersect1 "
      "(docs/benchmarks.md, docs/results.md)",
      "bench_trace"};
  bench::add_threads(app, a.threads);
  app.add_option("--rays", a.rays, "rays per scene")->check(CLI::PositiveNumber);
  app.add_option("--repeat", a.repeat, "runs; the best is reported")->check(CLI::PositiveNumber);
  app.add_option("scenes", a.scenes,
                 "scene files or builtin: specs (default: builtin:room and the shared scenes "
                 "but sanmiguel_partial)");
  bench::parse_or_exit(app, argc, argv);
  if (a.scenes.empty()) {
    a.scenes.push_back("builtin:room");
    // EPOBVH_SCENES, else the configured default: ../shared/scenes beside the repository.
    const char* env = std::getenv("EPOBVH_SCENES");
    const std::string dir =
        env ? env
            : (std::filesystem::path(__FILE__).parent_path().parent_path().parent_path() /
               "shared/scenes")
                  .string();
    for (const char* f : {"bunny", "sibenik", "conference", "sponza_dabrovic"}) {
      const std::string p = dir + "/" + f + ".ply.gz";
      if (std::filesystem::exists(p)) a.scenes.push_back(p);
    }
  }
  return a;
}

// The best of `repeat` runs: the least disturbed by the other processes on the machine.
template <typename F>
double best_seconds(int repeat, F&& run) {
  double best = 1e30;
  for (int r = 0; r < repeat; ++r) best = std::min(best, run());
  return best;
}

void bench_scene(const std::string& spec, const Args& a) {
  LoadOptions lo;
  lo.keep_degenerate = true;  // as the reference figures were measured
  const Scene scene = load_scene(spec, lo);
  const std::vector<Triangle>& tris = scene.triangles;
  BuildOptions bo;
  bo.threads = a.threads;
  const Bvh bvh = build(tris, "embree-medium", bo);
  ThreadLimit limit(a.threads);
  const Traverser tree(bvh, tris);
  const FastTraverser fast(bvh, tris);
  const EmbreeReference embree(tris);
  const std::string name = std::filesystem::path(spec).stem().stem().string();
  const std::string spec_rays =
      fmt::format("diffuse:{},primary:1000x{}", a.rays, std::max<std::uint64_t>(1, a.rays / 1000));
  const std::vector<RaySet> sets = generate_rays(tris, parse_ray_spec(spec_rays), RayOptions{});
  for (const RaySet& set : sets) {
    TraceCounts ours;
    EmbreeReference::Result ref;
    const double t_ours = best_seconds(a.repeat, [&] { return (ours = trace(tree, set)).seconds; });
    const double t_embree =
        best_seconds(a.repeat, [&] { return (ref = embree.trace(set)).seconds; });
    const double t_fast = best_seconds(a.repeat, [&] {
      const TraceTiming timed = time_trace(fast, set, 1);
      if (first_disagreement(timed, ours) != set.rays.size())
        throw std::logic_error("the timing kernel's hits differ from the counting kernel's");
      return timed.ns_per_ray * 1e-9 * double(set.rays.size());
    });
    const RayTypeStats s = ray_stats(set, ours, bo.cost);
    const double n = double(set.rays.size()) * 1e-6;
    std::printf(
        "| %s | %zu | %s | %.2f | %.2f | %.2f | %.3f | %.3f | %.2f | %.2f | %.3f | %.6f |\n",
        name.c_str(), tris.size(), to_string(set.kind), n / t_ours, n / t_fast, n / t_embree,
        t_embree / t_ours, t_embree / t_fast, sah(bvh, bo.cost), s.mean_cost, s.lcv,
        agreement(set, ours, ref));
    std::fflush(stdout);
  }
}

}  // namespace

int main(int argc, char** argv) {
  epobvh::use_huge_pages(argv);
  const Args a = parse(argc, argv);
  std::printf(
      "threads %d, %llu rays per type, best of %d; tree: embree-medium (c_t 1.2, c_i 1, "
      "max leaf 4); zero-area triangles kept\n\n",
      ThreadLimit(a.threads).threads(), static_cast<unsigned long long>(a.rays), a.repeat);
  std::printf(
      "| scene | triangles | rays | counting Mrays/s | timing Mrays/s | Embree Mrays/s | "
      "counting / Embree | timing / Embree | SAH | measured cost | LCV | agreement |\n"
      "|---|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const std::string& s : a.scenes) bench_scene(s, a);
}
