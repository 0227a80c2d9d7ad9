#include <fmt/format.h>

#include "commands.h"
#include "common.h"
#include "epobvh/core/error.h"
#include "epobvh/core/parallel.h"
#include "epobvh/metrics/predictor.h"
#include "json.h"
#include "rays_options.h"
#include "trace_print.h"

namespace epobvh::cli {

namespace {

void print_report(const Scene& scene, const Tree& tree, const MetricsReport& r,
                  const CostConstants& cost) {
  const TreeStats& st = r.stats;
  fmt::print("scene        {} ({} triangles)\n", scene.name, scene.triangles.size());
  fmt::print("tree         {}\n", tree.description);
  fmt::print("nodes        {} ({} inner, {} leaves), {} references, max depth {}\n", st.nodes,
             st.inner, st.leaves, st.refs, st.max_depth);
  if (tree.build_seconds > 0) fmt::print("build time   {:.3f} s\n", tree.build_seconds);
  fmt::print("SAH          {:.4f}  (c_t {}, c_i {})\n", st.sah, cost.c_t, cost.c_i);
  fmt::print("EPO          {:.4f}  (inner nodes {:.4f}, leaves {:.4f}; {:.2f} s)\n", r.epo.epo,
             r.epo.inner, r.epo.leaves, r.epo_seconds);
  fmt::print("predictor    p({}) = (1 - alpha) SAH + alpha EPO = {:.4f}\n", r.alpha, r.predictor);
  if (r.epo.worst.empty()) return;
  fmt::print(
      "worst nodes  (node, depth, kind, C_n, overlapped area, contribution C_n area / A_P)\n");
  for (const EpoNode& n : r.epo.worst)
    fmt::print("  {:>9} {:>4} {:5} {:8.3f} {:12.6g} {:8.4f}\n", n.node, n.depth,
               n.leaf ? "leaf" : "inner", n.c_n, n.area, n.contribution);
}

// The wide tree's SAH, EPO and predictor (docs/metrics.md, "Wide trees"): the same report without
// the per-depth and worst-node detail, which is the binary kernel's.
nlohmann::json wide_report(const Scene& scene, const Tree& tree, const MetricsOptions& mo) {
  const WideBvh& w = *tree.wide;
  const WideTreeStats st = wide_tree_stats(w, mo.cost);
  const WideEpoResult e = staged("measuring the wide SAH and exact EPO",
                                 [&] { return wide_epo(w, scene.triangles, mo.cost); });
  const double p = predictor(st.sah, e.epo, mo.alpha);
  fmt::print("scene        {} ({} triangles)\n", scene.name, scene.triangles.size());
  fmt::print("tree         {}\n", tree.description);
  fmt::print(
      "nodes        BVH{}: {} nodes, {:.2f} children per node, {} leaves, {} references, "
      "max depth {}\n",
      w.width, st.nodes, st.mean_children, st.leaves, st.refs, st.max_depth);
  if (tree.build_seconds > 0) fmt::print("build time   {:.3f} s\n", tree.build_seconds);
  fmt::print("SAH          {:.4f}  (c_t {}, c_i {})\n", st.sah, mo.cost.c_t, mo.cost.c_i);
  fmt::print("EPO          {:.4f}  (inner nodes {:.4f}, leaves {:.4f})\n", e.epo, e.inner,
             e.leaves);
  fmt::print("predictor    p({}) = (1 - alpha) SAH + alpha EPO = {:.4f}\n", mo.alpha, p);
  nlohmann::json j = to_json(st, w.width);
  j["epo"] = to_json(e);
  j["alpha"] = mo.alpha;
  j["predictor"] = p;
  return j;
}

}  // namespace

void add_metrics_command(CLI::App& app) {
  struct Args : TreeArgs {
    std::string spec, builder, bvh, json, breakdown;
    std::optional<double> alpha;
    std::size_t worst = 10;
    RayArgs rays;
  };
  auto [cmd, args] = add_command<Args>(
      app, "metrics",
      "measure a tree: SAH, exact EPO, the predictor, counts and (with --rays) the "
      "measured traversal cost; build it now or read it with --bvh");
  add_tree_source(*cmd, args->spec, args->builder, args->bvh);
  add_json_output(*cmd, args->json, "the report (keys: docs/cli.md)");
  output_path(*cmd, cmd->add_option("--epo-breakdown", args->breakdown,
                                    "write every node's EPO contribution to this CSV file"));
  static const BuildOption worst{
      .key = "worst", .kind = OptionKind::integer, .range = {.min = 0, .max = 1e6}};
  add_checked_option(
      *cmd, worst, [args](const OptionValue& v) { args->worst = std::size_t(to_number(v)); },
      "how many of the worst EPO nodes to list")
      ->default_str("10");
  add_tree_options(*cmd, *args, &args->alpha);
  add_ray_options(*cmd, args->rays);
  cmd->callback([args] {
    ThreadLimit threads(args->build.threads);
    const bool trace_rays = wants_rays(args->rays);  // checks the ray options before any work
    if (args->alpha) args->build.alpha = *args->alpha;
    const Scene scene = load(args->spec, args->load);
    const Tree tree = get_tree(scene, args->builder, args->bvh, args->build);
    MetricsOptions mo;
    mo.cost = args->build.cost;
    mo.alpha = args->alpha.value_or(default_alpha);
    mo.worst = args->worst;
    if (tree.wide && !args->breakdown.empty())
      throw InputError(
          "--epo-breakdown lists binary nodes; it has no wide form (leave out --width)");
    nlohmann::json metrics;
    if (tree.wide) {
      metrics = wide_report(scene, tree, mo);
    } else {
      const MetricsReport r = staged("measuring SAH and exact EPO",
                                     [&] { return metrics_report(tree.bvh, scene.triangles, mo); });
      print_report(scene, tree, r, mo.cost);
      if (!args->breakdown.empty()) write_epo_breakdown(args->breakdown, tree.bvh, r.epo);
      metrics = to_json(r);
    }

    std::vector<RayTypeStats> measured;
    if (trace_rays) {
      const auto sets = ray_sets(scene, args->rays, args->build.seed);
      TraceOptions to{mo.cost, args->build.threads, !args->rays.no_embree, args->rays.timed};
      measured = staged("tracing", [&] {
        return (tree.wide ? measure_traversal(*tree.wide, scene.triangles, sets, to)
                          : measure_traversal(tree.bvh, scene.triangles, sets, to))
            .sets;
      });
      print_ray_stats(measured);
    }
    if (args->json.empty()) return;
    write_json(args->json, {{"scene", to_json(scene, summarize(scene))},
                            {"tree",
                             {{"description", tree.description},
                              {"builder", tree.builder},
                              {"bvh_file", args->bvh},
                              {"options", tree.options ? to_json(*tree.options) : nullptr},
                              {"build_seconds", tree.build_seconds}}},
                            {"metrics", metrics},
                            {"rays", to_json(measured)}});
  });
}

}  // namespace epobvh::cli
