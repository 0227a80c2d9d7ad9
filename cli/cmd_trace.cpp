#include <fmt/format.h>

#include "commands.h"
#include "common.h"
#include "epobvh/core/error.h"
#include "epobvh/core/parallel.h"
#include "epobvh/metrics/heatmap.h"
#include "json.h"
#include "rays_options.h"
#include "trace_print.h"

namespace epobvh::cli {

namespace {

struct Traced {
  Tree tree;
  TraceReport report;
};

Traced trace_tree(Tree tree, const Scene& scene, const std::vector<RaySet>& sets,
                  const TraceOptions& to) {
  Traced t{std::move(tree), {}};
  t.report = staged("tracing " + t.tree.description, [&] {
    return t.tree.wide ? measure_traversal(*t.tree.wide, scene.triangles, sets, to)
                       : measure_traversal(t.tree.bvh, scene.triangles, sets, to);
  });
  return t;
}

std::size_t primary_index(const std::vector<RaySet>& sets) {
  for (std::size_t i = 0; i < sets.size(); ++i)
    if (sets[i].kind == RayKind::primary) return i;
  throw InputError("--heatmap needs a primary ray set in --rays (e.g. primary:640x480)");
}

nlohmann::json tree_json(const Traced& t) {
  return {{"description", t.tree.description},
          {"build_seconds", t.tree.build_seconds},
          {"rays", to_json(t.report.sets)}};
}

}  // namespace

void add_trace_command(CLI::App& app) {
  struct Args : TreeArgs {
    std::string spec, builder, bvh, json, heatmap, compare, compare_builder;
    RayArgs rays;
  };
  auto [cmd, args] = add_command<Args>(
      app, "trace",
      "trace ray sets through a tree with the counting kernel, cross-check with Embree");
  add_tree_source(*cmd, args->spec, args->builder, args->bvh);
  add_json_output(*cmd, args->json, "the report (keys: docs/cli.md)");
  output_path(*cmd, cmd->add_option("--heatmap", args->heatmap,
                                    "write the primary rays' cost per pixel as a PNG"));
  input_path(*cmd, cmd->add_option("--compare", args->compare,
                                   "a second tree (.bvh) traced with the same rays, "
                                   "side by side in the heat map with one scale")
                       ->check(CLI::ExistingFile));
  cmd->add_option("--compare-builder", args->compare_builder,
                  "a second tree built now by this builder (instead of --compare)");
  builds_with(*cmd, [args = args.get()] {
    return args->compare_builder.empty() ? std::vector<std::string>{}
                                         : std::vector{args->compare_builder};
  });
  add_tree_options(*cmd, *args);
  add_ray_options(*cmd, args->rays);
  cmd->callback([args] {
    ThreadLimit threads(args->build.threads);
    if (!wants_rays(args->rays)) throw InputError("give the ray sets with --rays or --ray-file");
    if (!args->compare.empty() && !args->compare_builder.empty())
      throw InputError("give --compare or --compare-builder, not both");
    const Scene scene = load(args->spec, args->load);
    const auto sets = ray_sets(scene, args->rays, args->build.seed);
    const TraceOptions to{args->build.cost, args->build.threads, !args->rays.no_embree,
                          args->rays.timed};

    std::vector<Traced> traced;
    traced.push_back(
        trace_tree(get_tree(scene, args->builder, args->bvh, args->build), scene, sets, to));
    if (!args->compare.empty() || !args->compare_builder.empty())
      traced.push_back(trace_tree(
          get_tree(scene, args->compare_builder, args->compare, args->build), scene, sets, to));

    nlohmann::json trees = nlohmann::json::array();
    for (const Traced& t : traced) {
      fmt::print("{}\n", t.tree.description);
      print_ray_stats(t.report.sets);
      trees.push_back(tree_json(t));
    }
    if (!args->heatmap.empty()) {
      const std::size_t p = primary_index(sets);
      std::vector<HeatmapPanel> panels;
      for (const Traced& t : traced)
        panels.push_back(heatmap_panel(sets[p], t.report.counts[p], to.cost, t.tree.description));
      write_heatmap(args->heatmap, panels);
      fmt::print("heat map: {}\n", args->heatmap);
    }
    if (!args->json.empty())
      write_json(args->json, {{"scene", to_json(scene, summarize(scene))},
                              {"options", to_json(args->build)},
                              {"trees", trees}});
  });
}

}  // namespace epobvh::cli
