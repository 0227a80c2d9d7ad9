#include <fmt/format.h>

#include "commands.h"
#include "common.h"
#include "epobvh/core/parallel.h"
#include "json.h"

namespace epobvh::cli {

void add_metrics_command(CLI::App& app) {
  struct Args {
    std::string spec, builder, bvh, json;
    BuildOptions build;
    LoadOptions load;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "metrics", "measure a tree: SAH, counts and depth (build it now or read it with --bvh)");
  cmd->add_option("SCENE", args->spec, "a scene file or builtin:KIND?tris=N&seed=S")->required();
  add_builder_option(*cmd, args->builder);
  cmd->add_option("--bvh", args->bvh, "a .bvh file built for SCENE")->check(CLI::ExistingFile);
  cmd->add_option("--json", args->json, "also write the report as JSON (keys: docs/cli.md)");
  add_build_options(*cmd, args->build);
  add_load_options(*cmd, args->load);
  cmd->callback([args] {
    ThreadLimit threads(args->build.threads);
    const Scene scene = load(args->spec, args->load);
    const SceneSummary summary = summarize(scene);
    const Tree tree = get_tree(scene, args->builder, args->bvh, args->build);
    const TreeStats st = tree_stats(tree.bvh, args->build.cost);

    fmt::print("scene        {} ({} triangles)\n", scene.name, summary.triangles);
    fmt::print("tree         {}\n", tree.description);
    fmt::print("nodes        {} ({} inner, {} leaves), {} references, max depth {}\n", st.nodes,
               st.inner, st.leaves, st.refs, st.max_depth);
    fmt::print("SAH          {:.4f}  (c_t {}, c_i {})\n", st.sah, args->build.cost.c_t,
               args->build.cost.c_i);
    if (tree.build_seconds > 0) fmt::print("build time   {:.3f} s\n", tree.build_seconds);

    if (args->json.empty()) return;
    write_json(args->json, {{"scene", to_json(scene, summary)},
                            {"tree", {{"description", tree.description},
                                      {"builder", args->builder},
                                      {"bvh_file", args->bvh},
                                      {"options", to_json(args->build)},
                                      {"build_seconds", tree.build_seconds}}},
                            {"metrics", to_json(st)}});
  });
}

}  // namespace epobvh::cli
