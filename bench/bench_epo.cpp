// Exact EPO time on Embree's trees of the shared scenes, with 1 and 2 threads side by side, and the
// EPO values beside the figures of REFERENCES.md. Prints a Markdown table (docs/benchmarks.md).
//
//   bench_epo [--scenes DIR] [--high] [--repeat N] [SCENE ...]
//
// SCENE names a file in DIR without ".ply.gz" (default: all five). --high also measures the
// EPO of the embree-high tree (value and time with 2 threads).

#include <fmt/format.h>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "epobvh/builder/build.h"
#include "epobvh/core/parallel.h"
#include "epobvh/core/scene_io.h"
#include "epobvh/metrics/epo.h"
#include "epobvh/metrics/sah.h"

namespace {

using namespace epobvh;

// REFERENCES.md: Embree MEDIUM and HIGH EPO, zero-area triangles kept.
const std::map<std::string, std::pair<double, double>> kReference = {
    {"bunny", {2.551, 2.546}},
    {"sibenik", {4.900, 2.289}},
    {"conference", {8.864, 3.400}},
    {"sponza_dabrovic", {9.454, 2.480}}};

// Best of `repeat` runs of the EPO of `bvh` under a thread limit, and the value.
std::pair<double, double> time_epo(const Bvh& bvh, const Scene& scene, int threads, int repeat) {
  ThreadLimit limit(threads);
  double best = 1e300, value = 0;
  for (int i = 0; i < repeat; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    value = epo(bvh, scene.triangles).epo;
    best = std::min(best,
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  return {best, value};
}

std::string reference(const std::string& name, bool high) {
  const auto it = kReference.find(name);
  if (it == kReference.end()) return "-";
  return fmt::format("{:.3f}", high ? it->second.second : it->second.first);
}

void run(const std::string& dir, const std::string& name, bool high, int repeat) {
  LoadOptions load;
  load.keep_degenerate = true;
  const Scene scene = load_scene(dir + "/" + name + ".ply.gz", load);
  BuildOptions options;
  const Bvh medium = build(scene.triangles, "embree-medium", options);
  const auto [t1, epo1] = time_epo(medium, scene, 1, repeat);
  const auto [t2, epo2] = time_epo(medium, scene, 2, repeat);
  if (std::memcmp(&epo1, &epo2, sizeof(double)) != 0)
    fmt::print(stderr, "bench_epo: {}: EPO differs between 1 and 2 threads\n", name);
  fmt::print("| {} | {} | {} | {:.4f} | {:.3f} | {} | {:.3f} | {:.3f} | {:.2f} |", name,
             scene.triangles.size(), medium.nodes.size(), sah(medium, options.cost), epo2,
             reference(name, false), t1, t2, t1 / t2);
  if (high) {
    const Bvh tree = build(scene.triangles, "embree-high", options);
    const auto [th, epoh] = time_epo(tree, scene, 2, 1);
    fmt::print(" {} | {:.3f} | {} | {:.3f} |", tree.refs.size(), epoh, reference(name, true), th);
  }
  fmt::print("\n");
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  const char* env = std::getenv("EPOBVH_SCENES");
  std::string dir = env ? env : "../shared/scenes";
  bool high = false;
  int repeat = 3;
  std::vector<std::string> scenes;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--scenes" && i + 1 < argc)
      dir = argv[++i];
    else if (a == "--high")
      high = true;
    else if (a == "--repeat" && i + 1 < argc)
      repeat = std::max(1, std::atoi(argv[++i]));
    else
      scenes.push_back(a);
  }
  if (scenes.empty())
    scenes = {"bunny", "sibenik", "conference", "sponza_dabrovic", "sanmiguel_partial"};
  fmt::print(
      "| scene | triangles | nodes | SAH | EPO | reference EPO | 1 thread (s) | "
      "2 threads (s) | speed-up |{}\n",
      high ? " HIGH refs | HIGH EPO | reference | HIGH 2 threads (s) |" : "");
  fmt::print("|---|---:|---:|---:|---:|---:|---:|---:|---:|{}\n",
             high ? "---:|---:|---:|---:|" : "");
  for (const std::string& s : scenes) {
    try {
      run(dir, s, high, s == "sanmiguel_partial" ? 1 : repeat);
    } catch (const std::exception& e) {
      fmt::print(stderr, "bench_epo: {}: {}\n", s, e.what());
      return 1;
    }
  }
  return 0;
}
