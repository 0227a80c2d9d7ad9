// --width on build, metrics and trace: a wide tree written as version 2 and read back, its metrics
// against the library's recomputed here on the tree the program wrote, bad widths refused.

#include "cli_run.h"
#include "epobvh/core/bvh_io.h"
#include "epobvh/core/scene_io.h"
#include "epobvh/metrics/wide_metrics.h"

namespace epobvh::test {
namespace {

TEST(CliWide, BuildWritesVersion2AndMetricsReadIt) {
  TempDir dir;
  const std::string bvh = dir.file("room4.bvh");
  const CliResult b = run_cli(dir, {"build", kRoom, "--builder", "sah", "--width", "4", "-o", bvh});
  ASSERT_EQ(b.status, 0) << describe(b);
  EXPECT_NE(b.out.find("BVH4"), std::string::npos) << b.out;
  const BvhFile file = read_bvh(bvh);
  ASSERT_TRUE(file.wide.has_value());
  EXPECT_EQ(file.wide->width, 4u);
  EXPECT_NE(file.builder.find("width=4 wide_max_leaf=4"), std::string::npos) << file.builder;
  const Scene scene = load_scene(kRoom);
  const double sah = wide_sah(*file.wide, {});
  const double epo = wide_epo(*file.wide, scene.triangles, {}).epo;

  const std::string from_file = dir.file("file.json"), built = dir.file("built.json");
  const CliResult m1 = run_cli(dir, {"metrics", kRoom, "--bvh", bvh, "--json", from_file});
  ASSERT_EQ(m1.status, 0) << describe(m1);
  const CliResult m2 = run_cli(dir, {"metrics", kRoom, "--builder", "sah", "--width", "4", "--json",
                                     built, "--rays", "diffuse:3000"});
  ASSERT_EQ(m2.status, 0) << describe(m2);
  for (const std::string& path : {from_file, built}) {
    const nlohmann::json m = read_json(path)["metrics"];
    EXPECT_EQ(m["width"], 4);
    EXPECT_EQ(m["sah"].get<double>(), sah);
    EXPECT_EQ(m["epo"]["epo"].get<double>(), epo);
    EXPECT_EQ(m["nodes"], file.wide->nodes.size());
  }
  const nlohmann::json rays = read_json(built)["rays"];
  ASSERT_EQ(rays.size(), 1u);
  EXPECT_EQ(rays[0]["embree_agreement"].get<double>(), 1.0);

  const CliResult info = run_cli(dir, {"info", bvh});
  ASSERT_EQ(info.status, 0) << describe(info);
  EXPECT_NE(info.out.find("BVH4"), std::string::npos) << info.out;
}

TEST(CliWide, TraceCountsFewerNodeVisitsThanTheBinaryTree) {
  TempDir dir;
  const std::string binary = dir.file("b.json"), wide = dir.file("w.json");
  for (const auto& [width, json] : {std::pair{"2", binary}, std::pair{"8", wide}}) {
    const CliResult r = run_cli(dir, {"trace", kRoom, "--builder", "sah", "--width", width,
                                      "--rays", "diffuse:3000", "--json", json});
    ASSERT_EQ(r.status, 0) << describe(r);
  }
  const nlohmann::json b = read_json(binary)["trees"][0]["rays"][0];
  const nlohmann::json w = read_json(wide)["trees"][0]["rays"][0];
  EXPECT_LT(w["inner_per_ray"].get<double>(), b["inner_per_ray"].get<double>());
  EXPECT_EQ(w["hits"], b["hits"]);
  EXPECT_EQ(w["embree_agreement"].get<double>(), 1.0);
}

TEST(CliWide, BadWidthsAndUnusedLeafLimitsAreRefused) {
  TempDir dir;
  CliResult r = run_cli(dir, {"metrics", kRoom, "--builder", "sah", "--width", "3"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("option --width = 3: must be one of 2, 4, 8"), std::string::npos) << r.err;
  r = run_cli(
      dir, {"build", kRoom, "--builder", "sah", "--wide-max-leaf", "2", "-o", dir.file("x.bvh")});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--wide-max-leaf"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--width 4 or 8"), std::string::npos) << r.err;
  // --width 2 is the binary tree, which every builder makes: accepted.
  r = run_cli(dir, {"metrics", kRoom, "--builder", "median", "--width", "2"});
  EXPECT_EQ(r.status, 0) << describe(r);
  r = run_cli(dir, {"compare", kRoom, "--builders", "sah", "--width", "4"});
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("compare measures binary trees"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace epobvh::test
