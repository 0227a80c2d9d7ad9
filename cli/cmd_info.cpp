#include <fmt/format.h>

#include "commands.h"
#include "common.h"
#include "epobvh/core/bvh_io.h"
#include "epobvh/metrics/sah.h"
#include "epobvh/metrics/wide_metrics.h"
#include "json.h"

namespace epobvh::cli {

void add_info_command(CLI::App& app) {
  struct Args {
    std::string path, json;
    BuildOptions options;  // only the costs: --ct, --ci
  };
  auto [cmd, args] = add_command<Args>(app, "info", "print the summary of a .bvh file");
  cmd->add_option("BVH", args->path, "a .bvh file")->required();
  add_build_options(*cmd, args->options, {"ct", "ci"});
  add_json_output(*cmd, args->json, "the summary (keys: docs/cli.md)");
  cmd->callback([args] {
    const BvhFile f = read_bvh(args->path);
    const CostConstants& cost = args->options.cost;
    const TreeStats st = tree_stats(f.bvh, cost);
    fmt::print("file         {}\n", args->path);
    fmt::print("built by     {}\n", f.builder);
    fmt::print("scene        {} triangles, fingerprint {:016x}\n", f.bvh.triangle_count,
               f.scene_fingerprint);
    // A wide file's `bvh` is its binary expansion: the wide counts and SAH are the tree's own.
    if (f.wide) {
      const WideTreeStats w = wide_tree_stats(*f.wide, cost);
      fmt::print("wide         BVH{}: {} nodes, {:.2f} children per node, {} leaves, SAH {:.4f}\n",
                 f.wide->width, w.nodes, w.mean_children, w.leaves, w.sah);
    }
    fmt::print("nodes        {} ({} inner, {} leaves)\n", st.nodes, st.inner, st.leaves);
    fmt::print("references   {} ({:.3f} per triangle)\n", st.refs,
               double(st.refs) / f.bvh.triangle_count);
    fmt::print("depth        max {}, mean leaf depth {:.2f}\n", st.max_depth, st.mean_leaf_depth);
    fmt::print("SAH          {:.4f} (c_t {}, c_i {})\n", st.sah, cost.c_t, cost.c_i);
    fmt::print("leaf sizes  ");
    for (std::size_t k = 1; k < st.leaf_sizes.size(); ++k)
      if (st.leaf_sizes[k]) fmt::print(" {}:{}", k, st.leaf_sizes[k]);
    fmt::print("\n");
    if (!args->json.empty())
      write_json(args->json,
                 {{"bvh_file", args->path},
                  {"description", f.builder},
                  {"scene_fingerprint", fmt::format("{:016x}", f.scene_fingerprint)},
                  {"triangles", f.bvh.triangle_count},
                  {"tree", to_json(st)},
                  {"wide", f.wide ? to_json(wide_tree_stats(*f.wide, cost), f.wide->width)
                                  : nlohmann::json()}});
  });
}

}  // namespace epobvh::cli
