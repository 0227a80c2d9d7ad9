// The `epo` builder beside the baselines on the same scenes and rays: SAH, exact EPO (and the
// builder's own estimate of it), references per triangle, build time, and the measured cost per
// diffuse and primary ray of the counting traversal (and ao ray with --ao), with the diffuse cost
// as a ratio to embree-high. Prints a Markdown table for docs/results.md.
//
//   bench_epo_builder [--threads N] [--rays N] [--ao] [--config NAME]... [SCENE...]
//
// A config is a builder name, or NAME:KEY=VALUE,... with the keys and values of the option table
// (option_table.h, docs/cli.md), e.g. epo:alpha=0.25,spatial_splits=true,presplit_budget=0.1.
// Default configs: sah, sweep, embree-medium, embree-high and epo at alpha 0.25, 0.5, 0.75.
// Default scenes: builtin:room.

#include <fmt/format.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "bench_cli.h"
#include "bench_config.h"
#include "epobvh/builder/build.h"
#include "epobvh/builder/epo_builder.h"
#include "epobvh/builder/option_table.h"
#include "epobvh/builder/sah_builders.h"
#include "epobvh/core/error.h"
#include "epobvh/core/huge_pages.h"
#include "epobvh/core/parallel.h"
#include "epobvh/core/scene_io.h"
#include "epobvh/metrics/epo.h"
#include "epobvh/metrics/ray_stats.h"
#include "epobvh/metrics/sah.h"
#include "epobvh/metrics/trace.h"

using namespace epobvh;

namespace {

struct Args {
  int threads = 0;
  std::uint64_t rays = 1000000;
  bool ao = false;
  std::vector<std::string> configs, scenes;
};

Args parse(int argc, char** argv) {
  Args a;
  CLI::App app{"The epo builder beside the baselines on the same scenes and rays (docs/results.md)",
               "bench_epo_builder"};
  bench::add_threads(app, a.threads);
  app.add_option("--rays", a.rays, "diffuse and primary rays per scene")
      ->check(CLI::PositiveNumber);
  app.add_flag("--ao", a.ao,
               "also as many ao rays (any-hit, a tenth of the scene diagonal long) and their "
               "cost");
  bench::add_repeated(app, "--config", a.configs,
                      "a builder, or BUILDER:KEY=VALUE,... with the option table's keys "
                      "(repeatable; default: sah, sweep, embree-medium, embree-high, epo at "
                      "alpha 0.25, 0.5, 0.75)");
  app.add_option("scenes", a.scenes, "scene files or builtin: specs (default: builtin:room)");
  bench::parse_or_exit(app, argc, argv);
  if (a.configs.empty())
    a.configs = {"sah",           "sweep",         "embree-medium", "embree-high", "epo:alpha=0.25",
                 "epo:alpha=0.5", "epo:alpha=0.75"};
  if (a.scenes.empty()) a.scenes.push_back("builtin:room");
  return a;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void bench_scene(const std::string& spec, const Args& a) {
  LoadOptions lo;
  lo.keep_degenerate = true;
  const Scene scene = load_scene(spec, lo);
  const std::vector<Triangle>& tris = scene.triangles;
  const std::string name =
      spec.rfind("builtin:", 0) == 0 ? spec : std::filesystem::path(spec).stem().stem().string();
  ThreadLimit limit(a.threads);
  std::string ray_spec =
      fmt::format("diffuse:{},primary:1000x{}", a.rays, std::max<std::uint64_t>(1, a.rays / 1000));
  if (a.ao) ray_spec += fmt::format(",ao:{}", a.rays);
  const std::vector<RaySet> sets = generate_rays(tris, parse_ray_spec(ray_spec), RayOptions{});
  double high_diffuse = 0;
  for (const std::string& config : a.configs) {
    BuildOptions o;
    o.threads = a.threads;
    const std::string builder = bench::configure(config, o);
    EpoBuildStats stats;
    SpatialBuildStats spatial;
    const auto t0 = std::chrono::steady_clock::now();
    // The builders' own functions give their statistics; refine() adds what build() would.
    const Bvh recursion = builder == "epo"    ? build_epo(tris, o, stats)
                          : builder == "sbvh" ? build_sbvh(tris, o, &spatial)
                                              : Bvh{};
    const Bvh bvh =
        recursion.nodes.empty() ? build(tris, builder, o) : refine(recursion, tris, builder, o);
    const double build_s = seconds_since(t0);
    if (builder == "epo") spatial = {stats.builds, stats.spatial_price};
    const EpoResult e = epo(bvh, tris);
    const Traverser tree(bvh, tris);
    double cost[3] = {0, 0, 0};
    for (std::size_t i = 0; i < sets.size(); ++i)
      cost[i] = ray_stats(sets[i], trace(tree, sets[i]), o.cost).mean_cost;
    if (config == "embree-high") high_diffuse = cost[0];
    // The estimate is of the recursion's tree: shown where that is the tree measured.
    const std::string estimate = builder == "epo" && bvh == recursion
                                     ? fmt::format("{:.3f}", stats.estimated_epo)
                                     : std::string("-");
    const std::string ratio =
        high_diffuse > 0 ? fmt::format("{:.3f}", cost[0] / high_diffuse) : std::string("-");
    const std::string builds = spatial.builds > 1 ? fmt::format(" ({} builds, price {:.3g})",
                                                                spatial.builds, spatial.price)
                                                  : std::string();
    const std::string ao = a.ao ? fmt::format(" {:.2f} |", cost[2]) : std::string();
    std::printf("| %s | %s | %.2f | %.3f | %s | %.3f%s | %.2f | %.2f | %.2f |%s %s |\n",
                name.c_str(), config.c_str(), sah(bvh, o.cost), e.epo, estimate.c_str(),
                double(bvh.refs.size()) / double(tris.size()), builds.c_str(), build_s, cost[0],
                cost[1], ao.c_str(), ratio.c_str());
    std::fflush(stdout);
  }
}

}  // namespace

int main(int argc, char** argv) {
  epobvh::use_huge_pages(argv);
  const Args a = parse(argc, argv);
  if (!bench::configs_valid(a.configs, "bench_epo_builder")) return 2;
  std::printf(
      "threads %d, %llu diffuse and %llu primary rays; c_t 1.2, c_i 1, max leaf 4, 32 bins; "
      "zero-area triangles kept\n\n",
      ThreadLimit(a.threads).threads(), static_cast<unsigned long long>(a.rays),
      static_cast<unsigned long long>(1000 * std::max<std::uint64_t>(1, a.rays / 1000)));
  std::printf(
      "| scene | builder | SAH | EPO | EPO est. | refs/tri | build s | diffuse cost | primary "
      "cost |%s diffuse / embree-high |\n|---|---|---:|---:|---:|---:|---:|---:|---:|%s---:|\n",
      a.ao ? " ao cost |" : "", a.ao ? "---:|" : "");
  for (const std::string& s : a.scenes) bench_scene(s, a);
}
