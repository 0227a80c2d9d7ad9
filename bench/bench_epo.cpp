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
#include <ctime>
#include <map>
#include <string>
#include <vector>

#include "bench_cli.h"
#include "epobvh/builder/build.h"
#include "epobvh/core/huge_pages.h"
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

double cpu_seconds() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

struct Timing {
  double wall = 1e300, cpu = 1e300;  // best of the runs; cpu: all threads of the process
  double epo = 0;
};

// The EPO of `bvh` under a thread limit, best of `repeat` runs. The CPU time matters on a shared
// machine, where other processes stretch the wall time.
Timing time_epo(const Bvh& bvh, const Scene& scene, int threads, int repeat) {
  ThreadLimit limit(threads);
  Timing t;
  for (int i = 0; i < repeat; ++i) {
    const auto w0 = std::chrono::steady_clock::now();
    const double c0 = cpu_seconds();
    t.epo = epo(bvh, scene.triangles).epo;
    t.cpu = std::min(t.cpu, cpu_seconds() - c0);
    t.wall = std::min(t.wall,
                      std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count());
  }
  return t;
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
  const Timing one = time_epo(medium, scene, 1, repeat);
  const Timing two = time_epo(medium, scene, 2, repeat);
  if (std::memcmp(&one.epo, &two.epo, sizeof(double)) != 0)
    fmt::print(stderr, "bench_epo: {}: EPO differs between 1 and 2 threads\n", name);
  fmt::print("| {} | {} | {} | {:.4f} | {:.3f} | {} | {:.3f} ({:.3f}) | {:.3f} ({:.3f}) | {:.2f} |",
             name, scene.triangles.size(), medium.nodes.size(), sah(medium, options.cost), two.epo,
             reference(name, false), one.wall, one.cpu, two.wall, two.cpu, one.wall / two.wall);
  if (high) {
    const Bvh tree = build(scene.triangles, "embree-high", options);
    const Timing h = time_epo(tree, scene, 2, 1);
    fmt::print(" {} | {:.3f} | {} | {:.3f} |", tree.refs.size(), h.epo, reference(name, true),
               h.wall);
  }
  fmt::print("\n");
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  epobvh::use_huge_pages(argv);
  const char* env = std::getenv("EPOBVH_SCENES");
  std::string dir = env ? env : "../shared/scenes";
  bool high = false;
  int repeat = 3;
  std::vector<std::string> scenes;
  CLI::App app{"Exact EPO: values and time, 1 and 2 threads (docs/benchmarks.md)", "bench_epo"};
  app.add_option("--scenes", dir, "the folder of the shared scenes");
  app.add_flag("--high", high, "also the EPO of Embree HIGH trees");
  app.add_option("--repeat", repeat, "runs; the best is reported")->check(CLI::PositiveNumber);
  app.add_option("scenes", scenes,
                 "shared scene names (default: bunny sibenik conference sponza_dabrovic "
                 "sanmiguel_partial)");
  epobvh::bench::parse_or_exit(app, argc, argv);
  if (scenes.empty())
    scenes = {"bunny", "sibenik", "conference", "sponza_dabrovic", "sanmiguel_partial"};
  fmt::print(
      "| scene | triangles | nodes | SAH | EPO | reference EPO | 1 thread: wall (CPU) s | "
      "2 threads: wall (CPU) s | speed-up |{}\n",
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
