#include "common.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "epobvh/builder/build.h"
#include "epobvh/core/bvh_io.h"
#include "epobvh/core/error.h"
#include "epobvh/core/validate.h"

namespace epobvh::cli {

void add_build_options(CLI::App& cmd, BuildOptions& o, std::optional<double>* alpha) {
  cmd.add_option("--max-leaf", o.max_leaf, "largest leaf (references)")->capture_default_str();
  cmd.add_option("--min-leaf", o.min_leaf, "nodes this small become leaves")->capture_default_str();
  cmd.add_option("--bins", o.bins, "bins per axis of the binned builders")->capture_default_str();
  cmd.add_option("--ct", o.cost.c_t, "c_t: cost of an inner-node visit")->capture_default_str();
  cmd.add_option("--ci", o.cost.c_i, "c_i: cost of a triangle test")->capture_default_str();
  if (alpha)
    cmd.add_option("--alpha", *alpha,
                   "EPO weight of the epo builder's split cost and of the predictor (default: "
                   "each its own, docs/cli.md)");
  else
    cmd.add_option("--alpha", o.alpha, "EPO weight of the epo builder's split cost")
        ->capture_default_str();
  cmd.add_flag("--spatial-splits", o.spatial_splits, "epo: EPO-aware spatial splits (SBVH)");
  cmd.add_option("--spatial-price", o.spatial_price,
                 "sbvh, epo: what an added reference must save, in units of c_i A(root) / N")
      ->capture_default_str();
  cmd.add_option("--spatial-overlap", o.spatial_overlap_threshold,
                 "epo: try spatial splits where the children overlap more than this fraction of "
                 "A(root)")
      ->capture_default_str();
  cmd.add_option("--max-refs", o.max_refs,
                 "epo: with spatial splits, at most this many references per triangle (0: no cap)")
      ->capture_default_str();
  cmd.add_option("--presplit", o.presplit_budget,
                 "epo: pre-split triangles up to this many extra references (fraction of the "
                 "triangles)")
      ->capture_default_str();
  cmd.add_option_function<std::string>(
         "--presplit-priority",
         [&o](const std::string& s) { o.presplit_by_overlap = s == "overlap"; },
         "epo: which triangles to pre-split first: overlap (foreign surface) or area")
      ->check(CLI::IsMember({"overlap", "area"}))
      ->default_str("overlap");
  cmd.add_option_function<std::string>(
         "--epo-weight", [&o](const std::string& s) { o.epo_depth_weight = s == "depth"; },
         "epo: weight of a child's overlap: depth (depth-aware) or plain (c_i |X|); default: "
         "depth, plain with --spatial-splits")
      ->check(CLI::IsMember({"depth", "plain"}));
  cmd.add_flag_function(
      "--no-unsplit", [&o](std::int64_t) { o.spatial_unsplit = false; },
      "epo: no SBVH reference unsplitting (a straddling reference always goes to both sides)");
  cmd.add_option("--threads", o.threads, "worker threads (0: all cores)")->capture_default_str();
  cmd.add_option("--seed", o.seed, "seed of everything random")->capture_default_str();
}

CLI::Option* add_builder_option(CLI::App& cmd, std::string& name) {
  std::vector<std::string> names;
  std::string help = "the builder:";
  for (const BuilderInfo& b : builders()) {
    names.push_back(b.name);
    help += fmt::format("\n  {:14} {}", b.name, b.description);
  }
  return cmd.add_option("--builder", name, help)->check(CLI::IsMember(names));
}

void add_load_options(CLI::App& cmd, LoadOptions& o) {
  cmd.add_flag("--keep-degenerate", o.keep_degenerate,
               "keep zero-area triangles (non-finite ones are always dropped)");
}

Scene load(const std::string& spec, const LoadOptions& o) {
  Scene s = staged("loading " + spec, [&] { return load_scene(spec, o); });
  for (const std::string& w : s.report.warnings) fmt::print(stderr, "epobvh: warning: {}\n", w);
  return s;
}

std::string describe(const std::string& builder, const BuildOptions& o) {
  std::string s = fmt::format("{} max_leaf={} min_leaf={} bins={} c_t={} c_i={}", builder,
                              o.max_leaf, o.min_leaf, o.bins, o.cost.c_t, o.cost.c_i);
  if (builder != "epo") return s;
  s += fmt::format(" alpha={} weight={}", o.alpha, uses_depth_weight(o) ? "depth" : "plain");
  if (o.spatial_splits)
    s += fmt::format(" spatial_price={} spatial_overlap={} max_refs={}{}", o.spatial_price,
                     o.spatial_overlap_threshold, o.max_refs,
                     o.spatial_unsplit ? "" : " no_unsplit");
  if (o.presplit_budget > 0)
    s += fmt::format(" presplit={} priority={}", o.presplit_budget,
                     o.presplit_by_overlap ? "overlap" : "area");
  return s;
}

Tree get_tree(const Scene& scene, const std::string& builder, const std::string& bvh_path,
              const BuildOptions& o) {
  if (builder.empty() == bvh_path.empty())
    throw InputError("give exactly one of --builder NAME and --bvh FILE");
  Tree t;
  if (!builder.empty()) {
    Stage s("building " + builder);
    t.bvh = build(scene.triangles, builder, o);
    t.build_seconds = s.seconds();
    t.description = describe(builder, o);
    return t;
  }
  BvhFile f = staged("reading " + bvh_path, [&] { return read_bvh(bvh_path); });
  if (f.scene_fingerprint != fingerprint(scene.triangles))
    throw InputError(
        fmt::format("{}: the tree was built for another scene (or other load options) than {} ({} "
                    "triangles now, {} in the tree)",
                    bvh_path, scene.name, scene.triangles.size(), f.bvh.triangle_count));
  const auto errors = validate(f.bvh, scene.triangles);
  if (!errors.empty())
    throw InputError(fmt::format("{}: invalid tree: {}", bvh_path, fmt::join(errors, "; ")));
  t.bvh = std::move(f.bvh);
  t.description = f.builder;
  return t;
}

Stage::Stage(std::string what) : what_(std::move(what)), start_(std::chrono::steady_clock::now()) {
  fmt::print(stderr, "epobvh: {} ...\n", what_);
}

Stage::~Stage() { fmt::print(stderr, "epobvh: {}: {:.2f} s\n", what_, seconds()); }

double Stage::seconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

}  // namespace epobvh::cli
