// Build time and SAH of our top-down builders against Embree's, through epobvh::build(), on the
// shared scenes, with the same options and threads, in one run. Prints a Markdown table with
// ratios to embree-medium (Embree's binned SAH), the baseline of docs/benchmarks.md.
//
//   bench_build [--runs N] [--threads T] [--scenes DIR] [--sanmiguel]
//
// Zero-area triangles are kept, as in the reference figures of ../shared/REFERENCES.md.

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "epobvh/builder/build.h"
#include "epobvh/core/error.h"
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
};

Args parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw epobvh::InputError(fmt::format("option {} needs a value", arg));
      return argv[++i];
    };
    if (arg == "--runs")
      a.runs = std::max(1, std::atoi(value().c_str()));
    else if (arg == "--threads")
      a.threads = std::atoi(value().c_str());
    else if (arg == "--scenes")
      a.scenes = value();
    else if (arg == "--sanmiguel")
      a.sanmiguel = true;
    else
      throw epobvh::InputError(fmt::format("unknown option {}", arg));
  }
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

double time_build(const std::vector<epobvh::Triangle>& t, const std::string& builder,
                  const epobvh::BuildOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  const epobvh::Bvh bvh = epobvh::build(t, builder, o);
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

// The runs of the builders are interleaved, so that a change in the machine's load during the
// benchmark hits every builder alike.
std::vector<Result> measure(const std::vector<epobvh::Triangle>& t,
                            const std::vector<std::string>& builders, const epobvh::BuildOptions& o,
                            int runs) {
  std::vector<Result> r(builders.size());
  // One untimed build each first: it pays for the thread pool and the first touch of the pages.
  for (std::size_t b = 0; b < builders.size(); ++b)
    r[b].sah = epobvh::sah(epobvh::build(t, builders[b], o), o.cost);
  for (int i = 0; i < runs; ++i)
    for (std::size_t b = 0; b < builders.size(); ++b)
      r[b].ms.push_back(time_build(t, builders[b], o));
  return r;
}

}  // namespace

int main(int argc, char** argv) try {
  const Args args = parse(argc, argv);
  std::vector<std::string> scenes = {"bunny", "sibenik", "conference", "sponza_dabrovic"};
  if (args.sanmiguel) scenes.push_back("sanmiguel_partial");
  const std::vector<std::string> builders = {"embree-medium", "sah", "sweep", "embree-high"};
  epobvh::BuildOptions o;
  o.threads = args.threads;
  fmt::print(
      "builders with max_leaf {}, min_leaf {}, bins {}, c_t {}, c_i {}, threads {}, "
      "median of {} runs; zero-area triangles kept\n\n",
      o.max_leaf, o.min_leaf, o.bins, o.cost.c_t, o.cost.c_i,
      args.threads == 0 ? std::string("all") : std::to_string(args.threads), args.runs);
  fmt::print(
      "| scene | triangles | builder | build ms | time / embree-medium | SAH | SAH / "
      "embree-medium |\n|---|---:|---|---:|---:|---:|---:|\n");
  for (const std::string& name : scenes) {
    const std::string path = args.scenes + "/" + name + ".ply.gz";
    if (!std::filesystem::exists(path)) {
      fmt::print(stderr, "skipping {}: {} not found\n", name, path);
      continue;
    }
    epobvh::LoadOptions load;
    load.keep_degenerate = true;
    const epobvh::Scene scene = epobvh::load_scene(path, load);
    const std::vector<Result> r = measure(scene.triangles, builders, o, args.runs);
    for (std::size_t b = 0; b < builders.size(); ++b) {
      fmt::print("| {} | {} | {} | {:.1f} | {:.2f} | {:.3f} | {:.4f} |\n", name,
                 scene.triangles.size(), builders[b], r[b].median_ms(),
                 r[b].median_ms() / r[0].median_ms(), r[b].sah, r[b].sah / r[0].sah);
    }
    std::fflush(stdout);
  }
  return 0;
} catch (const epobvh::InputError& e) {
  fmt::print(stderr, "bench_build: error: {}\n", e.what());
  return 2;
}
