// build -> info -> metrics round trips, checked against the library's metrics recomputed here on
// the tree the program wrote, and determinism across thread counts.

#include <cmath>
#include <cstdlib>
#include <regex>

#include "cli_run.h"
#include "epobvh/builder/build.h"
#include "epobvh/core/bvh_io.h"
#include "epobvh/core/scene_io.h"
#include "epobvh/metrics/epo.h"
#include "epobvh/metrics/sah.h"

namespace epobvh::test {
namespace {

// The SAH printed by `info` ("SAH          12.3456 (c_t ...").
double info_sah(const std::string& out) {
  std::smatch m;
  if (!std::regex_search(out, m, std::regex(R"(SAH\s+([0-9.]+))"))) return NAN;
  return std::stod(m[1]);
}

TEST(CliMetrics, BuildInfoMetricsRoundTripAgreeOnSah) {
  TempDir dir;
  const std::string bvh = dir.file("room.bvh");
  const CliResult b = run_cli(
      dir, {"build", kRoom, "--builder", "sah", "--max-leaf", "6", "--ct", "1.5", "-o", bvh});
  ASSERT_EQ(b.status, 0) << describe(b);

  // The independent computation: the tree as written, measured by the library in this process.
  const BvhFile file = read_bvh(bvh);
  const CostConstants cost{1.5, 1.0};
  const double expected = sah(file.bvh, cost);
  const Scene scene = load_scene(kRoom);
  EXPECT_EQ(file.bvh.triangle_count, scene.triangles.size());
  EXPECT_EQ(file.scene_fingerprint, fingerprint(scene.triangles));

  const CliResult info = run_cli(dir, {"info", bvh, "--ct", "1.5"});
  ASSERT_EQ(info.status, 0) << describe(info);
  EXPECT_NEAR(info_sah(info.out), expected, 5e-5) << info.out;

  const std::string from_file = dir.file("file.json"), built = dir.file("built.json");
  const CliResult m1 =
      run_cli(dir, {"metrics", kRoom, "--bvh", bvh, "--ct", "1.5", "--json", from_file});
  ASSERT_EQ(m1.status, 0) << describe(m1);
  const CliResult m2 = run_cli(dir, {"metrics", kRoom, "--builder", "sah", "--max-leaf", "6",
                                     "--ct", "1.5", "--json", built});
  ASSERT_EQ(m2.status, 0) << describe(m2);
  const nlohmann::json jf = read_json(from_file), jb = read_json(built);
  EXPECT_DOUBLE_EQ(jf["metrics"]["sah"].get<double>(), expected);
  EXPECT_DOUBLE_EQ(jb["metrics"]["sah"].get<double>(), expected);
  EXPECT_EQ(jf["metrics"]["nodes"].get<std::size_t>(), file.bvh.nodes.size());
  EXPECT_EQ(jf["tree"]["bvh_file"], bvh);
  EXPECT_EQ(jb["tree"]["builder"], "sah");
  EXPECT_EQ(jb["tree"]["options"]["max_leaf"], 6);
  // A tree read from a file reports the options it was built with, not the command's defaults.
  EXPECT_EQ(jf["tree"]["builder"], "sah");
  EXPECT_EQ(jf["tree"]["options"], jb["tree"]["options"]);
}

// scene, build and info write what they print as JSON: checked against the scene loaded and the
// tree read back and measured here.
TEST(CliMetrics, SceneBuildAndInfoWriteJson) {
  TempDir dir;
  const std::string bvh = dir.file("t.bvh"), sj = dir.file("s.json"), bj = dir.file("b.json"),
                    ij = dir.file("i.json");
  ASSERT_EQ(run_cli(dir, {"scene", kRoom, "--json", sj}).status, 0);
  ASSERT_EQ(
      run_cli(dir, {"build", kRoom, "--builder", "sah", "--max-leaf", "6", "-o", bvh, "--json", bj})
          .status,
      0);
  ASSERT_EQ(run_cli(dir, {"info", bvh, "--ct", "1.5", "--json", ij}).status, 0);
  const Scene scene = load_scene(kRoom);
  const BvhFile file = read_bvh(bvh);
  const nlohmann::json s = read_json(sj), b = read_json(bj), i = read_json(ij);
  EXPECT_EQ(s["scene"]["triangles"].get<std::size_t>(), scene.triangles.size());
  EXPECT_NEAR(s["scene"]["surface_area"].get<double>(), total_area(scene.triangles),
              1e-9 * total_area(scene.triangles));
  EXPECT_DOUBLE_EQ(b["tree"]["sah"].get<double>(), sah(file.bvh, CostConstants{1.2, 1.0}));
  EXPECT_EQ(b["tree"]["nodes"].get<std::size_t>(), file.bvh.nodes.size());
  EXPECT_EQ(b["options"]["max_leaf"], 6);
  EXPECT_EQ(b["description"], file.builder);
  EXPECT_DOUBLE_EQ(i["tree"]["sah"].get<double>(), sah(file.bvh, CostConstants{1.5, 1.0}));
  EXPECT_EQ(i["description"], file.builder);
  EXPECT_EQ(i["triangles"].get<std::size_t>(), scene.triangles.size());
}

// compare's rows carry the metrics of `metrics`: SAH, exact EPO and the predictor, checked against
// the library on the same builders' trees.
TEST(CliMetrics, CompareRowsCarryEpoAndThePredictor) {
  TempDir dir;
  const std::string json = dir.file("c.json");
  const CliResult c = run_cli(dir, {"compare", kRoom, "--builders", "sah,median", "--json", json});
  ASSERT_EQ(c.status, 0) << describe(c);
  const Scene scene = load_scene(kRoom);
  const nlohmann::json rows = read_json(json)["rows"];
  ASSERT_EQ(rows.size(), 2u);
  for (const nlohmann::json& row : rows) {
    const Bvh bvh = build(scene.triangles, row["builder"].get<std::string>(), BuildOptions{});
    const double s = sah(bvh, CostConstants{}), e = epo(bvh, scene.triangles).epo;
    EXPECT_NEAR(row["metrics"]["sah"].get<double>(), s, 1e-9 * s);
    EXPECT_NEAR(row["metrics"]["epo"]["epo"].get<double>(), e, 1e-9 * e);
    EXPECT_NEAR(row["metrics"]["predictor"].get<double>(), 0.29 * s + 0.71 * e, 1e-9 * s);
  }
}

TEST(CliMetrics, JsonHasTheDocumentedKeys) {
  TempDir dir;
  const std::string json = dir.file("m.json");
  const CliResult r = run_cli(dir, {"metrics", kRoom, "--builder", "median", "--json", json});
  ASSERT_EQ(r.status, 0) << describe(r);
  const nlohmann::json j = read_json(json);
  for (const char* k : {"spec", "triangles", "triangles_read", "zero_area_read", "non_finite_read",
                        "dropped", "zero_area_kept", "bounds", "surface_area"})
    EXPECT_TRUE(j["scene"].contains(k)) << "scene." << k;
  EXPECT_TRUE(j["scene"]["bounds"].contains("lo") && j["scene"]["bounds"].contains("hi"));
  for (const char* k : {"description", "builder", "bvh_file", "options", "build_seconds"})
    EXPECT_TRUE(j["tree"].contains(k)) << "tree." << k;
  for (const char* k : {"max_leaf", "min_leaf", "bins", "ct", "ci", "alpha", "threads", "seed"})
    EXPECT_TRUE(j["tree"]["options"].contains(k)) << "tree.options." << k;
  for (const char* k :
       {"sah", "nodes", "inner", "leaves", "refs", "max_depth", "mean_leaf_depth", "leaf_sizes"})
    EXPECT_TRUE(j["metrics"].contains(k)) << "metrics." << k;

  // The values against the scene loaded here: counts, A_P summed independently.
  const Scene scene = load_scene(kRoom);
  EXPECT_EQ(j["scene"]["spec"], kRoom);
  EXPECT_EQ(j["scene"]["triangles"].get<std::size_t>(), scene.triangles.size());
  double area = 0;
  for (const Triangle& t : scene.triangles) area += t.area();
  EXPECT_NEAR(j["scene"]["surface_area"].get<double>(), area, 1e-9 * area);
  const auto& m = j["metrics"];
  EXPECT_EQ(m["nodes"].get<int>(), m["inner"].get<int>() + m["leaves"].get<int>());
  std::uint64_t leaves = 0, refs = 0;
  const auto sizes = m["leaf_sizes"].get<std::vector<std::uint64_t>>();
  for (std::size_t k = 0; k < sizes.size(); ++k) leaves += sizes[k], refs += k * sizes[k];
  EXPECT_EQ(leaves, m["leaves"].get<std::uint64_t>());
  EXPECT_EQ(refs, m["refs"].get<std::uint64_t>());
}

TEST(CliMetrics, EpoMatchesLibraryAndBreakdownSumsToIt) {
  TempDir dir;
  const std::string bvh = dir.file("t.bvh"), json = dir.file("m.json"), csv = dir.file("b.csv");
  ASSERT_EQ(run_cli(dir, {"build", kRoom, "--builder", "sweep", "-o", bvh}).status, 0);
  const CliResult r =
      run_cli(dir, {"metrics", kRoom, "--bvh", bvh, "--json", json, "--epo-breakdown", csv});
  ASSERT_EQ(r.status, 0) << describe(r);
  const nlohmann::json j = read_json(json);
  const double reported = j["metrics"]["epo"]["epo"].get<double>();

  const EpoResult expected = epo(read_bvh(bvh).bvh, load_scene(kRoom).triangles);
  EXPECT_GT(expected.epo, 0);
  EXPECT_DOUBLE_EQ(reported, expected.epo);

  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  ASSERT_NE(line.find("contribution"), std::string::npos) << line;
  double sum = 0;
  std::size_t rows = 0;
  while (std::getline(in, line)) {
    sum += std::strtod(line.substr(line.rfind(',') + 1).c_str(), nullptr);
    ++rows;
  }
  EXPECT_EQ(rows, j["metrics"]["nodes"].get<std::size_t>());
  EXPECT_NEAR(sum, reported, 1e-9 * reported);
}

TEST(CliMetrics, DiffuseRaysAgreeWithEmbree) {
  TempDir dir;
  const std::string json = dir.file("m.json");
  const CliResult r = run_cli(
      dir, {"metrics", kRoom, "--builder", "sah", "--rays", "diffuse:2000", "--json", json});
  ASSERT_EQ(r.status, 0) << describe(r);
  const nlohmann::json rays = read_json(json)["rays"];
  ASSERT_EQ(rays.size(), 1u);
  EXPECT_EQ(rays[0]["kind"], "diffuse");
  EXPECT_EQ(rays[0]["rays"], 2000);
  EXPECT_GT(rays[0]["m_mean"].get<double>(), 0);
  ASSERT_TRUE(rays[0]["embree_agreement"].is_number()) << rays[0].dump();
  EXPECT_GE(rays[0]["embree_agreement"].get<double>(), 0.9999);
}

// The JSON without wall-clock times and the thread count itself.
nlohmann::json without_timing(nlohmann::json j) {
  j["tree"].erase("build_seconds");
  j["tree"]["options"].erase("threads");
  j["metrics"].erase("sah_seconds");
  j["metrics"].erase("epo_seconds");
  for (auto& s : j["rays"])
    for (const char* k :
         {"trace_seconds", "mrays_per_second", "embree_seconds", "embree_mrays_per_second"})
      s.erase(k);
  return j;
}

TEST(CliMetrics, SameBitsForOneAndTwoThreads) {
  TempDir dir;
  std::string dumps[2];
  for (int t = 1; t <= 2; ++t) {
    const std::string json = dir.file("t" + std::to_string(t) + ".json");
    const CliResult r =
        run_cli(dir, {"metrics", kRoom, "--builder", "sah", "--rays", "diffuse:500,ao:300",
                      "--threads", std::to_string(t), "--json", json});
    ASSERT_EQ(r.status, 0) << describe(r);
    dumps[t - 1] = without_timing(read_json(json)).dump();
  }
  EXPECT_EQ(dumps[0], dumps[1]);
}

// docs/metrics.md: a .bvh file whose child box leaves its parent's is refused by `metrics --bvh`
// (its traversal would miss triangles), while `info`, given no scene, reads it.
TEST(CliMetrics, ATreeWhoseChildLeavesItsParentIsRefusedButInfoReadsIt) {
  TempDir dir;
  const std::string good = dir.file("good.bvh"), bad = dir.file("bad.bvh");
  ASSERT_EQ(run_cli(dir, {"build", kRoom, "--builder", "sah", "-o", good}).status, 0);
  BvhFile f = read_bvh(good);
  ASSERT_EQ(f.bvh.nodes[0].count, 0u);
  const std::uint32_t child = f.bvh.nodes[0].index;
  f.bvh.nodes[child].bounds.hi.x = f.bvh.nodes[0].bounds.hi.x + 10;
  write_bvh(bad, f);
  const CliResult m = run_cli(dir, {"metrics", kRoom, "--bvh", bad});
  EXPECT_EQ(m.status, 2) << describe(m);
  EXPECT_NE(m.err.find(bad + ": invalid tree"), std::string::npos) << m.err;
  const CliResult info = run_cli(dir, {"info", bad});
  EXPECT_EQ(info.status, 0) << describe(info);
}

}  // namespace
}  // namespace epobvh::test
