// Build time and SAH of our top-down builders against Embree's, through epobvh::build(), on the
// shared scenes, with the same options and threads, in one run. Prints a Markdown table with
// time ratios to embree-medium (Embree's binned SAH, the baseline of docs/benchmarks.md), to `sah`
// and to embree-high, and the SAH ratio to embree-medium.
//
//   bench_build [--runs N] [--threads T] [--scenes DIR] [--sanmiguel] [--config C]...
//
// A config is a builder or BUILDER:KEY=VALUE,... (bench_config.h). Default configs: embree-medium,
// sah, sweep, sbvh, epo, epo:spatial_splits=true, embree-high.
//
// Zero-area triangles are kept, as in the reference figures of ../shared/REFERENCES.md.

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "bench_cli.h"
#include "bench_config.h"
#include "epobvh/builder/build.h"
#include "epobvh/core/error.h"
#include "epobvh/core/huge_pages.h"
#include "epobvh/core/scene_io.h"
#include "epobvh/metrics/sah.h"

namespace {

struct Args {
  int runs = 5;
  int threads = 0;
  // The shared scenes next to the repository (run from its root), or $EPOBVH_SCENES.
  std::string scenes =
      std::getenv("EPOBVH_SCENES") ? std::getenv("EPOBVH_SCENES") : "../shared/scenes";
  bool sanmiguel = false;
  std::vector<std::string> configs;
};

Args parse(int argc, char** argv) {
  Args a;
  CLI::App app{"Build time of our builders against Embree's, ratios in one run (docs/results.md)",
               "bench_build"};
  app.add_option("--runs", a.runs, "runs per builder, interleaved; the median is reported")
      ->check(CLI::PositiveNumber);
  epobvh::bench::add_threads(app, a.threads);
  app.add_option("--scenes", a.scenes, "the folder of the shared scenes");
  app.add_flag("--sanmiguel", a.sanmiguel, "also sanmiguel_partial");
  epobvh::bench::add_repeated(app, "--config", a.configs,
                              "a builder, or BUILDER:KEY=VALUE,... (repeatable; default: "
                              "embree-medium, sah, sweep, sbvh, epo, epo:spatial_splits=true, "
                              "embree-high)");
  epobvh::bench::parse_or_exit(app, argc, argv);
  if (a.configs.empty())
    a.configs = {"embree-medium",           "sah",        "sweep", "sbvh", "epo",
                 "epo:spatial_splits=true", "embree-high"};
  return a;
}

struct Result {
  std::vector<double> ms;
  double sah = 0;

  double median_ms() const {
    std::vector<double> v = ms;
    std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(v.size() / 2), v.end());
    return v[v.size() / 2];
  }
};

struct Config {
  std::string name, builder;
  epobvh::BuildOptions options;
};

double time_build(const std::vector<epobvh::Triangle>& t, const Config& c) {
  const auto start = std::chrono::steady_clock::now();
  const epobvh::Bvh bvh = epobvh::build(t, c.builder, c.options);
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

// The runs of the builders are interleaved, so that a change in the machine's load during the
// benchmark hits every builder alike.
std::vector<Result> measure(const std::vector<epobvh::Triangle>& t,
                            const std::vector<Config>& configs, int runs) {
  std::vector<Result> r(configs.size());
  // One untimed build each first: it pays for the thread pool and the first touch of the pages.
  for (std::size_t b = 0; b < configs.size(); ++b)
    r[b].sah = epobvh::sah(epobvh::build(t, configs[b].builder, configs[b].options),
                           configs[b].options.cost);
  for (int i = 0; i < runs; ++i)
    for (std::size_t b = 0; b < configs.size(); ++b) r[b].ms.push_back(time_build(t, configs[b]));
  return r;
}

// The result of the config named `name`, or of the first config.
const Result& of(const std::vector<Config>& c, const std::vector<Result>& r,
                 const std::string& name) {
  for (std::size_t i = 0; i < c.size(); ++i)
    if (c[i].name == name) return r[i];
  return r[0];
}

}  // namespace

int main(int argc, char** argv) try {
  epobvh::use_huge_pages(argv);
  const Args args = parse(argc, argv);
  std::vector<std::string> scenes = {"bunny", "sibenik", "conference", "sponza_dabrovic"};
  if (args.sanmiguel) scenes.push_back("sanmiguel_partial");
  std::vector<Config> configs;
  for (const std::string& c : args.configs) {
    Config cfg{c, "", {}};
    cfg.options.threads = args.threads;
    cfg.builder = epobvh::bench::configure(c, cfg.options);
    epobvh::check(cfg.options);
    configs.push_back(cfg);
  }
  const epobvh::BuildOptions& o = configs[0].options;
  fmt::print(
      "builders with max_leaf {}, min_leaf {}, bins {}, c_t {}, c_i {}, threads {}, "
      "median of {} runs; zero-area triangles kept\n\n",
      o.max_leaf, o.min_leaf, o.bins, o.cost.c_t, o.cost.c_i,
      args.threads == 0 ? std::string("all") : std::to_string(args.threads), args.runs);
  fmt::print(
      "| scene | triangles | builder | build ms | time / {0} | time / sah | time / embree-high | "
      "SAH | SAH / {0} |\n|---|---:|---|---:|---:|---:|---:|---:|---:|\n",
      configs[0].name);
  for (const std::string& name : scenes) {
    const std::string path = args.scenes + "/" + name + ".ply.gz";
    if (!std::filesystem::exists(path)) {
      fmt::print(stderr, "skipping {}: {} not found\n", name, path);
      continue;
    }
    epobvh::LoadOptions load;
    load.keep_degenerate = true;
    const epobvh::Scene scene = epobvh::load_scene(path, load);
    const std::vector<Result> r = measure(scene.triangles, configs, args.runs);
    const double sah_ms = of(configs, r, "sah").median_ms();
    const double high_ms = of(configs, r, "embree-high").median_ms();
    for (std::size_t b = 0; b < configs.size(); ++b) {
      const double ms = r[b].median_ms();
      fmt::print("| {} | {} | {} | {:.1f} | {:.2f} | {:.2f} | {:.2f} | {:.3f} | {:.4f} |\n", name,
                 scene.triangles.size(), configs[b].name, ms, ms / r[0].median_ms(), ms / sah_ms,
                 ms / high_ms, r[b].sah, r[b].sah / r[0].sah);
    }
    std::fflush(stdout);
  }
  return 0;
} catch (const epobvh::InputError& e) {
  fmt::print(stderr, "bench_build: error: {}\n", e.what());
  return 2;
}
