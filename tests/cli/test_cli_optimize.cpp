// `optimize`: a tree built, optimised and read back is valid, better in p by the library's exact
// metrics, described as a +opt tree, with a per-round log; bad options and files are refused.

#include "cli_run.h"
#include "epobvh/core/bvh_io.h"
#include "epobvh/core/scene_io.h"
#include "epobvh/core/validate.h"
#include "epobvh/metrics/epo.h"
#include "epobvh/metrics/sah.h"

namespace epobvh::test {
namespace {

TEST(CliOptimize, RoundTrip) {
  TempDir dir;
  const std::string in = dir.file("in.bvh"), out = dir.file("out.bvh"), log = dir.file("log.json");
  ASSERT_EQ(run_cli(dir, {"build", kRoom, "--builder", "median", "-o", in}).status, 0);
  const CliResult r = run_cli(dir, {"optimize", kRoom, "--bvh", in, "-o", out, "--alpha", "0.4",
                                    "--iterations", "3", "--log", log});
  ASSERT_EQ(r.status, 0) << describe(r);
  const Scene scene = load_scene(kRoom);
  const BvhFile before = read_bvh(in), after = read_bvh(out);
  EXPECT_TRUE(validate(after.bvh, scene.triangles).empty());
  const auto p = [&](const Bvh& b) { return 0.6 * sah(b, {}) + 0.4 * epo(b, scene.triangles).epo; };
  EXPECT_LT(p(after.bvh), p(before.bvh));
  EXPECT_EQ(after.builder.rfind("median+opt ", 0), 0u) << after.builder;
  EXPECT_NE(after.builder.find("opt_alpha=0.4"), std::string::npos) << after.builder;
  const nlohmann::json j = read_json(log);
  EXPECT_EQ(j["alpha"], 0.4);
  ASSERT_FALSE(j["rounds"].empty());
  EXPECT_NEAR(j["output"]["p"].get<double>(), p(after.bvh), 1e-9 * p(after.bvh));
  // The optimised tree reads back as a tree of the +opt builder.
  const CliResult info = run_cli(dir, {"info", out});
  EXPECT_EQ(info.status, 0) << describe(info);
}

TEST(CliOptimize, BadInputIsRefused) {
  TempDir dir;
  const std::string in = dir.file("in.bvh"), out = dir.file("out.bvh");
  ASSERT_EQ(run_cli(dir, {"build", kRoom, "--builder", "sah", "-o", in}).status, 0);
  CliResult r = run_cli(dir, {"optimize", kRoom, "--bvh", in, "-o", out, "--alpha", "1.5"});
  EXPECT_EQ(r.status, 2) << describe(r);
  EXPECT_NE(r.err.find("--alpha"), std::string::npos) << r.err;
  r = run_cli(dir, {"optimize", kRoom, "--bvh", in, "-o", out, "--iterations", "0"});
  EXPECT_EQ(r.status, 2) << describe(r);
  const std::string junk = dir.file("fit.json");
  std::ofstream(junk) << "not json";
  r = run_cli(dir, {"optimize", kRoom, "--bvh", in, "-o", out, "--alpha-from", junk});
  EXPECT_EQ(r.status, 2) << describe(r);
  EXPECT_NE(r.err.find("--alpha-from"), std::string::npos) << r.err;
  r = run_cli(dir, {"optimize", "builtin:tilted?tris=2000", "--bvh", in, "-o", out});
  EXPECT_EQ(r.status, 2) << describe(r);
  EXPECT_NE(r.err.find("another scene"), std::string::npos) << r.err;
  r = run_cli(dir, {"optimize", kRoom, "--bvh", in, "-o", out, "--accept-rays", "diffuse:x"});
  EXPECT_EQ(r.status, 2) << describe(r);
  EXPECT_NE(r.err.find("--accept-rays diffuse:x"), std::string::npos) << r.err;
  r = run_cli(dir, {"optimize", kRoom, "--bvh", in, "-o", out, "--treelet", "2"});
  EXPECT_EQ(r.status, 2) << describe(r);
  EXPECT_NE(r.err.find("--treelet = 2: must be 0 (none) or in [3, 8]"), std::string::npos) << r.err;
}

// --treelet: the last round rebuilds treelets; the log says which round did, the description
// carries the option, and the tree is valid and better in p than reinsertion's alone.
TEST(CliOptimize, TreeletsInTheLastRound) {
  TempDir dir;
  const std::string in = dir.file("in.bvh"), log = dir.file("log.json");
  ASSERT_EQ(run_cli(dir, {"build", kRoom, "--builder", "median", "-o", in}).status, 0);
  const Scene scene = load_scene(kRoom);
  const auto p = [&](const Bvh& b) { return 0.5 * sah(b, {}) + 0.5 * epo(b, scene.triangles).epo; };
  double p_alone = 0;
  for (const std::string treelet : {"0", "7"}) {
    const std::string out = dir.file("out" + treelet + ".bvh");
    const CliResult r = run_cli(dir, {"optimize", kRoom, "--bvh", in, "-o", out, "--iterations",
                                      "3", "--treelet", treelet, "--log", log});
    ASSERT_EQ(r.status, 0) << describe(r);
    const BvhFile after = read_bvh(out);
    EXPECT_TRUE(validate(after.bvh, scene.triangles).empty());
    const nlohmann::json rounds = read_json(log)["rounds"];
    ASSERT_EQ(rounds.size(), 3u);
    EXPECT_EQ(rounds.back()["treelets"], treelet == "7");
    EXPECT_FALSE(rounds.front()["treelets"]);
    if (treelet == "0") {
      p_alone = p(after.bvh);
      continue;
    }
    EXPECT_NE(after.builder.find("opt_treelet=7"), std::string::npos) << after.builder;
    EXPECT_NE(r.err.find("treelets rebuilt"), std::string::npos) << r.err;
    EXPECT_LT(p(after.bvh), p_alone);
  }
}

// With training rays the optimiser reports their measured cost before and after, per round too.
TEST(CliOptimize, TrainingRaysSteerTheAcceptance) {
  TempDir dir;
  const std::string in = dir.file("in.bvh"), out = dir.file("out.bvh");
  ASSERT_EQ(run_cli(dir, {"build", kRoom, "--builder", "median", "-o", in}).status, 0);
  const CliResult r = run_cli(dir, {"optimize", kRoom, "--bvh", in, "-o", out, "--accept-rays",
                                    "diffuse:3000", "--accept-seed", "5"});
  ASSERT_EQ(r.status, 0) << describe(r);
  EXPECT_NE(r.out.find("measured cost on the training rays (diffuse:3000, seed 5)"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.err.find("(kept)"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace epobvh::test
