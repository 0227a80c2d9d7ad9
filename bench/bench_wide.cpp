// Binary trees against their SAH-optimal collapse into BVH4 and BVH8 (builder/collapse.h) on the
// same scenes and rays: SAH and exact EPO of each width (wide_metrics.h), the measured diffuse
// cost per ray of the counting traversal with its node visits and triangle tests, and the cost as
// a ratio to embree-high's tree of the same width. Prints a Markdown table for docs/results.md.
//
//   bench_wide [--threads N] [--rays N] [--wide-max-leaf N] [--config NAME]... [SCENE...]
//
// A config is as in bench_epo_builder (bench_config.h); embree-high is always measured, first.
// Default configs: sah, embree-high, epo:spatial_splits=true. Default scenes: builtin:room.

#include <fmt/format.h>

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "bench_cli.h"
#include "bench_config.h"
#include "epobvh/builder/build.h"
#include "epobvh/builder/collapse.h"
#include "epobvh/core/error.h"
#include "epobvh/core/huge_pages.h"
#include "epobvh/core/parallel.h"
#include "epobvh/core/scene_io.h"
#include "epobvh/metrics/epo.h"
#include "epobvh/metrics/ray_stats.h"
#include "epobvh/metrics/sah.h"
#include "epobvh/metrics/trace.h"
#include "epobvh/metrics/wide_metrics.h"

using namespace epobvh;

namespace {

struct Args {
  int threads = 0;
  std::uint64_t rays = 1000000;
  int wide_max_leaf = BuildOptions{}.wide_max_leaf;
  std::vector<std::string> configs, scenes;
};

Args parse(int argc, char** argv) {
  Args a;
  CLI::App app{"Binary trees against their collapse into BVH4 and BVH8 (docs/results.md)",
               "bench_wide"};
  bench::add_threads(app, a.threads);
  app.add_option("--rays", a.rays, "diffuse rays per scene")->check(CLI::PositiveNumber);
  app.add_option("--wide-max-leaf", a.wide_max_leaf, "the collapse's leaf limit")
      ->check(CLI::Range(1, 32));
  bench::add_repeated(app, "--config", a.configs,
                      "a builder, or BUILDER:KEY=VALUE,... (repeatable; default: sah, "
                      "embree-high, epo:spatial_splits=true)");
  app.add_option("scenes", a.scenes, "scene files or builtin: specs (default: builtin:room)");
  bench::parse_or_exit(app, argc, argv);
  if (a.configs.empty()) a.configs = {"sah", "epo:spatial_splits=true"};
  std::erase(a.configs, std::string("embree-high"));
  a.configs.insert(a.configs.begin(), "embree-high");
  if (a.scenes.empty()) a.scenes.push_back("builtin:room");
  return a;
}

struct Row {
  double sah = 0, epo = 0, cost = 0, inner = 0, tris = 0;
};

template <typename Tree, typename Layout>
void trace_into(const Layout& layout, const std::vector<Triangle>& tris, const RaySet& rays,
                const CostConstants& cost, Row& r) {
  const RayTypeStats s = ray_stats(rays, trace(Tree(layout, tris), rays), cost);
  r.cost = s.mean_cost;
  r.inner = s.mean_inner;
  r.tris = s.mean_tris;
}

Row measure(const Bvh& bvh, std::uint32_t width, const Args& a, const BuildOptions& o,
            const std::vector<Triangle>& tris, const RaySet& rays) {
  Row r;
  if (width == 2) {
    r.sah = sah(bvh, o.cost);
    r.epo = epo(bvh, tris, {o.cost, 0, 0}).epo;
    trace_into<Traverser>(bvh, tris, rays, o.cost, r);
    return r;
  }
  const WideBvh w = collapse(bvh, {width, std::uint32_t(a.wide_max_leaf), o.cost});
  r.sah = wide_sah(w, o.cost);
  r.epo = wide_epo(w, tris, o.cost).epo;
  trace_into<WideTraverser>(w, tris, rays, o.cost, r);
  return r;
}

void bench_scene(const std::string& spec, const Args& a) {
  LoadOptions lo;
  lo.keep_degenerate = true;
  const Scene scene = load_scene(spec, lo);
  const std::vector<Triangle>& tris = scene.triangles;
  const std::string name =
      spec.rfind("builtin:", 0) == 0 ? spec : std::filesystem::path(spec).stem().stem().string();
  ThreadLimit limit(a.threads);
  const RaySet rays =
      generate_rays(tris, parse_ray_spec(fmt::format("diffuse:{}", a.rays)), RayOptions{}).front();
  double high[9] = {};
  for (const std::string& config : a.configs) {
    BuildOptions o;
    o.threads = a.threads;
    const std::string builder = bench::configure(config, o);
    const Bvh bvh = build(tris, builder, o);
    for (std::uint32_t width : {2u, 4u, 8u}) {
      const Row r = measure(bvh, width, a, o, tris, rays);
      if (config == "embree-high") high[width] = r.cost;
      std::printf("| %s | %s | %u | %.2f | %.3f | %.2f | %.2f | %.2f | %.3f |\n", name.c_str(),
                  config.c_str(), width, r.sah, r.epo, r.inner, r.tris, r.cost,
                  r.cost / high[width]);
      std::fflush(stdout);
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  epobvh::use_huge_pages(argv);
  const Args a = parse(argc, argv);
  if (!bench::configs_valid(a.configs, "bench_wide")) return 2;
  std::printf(
      "threads %d, %llu diffuse rays; c_t 1.2, c_i 1, max leaf 4, wide max leaf %d; zero-area "
      "triangles kept\n\n",
      ThreadLimit(a.threads).threads(), static_cast<unsigned long long>(a.rays), a.wide_max_leaf);
  std::printf(
      "| scene | builder | width | SAH | EPO | nodes/ray | tris/ray | diffuse cost | diffuse / "
      "embree-high |\n|---|---|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const std::string& s : a.scenes) bench_scene(s, a);
}
