#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <memory>
#include <optional>

#include "commands.h"
#include "common.h"
#include "epobvh/builder/build.h"
#include "epobvh/builder/reinsertion.h"
#include "epobvh/core/bvh_io.h"
#include "epobvh/core/error.h"
#include "epobvh/core/parallel.h"
#include "epobvh/metrics/ray_stats.h"
#include "epobvh/metrics/trace.h"
#include "json.h"

namespace epobvh::cli {

namespace {

// The proportional model's alpha of a `fit --json` file: the scene's diffuse fit, or the only fit.
double alpha_from_fit(const std::string& path, const std::string& scene) {
  std::ifstream in(path);
  nlohmann::json fits;
  try {
    fits = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(fmt::format("--alpha-from {}: not JSON: {}", path, e.what()));
  }
  std::vector<const nlohmann::json*> usable;
  if (fits.is_array())
    for (const nlohmann::json& f : fits)
      if (f.is_object() && f.contains("fit") && f["fit"]["proportional"]["alpha"].is_number())
        usable.push_back(&f);
  for (const nlohmann::json* f : usable)
    if (f->value("scene", "") == scene && f->value("rays", "") == "diffuse")
      return (*f)["fit"]["proportional"]["alpha"].get<double>();
  if (usable.size() == 1) return (*usable[0])["fit"]["proportional"]["alpha"].get<double>();
  throw InputError(fmt::format(
      "--alpha-from {}: {} fits with an alpha and none for scene '{}' and diffuse rays (a file "
      "of `epobvh fit --json`, docs/cli.md)",
      path, usable.size(), scene));
}

// The optimised tree's description: its builder with "+opt" and the options it used.
std::string optimized_description(const Tree& tree, const BuildOptions& o) {
  if (!tree.options) return tree.description + std::string(kOptSuffix);
  BuildOptions d = *tree.options;
  d.opt_alpha = o.opt_alpha;
  d.opt_iterations = o.opt_iterations;
  d.opt_candidates = o.opt_candidates;
  d.opt_schedule = o.opt_schedule;
  d.opt_treelet = o.opt_treelet;
  const std::string base(split_builder_name(tree.builder).base);
  return describe(base + std::string(kOptSuffix), d);
}

nlohmann::json to_json(const Objective& o) { return {{"sah", o.sah}, {"epo", o.epo}, {"p", o.p}}; }

// The measured-cost acceptance's cost: the counting traversal's mean cost per ray over the
// training sets (weighted by their sizes).
std::function<double(const Bvh&)> training_cost(const Scene& scene, const std::string& spec,
                                                std::uint64_t seed, CostConstants cost) {
  std::vector<RaySetSpec> specs;
  try {
    specs = parse_ray_spec(spec);
  } catch (const InputError& e) {
    throw InputError(fmt::format("--accept-rays {}: {}", spec, e.what()));
  }
  RayOptions o;
  o.seed = seed;
  auto sets =
      std::make_shared<std::vector<RaySet>>(staged("generating the training rays " + spec, [&] {
        return generate_rays(scene.triangles, specs, o);
      }));
  const std::vector<Triangle>* tris = &scene.triangles;
  return [sets, tris, cost](const Bvh& bvh) {
    const Traverser tree(bvh, *tris);
    double sum = 0, n = 0;
    for (const RaySet& s : *sets) {
      sum += ray_stats(s, trace(tree, s), cost).mean_cost * double(s.rays.size());
      n += double(s.rays.size());
    }
    return n > 0 ? sum / n : 0.0;
  };
}

}  // namespace

void add_optimize_command(CLI::App& app) {
  struct Args {
    std::string spec, bvh, out, alpha_from, log, accept_rays;
    BuildOptions build;
    LoadOptions load;
    double time_limit = 0;
    std::uint64_t accept_seed = 2;
  };
  auto [cmd, args] = add_command<Args>(
      app, "optimize",
      "optimise a tree by reinsertion for p = (1 - alpha) SAH + alpha EPO (docs/cli.md)");
  add_scene_argument(*cmd, args->spec);
  add_input_file(*cmd, "--bvh", args->bvh, "the .bvh file to optimise, built for SCENE");
  output_path(*cmd,
              cmd->add_option("-o,--output", args->out, "the .bvh file to write")->required());
  // The table's reinsertion rows under the command's own names (--iterations for
  // --opt-iterations): one range, one setter and one default for both spellings.
  const auto renamed = [](std::string_view table_key, std::string_view key) {
    BuildOption r = *find_build_option(table_key);
    r.key = key;
    return r;
  };
  static const BuildOption alpha = renamed("opt_alpha", "alpha"),
                           iterations = renamed("opt_iterations", "iterations"),
                           candidates = renamed("opt_candidates", "candidates"),
                           schedule = renamed("opt_schedule", "schedule"),
                           treelet = renamed("opt_treelet", "treelet");
  static const BuildOption time_limit{
      .key = "time_limit", .kind = OptionKind::number, .range = {.min = 0, .above_min = true}};
  const auto add_row = [&](const BuildOption& row, const std::string& help) {
    return add_checked_option(
        *cmd, row, [a = args.get(), &row](const OptionValue& v) { row.set(a->build, v); }, help);
  };
  CLI::Option* given_alpha =
      add_row(alpha, "the predictor's alpha to optimise (default: --opt-alpha's, docs/cli.md)");
  input_path(*cmd, cmd->add_option("--alpha-from", args->alpha_from,
                                   "take alpha from a `fit --json` file: the scene's diffuse fit")
                       ->check(CLI::ExistingFile)
                       ->excludes(given_alpha));
  add_row(iterations, "at most this many rounds")->default_str(iterations.text(BuildOptions{}));
  add_row(candidates, "positions per move whose exact p is compared")
      ->default_str(candidates.text(BuildOptions{}));
  add_row(schedule,
          "how the moves are made: sequential, or batched (each round's best moves searched in "
          "parallel, the non-conflicting ones made together)")
      ->default_str(schedule.text(BuildOptions{}));
  add_row(treelet,
          "when reinsertion gains no more and in the last round, rebuild the treelets of this "
          "many subtrees in their best topology (Karras and Aila 2013); 0: none")
      ->default_str(treelet.text(BuildOptions{}));
  add_checked_option(
      *cmd, time_limit, [a = args.get()](const OptionValue& v) { a->time_limit = to_number(v); },
      "stop after this many seconds (the tree then depends on the machine's speed)");
  output_path(*cmd, cmd->add_option("--log", args->log, "write the objective per round as JSON"));
  cmd->add_option("--accept-rays", args->accept_rays,
                  "keep a round only if the measured cost on these training rays drops (a ray "
                  "spec, e.g. diffuse:100000)")
      ->check([](const std::string& v) { return v.empty() ? std::string("empty ray spec") : ""; });
  cmd->add_option("--accept-seed", args->accept_seed,
                  "seed of the training rays; measure the result on rays of another seed")
      ->default_str("2");
  add_build_options(*cmd, args->build, {"max_leaf", "ct", "ci", "threads"});
  add_load_options(*cmd, args->load);
  cmd->callback([args] {
    const Scene scene = load(args->spec, args->load);
    const Tree tree = get_tree(scene, "", args->bvh, args->build);
    if (tree.wide)
      throw InputError(fmt::format("{}: a BVH{}; optimize reinserts nodes of binary trees",
                                   args->bvh, tree.wide->width));
    if (!args->alpha_from.empty())
      args->build.opt_alpha = alpha_from_fit(args->alpha_from, scene.name);
    ReinsertionOptions o = reinsertion_options(args->build);
    o.time_limit = args->time_limit;
    ThreadLimit limit(args->build.threads);
    if (!args->accept_rays.empty())
      o.measured_cost =
          training_cost(scene, args->accept_rays, args->accept_seed, args->build.cost);
    ReinsertionResult r;
    {
      Stage s(fmt::format("optimizing at alpha {}", o.alpha));
      r = optimize_reinsertion(tree.bvh, scene.triangles, o, [&](const ReinsertionRound& round) {
        const std::string measured = std::isnan(round.measured)
                                         ? std::string()
                                         : fmt::format(", measured {:.4f} ({})", round.measured,
                                                       round.accepted ? "kept" : "undone");
        fmt::print(
            stderr, "epobvh: round {}/{}: {} {}{}, SAH {:.4f}, EPO {:.4f}, p {:.4f}{}, {:.1f} s\n",
            round.round, o.iterations, round.moves, round.treelets ? "treelets rebuilt" : "moves",
            round.fell_back ? " (the batch undone, made sequentially)" : "", round.objective.sah,
            round.objective.epo, round.objective.p, measured, round.seconds);
      });
    }
    write_bvh(args->out,
              {r.bvh, fingerprint(scene.triangles), optimized_description(tree, args->build)});
    fmt::print("{}: p {:.4f} -> {:.4f} (SAH {:.4f} -> {:.4f}, EPO {:.4f} -> {:.4f}), {} moves{}\n",
               args->out, r.input.p, r.output.p, r.input.sah, r.output.sah, r.input.epo,
               r.output.epo, r.moves, r.kept_input ? " (no gain: the input kept)" : "");
    if (o.measured_cost)
      fmt::print("measured cost on the training rays ({}, seed {}): {:.4f} -> {:.4f}\n",
                 args->accept_rays, args->accept_seed, r.input_measured, r.output_measured);
    if (args->log.empty()) return;
    nlohmann::json rounds = nlohmann::json::array();
    for (const ReinsertionRound& round : r.rounds)
      rounds.push_back({{"round", round.round},
                        {"moves", round.moves},
                        {"treelets", round.treelets},
                        {"seconds", round.seconds},
                        {"objective", to_json(round.objective)},
                        {"measured", round.measured},
                        {"accepted", round.accepted},
                        {"batches", round.batches},
                        {"proposed", round.proposed},
                        {"fell_back", round.fell_back}});
    write_json(args->log, {{"alpha", o.alpha},
                           {"input", to_json(r.input)},
                           {"output", to_json(r.output)},
                           {"moves", r.moves},
                           {"kept_input", r.kept_input},
                           {"input_measured", r.input_measured},
                           {"output_measured", r.output_measured},
                           {"rounds", rounds}});
  });
}

}  // namespace epobvh::cli
