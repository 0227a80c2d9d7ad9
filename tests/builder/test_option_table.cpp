// The option table: one spelling per option, text round trips, defaults, the range checks that
// check() derives from it, and docs/cli.md against it.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "epobvh/builder/build.h"
#include "epobvh/builder/option_table.h"
#include "epobvh/core/builtin_scenes.h"
#include "epobvh/core/error.h"
#include "test_support.h"

namespace epobvh {
namespace {

const BuildOption& option(std::string_view key) {
  const BuildOption* row = find_build_option(key);
  if (!row) throw std::logic_error(fmt::format("no option {}", key));
  return *row;
}

// The message of the InputError that f throws, or "" when it throws none.
template <typename F>
std::string error_of(F f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::string check_error(const BuildOptions& o) {
  return error_of([&] { check(o); });
}

TEST(OptionTable, KeysAreSnakeCaseAndFlagsAreTheKeysWithDashes) {
  std::set<std::string_view> keys;
  std::set<std::string> names;
  for (const BuilderInfo& b : builders()) names.insert(b.name);
  for (const BuildOption& row : build_options()) {
    EXPECT_TRUE(keys.insert(row.key).second) << "twice: " << row.key;
    EXPECT_EQ(row.key.find_first_not_of("abcdefghijklmnopqrstuvwxyz_"), std::string::npos)
        << row.key;
    std::string flag = "--" + std::string(row.key);
    for (char& c : flag) c = c == '_' ? '-' : c;
    EXPECT_EQ(row.flag(), flag);
    EXPECT_FALSE(row.help.empty()) << row.key;
    for (std::string_view b : row.builders)
      EXPECT_TRUE(b == "all" || b == kOptSuffix || names.count(std::string(b)))
          << row.key << ": " << b;
    EXPECT_EQ(find_build_option(row.key), &row);
  }
  EXPECT_EQ(option("presplit_budget").flag(), "--presplit-budget");
  EXPECT_EQ(option("ct").flag(), "--ct");
  EXPECT_EQ(find_build_option("c_t"), nullptr);
}

// Read field by field here, so a row that reads the wrong field is caught.
TEST(OptionTable, DefaultsAreThoseOfBuildOptions) {
  const BuildOptions d;
  const auto num = [](double x) { return fmt::format("{}", x); };
  const std::map<std::string_view, std::string> want = {
      {"max_leaf", std::to_string(d.max_leaf)},
      {"min_leaf", std::to_string(d.min_leaf)},
      {"bins", std::to_string(d.bins)},
      {"ct", num(d.cost.c_t)},
      {"ci", num(d.cost.c_i)},
      {"alpha", num(d.alpha)},
      {"spatial_splits", d.spatial_splits ? "true" : "false"},
      {"spatial_price", num(d.spatial_price)},
      {"spatial_overlap", num(d.spatial_overlap_threshold)},
      {"max_refs", num(d.max_refs)},
      {"no_unsplit", d.spatial_unsplit ? "false" : "true"},
      {"final_treelet", std::to_string(d.final_treelet)},
      {"presplit_budget", num(d.presplit_budget)},
      {"presplit_priority", d.presplit_by_overlap ? "overlap" : "area"},
      {"epo_weight", d.epo_depth_weight ? (*d.epo_depth_weight ? "depth" : "plain") : "auto"},
      {"epo_min_refs", std::to_string(d.epo_min_refs)},
      {"epo_max_refs", std::to_string(d.epo_max_refs)},
      {"lookahead_depth", std::to_string(d.lookahead_depth)},
      {"lookahead_candidates", std::to_string(d.lookahead_candidates)},
      {"lookahead_cost", d.lookahead_epo ? "epo" : "sah"},
      {"lookahead_frontier", d.lookahead_subtree_frontier ? "subtree" : "leaf"},
      {"opt_alpha", num(d.opt_alpha)},
      {"opt_iterations", std::to_string(d.opt_iterations)},
      {"opt_candidates", std::to_string(d.opt_candidates)},
      {"opt_schedule", "sequential"},
      {"opt_treelet", std::to_string(d.opt_treelet)},
      {"width", std::to_string(d.width)},
      {"wide_max_leaf", std::to_string(d.wide_max_leaf)},
      {"threads", std::to_string(d.threads)},
      {"seed", std::to_string(d.seed)},
  };
  EXPECT_EQ(build_options().size(), want.size());
  for (const BuildOption& row : build_options()) {
    ASSERT_TRUE(want.count(row.key)) << row.key;
    EXPECT_EQ(row.text(d), want.at(row.key)) << row.key;
  }
  EXPECT_EQ(check_error(d), "");
}

// Valid texts of the option, in the form text() writes: its bounds, and every choice.
std::vector<std::string> samples(const BuildOption& row) {
  const auto num = [&](double x) {
    return row.kind == OptionKind::integer ? fmt::format("{}", std::int64_t(x))
                                           : fmt::format("{}", x);
  };
  switch (row.kind) {
    case OptionKind::flag:
      return {"true", "false"};
    case OptionKind::choice:
      return {row.choices.begin(), row.choices.end()};
    default:
      break;
  }
  std::vector<std::string> v;
  const OptionRange& r = row.range;
  v.push_back(num(r.above_min ? r.min + 0.5 : r.min));
  v.push_back(std::isfinite(r.max) ? num(r.max) : num(r.min + 12345));
  if (row.kind == OptionKind::number) v.push_back(num(r.min + 0.1 + (r.above_min ? 1 : 0)));
  if (!r.zero_means.empty()) v.push_back("0");
  return v;
}

TEST(OptionTable, EveryOptionRoundTripsThroughText) {
  const BuildOptions d;
  for (const BuildOption& row : build_options()) {
    bool changed = false;
    for (const std::string& text : samples(row)) {
      BuildOptions o;
      row.set_text(o, text);
      EXPECT_EQ(row.text(o), text) << row.key;
      EXPECT_EQ(to_string(row.get(o)), text) << row.key;
      changed = changed || row.text(o) != row.text(d);
      for (const BuildOption& other : build_options()) {
        if (&other != &row) {
          EXPECT_EQ(other.text(o), other.text(d)) << row.key << " set " << other.key;
        }
      }
    }
    EXPECT_TRUE(changed) << row.key << ": no sample differs from the default";
  }
}

TEST(OptionTable, NumbersAreSetAndReadAsNumbers) {
  BuildOptions o;
  option("alpha").set(o, 0.5);
  EXPECT_EQ(o.alpha, 0.5);
  option("ci").set(o, std::int64_t(3));
  EXPECT_EQ(o.cost.c_i, 3.0);
  EXPECT_EQ(to_number(option("ci").get(o)), 3.0);
  option("bins").set(o, std::int64_t(17));
  EXPECT_EQ(o.bins, 17);
  EXPECT_EQ(to_number(option("bins").get(o)), 17.0);
  EXPECT_EQ(error_of([&] { option("bins").set(o, 8.5); }),
            "option --bins = 8.5: must be an integer");
  EXPECT_EQ(error_of([&] { option("spatial_splits").set(o, 1.0); }),
            "option --spatial-splits = 1: must be true or false");
  option("no_unsplit").set(o, true);
  EXPECT_FALSE(o.spatial_unsplit);
  option("epo_weight").set(o, std::string("plain"));
  EXPECT_EQ(o.epo_depth_weight, std::optional<bool>(false));
  option("presplit_priority").set(o, std::string("area"));
  EXPECT_FALSE(o.presplit_by_overlap);
}

// Values just outside the range: below min, above max, 0.5 where 0 means "off" but the range
// starts at 1, and for numbers NaN and infinity.
std::vector<double> out_of_range(const BuildOption& row) {
  const OptionRange& r = row.range;
  std::vector<double> v;
  if (std::isfinite(r.min)) {
    const double below = r.above_min ? r.min : r.min - 1;
    v.push_back(below == 0 && !r.zero_means.empty() ? -1 : below);
  }
  if (std::isfinite(r.max)) v.push_back(r.max + 1);
  if (!r.zero_means.empty() && r.min > 0 && row.kind == OptionKind::number) v.push_back(r.min / 2);
  if (row.kind == OptionKind::number) {
    v.push_back(std::numeric_limits<double>::quiet_NaN());
    v.push_back(std::numeric_limits<double>::infinity());
  }
  return v;
}

OptionValue value_of(const BuildOption& row, double x) {
  if (row.kind == OptionKind::integer) return std::int64_t(x);
  return x;
}

TEST(OptionTable, CheckRejectsOutOfRangeValuesOfEveryNumericRow) {
  BuildOptions base;
  base.max_leaf = 32;  // so that min_leaf's whole range passes the min_leaf <= max_leaf check
  ASSERT_EQ(check_error(base), "");
  for (const BuildOption& row : build_options()) {
    if (!row.numeric()) continue;
    int checked = 0;
    for (double x : out_of_range(row)) {
      BuildOptions o = base;
      const std::string early = error_of([&] { row.set(o, value_of(row, x)); });
      if (!early.empty()) {  // a value the field cannot hold: a negative seed
        EXPECT_NE(early.find("option " + row.flag() + " = "), std::string::npos) << early;
        continue;
      }
      ++checked;
      EXPECT_EQ(check_error(o),
                fmt::format("option {} = {}: {}", row.flag(), row.text(o), row.requirement_for(x)))
          << row.key << " = " << x;
    }
    EXPECT_FALSE(out_of_range(row).empty()) << row.key;
    if (row.key != "seed") {
      EXPECT_GT(checked, 0) << row.key;
    }
    for (const std::string& text : samples(row)) {
      BuildOptions o = base;
      row.set_text(o, text);
      EXPECT_EQ(check_error(o), "") << row.key << " = " << text;
    }
  }
}

TEST(OptionTable, MessagesNameTheFlagAndTheRange) {
  BuildOptions o;
  o.max_leaf = 40;
  EXPECT_EQ(check_error(o), "option --max-leaf = 40: must be in [1, 32]");
  o = {};
  o.min_leaf = 5;
  EXPECT_EQ(check_error(o), "option --min-leaf = 5: must be in [1, --max-leaf]");
  o = {};
  o.max_refs = 0.5;
  EXPECT_EQ(check_error(o), "option --max-refs = 0.5: must be 0 (no cap) or in [1, 8]");
  o.max_refs = 0;
  EXPECT_EQ(check_error(o), "");
  o = {};
  o.cost.c_t = 0;
  EXPECT_EQ(check_error(o), "option --ct = 0: must be > 0");
  o = {};
  o.threads = -1;
  EXPECT_EQ(check_error(o), "option --threads = -1: must be in [0, 65536] (0: all cores)");
  o = {};
  o.presplit_budget = NAN;
  EXPECT_EQ(check_error(o), "option --presplit-budget = nan: must be finite and in [0, 4]");
  o = {};
  o.cost.c_t = INFINITY;
  EXPECT_EQ(check_error(o), "option --ct = inf: must be finite and > 0");
  o = {};
  o.max_refs = -INFINITY;
  EXPECT_EQ(check_error(o), "option --max-refs = -inf: must be finite and 0 (no cap) or in [1, 8]");
}

TEST(OptionTable, SeedTakesEvery64BitValueAndNothingElse) {
  const BuildOption& seed = option("seed");
  BuildOptions o;
  seed.set_text(o, "18446744073709551615");
  EXPECT_EQ(o.seed, std::numeric_limits<std::uint64_t>::max());
  EXPECT_EQ(seed.text(o), "18446744073709551615");
  seed.set_text(o, "0");
  EXPECT_EQ(o.seed, 0u);
  const auto err = [&](const char* text) { return error_of([&] { seed.set_text(o, text); }); };
  EXPECT_EQ(err("-1"), "option --seed = -1: must be >= 0");
  EXPECT_EQ(err("18446744073709551616"),
            "option --seed = 18446744073709551616: must be at most 18446744073709551615");
  for (const char* bad : {"1.5", "1e3", "abc", "", "+3", "7 "})
    EXPECT_EQ(err(bad), fmt::format("option --seed = {}: must be an integer", bad));
  EXPECT_EQ(o.seed, 0u);  // a refused value changes nothing
}

TEST(OptionTable, TextOfAnotherKindIsRefused) {
  BuildOptions o;
  const auto err = [&](const char* key, const char* text) {
    return error_of([&] { option(key).set_text(o, text); });
  };
  EXPECT_EQ(err("bins", "8.5"), "option --bins = 8.5: must be an integer");
  EXPECT_EQ(err("alpha", "x"), "option --alpha = x: must be a number");
  EXPECT_EQ(err("spatial_splits", "1"), "option --spatial-splits = 1: must be true or false");
  EXPECT_EQ(err("epo_weight", "heavy"),
            "option --epo-weight = heavy: must be one of auto, depth, plain");
  EXPECT_EQ(err("presplit_priority", "Area"),
            "option --presplit-priority = Area: must be one of overlap, area");
  EXPECT_EQ(o.bins, BuildOptions{}.bins);
}

TEST(OptionTable, AutoResolvesToTheWeightTheBuilderUses) {
  const BuildOption& weight = option("epo_weight");
  BuildOptions o;
  EXPECT_EQ(weight.text(o), "auto");
  EXPECT_EQ(weight.text(resolved(o)), "depth");
  o.spatial_splits = true;
  EXPECT_EQ(weight.text(resolved(o)), "plain");
  weight.set_text(o, "depth");
  EXPECT_EQ(weight.text(resolved(o)), "depth");
}

TEST(OptionTable, BuildersTextNamesTheFewOrTheExceptions) {
  EXPECT_EQ(option("max_leaf").builders_text(), "all");
  EXPECT_EQ(option("alpha").builders_text(), "epo, lookahead");
  EXPECT_EQ(option("lookahead_depth").builders_text(), "lookahead");
  EXPECT_EQ(option("bins").builders_text(), "sah, sbvh, epo, lookahead");
  EXPECT_EQ(option("opt_alpha").builders_text(), "any with +opt");
  EXPECT_EQ(option("min_leaf").builders_text(), "all but embree-low");
  EXPECT_EQ(option("ct").builders_text(), "all but median, embree-low");
  EXPECT_EQ(option("threads").builders_text(), "none");
  EXPECT_TRUE(option("bins").used_by("epo"));
  EXPECT_FALSE(option("bins").used_by("median"));
}

std::string trim(const std::string& s) {
  const std::size_t a = s.find_first_not_of(' '), b = s.find_last_not_of(' ');
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

// The cells of the table under `heading` (up to the next heading) whose first cell starts with
// `prefix`; an escaped \| stays in its cell.
std::vector<std::vector<std::string>> table_rows(const std::string& text,
                                                 const std::string& heading,
                                                 const std::string& prefix) {
  std::vector<std::vector<std::string>> rows;
  const std::size_t start = text.find("\n" + heading + "\n");
  if (start == std::string::npos) return rows;
  std::istringstream in(text.substr(start + heading.size() + 2));
  for (std::string line; std::getline(in, line) && line.rfind("## ", 0) != 0;) {
    if (line.rfind("| " + prefix, 0) != 0) continue;
    std::vector<std::string> cells(1);
    for (std::size_t i = 2; i < line.size(); ++i) {
      if (line[i] == '|' && line[i - 1] != '\\')
        cells.emplace_back();
      else
        cells.back() += line[i];
    }
    cells.pop_back();  // after the closing pipe
    for (std::string& c : cells) c = trim(c);
    rows.push_back(cells);
  }
  return rows;
}

TEST(OptionTableDocs, CliMdListsEveryOptionAndNoOther) {
  const std::string doc = test::source_text("docs/cli.md");
  ASSERT_FALSE(doc.empty()) << "docs/cli.md not found under " << EPOBVH_SOURCE_DIR;
  // | `--max-leaf N` | `max_leaf` | 4 | all | meaning |
  std::map<std::string, std::vector<std::string>> documented;
  for (const auto& cells : table_rows(doc, "## Build options", "`--")) {
    ASSERT_EQ(cells.size(), 5u) << cells[0];
    const std::string flag = cells[0].substr(1, cells[0].find_first_of(" `", 1) - 1);
    EXPECT_TRUE(documented.emplace(flag, cells).second) << "twice: " << flag;
    const bool known = std::any_of(build_options().begin(), build_options().end(),
                                   [&](const BuildOption& row) { return row.flag() == flag; });
    EXPECT_TRUE(known) << "docs/cli.md documents " << flag << ", which is not in the table";
  }
  const BuildOptions d;
  for (const BuildOption& row : build_options()) {
    ASSERT_TRUE(documented.count(row.flag())) << row.flag() << " is missing from docs/cli.md";
    const auto& cells = documented.at(row.flag());
    EXPECT_EQ(cells[1], fmt::format("`{}`", row.key)) << row.flag();
    EXPECT_EQ(cells[2], row.text(d)) << row.flag() << ": documented default";
    EXPECT_EQ(cells[3], row.builders_text()) << row.flag() << ": documented builders";
  }
  EXPECT_EQ(documented.size(), build_options().size());
}

// Hand-derived cases of each kind: read by the builder, not read, read only with spatial splits or
// a pre-split budget, and the options that are never the builder's alone (costs, threads, seed).
TEST(OptionUse, UnusedReasonNamesTheBuilderAndTheMissingCondition) {
  BuildOptions plain, spatial;
  spatial.spatial_splits = true;
  EXPECT_EQ(unused_reason(option("bins"), "sah", plain), "");
  EXPECT_EQ(unused_reason(option("spatial_splits"), "sah", plain),
            "the sah builder does not use it (used by: epo, lookahead)");
  EXPECT_EQ(unused_reason(option("alpha"), "embree-high", plain),
            "the embree-high builder does not use it (used by: epo, lookahead)");
  EXPECT_NE(unused_reason(option("alpha"), "lookahead", plain).find("without --lookahead-cost epo"),
            std::string::npos);
  BuildOptions epo_cost;
  epo_cost.lookahead_epo = true;
  EXPECT_EQ(unused_reason(option("alpha"), "lookahead", epo_cost), "");
  EXPECT_NE(unused_reason(option("spatial_price"), "epo", plain).find("without spatial splits"),
            std::string::npos);
  EXPECT_EQ(unused_reason(option("spatial_price"), "epo", spatial), "");
  EXPECT_EQ(unused_reason(option("spatial_price"), "sbvh", plain), "");
  BuildOptions presplit;
  presplit.presplit_budget = 0.5;
  EXPECT_NE(unused_reason(option("presplit_priority"), "epo", plain).find("pre-split budget"),
            std::string::npos);
  EXPECT_EQ(unused_reason(option("presplit_priority"), "epo", presplit), "");
  for (const char* key : {"ct", "ci", "threads", "seed"})
    EXPECT_EQ(unused_reason(option(key), "median", plain), "") << key;
}

// The warning is right: under the default cap, pre-splits of half the triangles leave the spatial
// splits no reference, so the tree has exactly the references of the same build without spatial
// splits' extra ones; a cap of 2 lets spatial splits add references.
TEST(OptionUse, ACapThatRemovesTheSpatialBudgetIsReported) {
  const std::vector<Triangle> tris = make_builtin({"tilted", 2000, 1});
  BuildOptions o;
  o.presplit_budget = 0.5;
  o.epo_depth_weight = false;
  const std::size_t presplit_only = build(tris, "epo", o).refs.size();
  o.spatial_splits = true;
  ASSERT_EQ(o.max_refs, 1.5);
  const std::vector<std::string> warnings = option_conflicts("epo", o);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("--max-refs 1.5 leaves no room for spatial splits"),
            std::string::npos);
  EXPECT_NE(warnings[0].find("--presplit-budget 0.5"), std::string::npos);
  EXPECT_LE(build(tris, "epo", o).refs.size(), presplit_only);

  o.max_refs = 2;
  EXPECT_TRUE(option_conflicts("epo", o).empty());
  EXPECT_GT(build(tris, "epo", o).refs.size(), presplit_only);
  o.spatial_splits = false;
  o.max_refs = 1.5;
  EXPECT_TRUE(option_conflicts("epo", o).empty());  // the cap binds spatial splits only
}

// KEY=VALUE, the form of descriptions and bench configs: set through the row, refused with the
// reason for an unknown key, a missing value or a value of the wrong kind.
TEST(OptionTable, AssignmentsSetOneOption) {
  BuildOptions o;
  set_assignment(o, "max_leaf=8");
  set_assignment(o, "spatial_splits=true");
  EXPECT_EQ(o.max_leaf, 8);
  EXPECT_TRUE(o.spatial_splits);
  EXPECT_NE(error_of([&] { set_assignment(o, "leaf=8"); }).find("unknown key 'leaf'"),
            std::string::npos);
  EXPECT_NE(error_of([&] { set_assignment(o, "bins"); }).find("has no value"), std::string::npos);
  EXPECT_NE(error_of([&] { set_assignment(o, "bins=many"); }).find("--bins"), std::string::npos);
}

}  // namespace
}  // namespace epobvh
