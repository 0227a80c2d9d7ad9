#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cmath>
#include <set>

#include "commands.h"
#include "common.h"
#include "epobvh/core/error.h"
#include "epobvh/fit/fit.h"
#include "epobvh/fit/fit_csv.h"
#include "epobvh/fit/populations.h"
#include "json.h"

namespace epobvh::cli {

namespace {

// NaN and infinities are written as null (docs/fit.md).
nlohmann::json num(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); }

nlohmann::json to_json(const Correlation& c) {
  return {{"pearson", num(c.pearson)}, {"spearman", num(c.spearman)}};
}

nlohmann::json terms_json(const ModelFit& m) {
  nlohmann::json t = nlohmann::json::object();
  for (std::size_t j = 0; j < m.terms.size(); ++j)
    t[m.term_names[j]] = {{"b", num(m.terms[j])}, {"b_se", num(m.terms_se[j])}};
  return t;
}

nlohmann::json to_json(const ModelFit& m) {
  return {{"parameters", m.parameters},
          {"alpha", num(m.alpha)},
          {"alpha_se", num(m.alpha_se)},
          {"alpha_at_bound", m.alpha_at_bound},
          {"k", num(m.k)},
          {"k_se", num(m.k_se)},
          {"k_at_bound", m.k_at_bound},
          {"c0", num(m.c0)},
          {"c0_se", num(m.c0_se)},
          {"loss_scale", num(m.loss_scale)},
          {"ssr", num(m.ssr)},
          {"sigma", num(m.sigma)},
          {"r2", num(m.r2)},
          {"adjusted_r2", num(m.adjusted_r2)},
          {"aicc", num(m.aicc)},
          {"bic", num(m.bic)},
          {"predictor", to_json(m.predictor)},
          {"loo",
           {{"rmse", num(m.loo_rmse)},
            {"mean_relative_error", num(m.loo_mean_relative_error)},
            {"note", m.loo_note}}},
          {"iterations", m.iterations},
          {"terms", terms_json(m)}};
}

nlohmann::json to_json(const FitResult& f) {
  nlohmann::json j = {{"rows", f.rows},
                      {"loss", to_string(f.loss)},
                      {"correlation", {{"sah", to_json(f.sah)}, {"epo", to_json(f.epo)}}},
                      {"proportional", to_json(f.proportional)},
                      {"intercept", nullptr},
                      {"comparison", nullptr}};
  if (f.has_intercept_model) {
    j["intercept"] = to_json(f.intercept);
    j["comparison"] = {{"delta_aicc", num(f.delta_aicc)},
                       {"intercept_preferred", f.intercept_preferred},
                       {"preference", f.preference}};
  }
  return j;
}

FitLoss parse_loss(const std::string& s) {
  for (FitLoss l : {FitLoss::none, FitLoss::huber, FitLoss::cauchy})
    if (s == to_string(l)) return l;
  throw InputError(fmt::format("--loss {}: must be none, huber or cauchy", s));
}

FitTarget parse_cost(const std::string& s) {
  for (FitTarget t : {FitTarget::counts, FitTarget::time})
    if (s == to_string(t)) return t;
  throw InputError(fmt::format("--cost {}: must be counts or time", s));
}

}  // namespace

