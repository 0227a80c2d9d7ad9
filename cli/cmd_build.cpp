#include <fmt/format.h>

#include "commands.h"
#include "common.h"
#include "epobvh/core/bvh_io.h"
#include "epobvh/metrics/sah.h"
#include "epobvh/metrics/wide_metrics.h"
#include "json.h"

namespace epobvh::cli {

void add_build_command(CLI::App& app) {
  struct Args : TreeArgs {
    std::string spec, builder, out, json;
  };
  auto [cmd, args] = add_command<Args>(app, "build", "build a tree and write it as a .bvh file");
  add_scene_argument(*cmd, args->spec);
  add_builder_option(*cmd, args->builder)->required();
  output_path(
      *cmd, cmd->add_option("-o,--output", args->out, "the .bvh file to write (docs/bvh-format.md)")
                ->required());
  add_tree_options(*cmd, *args);
  add_json_output(*cmd, args->json, "the tree's summary (keys: docs/cli.md)");
  cmd->callback([args] {
    const Scene scene = load(args->spec, args->load);
    const Tree tree = get_tree(scene, args->builder, "", args->build);
    write_bvh(args->out, {tree.bvh, fingerprint(scene.triangles), tree.description, tree.wide});
    nlohmann::json summary;
    if (tree.wide) {
      const WideTreeStats st = wide_tree_stats(*tree.wide, args->build.cost);
      fmt::print("{}: BVH{}, {} nodes, {} leaves, {} references, SAH {:.4f}, built in {:.3f} s\n",
                 args->out, tree.wide->width, st.nodes, st.leaves, st.refs, st.sah,
                 tree.build_seconds);
      summary = to_json(st, tree.wide->width);
    } else {
      const TreeStats st = tree_stats(tree.bvh, args->build.cost);
      fmt::print("{}: {} nodes, {} leaves, {} references, SAH {:.4f}, built in {:.3f} s\n",
                 args->out, st.nodes, st.leaves, st.refs, st.sah, tree.build_seconds);
      summary = to_json(st);
    }
    if (!args->json.empty())
      write_json(args->json, {{"bvh_file", args->out},
                              {"description", tree.description},
                              {"builder", tree.builder},
                              {"options", to_json(*tree.options)},
                              {"build_seconds", tree.build_seconds},
                              {"tree", summary}});
  });
}

}  // namespace epobvh::cli
