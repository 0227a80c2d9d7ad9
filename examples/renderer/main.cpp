// An ambient-occlusion renderer on epobvh's trees: load a scene, build a tree with any builder,
// render from the scene's camera with our own traversal (traverse.h), write a PNG, print the
// rays per second.
//
//   renderer SCENE [--builder NAME] [--BUILD-OPTION VALUE | --BUILD-FLAG]...
//            [--camera TEXT | --camera-file FILE] [--width W] [--height H] [--spp N]
//            [--seed S] [--threads T] [--ao-distance F] -o OUT.png

#include <epobvh/builder/build.h>
#include <epobvh/builder/option_table.h>
#include <epobvh/core/scene_io.h>
#include <epobvh/metrics/camera.h>
#include <epobvh/metrics/rays.h>  // kMaxImageSide

#include <charconv>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "render.h"

namespace {

struct Args {
  std::string scene, builder = "sah", output;
  epobvh::BuildOptions build;
  epobvh::CameraChoice camera;
  renderer::Settings settings;
};

template <typename T = std::uint32_t>
T whole(std::string_view flag, const std::string& value) {
  T v = 0;
  const auto [end, ec] = std::from_chars(value.data(), value.data() + value.size(), v);
  if (ec != std::errc() || end != value.data() + value.size())
    throw std::runtime_error(std::string(flag) + " = " + value + ": must be an integer >= 0");
  return v;
}

float fraction(std::string_view flag, const std::string& value) {
  float v = 0;
  const auto [end, ec] = std::from_chars(value.data(), value.data() + value.size(), v);
  if (ec != std::errc() || end != value.data() + value.size() || !(v > 0 && v <= 1))
    throw std::runtime_error(std::string(flag) + " = " + value + ": must be a number in (0, 1]");
  return v;
}

// The renderer's own options; every other --KEY is one of epobvh's build options (option_table.h).
bool own_option(std::string_view flag, const std::string& value, Args& a) {
  if (flag == "--builder")
    a.builder = value;
  else if (flag == "-o")
    a.output = value;
  else if (flag == "--camera")
    a.camera.text = value;
  else if (flag == "--camera-file")
    a.camera.file = value;
  else if (flag == "--width")
    a.settings.width = whole(flag, value);
  else if (flag == "--height")
    a.settings.height = whole(flag, value);
  else if (flag == "--spp")
    a.settings.spp = whole(flag, value);
  else if (flag == "--seed")
    a.settings.seed = whole<std::uint64_t>(flag, value);
  else if (flag == "--threads")
    a.settings.threads = whole(flag, value);
  else if (flag == "--ao-distance")
    a.settings.ao_distance = fraction(flag, value);
  else
    return false;
  return true;
}

// "--spatial-splits" -> the table's row "spatial_splits", or nullptr.
const epobvh::BuildOption* build_option(std::string_view flag) {
  if (flag.substr(0, 2) != "--") return nullptr;
  std::string key(flag.substr(2));
  for (char& c : key)
    if (c == '-') c = '_';
  return epobvh::find_build_option(key);
}

constexpr const char* kUsage =
    "renderer SCENE [--builder NAME] [--BUILD-OPTION VALUE | --BUILD-FLAG]...\n"
    "         [--camera TEXT | --camera-file FILE] [--width W] [--height H] [--spp N]\n"
    "         [--seed S] [--threads T] [--ao-distance F] -o OUT.png\n"
    "Build options are epobvh's (epobvh build --help), e.g. --spatial-splits --alpha 0.3.\n";

Args parse_args(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string_view flag = argv[i];
    if (flag == "--help" || flag == "-h") {
      std::fputs(kUsage, stdout);
      std::exit(0);
    }
    if (flag.substr(0, 1) != "-") {
      a.scene = argv[i];
      continue;
    }
    const epobvh::BuildOption* row = build_option(flag);
    if (row && row->kind == epobvh::OptionKind::flag) {
      row->set(a.build, true);
      continue;
    }
    if (i + 1 >= argc) throw std::runtime_error(std::string(flag) + " needs a value");
    const std::string value = argv[++i];
    if (own_option(flag, value, a)) continue;
    if (!row) throw std::runtime_error("unknown option " + std::string(flag));
    row->set_text(a.build, value);
  }
  if (a.scene.empty() || a.output.empty()) throw std::runtime_error("give a SCENE and -o OUT.png");
  const auto side_ok = [](std::uint32_t n) { return n > 0 && n <= epobvh::kMaxImageSide; };
  if (!side_ok(a.settings.width) || !side_ok(a.settings.height) || !a.settings.spp)
    throw std::runtime_error("--width and --height must be in [1, 16384], --spp positive");
  a.build.threads = int(a.settings.threads);
  epobvh::check(a.build);
  return a;
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

int run(const Args& a) {
  const epobvh::Scene scene = epobvh::load_scene(a.scene);
  const auto build_start = std::chrono::steady_clock::now();
  const epobvh::Bvh bvh = epobvh::build(scene.triangles, a.builder, a.build);
  std::printf("%zu triangles; %s: %zu nodes in %.2f s\n", scene.triangles.size(),
              epobvh::describe(a.builder, a.build).c_str(), bvh.nodes.size(),
              seconds_since(build_start));

  // The explicit camera, else the scene file's sidecar SCENE.camera, else the outside view.
  const epobvh::Boxf bounds = epobvh::summarize(scene).bounds;
  const epobvh::Camera camera = epobvh::choose_camera(a.camera, a.scene, bounds);
  const auto frame = epobvh::frame(camera, a.settings.width, a.settings.height);
  renderer::RenderStats stats;
  const renderer::GrayImage image =
      renderer::render(renderer::Scene(bvh, scene.triangles), frame,
                       epobvh::length(bounds.extent()), a.settings, stats);
  if (!renderer::write_png(a.output.c_str(), image))
    throw std::runtime_error("cannot write " + a.output);
  std::printf(
      "%ux%u, %u spp: %llu rays in %.3f s, %.2f Mrays/s (%.2f per CPU second)\n", image.width,
      image.height, a.settings.spp, static_cast<unsigned long long>(stats.rays), stats.seconds,
      double(stats.rays) / stats.seconds * 1e-6, double(stats.rays) / stats.cpu_seconds * 1e-6);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(parse_args(argc, argv));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "renderer: %s\n", e.what());
    return 2;
  }
}
