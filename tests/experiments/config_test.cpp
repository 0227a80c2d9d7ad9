// The experiment config: a good file expands into the expected matrix; every bad file is refused
// with a message that names the file, the line and the key.

#include "epobvh/experiments/config.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>
#include <string>

#include "epobvh/builder/option_table.h"
#include "epobvh/core/error.h"
#include "option_values.h"

namespace epobvh {
namespace {

const char* good = R"(# a comment
[experiment]
name = "tiny"
description = "two scenes"

[costs]
ct = 2.0
ci = 0.5

[[scene]]
spec = "builtin:room?tris=500&seed=3"

[[scene]]
name = "mesh"
spec = "meshes/thing.ply.gz"
keep_degenerate = true

[[rays]]
type = "diffuse"
count = 1000
seed = 9

[[rays]]
type = "primary"
width = 8
height = 4

[[builder]]
name = "sah"
max_leaf = [1, 4]
bins = [8, 16, 32]

[[builder]]
name = "median"
max_leaf = 4

[[builder]]
name = "sah"
max_leaf = 4
bins = 8

[heatmap]
trees = ["sah max_leaf=4 bins=8", "median max_leaf=4"]
width = 32
height = 24
)";

TEST(ExperimentConfig, ExpandsTheMatrix) {
  const ExperimentConfig c = parse_config_text(good, "/cfg/exp/tiny.toml");
  EXPECT_EQ(c.name, "tiny");
  EXPECT_EQ(c.description, "two scenes");
  EXPECT_EQ(c.cost.c_t, 2.0);
  EXPECT_EQ(c.cost.c_i, 0.5);

  ASSERT_EQ(c.scenes.size(), 2u);
  EXPECT_EQ(c.scenes[0].name, "room");
  EXPECT_EQ(c.scenes[0].path, "builtin:room?tris=500&seed=3");
  EXPECT_FALSE(c.scenes[0].load.keep_degenerate);
  EXPECT_EQ(c.scenes[1].name, "mesh");
  EXPECT_EQ(c.scenes[1].spec, "meshes/thing.ply.gz");
  EXPECT_EQ(c.scenes[1].path, "/cfg/exp/meshes/thing.ply.gz");  // relative to the config
  EXPECT_TRUE(c.scenes[1].load.keep_degenerate);

  ASSERT_EQ(c.rays.size(), 2u);
  EXPECT_EQ(c.rays[0].type, "diffuse");
  EXPECT_EQ(c.rays[0].count, 1000u);
  EXPECT_EQ(c.rays[0].seed, 9u);
  EXPECT_EQ(c.rays[1].type, "primary");
  EXPECT_EQ(c.rays[1].count, 32u);
  EXPECT_EQ(c.rays[1].seed, 1u);

  // sah: 2 leaf sizes x 3 bin counts; median: 1; the last sah tree repeats one of the grid.
  ASSERT_EQ(c.trees.size(), 7u);
  const char* labels[] = {"sah max_leaf=1 bins=8",  "sah max_leaf=1 bins=16",
                          "sah max_leaf=1 bins=32", "sah max_leaf=4 bins=8",
                          "sah max_leaf=4 bins=16", "sah max_leaf=4 bins=32",
                          "median max_leaf=4"};
  for (std::size_t i = 0; i < 7; ++i) EXPECT_EQ(c.trees[i].label, labels[i]);
  EXPECT_EQ(c.trees[4].builder, "sah");
  EXPECT_EQ(c.trees[4].options.max_leaf, 4);
  EXPECT_EQ(c.trees[4].options.bins, 16);
  EXPECT_EQ(c.trees[4].options.cost.c_t, 2.0);  // the builders get the config's costs
  EXPECT_EQ(c.trees[6].options.bins, BuildOptions{}.bins);
  EXPECT_NE(c.trees[0].canonical(), c.trees[1].canonical());
  // The canonical form that keys the cells holds every option that shapes a sah tree (the
  // builder's, the costs and the seed of the rays), and none that a sah tree ignores.
  EXPECT_EQ(c.trees[0].canonical(), "builder=sah;max_leaf=1;min_leaf=1;bins=8;ct=2;ci=0.5;seed=1");

  EXPECT_EQ(c.heatmap.width, 32);
  ASSERT_EQ(c.heatmap.trees.size(), 2u);
  EXPECT_EQ(c.heatmap.trees[1], "median max_leaf=4");
}

struct BadCase {
  const char* what;
  std::string text;
  int line;
  const char* key;  // "" for a syntax error
};

// gtest prints a parameter into the test's name; the default dumps the object's bytes, pointers
// included, so the name would change from run to run and ctest could not find the test again.
void PrintTo(const BadCase& c, std::ostream* os) { *os << c.what; }

const std::string scene = "[[scene]]\nspec = \"builtin:room\"\n";       // lines 1-2
const std::string rays = "[[rays]]\ntype = \"diffuse\"\ncount = 10\n";  // 3 lines
const std::string sah = "[[builder]]\nname = \"sah\"\n";                // 2 lines

class BadConfig : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadConfig, NamesFileLineAndKey) {
  const BadCase& c = GetParam();
  try {
    parse_config_text(c.text, "dir/bad.toml");
    FAIL() << c.what << ": accepted";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("dir/bad.toml:" + std::to_string(c.line) + ":"), std::string::npos)
        << c.what << ": " << msg;
    if (*c.key) {
      EXPECT_NE(msg.find(std::string("key '") + c.key + "'"), std::string::npos)
          << c.what << ": " << msg;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    Cases, BadConfig,
    ::testing::Values(
        BadCase{"syntax", scene + "[[rays]\n", 3, ""},
        BadCase{"unknown top-level key", scene + rays + sah + "bogus = 1\n", 8, "bogus"},
        BadCase{"unknown builder key", scene + rays + sah + "leaf = 4\n", 8, "leaf"},
        BadCase{"missing builder name", scene + rays + "[[builder]]\nbins = 8\n", 6, "name"},
        BadCase{"unknown builder", scene + rays + "[[builder]]\nname = \"bvh9000\"\n", 7, "name"},
        BadCase{"wrong type", scene + rays + sah + "bins = \"8\"\n", 8, "bins"},
        BadCase{"fraction for an integer", scene + rays + sah + "bins = [8, 8.5]\n", 8, "bins"},
        BadCase{"option out of range", scene + rays + sah + "max_leaf = [4,\n 64]\n", 8,
                "max_leaf"},
        BadCase{"min_leaf above max_leaf", scene + rays + sah + "max_leaf = 2\nmin_leaf = 3\n", 9,
                "min_leaf"},
        BadCase{"budget out of range",
                scene + rays +
                    "[[builder]]\nname = \"epo\"\nalpha = 0.5\npresplit_budget = [0.5, 5.0]\n",
                9, "presplit_budget"},
        BadCase{"negative seed", scene + rays + sah + "seed = [1, -2]\n", 8, "seed"},
        BadCase{"number for a flag", scene + rays + sah + "spatial_splits = 1\n", 8,
                "spatial_splits"},
        BadCase{"unknown choice", scene + rays + sah + "epo_weight = \"heavy\"\n", 8, "epo_weight"},
        BadCase{"number for a choice", scene + rays + sah + "presplit_priority = 1\n", 8,
                "presplit_priority"},
        BadCase{"an old spelling", scene + rays + sah + "epo_depth_weight = true\n", 8,
                "epo_depth_weight"},
        BadCase{"threads in a grid", scene + rays + sah + "threads = 2\n", 8, "threads"},
        BadCase{"costs in a grid", scene + rays + sah + "ct = 2.0\n", 8, "ct"},
        BadCase{"empty grid axis", scene + rays + sah + "bins = []\n", 8, "bins"},
        BadCase{"unknown ray type", scene + "[[rays]]\ntype = \"laser\"\ncount = 5\n" + sah, 4,
                "type"},
        BadCase{"missing ray count", scene + "[[rays]]\ntype = \"ao\"\n" + sah, 3, "count"},
        BadCase{"the same ray set twice", scene + rays + rays + sah, 7, "type"},
        BadCase{"a second primary set, of another seed",
                scene + "[[rays]]\ntype = \"primary\"\nwidth = 4\nheight = 4\n" +
                    "[[rays]]\ntype = \"primary\"\nwidth = 8\nheight = 8\nseed = 5\n" + sah,
                8, "type"},
        BadCase{"too many rays", scene + "[[rays]]\ntype = \"ao\"\ncount = 268435457\n" + sah, 5,
                "count"},
        BadCase{"negative ray seed",
                scene + "[[rays]]\ntype = \"ao\"\ncount = 5\nseed = -1\n" + sah, 6, "seed"},
        BadCase{"ray seed as a float",
                scene + "[[rays]]\ntype = \"ao\"\ncount = 5\nseed = 1e3\n" + sah, 6, "seed"},
        BadCase{"primary without size", scene + "[[rays]]\ntype = \"primary\"\nwidth = 8\n" + sah,
                3, "height"},
        BadCase{"missing scene spec", "[[scene]]\nname = \"x\"\n" + rays + sah, 1, "spec"},
        BadCase{"duplicate scene", scene + scene + rays + sah, 3, "name"},
        BadCase{"no scenes", rays + sah, 1, "scene"},
        BadCase{"scene is not a table array", "scene = \"builtin:room\"\n" + rays + sah, 1,
                "scene"},
        BadCase{"bad camera",
                "[[scene]]\nspec = \"builtin:room\"\ncamera = \"eye=1,2\"\n" + rays + sah, 3,
                "camera"},
        BadCase{"negative cost", "[costs]\nct = -1\n" + scene + rays + sah, 2, "ct"},
        BadCase{"built-in spec out of range",
                "[[scene]]\nname = \"r\"\nspec = \"builtin:room?tris=50\"\n" + rays + sah, 3,
                "spec"},
        BadCase{"an option the builder does not read", scene + rays + sah + "alpha = [0.25, 0.5]\n",
                8, "alpha"},
        BadCase{"an option without effect on any tree of the grid",
                scene + rays + "[[builder]]\nname = \"epo\"\nspatial_price = [1.0, 2.0]\n", 8,
                "spatial_price"},
        BadCase{"negative timing repeats", "[timing]\nrepeats = -1\n" + scene + rays + sah, 2,
                "repeats"},
        BadCase{"fractional timing repeats", "[timing]\nrepeats = 2.5\n" + scene + rays + sah, 2,
                "repeats"},
        BadCase{"unknown timing key", "[timing]\nruns = 3\n" + scene + rays + sah, 2, "runs"},
        BadCase{"heat map of an unknown tree",
                scene + rays + sah + "[heatmap]\ntrees = [\"sweep\"]\n", 9, "trees"}));

// 2^53 + 1 is the first integer a double cannot hold: a seed read through a double would
// silently become 2^53.
TEST(ExperimentConfig, TimingRepeats) {
  const std::string base =
      "[[scene]]\nspec = \"builtin:room\"\n[[rays]]\ntype = \"ao\"\n"
      "count = 5\n[[builder]]\nname = \"sah\"\n";
  EXPECT_EQ(parse_config_text(base, "a.toml").timing_repeats, 3);
  EXPECT_EQ(parse_config_text(base + "[timing]\nrepeats = 7\n", "a.toml").timing_repeats, 7);
  EXPECT_EQ(parse_config_text(base + "[timing]\nrepeats = 0\n", "a.toml").timing_repeats, 0);
}

TEST(ExperimentConfig, AnotherSeedOfARayTypeIsAnotherSet) {
  const ExperimentConfig c = parse_config_text(
      scene + rays + "[[rays]]\ntype = \"diffuse\"\ncount = 10\nseed = 2\n" + sah, "s.toml");
  ASSERT_EQ(c.rays.size(), 2u);
  EXPECT_EQ(c.rays[0].seed, 1u);
  EXPECT_EQ(c.rays[1].seed, 2u);
}

TEST(ExperimentConfig, RaySeedsAreExactIntegers) {
  const std::string text = std::string("[[scene]]\nspec = \"builtin:room\"\n") +
                           "[[rays]]\ntype = \"ao\"\ncount = 5\nseed = 9007199254740993\n" +
                           "[[builder]]\nname = \"sah\"\n";
  const ExperimentConfig c = parse_config_text(text, "seed.toml");
  ASSERT_EQ(c.rays.size(), 1u);
  EXPECT_EQ(c.rays[0].seed, (std::uint64_t(1) << 53) + 1);
}

TEST(ExperimentConfig, EveryGridKeySetsItsOption) {
  // lookahead+opt with lookahead_cost epo and spatial splits reads every option of the grid but
  // those for object splits only, which a second builder, epo+opt without spatial splits, reads.
  BuildOptions all;
  for (const std::string& key : grid_parameters())
    find_build_option(key)->set_text(all, test::other_value(*find_build_option(key)));
  BuildOptions object = all;
  object.spatial_splits = false;
  std::string text = scene + rays;
  std::vector<std::pair<std::string, std::vector<std::string>>> trees;  // label, keys
  for (const auto& [builder, o] : {std::pair{"lookahead+opt", all}, {"epo+opt", object}}) {
    text += fmt::format("[[builder]]\nname = \"{}\"\n", builder);
    std::string label = builder;
    std::vector<std::string> keys;
    for (const std::string& key : grid_parameters()) {
      const BuildOption& row = *find_build_option(key);
      if (!unused_reason(row, builder, o).empty()) continue;
      const std::string v = row.text(o);
      const std::string quote = row.kind == OptionKind::choice ? "\"" : "";
      text += fmt::format("{} = {}{}{}\n", key, quote, v, quote);
      label += fmt::format(" {}={}", key, v);
      keys.push_back(key);
    }
    trees.emplace_back(label, keys);
  }
  const ExperimentConfig c = parse_config_text(text, "grid.toml");
  ASSERT_EQ(c.trees.size(), 2u);
  const BuildOptions d;
  std::set<std::string> covered;
  for (std::size_t i = 0; i < 2; ++i) {
    for (const std::string& key : trees[i].second) {
      const BuildOption& row = *find_build_option(key);
      EXPECT_EQ(row.text(c.trees[i].options), row.text(i == 0 ? all : object)) << key;
      if (row.text(c.trees[i].options) != row.text(d)) covered.insert(key);
    }
    EXPECT_EQ(c.trees[i].label, trees[i].first);
  }
  for (const std::string& key : grid_parameters()) EXPECT_TRUE(covered.count(key)) << key;
}

TEST(ExperimentConfig, GridAndCostKeysAreTheOptionTables) {
  std::vector<std::string> want;
  for (const BuildOption& row : build_options())
    if (row.config == ConfigTable::builder) want.emplace_back(row.key);
  EXPECT_EQ(grid_parameters(), want);
  for (const char* key : {"max_leaf", "no_unsplit", "presplit_budget", "presplit_priority",
                          "epo_weight", "spatial_overlap", "seed"})
    EXPECT_NE(std::find(want.begin(), want.end(), key), want.end()) << key;
  for (const char* key : {"ct", "ci", "threads", "c_t", "epo_depth_weight", "spatial_unsplit"})
    EXPECT_EQ(std::find(want.begin(), want.end(), key), want.end()) << key;
}

// An explicit weight equal to what `auto` resolves to is the same tree: kept once.
TEST(ExperimentConfig, AutoAndItsResolvedWeightAreOneTree) {
  const ExperimentConfig c = parse_config_text(
      scene + rays + "[[builder]]\nname = \"epo\"\nepo_weight = [\"auto\", \"depth\", \"plain\"]\n",
      "w.toml");
  ASSERT_EQ(c.trees.size(), 2u);
  EXPECT_EQ(c.trees[0].label, "epo epo_weight=auto");
  EXPECT_EQ(c.trees[1].label, "epo epo_weight=plain");
  EXPECT_NE(c.trees[0].canonical().find(";epo_weight=depth;"), std::string::npos)
      << c.trees[0].canonical();
}

// The shipped configs parse, and give the fit populations of at least 24 trees per scene.
TEST(ExperimentConfig, ShippedConfigsParse) {
  const auto dir = std::filesystem::path(__FILE__).parent_path() / "../../experiments";
  const ExperimentConfig demo = parse_config((dir / "demo.toml").string());
  EXPECT_EQ(demo.scenes.size(), 4u);
  EXPECT_GE(demo.trees.size(), 24u);
  EXPECT_EQ(demo.rays.size(), 3u);
  EXPECT_EQ(demo.heatmap.trees.size(), 2u);
  const ExperimentConfig paper = parse_config((dir / "paper.toml").string());
  EXPECT_EQ(paper.scenes.size(), 5u);
  EXPECT_GE(paper.trees.size(), 24u);
  for (const SceneEntry& s : paper.scenes)
    EXPECT_NE(s.path.find("shared/scenes/"), std::string::npos) << s.path;
}

TEST(ExperimentConfig, MissingFileNamesIt) {
  try {
    parse_config("/nonexistent/x.toml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/x.toml"), std::string::npos);
  }
}

