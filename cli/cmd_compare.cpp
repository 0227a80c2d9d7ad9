#include <fmt/format.h>

#include "commands.h"
#include "common.h"
#include "epobvh/builder/build.h"
#include "epobvh/core/error.h"
#include "epobvh/core/parallel.h"
#include "json.h"

namespace epobvh::cli {

namespace {

std::vector<std::string> all_builders() {
  std::vector<std::string> v;
  for (const BuilderInfo& b : builders()) v.push_back(b.name);
  return v;
}

}  // namespace

void add_compare_command(CLI::App& app) {
  struct Args : TreeArgs {
    std::vector<std::string> scenes, builders = all_builders();
    std::string json;
  };
  auto [cmd, args] = add_command<Args>(
      app, "compare",
      "build every builder's tree on every scene and print a table of their metrics");
  cmd->add_option("SCENES", args->scenes, "scene files or builtin:KIND?tris=N&seed=S")->required();
  cmd->add_option("--builders", args->builders, "builders to compare (default: all)")
      ->delimiter(',')
      ->check(CLI::IsMember(builder_names()));
  builds_with(*cmd, [args = args.get()] { return args->builders; });
  add_json_output(*cmd, args->json, "the rows");
  add_tree_options(*cmd, *args);
  cmd->callback([args] {
    ThreadLimit threads(args->build.threads);
    nlohmann::json rows = nlohmann::json::array();
    MetricsOptions mo;
    mo.cost = args->build.cost;
    fmt::print(
        "| scene | triangles | builder | SAH | EPO | p({}) | nodes | leaves | references | "
        "build s |\n|---|---:|---|---:|---:|---:|---:|---:|---:|---:|\n",
        mo.alpha);
    if (args->build.width > 2)
      throw InputError("compare measures binary trees; measure a wide one with metrics --width");
    for (const std::string& spec : args->scenes) {
      const Scene scene = load(spec, args->load);
      for (const std::string& b : args->builders) {
        const Tree tree = get_tree(scene, b, "", args->build);
        const MetricsReport r = metrics_report(tree.bvh, scene.triangles, mo);
        const TreeStats& st = r.stats;
        fmt::print("| {} | {} | {} | {:.3f} | {:.3f} | {:.3f} | {} | {} | {} | {:.3f} |\n", spec,
                   scene.triangles.size(), b, st.sah, r.epo.epo, r.predictor, st.nodes, st.leaves,
                   st.refs, tree.build_seconds);
        std::fflush(stdout);
        rows.push_back({{"scene", spec},
                        {"triangles", scene.triangles.size()},
                        {"builder", b},
                        {"build_seconds", tree.build_seconds},
                        {"metrics", to_json(r)}});
      }
    }
    if (!args->json.empty())
      write_json(args->json, {{"options", to_json(args->build)}, {"rows", rows}});
  });
}

}  // namespace epobvh::cli
