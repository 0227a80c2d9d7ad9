// A tiny experiment (2 scenes x 3 trees x 2 ray sets): the rows and columns it writes, their
// values against direct calls of the library, resume after a lost cell, and the same results with
// 1 and 2 threads.

#include "epobvh/experiments/run.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "epobvh/builder/build.h"
#include "epobvh/builder/collapse.h"
#include "epobvh/core/parallel.h"
#include "epobvh/core/scene_io.h"
#include "epobvh/experiments/config.h"
#include "epobvh/experiments/results.h"
#include "epobvh/metrics/embree_reference.h"
#include "epobvh/metrics/epo.h"
#include "epobvh/metrics/ray_stats.h"
#include "epobvh/metrics/rays.h"
#include "epobvh/metrics/sah.h"
#include "epobvh/metrics/trace.h"
#include "epobvh/metrics/wide_metrics.h"
#include "test_support.h"

namespace epobvh {
namespace {

const char* tiny = R"(
[costs]
ct = 1.5
ci = 1.0

[[scene]]
spec = "builtin:room?tris=400&seed=2"

[[scene]]
spec = "builtin:soup?tris=300&seed=5"

[[rays]]
type = "diffuse"
count = 400
seed = 3

[[rays]]
type = "primary"
width = 12
height = 9
seed = 4

[[builder]]
name = "sah"
max_leaf = [1, 4]

[[builder]]
name = "median"
max_leaf = 2
)";

ExperimentConfig tiny_config() { return parse_config_text(tiny, "tiny.toml"); }

nlohmann::json read_json(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

std::vector<std::string> lines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> out;
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

// The results without the timing columns, which differ between runs.
nlohmann::json without_times(nlohmann::json rows) {
  for (auto& r : rows)
    for (const std::string& c : result_columns())
      if (is_timing_column(c)) r.erase(c);
  return rows;
}

TEST(ExperimentRun, RowsColumnsAndValuesEqualDirectCalls) {
  test::TempDir dir;
  const std::string out = dir.file("out");
  const RunSummary s = run_experiment(tiny_config(), out, {.threads = 2, .progress = nullptr});
  EXPECT_EQ(s.cells, 6u);
  EXPECT_EQ(s.computed, 6u);
  EXPECT_EQ(s.rows, 12u);

  // The CSV: the documented header and one line per scene x tree x ray set.
  const auto csv = lines(out + "/results.csv");
  ASSERT_EQ(csv.size(), 13u);
  std::string header;
  for (const std::string& c : result_columns()) header += (header.empty() ? "" : ",") + c;
  EXPECT_EQ(csv[0], header);

  const nlohmann::json rows = read_json(out + "/results.json");
  ASSERT_EQ(rows.size(), 12u);
  const CostConstants cost{1.5, 1.0};
  const char* scenes[] = {"builtin:room?tris=400&seed=2", "builtin:soup?tris=300&seed=5"};
  const char* builders_[] = {"sah", "sah", "median"};
  const int leaf[] = {1, 4, 2};
  std::size_t i = 0;
  for (int sc = 0; sc < 2; ++sc) {
    const Scene scene = load_scene(scenes[sc]);
    RayOptions diffuse_options, primary_options;
    diffuse_options.seed = 3;
    primary_options.seed = 4;
    const std::vector<RaySet> sets = {
        generate_rays(scene.triangles, parse_ray_spec("diffuse:400").front(), diffuse_options),
        generate_rays(scene.triangles, parse_ray_spec("primary:12x9").front(), primary_options)};
    const EmbreeReference embree(scene.triangles);
    for (int t = 0; t < 3; ++t) {
      BuildOptions o;
      o.cost = cost;
      o.max_leaf = leaf[t];
      const Bvh bvh = build(scene.triangles, builders_[t], o);
      EpoOptions eo;
      eo.cost = cost;
      const double epo_value = epo(bvh, scene.triangles, eo).epo;
      const Traverser tree(bvh, scene.triangles);
      for (int r = 0; r < 2; ++r, ++i) {
        const nlohmann::json& row = rows[i];
        SCOPED_TRACE(row.dump());
        // Every column, in order, in every row of the JSON.
        std::vector<std::string> keys;
        for (auto it = row.begin(); it != row.end(); ++it) keys.push_back(it.key());
        EXPECT_EQ(keys.size(), result_columns().size());
        EXPECT_EQ(row["scene"], sc == 0 ? "room" : "soup");
        EXPECT_EQ(row["builder"], builders_[t]);
        EXPECT_EQ(row["max_leaf"], leaf[t]);
        EXPECT_EQ(row["rays"], r == 0 ? "diffuse" : "primary");
        EXPECT_EQ(row["triangles"], scene.triangles.size());
        EXPECT_EQ(row["sah"].get<double>(), sah(bvh, cost));
        EXPECT_EQ(row["epo"].get<double>(), epo_value);
        EXPECT_EQ(row["nodes"], bvh.nodes.size());
        EXPECT_EQ(row["refs"], bvh.refs.size());

        const TraceCounts counts = trace(tree, sets[r]);
        const RayTypeStats st = ray_stats(sets[r], counts, cost);
        EXPECT_EQ(row["ray_count"], sets[r].rays.size());
        EXPECT_EQ(row["m_mean"].get<double>(), st.mean_cost);
        EXPECT_EQ(row["nodes_per_ray"].get<double>(), st.mean_inner);
        EXPECT_EQ(row["tris_per_ray"].get<double>(), st.mean_tris);
        EXPECT_EQ(row["lcv"].get<double>(), st.lcv);
        EXPECT_NEAR(row["m_mean"].get<double>(), 1.5 * st.mean_inner + 1.0 * st.mean_tris,
                    1e-12 * st.mean_cost);
        EXPECT_EQ(row["embree_agreement"].get<double>(),
                  agreement(sets[r], counts, embree.trace(sets[r])));
        EXPECT_GT(row["embree_agreement"].get<double>(), 0.99);
      }
    }
  }
}

// `width` is a grid key: the BVH4 and BVH8 rows are the collapsed trees' wide metrics and counts.
TEST(ExperimentRun, WidthRowsMeasureTheCollapsedTree) {
  const char* config = R"(
[[scene]]
spec = "builtin:room?tris=400&seed=2"

[[rays]]
type = "diffuse"
count = 400
seed = 3

[[builder]]
name = "sah"
width = [2, 4, 8]
)";
  test::TempDir dir;
  run_experiment(parse_config_text(config, "wide.toml"), dir.file("out"),
                 {.threads = 2, .progress = nullptr});
  const nlohmann::json rows = read_json(dir.file("out") + "/results.json");
  ASSERT_EQ(rows.size(), 3u);
  const Scene scene = load_scene("builtin:room?tris=400&seed=2");
  RayOptions ro;
  ro.seed = 3;
  const RaySet set = generate_rays(scene.triangles, parse_ray_spec("diffuse:400").front(), ro);
  const Bvh bvh = build(scene.triangles, "sah", {});
  EXPECT_EQ(rows[0]["tree"], "sah width=2");
  EXPECT_EQ(rows[0]["sah"].get<double>(), sah(bvh, {}));
  for (int k = 1; k < 3; ++k) {
    SCOPED_TRACE(rows[k].dump());
    const std::uint32_t width = k == 1 ? 4 : 8;
    EXPECT_EQ(rows[k]["width"], width);
    const WideBvh w = collapse(bvh, {.width = width});
    EXPECT_EQ(rows[k]["sah"].get<double>(), wide_sah(w, {}));
    EXPECT_EQ(rows[k]["epo"].get<double>(), wide_epo(w, scene.triangles, {}).epo);
    const RayTypeStats st = ray_stats(set, trace(WideTraverser(w, scene.triangles), set), {});
    EXPECT_EQ(rows[k]["nodes_per_ray"].get<double>(), st.mean_inner);
    EXPECT_EQ(rows[k]["m_mean"].get<double>(), st.mean_cost);
    EXPECT_LT(st.mean_inner, rows[0]["nodes_per_ray"].get<double>());
    EXPECT_EQ(rows[k]["embree_agreement"].get<double>(), 1.0);
  }
}

TEST(ExperimentRun, ResumeRecomputesOnlyTheLostCell) {
  test::TempDir dir;
  const std::string out = dir.file("out");
  const ExperimentConfig c = tiny_config();
  const RunOptions quiet{.threads = 2, .progress = nullptr};
  run_experiment(c, out, quiet);
  const nlohmann::json first = read_json(out + "/results.json");

  std::vector<std::filesystem::path> cells;
  for (const auto& e : std::filesystem::directory_iterator(out + "/cells"))
    cells.push_back(e.path());
  ASSERT_EQ(cells.size(), 6u);
  std::sort(cells.begin(), cells.end());

  const RunSummary again = run_experiment(c, out, quiet);
  EXPECT_EQ(again.computed, 0u);
  EXPECT_EQ(again.skipped, 6u);
  EXPECT_EQ(read_json(out + "/results.json"), first);  // the same cells, the same bytes

  std::filesystem::remove(cells[2]);
  const RunSummary resumed = run_experiment(c, out, quiet);
  EXPECT_EQ(resumed.computed, 1u);
  EXPECT_EQ(resumed.skipped, 5u);
  EXPECT_TRUE(std::filesystem::exists(cells[2]));
  EXPECT_EQ(without_times(read_json(out + "/results.json")), without_times(first));

  // A cell that holds another key (edited, or a hash collision) is not trusted.
  { std::ofstream(cells[0]) << R"({"key": "something else", "rows": []})"; }
  EXPECT_EQ(run_experiment(c, out, quiet).computed, 1u);
}

TEST(ExperimentRun, ChangingTheConfigRecomputesOnlyWhatItChanges) {
  test::TempDir dir;
  const std::string out = dir.file("out");
  ExperimentConfig c = tiny_config();
  run_experiment(c, out, {.threads = 2, .progress = nullptr});
  // One more tree: only its two cells are new. Other costs: every cell is new.
  std::string more = std::string(tiny) + "\n[[builder]]\nname = \"sweep\"\n";
  const RunSummary grown = run_experiment(parse_config_text(more, "tiny.toml"), out,
                                          {.threads = 2, .progress = nullptr});
  EXPECT_EQ(grown.computed, 2u);
  EXPECT_EQ(grown.rows, 16u);
  c.cost.c_t = 2.0;
  for (TreeSpec& t : c.trees) t.options.cost = c.cost;
  EXPECT_EQ(run_experiment(c, out, {.threads = 2, .progress = nullptr}).computed, 6u);
}

TEST(ExperimentRun, SameResultsWithOneAndTwoThreads) {
  test::TempDir dir;
  const ExperimentConfig c = tiny_config();
  run_experiment(c, dir.file("one"), {.threads = 1, .progress = nullptr});
  run_experiment(c, dir.file("two"), {.threads = 2, .progress = nullptr});
  const nlohmann::json one = without_times(read_json(dir.file("one") + "/results.json"));
  const nlohmann::json two = without_times(read_json(dir.file("two") + "/results.json"));
  ASSERT_EQ(one.size(), 12u);
  EXPECT_EQ(one, two);
}

}  // namespace
}  // namespace epobvh
