// What a hostile but realistic user tries: huge coordinates, cameras and ray files; costs and
// seeds out of range on every command; a fit that overflows; paths of the wrong kind; sizes that
// cannot fit in memory. Each must be an error naming the file, line, byte or option with the
// documented exit status (docs/cli.md, "Exit status"), never a crash, an abort or a silent number.

#include <fmt/format.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>

#include "cli_run.h"

namespace epobvh::test {
namespace {

::testing::AssertionResult contains(const std::string& text, const std::string& word) {
  if (text.find(word) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "'" << word << "' not in:\n" << text;
}

void expect_status(const CliResult& r, int status, const std::vector<std::string>& words) {
  EXPECT_EQ(r.status, status) << describe(r);
  EXPECT_TRUE(contains(r.err, "epobvh: error:"));
  for (const std::string& w : words) EXPECT_TRUE(contains(r.err, w));
}

void write_file(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

// A triangle with a corner at 1e19, as in the reports of Embree's 'ray.valid()' assertion.
std::string huge_scene(const TempDir& dir) {
  const std::string path = dir.file("huge.obj");
  write_file(path, "v -1e19 0 0\nv 1e19 0 0\nv 0 1e19 0\nv 0 0 1\nf 1 2 3\nf 1 2 4\n");
  return path;
}

TEST(CliReliability, HugeScenesAreRefusedByEveryCommand) {
  TempDir dir;
  const std::string scene = huge_scene(dir);
  const std::vector<std::vector<std::string>> commands = {
      {"scene", scene},
      {"build", scene, "--builder", "sbvh", "-o", dir.file("t.bvh")},
      {"metrics", scene, "--builder", "epo", "--spatial-splits", "--rays", "diffuse:100"},
      {"metrics", scene, "--builder", "sah", "--rays", "diffuse:100", "--no-embree-check"},
      {"trace", scene, "--builder", "sah", "--rays", "primary:8x8"},
      {"compare", scene, "--builders", "sah"}};
  for (const auto& args : commands)
    expect_status(run_cli(dir, args), 2,
                  {scene + ": line 5: vertex (-1e+19, 0, 0) is outside the coordinate range"});
}

TEST(CliReliability, CamerasOutsideTheRangeOrRepeatedAreRefused) {
  TempDir dir;
  for (const char* camera : {"eye=1e19,0,1 target=0,0,0", "eye=0,0,1 target=0,3e13,0"})
    expect_status(run_cli(dir, {"metrics", kRoom, "--builder", "sah", "--rays", "primary:8x8",
                                "--camera", camera}),
                  2, {"--camera:", "is outside the coordinate range"});
  expect_status(run_cli(dir, {"trace", kRoom, "--builder", "sah", "--rays", "primary:8x8",
                              "--camera", "eye=0,0,5 eye=1,1,5"}),
                2, {"--camera: key 'eye' given twice"});
  const std::string file = dir.file("cam.txt");
  write_file(file, "eye=1,2,30\nfov=40\nfov=50\n");
  expect_status(run_cli(dir, {"trace", kRoom, "--builder", "sah", "--rays", "primary:8x8",
                              "--camera-file", file}),
                2, {file + ":3: key 'fov' given twice"});
}

// A saved ray file whose fourth ray gets a direction of 1e30 (Embree would assert on it): the
// file and the ray's byte are named, with and without the Embree check.
TEST(CliReliability, RayFilesWithHugeDirectionsAreRefused) {
  TempDir dir;
  const std::string rays = dir.file("rays.bin");
  ASSERT_EQ(run_cli(dir, {"trace", kRoom, "--builder", "sah", "--rays", "diffuse:10", "--save-rays",
                          rays, "--no-embree-check"})
                .status,
            0);
  std::string bytes = read_text(rays);
  // 24 bytes of file header, 32 of set header, 3 rays of 32, then org (12) and tmin (4): dir.y
  // is 4 bytes further.
  const std::size_t at = 24 + 32 + 3 * 32;
  const float huge = 1e30f;
  std::memcpy(bytes.data() + at + 16 + 4, &huge, 4);
  write_file(rays, bytes);
  for (const bool check : {true, false}) {
    std::vector<std::string> args = {"metrics", kRoom, "--builder", "sah", "--ray-file", rays};
    if (!check) args.push_back("--no-embree-check");
    expect_status(run_cli(dir, args), 2, {rays + ": byte " + std::to_string(at), "out-of-range"});
  }
}

// A unit quad at x = 1e9 is inside the range, but floats there are 64 apart: the diffuse rays
// cannot leave the surface and the default camera cannot look at it. Both say so.
TEST(CliReliability, FloatResolutionThatCannotWorkIsAnError) {
  TempDir dir;
  const std::string quad = dir.file("far.obj");
  write_file(quad, "v 1e9 0 0\nv 1e9 1 0\nv 1e9 1 1\nv 1e9 0 1\nf 1 2 3 4\n");
  expect_status(run_cli(dir, {"metrics", quad, "--builder", "sah", "--rays", "diffuse:100"}), 2,
                {"diffuse rays: the scene reaches 1e+09, where floats are 64 apart"});
  expect_status(run_cli(dir, {"trace", quad, "--builder", "sah", "--rays", "primary:8x8",
                              "--no-embree-check"}),
                2, {"primary rays: the default camera", "64 each"});
  // A camera of its own, far enough away, sees the quad.
  const CliResult r = run_cli(dir, {"trace", quad, "--builder", "sah", "--rays", "primary:8x8",
                                    "--camera", "eye=1.0001e9,0.5,0.5 target=1e9,0.5,0.5"});
  ASSERT_EQ(r.status, 0) << describe(r);
  EXPECT_TRUE(contains(r.out, "| primary | 64 |"));
}

// --ct and --ci are checked by one rule on every command that takes them (info printed SAH nan).
TEST(CliReliability, CostsAreCheckedOnEveryCommand) {
  TempDir dir;
  const std::string bvh = dir.file("t.bvh");
  ASSERT_EQ(run_cli(dir, {"build", kRoom, "--builder", "sah", "-o", bvh}).status, 0);
  const std::vector<std::vector<std::string>> commands = {
      {"info", bvh},
      {"build", kRoom, "--builder", "sah", "-o", dir.file("u.bvh")},
      {"metrics", kRoom, "--bvh", bvh},
      {"trace", kRoom, "--bvh", bvh, "--rays", "diffuse:10"},
      {"compare", kRoom, "--builders", "sah"}};
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"--ct", "nan"}, {"--ct", "inf"}, {"--ci", "-1"}, {"--ci", "0"}};
  for (auto args : commands)
    for (const auto& [flag, value] : bad) {
      std::vector<std::string> a = args;
      a.insert(a.end(), {flag, value});
      const std::string why =
          value == "nan" || value == "inf" ? "must be finite and > 0" : "must be > 0";
      expect_status(run_cli(dir, a), 2, {"option " + flag + " = " + value + ": " + why});
    }
}

TEST(CliReliability, CountsAndSeedsAreCheckedNotWrapped) {
  TempDir dir;
  const std::vector<std::pair<std::string, std::string>> bad = {{"--worst", "-1"},
                                                                {"--worst", "abc"},
                                                                {"--seed", "-1"},
                                                                {"--seed", "1e3"},
                                                                {"--seed", "18446744073709551616"}};
  for (const auto& [flag, value] : bad)
    expect_status(run_cli(dir, {"metrics", kRoom, "--builder", "sah", flag, value}), 2,
                  {"option " + flag + " = " + value + ": must be"});
  expect_status(run_cli(dir, {"scene", "builtin:room?seed=18446744073709551616"}), 2,
                {"seed = '18446744073709551616'"});
  expect_status(
      run_cli(dir, {"metrics", kRoom, "--builder", "sah", "--rays", "primary:65536x65536"}), 2,
      {"larger than 16384 pixels on a side"});
  expect_status(run_cli(dir, {"metrics", kRoom, "--builder", "sah", "--rays",
                              "primary:16384x16384,diffuse:1"}),
                2, {"more than 268435456 rays in all"});
}

// One m of 1e300 in one group: that group is an error (no -nan, no alpha), the other group is
// fitted, and the exit status says that a group failed.
TEST(CliReliability, FitWithNonFiniteResultsFailsThatGroup) {
  TempDir dir;
  const std::string csv = dir.file("r.csv"), json = dir.file("fit.json");
  std::string text = "scene,rays,sah,epo,m_mean\n";
  for (int i = 0; i < 8; ++i) {
    const double sah = 10 + i, epo = 5 + (i * 7) % 5;
    text += fmt::format("room,diffuse,{},{},{}\n", sah, epo,
                        i == 3 ? 1e300 : 0.7 * sah + 0.3 * epo + 0.01 * i);
    text +=
        fmt::format("hall,diffuse,{},{},{}\n", sah, epo, 0.5 * sah + 0.5 * epo + 0.02 * (i % 3));
  }
  write_file(csv, text);
  const CliResult r = run_cli(dir, {"fit", csv, "--json", json});
  expect_status(r, 2, {csv + ": 1 of 2 groups could not be fitted: room / diffuse"});
  const std::size_t room = r.out.find("## room"), hall = r.out.find("## hall");
  ASSERT_NE(room, std::string::npos);
  ASSERT_NE(hall, std::string::npos);
  const std::string failed = r.out.substr(room, hall > room ? hall - room : std::string::npos);
  EXPECT_TRUE(contains(failed, "cannot fit: fit: m = k*p gives non-finite results"));
  EXPECT_FALSE(contains(failed, "alpha ="));
  EXPECT_TRUE(contains(r.out.substr(hall), "alpha ="));
  const nlohmann::json j = read_json(json);
  ASSERT_EQ(j.size(), 2u);
  for (const nlohmann::json& g : j)
    EXPECT_EQ(g.contains("error"), g["scene"] == "room") << g.dump();
  for (const char* scale : {"-1", "nan", "inf"})
    expect_status(
        run_cli(dir, {"fit", csv, "--scene", "hall", "--loss", "huber", "--loss-scale", scale}), 2,
        {std::string("option --loss-scale = ") + scale + ": must be"});
}

TEST(CliReliability, OutputFolderThatIsAFileIsNamed) {
  TempDir dir;
  const std::string file = dir.file("afile");
  write_file(file, "x");
  const std::string config = dir.file("c.toml");
  write_file(config,
             "[[scene]]\nspec = \"builtin:room?tris=300\"\n[[rays]]\ntype = \"diffuse\"\ncount = "
             "10\n[[builder]]\nname = \"sah\"\n");
  expect_status(run_cli(dir, {"experiment", "run", config, "--out", file}), 2,
                {file + " exists and is not a folder"});
  EXPECT_EQ(read_text(file), "x");
}

// docs/cli.md's table lists exactly the statuses 0-4, and a command of each kind gets its
// status (3 in OutOfMemoryIsStatus3; 4, an internal error, has no command that reaches it).
TEST(CliReliability, ExitStatusesAreTheDocumentedTable) {
  TempDir dir;
  std::set<int> documented;
  const std::string doc = source_text("docs/cli.md");
  const std::string table = doc.substr(doc.find("## Exit status"));
  const std::regex row(R"(\n\| (\d+) \|)");
  for (auto it = std::sregex_iterator(table.begin(), table.end(), row);
       it != std::sregex_iterator(); ++it)
    documented.insert(std::stoi((*it)[1]));
  EXPECT_EQ(documented, (std::set<int>{0, 1, 2, 3, 4}));

  EXPECT_EQ(run_cli(dir, {"scene", kRoom}).status, 0);
  EXPECT_EQ(run_cli(dir, {"--version"}).status, 0);
  expect_status(run_cli(dir, {"bogus"}), 1, {"unknown command 'bogus'"});
  expect_status(run_cli(dir, {"experiment", "bogus"}), 1, {"unknown command 'experiment bogus'"});
  expect_status(run_cli(dir, {"metrics", kRoom, "--builder", "sah", "--frobnicate"}), 1,
                {"--frobnicate"});
  expect_status(run_cli(dir, {"metrics", "--builder", "sah"}), 1, {"SCENE is required"});
  // Formerly CLI11's conversion error, 104.
  const std::string csv = dir.file("r.csv");
  write_file(csv, "scene,rays,sah,epo,m_mean\nroom,diffuse,1,2,3\n");
  expect_status(run_cli(dir, {"fit", csv, "--loss-scale", "abc"}), 2,
                {"option --loss-scale = abc: must be a number"});
  expect_status(run_cli(dir, {"metrics", kRoom, "--bvh", dir.file("none.bvh")}), 2, {"none.bvh"});
}

// 2^28 primary rays need 8 GiB: beyond a 2 GiB address space, a clear out-of-memory status.
// AddressSanitizer reserves far more address space than that to start at all.
TEST(CliReliability, OutOfMemoryIsStatus3) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "an address-space limit cannot be tested under AddressSanitizer";
#endif
  TempDir dir;
  const CliResult oom = run_program(
      dir, {"/bin/sh", "-c",
            std::string("ulimit -v 2000000; exec ") + EPOBVH_CLI + " trace '" + kRoom +
                "' --builder sah --rays primary:16384x16384 --no-embree-check --threads 1"});
  expect_status(oom, 3, {"out of memory"});
}

}  // namespace
}  // namespace epobvh::test
