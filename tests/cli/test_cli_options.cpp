// The build options on the command line are the option table's: every flag is in the help with
// its default, sets its option (as the JSON reports it), and a malformed value is bad input.

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <set>
#include <variant>

#include "cli_run.h"
#include "epobvh/builder/option_table.h"
#include "option_values.h"

namespace epobvh::test {
namespace {

nlohmann::json json_of(const OptionValue& v) {
  return std::visit([](const auto& x) { return nlohmann::json(x); }, v);
}

TEST(CliOptions, BuildHelpListsEveryFlagWithItsDefault) {
  TempDir dir;
  const CliResult r = run_cli(dir, {"build", "--help"});
  ASSERT_EQ(r.status, 0) << describe(r);
  const BuildOptions d;
  for (const BuildOption& row : build_options()) {
    // "--max-leaf INT=4", "--epo-weight auto|depth|plain=auto"; a flag has no value.
    const std::string want =
        row.kind == OptionKind::flag
            ? row.flag() + " "
            : fmt::format("{} {}={}", row.flag(), row.value_name(), row.text(d));
    EXPECT_NE(r.out.find(want), std::string::npos) << want << " not in:\n" << r.out;
  }
}

// Runs `metrics` with every option that `builder` reads set to another value than its default
// (spatial splits on or off), checks the JSON's options, and adds the keys it set to `covered`.
void check_every_flag(const std::string& builder, bool spatial, std::set<std::string>& covered) {
  TempDir dir;
  const std::string json = dir.file("m.json");
  std::vector<std::string> args = {"metrics", kRoom, "--builder", builder, "--json", json};
  BuildOptions want;
  for (const BuildOption& row : build_options()) row.set_text(want, other_value(row));
  want.spatial_splits = spatial;
  for (const BuildOption& row : build_options()) {
    if (!unused_reason(row, builder, want).empty()) {
      row.set_text(want, row.text(BuildOptions{}));
      continue;
    }
    covered.insert(std::string(row.key));
    if (row.kind == OptionKind::flag) {
      if (std::get<bool>(row.get(want))) args.push_back(row.flag());
    } else {
      args.insert(args.end(), {row.flag(), row.text(want)});
    }
  }
  ASSERT_NE(want.seed, BuildOptions{}.seed);
  const CliResult r = run_cli(dir, args);
  ASSERT_EQ(r.status, 0) << describe(r);
  const nlohmann::json got = read_json(json)["tree"]["options"];
  EXPECT_EQ(got.size(), build_options().size());
  for (const BuildOption& row : build_options())
    EXPECT_EQ(got[std::string(row.key)], json_of(row.get(want))) << builder << " " << row.flag();
}

TEST(CliOptions, EveryFlagSetsItsOption) {
  // lookahead+opt with --lookahead-cost epo (other_value's choice) and spatial splits reads every
  // option but those for object splits only, which epo+opt without spatial splits reads.
  std::set<std::string> covered;
  check_every_flag("lookahead+opt", true, covered);
  check_every_flag("epo+opt", false, covered);
  for (const BuildOption& row : build_options())
    EXPECT_TRUE(covered.count(std::string(row.key))) << row.key;
}

TEST(CliOptions, DefaultsAreTheTablesAndTheDescriptionListsWhatTheBuilderUses) {
  TempDir dir;
  const std::string json = dir.file("m.json");
  const CliResult r = run_cli(dir, {"metrics", kRoom, "--builder", "median", "--json", json});
  ASSERT_EQ(r.status, 0) << describe(r);
  const nlohmann::json tree = read_json(json)["tree"];
  const BuildOptions d = resolved(BuildOptions{});
  for (const BuildOption& row : build_options())
    EXPECT_EQ(tree["options"][std::string(row.key)], json_of(row.get(d))) << row.flag();
  // median reads no bins and no costs.
  EXPECT_EQ(tree["description"], "median max_leaf=4 min_leaf=1");
}

TEST(CliOptions, SpatialOptionsAreDescribedWithSpatialSplitsOnly) {
  TempDir dir;
  const std::string bvh = dir.file("t.bvh");
  ASSERT_EQ(run_cli(dir, {"build", kRoom, "--builder", "epo", "--spatial-splits", "--max-refs", "2",
                          "-o", bvh})
                .status,
            0);
  const CliResult info = run_cli(dir, {"info", bvh});
  EXPECT_NE(info.out.find("epo max_leaf=4 min_leaf=1 bins=32 ct=1.2 ci=1 alpha=0.25 "
                          "spatial_splits=true spatial_price=1 spatial_overlap=1e-05 max_refs=2 "
                          "no_unsplit=false final_treelet=7 presplit_budget=0 epo_weight=plain "
                          "epo_min_refs=16\n"),
            std::string::npos)
      << info.out;
}

// A value of another kind and a value out of range are both bad input naming the flag (exit
// status 2, docs/cli.md), found while the command line is parsed, before any work.
TEST(CliOptions, ABadValueIsBadInputNamingTheFlag) {
  TempDir dir;
  const std::string out = dir.file("x.bvh");
  for (const std::vector<std::string>& bad : {std::vector<std::string>{"--bins", "8.5"},
                                              {"--epo-weight", "heavy"},
                                              {"--alpha", "x"},
                                              {"--seed", "18446744073709551616"},
                                              {"--seed", "-1"},
                                              {"--seed", "1e3"},
                                              {"--ct", "inf"}}) {
    std::vector<std::string> args = {"build", kRoom, "--builder", "epo", "-o", out};
    args.insert(args.end(), bad.begin(), bad.end());
    const CliResult r = run_cli(dir, args);
    EXPECT_EQ(r.status, 2) << describe(r);
    EXPECT_NE(r.err.find("epobvh: error: option " + bad[0] + " = " + bad[1] + ": must be"),
              std::string::npos)
        << r.err;
    EXPECT_EQ(r.err.find("loading"), std::string::npos) << "the scene was loaded first: " << r.err;
  }
  EXPECT_FALSE(std::filesystem::exists(out));
}

// An option that changes no tree the command builds is refused before any work, naming the option,
// its value and why; the same options where a builder reads them are accepted.
TEST(CliOptions, AnOptionNoBuiltTreeUsesIsRefused) {
  TempDir dir;
  const std::string bvh = dir.file("t.bvh");
  struct Case {
    std::vector<std::string> args;
    std::string message;
  };
  const std::vector<Case> cases = {
      {{"build", kRoom, "--builder", "sah", "--spatial-splits", "--presplit-budget", "2", "-o",
        bvh},
       "option --spatial-splits = true: the sah builder does not use it (used by: epo, "
       "lookahead)"},
      {{"build", kRoom, "--builder", "lookahead", "--alpha", "0.5", "-o", bvh},
       "option --alpha = 0.5: it has no effect on the lookahead tree without "
       "--lookahead-cost epo"},
      {{"build", kRoom, "--builder", "epo", "--spatial-price", "3", "-o", bvh},
       "option --spatial-price = 3: it has no effect on the epo tree without spatial splits"},
      {{"compare", kRoom, "--builders", "sah,median", "--alpha", "0.5"},
       "option --alpha = 0.5: no tree of sah, median depends on it"},
  };
  for (const Case& c : cases) {
    const CliResult r = run_cli(dir, c.args);
    EXPECT_EQ(r.status, 2) << describe(r);
    EXPECT_NE(r.err.find(c.message), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("building"), std::string::npos) << r.err;  // refused before any work
  }
  ASSERT_EQ(run_cli(dir, {"build", kRoom, "--builder", "sah", "-o", bvh}).status, 0);
  const CliResult read = run_cli(dir, {"metrics", kRoom, "--bvh", bvh, "--max-leaf", "8"});
  EXPECT_EQ(read.status, 2) << describe(read);
  EXPECT_NE(read.err.find("option --max-leaf = 8: no tree is built"), std::string::npos)
      << read.err;
  for (const std::vector<std::string>& ok :
       {std::vector<std::string>{"build", kRoom, "--builder", "sbvh", "--spatial-price", "3", "-o",
                                 bvh},
        {"metrics", kRoom, "--bvh", bvh, "--ct", "2", "--seed", "5"},
        {"compare", kRoom, "--builders", "sah,epo", "--alpha", "0.5"}}) {
    const CliResult r = run_cli(dir, ok);
    EXPECT_EQ(r.status, 0) << describe(r);
  }
}

TEST(CliOptions, ACapThatRemovesTheSpatialBudgetWarns) {
  TempDir dir;
  const std::string bvh = dir.file("t.bvh");
  const std::vector<std::string> args = {
      "build", kRoom, "--builder", "epo", "--spatial-splits", "--presplit-budget",
      "0.5",   "-o",  bvh};
  const CliResult capped = run_cli(dir, args);
  ASSERT_EQ(capped.status, 0) << describe(capped);
  EXPECT_NE(capped.err.find("epobvh: warning: --max-refs 1.5 leaves no room for spatial splits"),
            std::string::npos)
      << capped.err;
  std::vector<std::string> roomy = args;
  roomy.insert(roomy.end(), {"--max-refs", "2"});
  const CliResult r = run_cli(dir, roomy);
  ASSERT_EQ(r.status, 0) << describe(r);
  EXPECT_EQ(r.err.find("warning"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace epobvh::test
