// The report of a run: the fit per scene and ray type equals a direct fit_alpha() of the rows, and
// the script writes the Markdown report, booktabs tables and every plot.

#include "epobvh/experiments/report.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "epobvh/core/error.h"
#include "epobvh/experiments/config.h"
#include "epobvh/experiments/run.h"
#include "epobvh/fit/bootstrap.h"
#include "epobvh/fit/fit.h"
#include "epobvh/fit/populations.h"
#include "test_support.h"

namespace epobvh {
namespace {

const char* config = R"(
[[scene]]
spec = "builtin:spheres?tris=300&seed=1"

[[rays]]
type = "diffuse"
count = 300

[[rays]]
type = "primary"
width = 10
height = 8

[[builder]]
name = "sah"
max_leaf = [1, 2, 4, 8]
bins = [4, 16]

[[builder]]
name = "median"
max_leaf = [1, 4]

[heatmap]
trees = ["median max_leaf=4", "sah max_leaf=4 bins=16"]
width = 16
height = 12
)";

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(ExperimentReport, FitsEachGroupAndWritesTablesAndPlots) {
  if (std::system("/usr/bin/python3 -c 'import matplotlib, pandas, numpy' 2>/dev/null") != 0)
    GTEST_SKIP() << "Debian's python3-matplotlib / python3-pandas are not installed";
  test::TempDir dir;
  const std::string out = dir.file("out");
  run_experiment(parse_config_text(config, "r.toml"), out, {.threads = 2, .progress = nullptr});
  const std::string md = write_report(out);
  EXPECT_EQ(md, out + "/report/report.md");

  // fit.json: one group per ray type, equal to fitting the rows directly.
  const nlohmann::json rows = nlohmann::json::parse(read(out + "/results.json"));
  const nlohmann::json fits = nlohmann::json::parse(read(out + "/fit.json"));
  ASSERT_EQ(fits.size(), 2u);
  for (const auto& f : fits) {
    std::vector<FitRow> population;
    for (const auto& r : rows)
      if (r["rays"] == f["rays"])
        population.push_back({r["sah"].get<double>(), r["epo"].get<double>(),
                              r["m_mean"].get<double>(), 1.0, r["tree"].get<std::string>()});
    ASSERT_EQ(population.size(), 10u);
    EXPECT_EQ(f["trees"], 10);
    const FitResult direct = fit_alpha(population);
    EXPECT_EQ(f["alpha"].get<double>(), direct.proportional.alpha) << f.dump();
    EXPECT_EQ(f["k"].get<double>(), direct.proportional.k);
  }

  // populations.json: per ray type four populations, each the fits of its selected rows.
  const PopulationTables tables =
      population_tables(nlohmann::ordered_json::parse(read(out + "/results.json")));
  ASSERT_EQ(tables.populations.size(), 8u);
  std::size_t fitted = 0;
  for (const auto& p : tables.populations) {
    std::vector<FitRow> all;
    for (const auto& r : rows)
      if (r["rays"] == p["rays"]) {
        FitRow f{r["sah"].get<double>(), r["epo"].get<double>(), r["m_mean"].get<double>(), 1.0,
                 r["tree"].get<std::string>()};
        f.split_references = r["refs"].get<double>() > r["triangles"].get<double>();
        all.push_back(f);
      }
    const std::vector<FitRow> selected =
        select_population(all, parse_population(p["population"].get<std::string>()));
    EXPECT_EQ(p["trees"], selected.size());
    if (!p.contains("alpha")) continue;  // too few trees: the note says so
    ++fitted;
    const PredictorComparison c = compare_with_sah(selected);
    EXPECT_EQ(p["alpha"].get<double>(), c.p.alpha);
    EXPECT_EQ(p["loo_sah"].get<double>(), c.sah.loo_mean_relative_error);
    // SAH alone, m = k SAH, in closed form: k = sum(SAH m) / sum(SAH^2), R² about the mean.
    double sm = 0, ss = 0, mean = 0;
    for (const FitRow& r : selected) {
      sm += r.sah * r.m;
      ss += r.sah * r.sah;
      mean += r.m / double(selected.size());
    }
    double ssr = 0, sst = 0;
    for (const FitRow& r : selected) {
      ssr += std::pow(r.m - sm / ss * r.sah, 2);
      sst += std::pow(r.m - mean, 2);
    }
    EXPECT_NEAR(p["r2_sah"].get<double>(), 1 - ssr / sst, 1e-9) << p.dump();
    EXPECT_EQ(p["p_beats_sah"].get<bool>(), c.p_beats_sah);
  }
  EXPECT_GE(fitted, 4u) << "every ray type's all and object-splits populations fit";
  EXPECT_FALSE(tables.terms.empty());
  EXPECT_TRUE(std::filesystem::exists(out + "/populations.csv"));
  EXPECT_TRUE(std::filesystem::exists(out + "/terms.csv"));

  const std::string report = read(md);
  EXPECT_NE(report.find("## Populations: does p predict m better than SAH alone?"),
            std::string::npos);
  EXPECT_NE(report.find("## What explains the rest? Extra terms"), std::string::npos);
  EXPECT_NE(report.find("## spheres"), std::string::npos);
  EXPECT_NE(report.find("| median | max_leaf=4 |"), std::string::npos);
  const std::string tex = read(out + "/report/tables/trees_spheres.tex");
  EXPECT_NE(tex.find("\\toprule"), std::string::npos);
  EXPECT_NE(tex.find("\\bottomrule"), std::string::npos);
  EXPECT_NE(read(out + "/report/tables/fit.tex").find("\\midrule"), std::string::npos);
  for (const char* plot :
       {"alpha", "predicted_spheres", "sah_epo_spheres", "pareto_spheres", "heatmap_spheres"}) {
    const std::string png = out + "/report/plots/" + plot + ".png";
    EXPECT_TRUE(std::filesystem::exists(png)) << png;
    EXPECT_EQ(read(png).substr(1, 3), "PNG") << png;
    EXPECT_NE(report.find(std::string("plots/") + plot + ".png"), std::string::npos) << plot;
  }
}

// Two seeds of diffuse rays are two ray sets: each is fitted on its own rows, its bootstrap
// interval is bootstrap_alpha's on them, and the report compares the seeds' alpha.
TEST(ExperimentReport, FitsEachSeedOfARayTypeAndComparesThem) {
  if (std::system("/usr/bin/python3 -c 'import matplotlib, pandas, numpy' 2>/dev/null") != 0)
    GTEST_SKIP() << "Debian's python3-matplotlib / python3-pandas are not installed";
  std::string two_seeds = config;
  two_seeds.replace(
      two_seeds.find("count = 300\n"), 12,
      "count = 300\nseed = 4\n\n[[rays]]\ntype = \"diffuse\"\ncount = 300\nseed = 5\n");
  test::TempDir dir;
  const std::string out = dir.file("out");
  run_experiment(parse_config_text(two_seeds, "r.toml"), out, {.threads = 2, .progress = nullptr});
  const std::string md = write_report(out);

  const nlohmann::json rows = nlohmann::json::parse(read(out + "/results.json"));
  const nlohmann::json fits = nlohmann::json::parse(read(out + "/fit.json"));
  ASSERT_EQ(fits.size(), 3u);
  std::vector<double> diffuse_alpha;
  for (const auto& f : fits) {
    std::vector<FitRow> population;
    for (const auto& r : rows)
      if (r["rays"] == f["rays"] && r["ray_seed"] == f["ray_seed"])
        population.push_back({r["sah"].get<double>(), r["epo"].get<double>(),
                              r["m_mean"].get<double>(), 1.0, r["tree"].get<std::string>()});
    ASSERT_EQ(population.size(), 10u) << f.dump();
    EXPECT_EQ(f["alpha"].get<double>(), fit_alpha(population).proportional.alpha);
    const BootstrapInterval b = bootstrap_alpha(population);
    EXPECT_EQ(f["alpha_boot_lo"].get<double>(), b.lo);
    EXPECT_EQ(f["alpha_boot_hi"].get<double>(), b.hi);
    if (f["rays"] == "diffuse") diffuse_alpha.push_back(f["alpha"].get<double>());
  }
  ASSERT_EQ(diffuse_alpha.size(), 2u);
  EXPECT_EQ(fits[0]["ray_seed"], 4);
  EXPECT_EQ(fits[1]["ray_seed"], 5);

  const std::string report = read(md);
  EXPECT_NE(report.find("## α across ray seeds"), std::string::npos);
  const std::string seeds = read(out + "/report/tables/seeds.csv");
  EXPECT_NE(seeds.find("spheres,diffuse,2,"), std::string::npos) << seeds;
  // Columns scene, rays, seeds, alpha_mean, alpha_spread: the spread is |alpha(4) - alpha(5)|.
  std::istringstream line(seeds.substr(seeds.find("spheres,diffuse")));
  std::vector<std::string> fields;
  for (std::string field; std::getline(line, field, ',');) fields.push_back(field);
  ASSERT_GE(fields.size(), 5u) << seeds;
  EXPECT_NEAR(std::stod(fields[3]), (diffuse_alpha[0] + diffuse_alpha[1]) / 2, 1e-9) << seeds;
  EXPECT_NEAR(std::stod(fields[4]), std::abs(diffuse_alpha[0] - diffuse_alpha[1]), 1e-9) << seeds;
}

TEST(ExperimentReport, RefusesAFolderWithoutResults) {
  test::TempDir dir;
  EXPECT_THROW(write_report(dir.file("nothing")), InputError);
}

}  // namespace
}  // namespace epobvh
