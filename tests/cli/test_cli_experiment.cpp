// `epobvh experiment run`, `experiment report`'s input and `epobvh fit` through the program: a
// re-run keeps every finished cell, and the fit the CLI prints is the library's fit of the rows
// the run wrote.

#include <filesystem>
#include <fstream>

#include "cli_run.h"
#include "epobvh/fit/fit.h"
#include "epobvh/fit/fit_csv.h"
#include "epobvh/fit/populations.h"

namespace epobvh::test {
namespace {

const char* kConfig = R"(
[[scene]]
spec = "builtin:room?tris=600&seed=3"

[[rays]]
type = "diffuse"
count = 600
seed = 2

[[builder]]
name = "sah"
max_leaf = [1, 2, 4, 8]
bins = [4, 32]

[[builder]]
name = "median"
max_leaf = [2, 8]
)";

std::string write_config(const TempDir& dir) {
  const std::string path = dir.file("tiny.toml");
  std::ofstream(path) << kConfig;
  return path;
}

TEST(CliExperiment, ReRunKeepsEveryCellAndFitMatchesTheLibrary) {
  TempDir dir;
  const std::string config = write_config(dir), out = dir.file("out");
  const CliResult first = run_cli(dir, {"experiment", "run", config, "--out", out});
  ASSERT_EQ(first.status, 0) << describe(first);
  EXPECT_NE(first.out.find("10 cells (10 computed, 0 kept"), std::string::npos) << first.out;

  const CliResult again = run_cli(dir, {"experiment", "run", config, "--out", out});
  ASSERT_EQ(again.status, 0) << describe(again);
  EXPECT_NE(again.out.find("10 cells (0 computed, 10 kept"), std::string::npos) << again.out;

  const std::string csv = out + "/results.csv", json = dir.file("fit.json");
  const CliResult fit = run_cli(dir, {"fit", csv, "--rays", "diffuse", "--json", json});
  ASSERT_EQ(fit.status, 0) << describe(fit);
  const nlohmann::json j = read_json(json);
  ASSERT_EQ(j.size(), 1u);
  const FitResult want = fit_alpha(read_fit_rows_csv(csv, j[0]["scene"], "diffuse"));
  EXPECT_EQ(j[0]["fit"]["rows"], 10);
  EXPECT_DOUBLE_EQ(j[0]["fit"]["proportional"]["alpha"].get<double>(), want.proportional.alpha);
  EXPECT_DOUBLE_EQ(j[0]["fit"]["proportional"]["k"].get<double>(), want.proportional.k);
  EXPECT_EQ(j[0]["fit"]["proportional"]["iterations"], want.proportional.iterations);
  EXPECT_EQ(j[0]["ray_seed"], "2");  // the config's seed

  // --ray-seed selects a set; a seed the file does not hold is an error naming it.
  const CliResult seeded = run_cli(dir, {"fit", csv, "--rays", "diffuse", "--ray-seed", "2"});
  EXPECT_EQ(seeded.status, 0) << describe(seeded);
  const CliResult unseeded = run_cli(dir, {"fit", csv, "--rays", "diffuse", "--ray-seed", "7"});
  EXPECT_EQ(unseeded.status, 2) << describe(unseeded);
  EXPECT_NE(unseeded.err.find("ray seed '7'"), std::string::npos) << describe(unseeded);

  // The same trees fitted to the timing kernel's time per ray, which the run recorded by default.
  const std::string time_json = dir.file("fit_time.json");
  const CliResult timed =
      run_cli(dir, {"fit", csv, "--rays", "diffuse", "--cost", "time", "--json", time_json});
  ASSERT_EQ(timed.status, 0) << describe(timed);
  const nlohmann::json t = read_json(time_json);
  EXPECT_EQ(t[0]["cost"], "time");
  const std::vector<FitRow> rows =
      read_fit_rows_csv(csv, j[0]["scene"], "diffuse", FitTarget::time);
  const std::vector<FitRow> counted = read_fit_rows_csv(csv, j[0]["scene"], "diffuse");
  ASSERT_EQ(rows.size(), counted.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(rows[i].sah, counted[i].sah);
    EXPECT_GT(rows[i].m, 1.0) << "ns per ray";
  }
  EXPECT_DOUBLE_EQ(t[0]["fit"]["proportional"]["alpha"].get<double>(),
                   fit_alpha(rows).proportional.alpha);
  // Extra terms from the results' columns, on one population.
  const std::string terms_json = dir.file("fit_terms.json");
  const CliResult with_terms =
      run_cli(dir, {"fit", csv, "--rays", "diffuse", "--terms", "lcv,m_oracle", "--population",
                    "object-splits", "--no-intercept", "--json", terms_json});
  ASSERT_EQ(with_terms.status, 0) << describe(with_terms);
  const nlohmann::json tj = read_json(terms_json)[0];
  EXPECT_EQ(tj["population"], "object-splits");
  FitOptions o;
  o.terms = {"lcv", "m_oracle"};
  o.with_intercept = false;
  const std::vector<FitRow> similar = select_population(
      read_fit_rows_csv(csv, j[0]["scene"], "diffuse", FitTarget::counts, o.terms),
      Population::object_splits);
  EXPECT_EQ(tj["fit"]["rows"], similar.size());
  const FitResult direct = fit_alpha(similar, o);
  EXPECT_DOUBLE_EQ(tj["fit"]["proportional"]["terms"]["m_oracle"]["b"].get<double>(),
                   direct.proportional.terms[1]);
  EXPECT_DOUBLE_EQ(tj["fit"]["proportional"]["alpha"].get<double>(), direct.proportional.alpha);
  const CliResult unknown = run_cli(dir, {"fit", csv, "--terms", "lvc"});
  EXPECT_EQ(unknown.status, 2) << describe(unknown);
  EXPECT_NE(unknown.err.find("no column 'lvc'"), std::string::npos) << unknown.err;

  const CliResult bogus = run_cli(dir, {"fit", csv, "--cost", "cycles"});
  EXPECT_EQ(bogus.status, 2) << describe(bogus);
  EXPECT_NE(bogus.err.find("--cost cycles: must be counts or time"), std::string::npos)
      << bogus.err;
}

TEST(CliExperiment, WithoutTimingTheTimeFitSaysWhy) {
  TempDir dir;
  const std::string config = dir.file("untimed.toml"), out = dir.file("out");
  std::ofstream(config) << kConfig << "\n[timing]\nrepeats = 0\n";
  ASSERT_EQ(run_cli(dir, {"experiment", "run", config, "--out", out}).status, 0);
  const CliResult counts = run_cli(dir, {"fit", out + "/results.csv"});
  EXPECT_EQ(counts.status, 0) << describe(counts);
  const CliResult time = run_cli(dir, {"fit", out + "/results.csv", "--cost", "time"});
  EXPECT_EQ(time.status, 2) << describe(time);
  EXPECT_NE(time.err.find("results.csv:2, column "), std::string::npos) << time.err;
  EXPECT_NE(time.err.find("(time_per_ray_1t_s): empty (the time of the timing kernel: run the "
                          "experiment with [timing] repeats > 0)"),
            std::string::npos)
      << time.err;
}

TEST(CliExperiment, BadConfigAndMissingRowsAreNamed) {
  TempDir dir;
  const std::string config = dir.file("bad.toml");
  std::ofstream(config) << "[[scene]]\nspec = \"builtin:room\"\n[[builder]]\nname = \"nope\"\n";
  const CliResult bad = run_cli(dir, {"experiment", "run", config, "--out", dir.file("o")});
  EXPECT_EQ(bad.status, 2) << describe(bad);
  EXPECT_NE(bad.err.find("bad.toml:"), std::string::npos) << bad.err;

  const std::string csv = dir.file("r.csv");
  std::ofstream(csv) << "scene,rays,sah,epo,m_mean\nroom,diffuse,1,2,3\n";
  const CliResult none = run_cli(dir, {"fit", csv, "--scene", "hall"});
  EXPECT_EQ(none.status, 2) << describe(none);
  EXPECT_NE(none.err.find("r.csv"), std::string::npos) << none.err;
  EXPECT_NE(none.err.find("(scenes: room; rays: diffuse)"), std::string::npos) << none.err;
}

// --out is a folder the run writes into: a CONFIG where it writes its copy is refused before the
// run, and the file is left as it was.
TEST(CliExperiment, OutOverTheConfigIsRefused) {
  TempDir dir;
  std::filesystem::create_directories(dir.file("out"));
  const std::string config = dir.file("out/config.toml");
  std::ofstream(config) << kConfig;
  const CliResult r = run_cli(dir, {"experiment", "run", config, "--out", dir.file("out")});
  EXPECT_EQ(r.status, 2) << describe(r);
  EXPECT_NE(r.err.find("--out " + dir.file("out") +
                       ": the command writes config.toml there, "
                       "which holds the input CONFIG"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(read_text(config), kConfig);
}

TEST(CliExperiment, AnotherExperimentsFolderNeedsForce) {
  TempDir dir;
  const std::string first = write_config(dir), out = dir.file("out");
  ASSERT_EQ(run_cli(dir, {"experiment", "run", first, "--out", out}).status, 0);
  const std::string csv = read_text(out + "/results.csv");
  const std::string second = dir.file("other.toml");
  std::ofstream(second) << kConfig << "\n[[builder]]\nname = \"sweep\"\n";
  const CliResult refused = run_cli(dir, {"experiment", "run", second, "--out", out});
  EXPECT_EQ(refused.status, 2) << describe(refused);
  EXPECT_NE(refused.err.find("holds the results of experiment 'tiny', not of experiment 'other'"),
            std::string::npos)
      << refused.err;
  EXPECT_EQ(read_text(out + "/results.csv"), csv);
  const CliResult forced = run_cli(dir, {"experiment", "run", second, "--out", out, "--force"});
  EXPECT_EQ(forced.status, 0) << describe(forced);
  EXPECT_NE(read_json(out + "/run.json")["name"], "tiny");
}

}  // namespace
}  // namespace epobvh::test