void add_fit_command(CLI::App& app) {
  struct Args {
    std::string csv, scene, rays, ray_seed, loss = "none", cost = "counts", population = "all",
                                            json;
    std::vector<std::string> terms;
    double loss_scale = 0;
    bool no_intercept = false;
  };
  auto [cmd, args] = add_command<Args>(
      app, "fit",
      "fit m = k ((1 - alpha) SAH + alpha EPO) (and with an intercept) with Ceres, per "
      "scene and ray type, from experiment results (docs/fit.md)");
  add_input_file(*cmd, "RESULTS", args->csv, "a results.csv of `epobvh experiment run`");
  cmd->add_option("--scene", args->scene, "only this scene (default: every scene)");
  cmd->add_option("--rays", args->rays, "only this ray type: diffuse, primary, ao (default: all)");
  cmd->add_option("--ray-seed", args->ray_seed,
                  "only the ray sets of this seed (column ray_seed; default: every set)");
  cmd->add_option("--loss", args->loss, "none, huber or cauchy")->capture_default_str();
  cmd->add_option("--cost", args->cost,
                  "the measured cost m to fit: counts (m_mean, c_t inner + c_i tris per ray) or "
                  "time (the timing kernel's ns per ray on one thread)")
      ->capture_default_str();
  cmd->add_option("--terms", args->terms,
                  "extra terms of the model, m = k p + sum b_j x_j: results columns, e.g. "
                  "lcv,m_oracle (docs/fit.md)")
      ->delimiter(',');
  cmd->add_option("--population", args->population,
                  "the trees of each group to fit: all, similar-sah (SAH within 5% of the "
                  "group's best), object-splits or spatial-splits")
      ->capture_default_str();
  static const BuildOption loss_scale{
      .key = "loss_scale",
      .kind = OptionKind::number,
      .range = {.min = 0, .above_min = true, .zero_means = "automatic"}};
  add_checked_option(
      *cmd, loss_scale, [args](const OptionValue& v) { args->loss_scale = to_number(v); },
      "the robust loss's scale, in units of m (0: automatic)")
      ->default_str("0");
  cmd->add_flag("--no-intercept", args->no_intercept, "fit only m = k p");
  add_json_output(*cmd, args->json, "the fits");
  cmd->callback([args] {
    FitOptions o;
    o.loss = parse_loss(args->loss);
    o.loss_scale = args->loss_scale;
    o.with_intercept = !args->no_intercept;
    o.terms = args->terms;
    const Population population = parse_population(args->population);
    nlohmann::json fits = nlohmann::json::array();
    std::size_t fitted = 0;
    std::set<std::string> scenes, ray_types;  // present, for the message when none is selected
    std::vector<std::string> failed;
    for (FitGroup& g : read_fit_groups_csv(args->csv, parse_cost(args->cost), args->terms)) {
      scenes.insert(g.scene);
      ray_types.insert(g.rays);
      if ((!args->scene.empty() && g.scene != args->scene) ||
          (!args->rays.empty() && g.rays != args->rays) ||
          (!args->ray_seed.empty() && g.ray_seed != args->ray_seed))
        continue;
      ++fitted;
      g.rows = select_population(g.rows, population);
      const std::string set =
          g.ray_seed.empty() ? g.rays : fmt::format("{} seed {}", g.rays, g.ray_seed);
      fmt::print("## {} / {} ({} trees, population {})\n", g.scene, set, g.rows.size(),
                 args->population);
      try {
        const FitResult f = fit_alpha(g.rows, o);
        fmt::print("{}\n", fit_report_text(f));
        fits.push_back({{"scene", g.scene},
                        {"rays", g.rays},
                        {"ray_seed", g.ray_seed},
                        {"cost", args->cost},
                        {"population", args->population},
                        {"fit", to_json(f)}});
      } catch (const InputError& e) {
        // One population that cannot be fitted does not hide the others' fits.
        fmt::print("cannot fit: {}\n\n", e.what());
        fits.push_back(
            {{"scene", g.scene}, {"rays", g.rays}, {"ray_seed", g.ray_seed}, {"error", e.what()}});
        failed.push_back(g.scene + " / " + set);
      }
    }
    if (fitted == 0)
      throw InputError(fmt::format(
          "{}: no rows for scene '{}', rays '{}' and ray seed '{}' (scenes: {}; rays: {})",
          args->csv, args->scene.empty() ? "*" : args->scene, args->rays.empty() ? "*" : args->rays,
          args->ray_seed.empty() ? "*" : args->ray_seed, fmt::join(scenes, ", "),
          fmt::join(ray_types, ", ")));
    if (!args->json.empty()) write_json(args->json, fits);
    // The fits that worked are printed and written; the status still says that some did not.
    if (!failed.empty())
      throw InputError(fmt::format("{}: {} of {} groups could not be fitted: {}", args->csv,
                                   failed.size(), fitted, fmt::join(failed, ", ")));
  });
}

}  // namespace epobvh::cli
