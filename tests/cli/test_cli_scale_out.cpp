// `epobvh experiment plan`, `cell` and `merge`, by hand and through the Snakemake workflow: the
// results are `experiment run`'s but for the timing columns, a finished cell is kept, and a folder
// or a cell that is not the plan's is bad input (exit status 2).

#include <filesystem>
#include <fstream>
#include <sstream>

#include "cli_run.h"

namespace epobvh::test {
namespace {

namespace fs = std::filesystem;

const char* kConfig = R"(
[[scene]]
spec = "builtin:room?tris=500&seed=3"

[[scene]]
spec = "builtin:tilted?tris=400&seed=1"

[[rays]]
type = "diffuse"
count = 500
seed = 2

[[rays]]
type = "primary"
width = 10
height = 8

[[builder]]
name = "sah"
max_leaf = [2, 8]

[[builder]]
name = "median"

[heatmap]
trees = ["median"]
width = 12
height = 8
)";

std::string write_config(const TempDir& dir, const std::string& extra = "") {
  const std::string path = dir.file("tiny.toml");
  std::ofstream(path) << kConfig << extra;
  return path;
}

// The lines of a results.csv without its timing columns (the `_s` ones), which differ between
// runs; the fields hold no commas (no quoted field in these configs).
std::vector<std::string> without_times(const std::string& csv) {
  std::istringstream in(read_text(csv));
  std::vector<std::string> lines;
  std::vector<bool> timing;
  for (std::string line; std::getline(in, line);) {
    std::istringstream fields(line);
    std::string kept;
    std::size_t i = 0;
    for (std::string f; std::getline(fields, f, ','); ++i) {
      if (lines.empty()) timing.push_back(f.size() > 2 && f.ends_with("_s"));
      if (i < timing.size() && !timing[i]) kept += f + ",";
    }
    lines.push_back(kept);
  }
  return lines;
}

nlohmann::json without_times(nlohmann::json rows) {
  for (auto& r : rows) {
    nlohmann::json kept;
    for (const auto& [key, value] : r.items())
      if (!(key.size() > 2 && key.ends_with("_s"))) kept[key] = value;
    r = kept;
  }
  return rows;
}

std::vector<std::string> cell_ids(const std::string& out) {
  const nlohmann::json plan = read_json(out + "/plan.json");
  std::vector<std::string> ids;
  for (const auto& c : plan["cells"]) ids.push_back(c["id"]);
  return ids;
}

CliResult ok(const TempDir& dir, const std::vector<std::string>& args) {
  const CliResult r = run_cli(dir, args);
  EXPECT_EQ(r.status, 0) << describe(r);
  return r;
}

void expect_same_results(const std::string& a, const std::string& b) {
  const auto csv = without_times(a + "/results.csv");
  ASSERT_EQ(csv.size(), 13u);  // the header, 2 scenes x 3 trees x 2 ray sets
  EXPECT_EQ(csv, without_times(b + "/results.csv"));
  EXPECT_EQ(without_times(read_json(a + "/results.json")),
            without_times(read_json(b + "/results.json")));
}

TEST(CliScaleOut, PlanCellMergeGiveTheResultsOfRun) {
  TempDir dir;
  const std::string config = write_config(dir), run = dir.file("run"), out = dir.file("out");
  ok(dir, {"experiment", "run", config, "--out", run});
  const CliResult plan = ok(dir, {"experiment", "plan", config, "--out", out});
  EXPECT_NE(plan.out.find("6 cells (0 finished, 6 to compute)"), std::string::npos) << plan.out;
  for (const std::string& id : cell_ids(out)) {
    const CliResult cell = ok(dir, {"experiment", "cell", out, id, "--threads", "1"});
    EXPECT_NE(cell.out.find("computed in"), std::string::npos) << cell.out;
    EXPECT_TRUE(fs::exists(run + "/cells/" + id + ".json")) << "run stored no cell " << id;
  }
  ok(dir, {"experiment", "merge", out});
  expect_same_results(run, out);
  EXPECT_EQ(read_json(out + "/run.json")["heatmaps"].size(), 2u);
}

TEST(CliScaleOut, FinishedCellsAreKept) {
  TempDir dir;
  const std::string config = write_config(dir), out = dir.file("out");
  ok(dir, {"experiment", "plan", config, "--out", out});
  const std::string id = cell_ids(out).front(), file = out + "/cells/" + id + ".json";
  ok(dir, {"experiment", "cell", out, id});
  const std::string first = read_text(file);  // its timings would change if computed again
  const CliResult again = ok(dir, {"experiment", "cell", out, id});
  EXPECT_NE(again.out.find("finished earlier, kept"), std::string::npos) << again.out;
  EXPECT_EQ(read_text(file), first);

  const CliResult plan = ok(dir, {"experiment", "plan", config, "--out", out});
  EXPECT_NE(plan.out.find("6 cells (1 finished, 5 to compute)"), std::string::npos) << plan.out;
  const CliResult run = ok(dir, {"experiment", "run", config, "--out", out});
  EXPECT_NE(run.out.find("6 cells (5 computed, 1 kept"), std::string::npos) << run.out;
  EXPECT_EQ(read_text(file), first);
}

TEST(CliScaleOut, WhatIsNotThePlansIsStatus2) {
  TempDir dir;
  const std::string config = write_config(dir), out = dir.file("out");
  fs::create_directories(dir.file("empty"));
  for (const char* cmd : {"cell", "merge"}) {
    std::vector<std::string> args = {"experiment", cmd, dir.file("empty")};
    if (std::string(cmd) == "cell") args.push_back("0123456789abcdef");
    const CliResult r = run_cli(dir, args);
    EXPECT_EQ(r.status, 2) << describe(r);
    EXPECT_NE(r.err.find("not a plan (no plan.json)"), std::string::npos) << r.err;
  }

  ok(dir, {"experiment", "plan", config, "--out", out});
  const CliResult unknown = run_cli(dir, {"experiment", "cell", out, "0123456789abcdef"});
  EXPECT_EQ(unknown.status, 2) << describe(unknown);
  EXPECT_NE(unknown.err.find("its plan has no cell '0123456789abcdef' (the 6 cells"),
            std::string::npos)
      << unknown.err;
  const CliResult early = run_cli(dir, {"experiment", "merge", out});
  EXPECT_EQ(early.status, 2) << describe(early);
  EXPECT_NE(early.err.find("6 of the plan's 6 cells are not computed yet"), std::string::npos)
      << early.err;

  write_config(dir, "\n[[builder]]\nname = \"sweep\"\n");
  for (const char* cmd : {"cell", "merge"}) {
    std::vector<std::string> args = {"experiment", cmd, out};
    if (std::string(cmd) == "cell") args.push_back(cell_ids(out).front());
    const CliResult r = run_cli(dir, args);
    EXPECT_EQ(r.status, 2) << describe(r);
    EXPECT_NE(r.err.find("tiny.toml: changed since " + out + " was planned; plan again"),
              std::string::npos)
        << r.err;
  }
}

// A scene file edited after planning: the plan's keys hold its old content.
TEST(CliScaleOut, SceneChangedSincePlanningIsStatus2) {
  TempDir dir;
  const std::string obj = dir.file("tri.obj"), config = dir.file("s.toml"), out = dir.file("out");
  std::ofstream(obj) << "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 2 4\n";
  std::ofstream(config) << "[[scene]]\nspec = \"tri.obj\"\n[[rays]]\ntype = \"diffuse\"\n"
                           "count = 50\n[[builder]]\nname = \"median\"\n";
  ok(dir, {"experiment", "plan", config, "--out", out});
  std::ofstream(obj) << "v 0 0 0\nv 2 0 0\nv 0 2 0\nv 0 0 2\nf 1 2 3\nf 1 2 4\n";
  const CliResult r = run_cli(dir, {"experiment", "cell", out, cell_ids(out).front()});
  EXPECT_EQ(r.status, 2) << describe(r);
  EXPECT_NE(r.err.find(obj + " changed since " + out + " was planned; plan again"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(out + "/cells/" + cell_ids(out).front() + ".json"));
}

// The workflow's local run, once from nothing and once more with every output there.
TEST(CliScaleOut, SnakemakeWorkflowGivesTheResultsOfRun) {
  const std::string snakemake = "/usr/bin/snakemake";
  if (!fs::exists(snakemake)) GTEST_SKIP() << snakemake << " is not installed";
  TempDir dir;
  const std::string config = write_config(dir), run = dir.file("run"), out = dir.file("out");
  ok(dir, {"experiment", "run", config, "--out", run});
  const std::vector<std::string> workflow = {
      snakemake,
      "-s",
      std::string(EPOBVH_SOURCE_DIR) + "/experiments/workflow/Snakefile",
      "--directory",
      dir.file(""),
      "--cores",
      "2",
      "--config",
      "experiment=" + config,
      "out=" + out,
      std::string("epobvh=") + EPOBVH_CLI,
      "--",
      out + "/results.csv"};
  const CliResult first = run_program(dir, workflow);
  ASSERT_EQ(first.status, 0) << describe(first);
  expect_same_results(run, out);

  const CliResult again = run_program(dir, workflow);
  ASSERT_EQ(again.status, 0) << describe(again);
  EXPECT_NE((again.out + again.err).find("Nothing to be done"), std::string::npos)
      << describe(again);
}

}  // namespace
}  // namespace epobvh::test