// The label lists the parameters as the table writes them; a heat map may name them in any order.
TEST(ExperimentConfig, LabelFollowsTheTablesOrder) {
  const ExperimentConfig c = parse_config_text(
      scene + rays + sah +
          "bins = 8\nmax_leaf = [2, 4]\n[heatmap]\ntrees = [\"sah max_leaf=4 bins=8\"]\n",
      "order.toml");
  ASSERT_EQ(c.trees.size(), 2u);
  EXPECT_EQ(c.trees[0].label, "sah bins=8 max_leaf=2");
  EXPECT_EQ(c.trees[1].label, "sah bins=8 max_leaf=4");
  ASSERT_EQ(c.heatmap.trees.size(), 1u);
  EXPECT_EQ(c.heatmap.trees[0], "sah bins=8 max_leaf=4");
  EXPECT_TRUE(same_label("epo alpha=0.5 max_leaf=2", "epo max_leaf=2 alpha=0.5"));
  EXPECT_FALSE(same_label("epo alpha=0.5 max_leaf=2", "sah max_leaf=2 alpha=0.5"));
}

// spatial_price changes the spatial trees only: of the 2 x 2 grid, the two object-split trees are
// one tree, measured once under its first label.
TEST(ExperimentConfig, TreesAnOptionDoesNotChangeAreMeasuredOnce) {
  const ExperimentConfig c = parse_config_text(scene + rays +
                                                   "[[builder]]\nname = \"epo\"\nspatial_splits = "
                                                   "[false, true]\nspatial_price = [1.0, 2.0]\n",
                                               "dup.toml");
  std::vector<std::string> labels;
  for (const TreeSpec& t : c.trees) labels.push_back(t.label);
  EXPECT_EQ(labels, (std::vector<std::string>{"epo spatial_splits=false spatial_price=1",
                                              "epo spatial_splits=true spatial_price=1",
                                              "epo spatial_splits=true spatial_price=2"}));
  ASSERT_EQ(c.warnings.size(), 1u);
  EXPECT_NE(c.warnings[0].find("dup.toml: tree 'epo spatial_splits=false spatial_price=2' is the "
                               "tree 'epo spatial_splits=false spatial_price=1'"),
            std::string::npos)
      << c.warnings[0];
}

// With the default cap of 1.5 references per triangle a pre-split budget of 0.5 leaves the
// spatial splits nothing: a warning naming both options and the table; a cap of 2 leaves 0.5.
TEST(ExperimentConfig, ACapThatRemovesTheSpatialBudgetWarns) {
  const std::string epo =
      "[[builder]]\nname = \"epo\"\nspatial_splits = true\npresplit_budget = 0.5\n";
  const ExperimentConfig c = parse_config_text(scene + rays + epo, "cap.toml");
  ASSERT_EQ(c.warnings.size(), 1u);
  EXPECT_NE(
      c.warnings[0].find("cap.toml:7: [[builder]] #1, key 'name': tree 'epo spatial_splits=true "
                         "presplit_budget=0.5': --max-refs 1.5 leaves no room for spatial splits"),
      std::string::npos)
      << c.warnings[0];
  EXPECT_TRUE(
      parse_config_text(scene + rays + epo + "max_refs = 2.0\n", "cap.toml").warnings.empty());
}

}  // namespace
}  // namespace epobvh
