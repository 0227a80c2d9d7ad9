#include "epobvh/experiments/report.h"

#include <fmt/format.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <tuple>

#include "epobvh/core/error.h"
#include "epobvh/experiments/results.h"
#include "epobvh/fit/bootstrap.h"
#include "epobvh/fit/fit.h"
#include "epobvh/fit/fit_csv.h"
#include "epobvh/fit/populations.h"

namespace epobvh {

namespace {

// alpha's 95% bootstrap interval over trees, as the columns `prefix`alpha_boot_lo and _hi; empty
// when too few resamples can be fitted, and the `prefix`note says so.
void add_bootstrap(nlohmann::ordered_json& g, const std::vector<FitRow>& rows,
                   const std::string& prefix) {
  try {
    const BootstrapInterval b = bootstrap_alpha(rows);
    g[prefix + "alpha_boot_lo"] = finite_or_null(b.lo);
    g[prefix + "alpha_boot_hi"] = finite_or_null(b.hi);
  } catch (const InputError& e) {
    const std::string note = g.value(prefix + "note", std::string());
    g[prefix + "note"] = note.empty() ? e.what() : note + "; " + e.what();
  }
}

// The fit of the same trees to the timing kernel's time per ray (in ns), beside the counts' fit:
// its columns are empty when the rows were not timed.
void add_time_fit(nlohmann::ordered_json& g, const std::vector<FitRow>& timed) {
  for (const FitRow& r : timed)
    if (!std::isfinite(r.m)) return;
  try {
    const ModelFit p = fit_model(timed, false);
    g["time_alpha"] = finite_or_null(p.alpha);
    g["time_alpha_se"] = finite_or_null(p.alpha_se);
    add_bootstrap(g, timed, "time_");
    g["time_k"] = finite_or_null(p.k);
    g["time_r2"] = finite_or_null(p.r2);
    g["time_pearson_p"] = finite_or_null(p.predictor.pearson);
    g["time_loo_mean_relative_error"] = finite_or_null(p.loo_mean_relative_error);
  } catch (const InputError& e) {
    g["time_note"] = e.what();
  }
}

nlohmann::ordered_json fit_row(const FitGroup& counted, const FitGroup& timed) {
  const std::vector<FitRow>& population = counted.rows;
  nlohmann::ordered_json g;
  g["scene"] = counted.scene;
  g["rays"] = counted.rays;
  g["ray_seed"] = std::stoull(counted.ray_seed);
  g["trees"] = population.size();
  add_time_fit(g, timed.rows);
  FitResult f;
  try {
    f = fit_alpha(population);
  } catch (const InputError& e) {
    g["note"] = e.what();
    return g;
  }
  const ModelFit& p = f.proportional;
  g["alpha"] = finite_or_null(p.alpha);
  g["alpha_se"] = finite_or_null(p.alpha_se);
  g["k"] = finite_or_null(p.k);
  g["k_se"] = finite_or_null(p.k_se);
  g["alpha_at_bound"] = p.alpha_at_bound;
  g["r2"] = finite_or_null(p.r2);
  g["sigma"] = finite_or_null(p.sigma);
  g["pearson_sah"] = finite_or_null(f.sah.pearson);
  g["spearman_sah"] = finite_or_null(f.sah.spearman);
  g["pearson_epo"] = finite_or_null(f.epo.pearson);
  g["spearman_epo"] = finite_or_null(f.epo.spearman);
  g["pearson_p"] = finite_or_null(p.predictor.pearson);
  g["spearman_p"] = finite_or_null(p.predictor.spearman);
  g["loo_rmse"] = finite_or_null(p.loo_rmse);
  g["loo_mean_relative_error"] = finite_or_null(p.loo_mean_relative_error);
  if (f.has_intercept_model) {
    const ModelFit& i = f.intercept;
    g["intercept_alpha"] = finite_or_null(i.alpha);
    g["intercept_alpha_se"] = finite_or_null(i.alpha_se);
    g["intercept_k"] = finite_or_null(i.k);
    g["intercept_c0"] = finite_or_null(i.c0);
    g["intercept_c0_se"] = finite_or_null(i.c0_se);
    g["delta_aicc"] = finite_or_null(f.delta_aicc);
    g["intercept_preferred"] = f.intercept_preferred;
  }
  g["note"] = f.preference;
  add_bootstrap(g, population, "");
  return g;
}

const std::vector<std::string>& fit_columns() {
  static const std::vector<std::string> c = {"scene",
                                             "rays",
                                             "ray_seed",
                                             "trees",
                                             "alpha",
                                             "alpha_se",
                                             "alpha_boot_lo",
                                             "alpha_boot_hi",
                                             "k",
                                             "k_se",
                                             "alpha_at_bound",
                                             "r2",
                                             "sigma",
                                             "pearson_sah",
                                             "spearman_sah",
                                             "pearson_epo",
                                             "spearman_epo",
                                             "pearson_p",
                                             "spearman_p",
                                             "loo_rmse",
                                             "loo_mean_relative_error",
                                             "intercept_alpha",
                                             "intercept_alpha_se",
                                             "intercept_k",
                                             "intercept_c0",
                                             "intercept_c0_se",
                                             "delta_aicc",
                                             "intercept_preferred",
                                             "note",
                                             "time_alpha",
                                             "time_alpha_se",
                                             "time_alpha_boot_lo",
                                             "time_alpha_boot_hi",
                                             "time_k",
                                             "time_r2",
                                             "time_pearson_p",
                                             "time_loo_mean_relative_error",
                                             "time_note"};
  return c;
}

// The candidate extra terms: results columns that may explain what p leaves unexplained.
const std::vector<std::string>& candidate_terms() {
  static const std::vector<std::string> t = {"lcv",
                                             "leaves_per_hit_ray",
                                             "leaves_per_miss_ray",
                                             "tris_per_hit_ray",
                                             "tris_per_miss_ray",
                                             "m_oracle",
                                             "epo_sampled"};
  return t;
}

const std::vector<std::string>& population_columns() {
  static const std::vector<std::string> c = {"scene",  "rays",        "ray_seed",    "population",
                                             "trees",  "alpha",       "alpha_se",    "r2",
                                             "r2_sah", "pearson_sah", "pearson_epo", "pearson_p",
                                             "loo_p",  "loo_sah",     "p_beats_sah", "note"};
  return c;
}

const std::vector<std::string>& term_columns() {
  static const std::vector<std::string> c = {"scene", "rays", "ray_seed",   "population",
                                             "trees", "term", "partial_r2", "delta_aicc",
                                             "loo",   "b",    "b_se",       "note"};
  return c;
}

// The candidate terms that every row of `rows` has, and the rows with only those.
std::vector<std::string> available_terms(std::vector<FitRow>& rows) {
  std::vector<std::string> names;
  std::vector<std::size_t> keep;
  for (std::size_t j = 0; j < candidate_terms().size(); ++j) {
    bool all = true;
    for (const FitRow& r : rows) all = all && std::isfinite(r.terms[j]);
    if (all) {
      names.push_back(candidate_terms()[j]);
      keep.push_back(j);
    }
  }
  for (FitRow& r : rows) {
    std::vector<double> t;
    for (std::size_t j : keep) t.push_back(r.terms[j]);
    r.terms = std::move(t);
  }
  return names;
}

void add_population(const FitGroup& g, Population population, nlohmann::ordered_json& populations,
                    nlohmann::ordered_json& terms) {
  std::vector<FitRow> rows = select_population(g.rows, population);
  const std::uint64_t seed = std::stoull(g.ray_seed);
  nlohmann::ordered_json p = {{"scene", g.scene},
                              {"rays", g.rays},
                              {"ray_seed", seed},
                              {"population", to_string(population)},
                              {"trees", rows.size()}};
  const std::vector<std::string> names = available_terms(rows);
  try {
    const PredictorComparison c = compare_with_sah(rows);
    p["alpha"] = finite_or_null(c.p.alpha);
    p["alpha_se"] = finite_or_null(c.p.alpha_se);
    p["r2"] = finite_or_null(c.p.r2);
    p["r2_sah"] = finite_or_null(c.sah.r2);
    p["pearson_sah"] = finite_or_null(c.sah_r.pearson);
    p["pearson_epo"] = finite_or_null(c.epo_r.pearson);
    p["pearson_p"] = finite_or_null(c.p.predictor.pearson);
    p["loo_p"] = finite_or_null(c.p.loo_mean_relative_error);
    p["loo_sah"] = finite_or_null(c.sah.loo_mean_relative_error);
    p["p_beats_sah"] = c.p_beats_sah;
    for (const TermGain& t : term_gains(rows, names)) {
      nlohmann::ordered_json row = {{"scene", g.scene},     {"rays", g.rays},
                                    {"ray_seed", seed},     {"population", p["population"]},
                                    {"trees", rows.size()}, {"term", t.term}};
      if (t.note.empty()) {
        row["partial_r2"] = finite_or_null(t.partial_r2);
        row["delta_aicc"] = finite_or_null(t.delta_aicc);
        row["loo"] = finite_or_null(t.fit.loo_mean_relative_error);
        if (t.fit.terms.size() == 1) {
          row["b"] = finite_or_null(t.fit.terms[0]);
          row["b_se"] = finite_or_null(t.fit.terms_se[0]);
        }
      } else {
        row["note"] = t.note;
      }
      terms.push_back(std::move(row));
    }
  } catch (const InputError& e) {
    p["note"] = e.what();
  }
  populations.push_back(std::move(p));
}

double number_or_nan(const nlohmann::ordered_json& row, const std::string& key) {
  const auto v = row.find(key);
  return v != row.end() && v->is_number() ? v->get<double>() : fit_nan;
}

// The results' rows as the fits read them, grouped by (scene, ray type, ray seed) in order of
// appearance:
// m is m_mean, or with FitTarget::time the one-thread time per ray in ns (NaN where the set was
// not timed); with `terms`, every candidate term's value (NaN where the row has none).
std::vector<FitGroup> groups_of(const nlohmann::ordered_json& rows, FitTarget target, bool terms) {
  std::vector<FitGroup> groups;
  std::map<std::tuple<std::string, std::string, std::string>, std::size_t> index;
  for (const auto& r : rows) {
    const auto key =
        std::make_tuple(r.at("scene").get<std::string>(), r.at("rays").get<std::string>(),
                        std::to_string(r.at("ray_seed").get<std::uint64_t>()));
    const auto [it, fresh] = index.try_emplace(key, groups.size());
    if (fresh) groups.push_back({std::get<0>(key), std::get<1>(key), std::get<2>(key), {}});
    FitRow f;
    f.sah = r.at("sah").get<double>();
    f.epo = r.at("epo").get<double>();
    const FitTargetColumn m = target_column(target);
    f.m = number_or_nan(r, m.column) * m.scale;
    f.label = r.at("tree").get<std::string>();
    f.split_references = r.at("refs").get<double>() > r.at("triangles").get<double>();
    if (terms)
      for (const std::string& t : candidate_terms()) f.terms.push_back(number_or_nan(r, t));
    groups[it->second].rows.push_back(std::move(f));
  }
  return groups;
}

// Runs argv[0] with the arguments (no shell, so paths need no quoting); returns the exit status.
int run(const std::vector<std::string>& argv) {
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) throw InputError("cannot start a process for the report");
  if (pid == 0) {
    ::execv(args[0], args.data());
    ::_exit(127);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string report_script(const ReportOptions& o) {
  if (!o.script.empty()) return o.script;
  if (const char* env = std::getenv("EPOBVH_REPORT_SCRIPT")) return env;
  for (const char* candidate : {EPOBVH_REPORT_SCRIPT_SOURCE, EPOBVH_REPORT_SCRIPT_INSTALLED})
    if (std::filesystem::is_regular_file(candidate)) return candidate;
  throw InputError(
      fmt::format("the report script is in neither {} nor {}; set EPOBVH_REPORT_SCRIPT",
                  EPOBVH_REPORT_SCRIPT_SOURCE, EPOBVH_REPORT_SCRIPT_INSTALLED));
}

constexpr const char* install_hint =
    "the report needs Debian's Python 3 with matplotlib, pandas and numpy: sudo apt-get install "
    "python3-matplotlib python3-pandas python3-numpy (or run scripts/setup.sh)";

}  // namespace

nlohmann::ordered_json fit_groups(const nlohmann::ordered_json& rows) {
  const std::vector<FitGroup> counted = groups_of(rows, FitTarget::counts, false);
  const std::vector<FitGroup> timed = groups_of(rows, FitTarget::time, false);
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < counted.size(); ++i) out.push_back(fit_row(counted[i], timed[i]));
  return out;
}

PopulationTables population_tables(const nlohmann::ordered_json& rows) {
  PopulationTables t{nlohmann::ordered_json::array(), nlohmann::ordered_json::array()};
  for (const FitGroup& g : groups_of(rows, FitTarget::counts, true))
    for (Population p : kPopulations) add_population(g, p, t.populations, t.terms);
  return t;
}

std::string write_report(const std::string& dir, const ReportOptions& options) {
  const std::string results = dir + "/results.json";
  std::ifstream in(results, std::ios::binary);
  if (!in)
    throw InputError(fmt::format("{}: no results (run `epobvh experiment run` first)", results));
  const nlohmann::ordered_json rows = nlohmann::ordered_json::parse(in, nullptr, false);
  if (rows.is_discarded() || !rows.is_array() || rows.empty())
    throw InputError(fmt::format("{}: not a results file, or no rows", results));

  const nlohmann::ordered_json fits = fit_groups(rows);
  write_csv(dir + "/fit.csv", fit_columns(), fits);
  write_file_atomically(dir + "/fit.json", fits.dump(1) + "\n");
  const PopulationTables populations = population_tables(rows);
  write_csv(dir + "/populations.csv", population_columns(), populations.populations);
  write_csv(dir + "/terms.csv", term_columns(), populations.terms);

  if (!std::filesystem::is_regular_file(options.python) ||
      run({options.python, "-c", "import matplotlib, pandas, numpy"}) != 0)
    throw InputError(fmt::format("{}: {}", options.python, install_hint));
  const std::string script = report_script(options);
  if (run({options.python, script, dir}) != 0)
    throw InputError(fmt::format("{} {} failed (its messages are above)", script, dir));
  return dir + "/report/report.md";
}

}  // namespace epobvh
