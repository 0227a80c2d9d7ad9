#include <fmt/format.h>

#include "commands.h"
#include "common.h"
#include "epobvh/core/scene_io.h"
#include "json.h"

namespace epobvh::cli {

void add_scene_command(CLI::App& app) {
  struct Args {
    std::string spec, json, out;
    LoadOptions load;
  };
  auto [cmd, args] = add_command<Args>(app, "scene", "load a scene and print its summary");
  add_scene_argument(*cmd, args->spec);
  add_load_options(*cmd, args->load);
  add_json_output(*cmd, args->json, "the summary (keys: docs/cli.md)");
  output_path(*cmd, cmd->add_option("-o,--output", args->out,
                                    "also write the scene's triangles as .ply or .obj, for other "
                                    "tools (docs/formats.md)"));
  cmd->callback([args] {
    const Scene s = load(args->spec, args->load);
    const SceneSummary sum = summarize(s);
    fmt::print("scene        {}\n", s.name);
    fmt::print("triangles    {} (read {}, dropped {}: {} zero-area, {} non-finite)\n",
               sum.triangles, s.report.triangles_read, s.report.dropped, s.report.zero_area,
               s.report.non_finite);
    fmt::print("zero-area    {} kept\n", sum.zero_area);
    fmt::print("bounds       ({}, {}, {}) - ({}, {}, {})\n", sum.bounds.lo.x, sum.bounds.lo.y,
               sum.bounds.lo.z, sum.bounds.hi.x, sum.bounds.hi.y, sum.bounds.hi.z);
    fmt::print("surface area {:.6g}\n", sum.surface_area);
    if (!args->json.empty()) write_json(args->json, {{"scene", to_json(s, sum)}});
    if (!args->out.empty()) {
      write_scene(args->out, s.triangles);
      fmt::print("written      {}\n", args->out);
    }
  });
}

}  // namespace epobvh::cli
