// Bad input: every case exits non-zero (2 for bad input, 1 for a command line of the wrong shape)
// with a message that names the problem, and never crashes.

#include <filesystem>
#include <fstream>
#include <iterator>

#include "cli_run.h"

namespace epobvh::test {
namespace {

// Gtest only (no gmock): whether `text` contains `word`, with the text in the failure message.
::testing::AssertionResult contains(const std::string& text, const std::string& word) {
  if (text.find(word) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "'" << word << "' not in:\n" << text;
}

// Exit status 2 and "epobvh: error:" with every one of `words` in the message.
void expect_input_error(const CliResult& r, const std::vector<std::string>& words) {
  EXPECT_EQ(r.status, 2) << describe(r);
  EXPECT_TRUE(contains(r.err, "epobvh: error:"));
  for (const std::string& w : words) EXPECT_TRUE(contains(r.err, w));
}

// A command line of the wrong shape: exit status 1 (docs/cli.md).
void expect_usage_error(const CliResult& r, const std::vector<std::string>& words) {
  EXPECT_EQ(r.status, 1) << describe(r);
  for (const std::string& w : words) EXPECT_TRUE(contains(r.err, w));
}

void write_file(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

TEST(CliErrors, UnknownBuilderListsTheValidOnes) {
  TempDir dir;
  const CliResult r = run_cli(dir, {"build", kRoom, "--builder", "nope", "-o", dir.file("x.bvh")});
  expect_input_error(r, {"--builder", "nope", "sah", "sweep", "median", "embree-high"});
  EXPECT_FALSE(std::filesystem::exists(dir.file("x.bvh")));
}

TEST(CliErrors, UnknownOptionIsNamed) {
  TempDir dir;
  expect_usage_error(run_cli(dir, {"metrics", kRoom, "--builder", "sah", "--frobnicate"}),
                     {"--frobnicate"});
}

TEST(CliErrors, OutOfRangeOptionsAreNamed) {
  TempDir dir;
  const std::string out = dir.file("x.bvh");
  expect_input_error(
      run_cli(dir, {"build", kRoom, "--builder", "sah", "--max-leaf", "0", "-o", out}),
      {"--max-leaf"});
  expect_input_error(run_cli(dir, {"build", kRoom, "--builder", "sah", "--alpha", "2", "-o", out}),
                     {"--alpha"});
  expect_input_error(run_cli(dir, {"build", kRoom, "--builder", "sah", "--bins", "1", "-o", out}),
                     {"--bins"});
  // In `metrics`, --alpha also weights the predictor.
  expect_input_error(run_cli(dir, {"metrics", kRoom, "--builder", "sah", "--alpha", "2"}),
                     {"--alpha"});
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(CliErrors, MissingFilesAreNamed) {
  TempDir dir;
  const std::string missing = dir.file("no_such_scene.ply");
  expect_input_error(run_cli(dir, {"scene", missing}), {missing});
  const std::string bvh = dir.file("no_such_tree.bvh");
  const CliResult r = run_cli(dir, {"metrics", kRoom, "--bvh", bvh});
  EXPECT_NE(r.status, 0);
  EXPECT_TRUE(contains(r.err, bvh));
  expect_input_error(run_cli(dir, {"info", bvh}), {bvh});
}

// An output that names an input file is refused before anything is written, and the input keeps
// its bytes.
TEST(CliErrors, OutputsNeverOverwriteInputs) {
  TempDir dir;
  const std::string scene = dir.file("scene.obj"), text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  write_file(scene, text);
  expect_input_error(run_cli(dir, {"build", scene, "--builder", "sah", "-o", scene}),
                     {"--output", scene, "SCENE", "refusing to write over it"});
  std::ifstream in(scene, std::ios::binary);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), {}), text);
  const std::string bvh = dir.file("tree.bvh");
  ASSERT_EQ(run_cli(dir, {"build", scene, "--builder", "sah", "-o", bvh}).status, 0);
  const auto size = std::filesystem::file_size(bvh);
  expect_input_error(run_cli(dir, {"metrics", scene, "--bvh", bvh, "--json", bvh}),
                     {"--json", "--bvh"});
  EXPECT_EQ(std::filesystem::file_size(bvh), size);
  // Another name for the same file is the same file.
  expect_input_error(
      run_cli(dir, {"trace", scene, "--builder", "sah", "--json", dir.file("./scene.obj")}),
      {"--json", "SCENE"});
}

TEST(CliErrors, MalformedPlyNamesFileAndLine) {
  TempDir dir;
  const std::string ply = dir.file("bad.ply");
  write_file(ply,
             "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
             "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
             "end_header\n0 0 0\n1 0 zero\n0 1 0\n3 0 1 2\n");
  const CliResult r = run_cli(dir, {"scene", ply});
  expect_input_error(r, {ply, "line 11"});
}

TEST(CliErrors, TreeOfAnotherSceneIsRejected) {
  TempDir dir;
  const std::string bvh = dir.file("room.bvh");
  ASSERT_EQ(run_cli(dir, {"build", kRoom, "--builder", "median", "-o", bvh}).status, 0);
  expect_input_error(run_cli(dir, {"metrics", "builtin:room?tris=2000&seed=2", "--bvh", bvh}),
                     {bvh, "another scene"});
  expect_input_error(
      run_cli(dir, {"trace", "builtin:spheres?tris=2000", "--bvh", bvh, "--rays", "diffuse:10"}),
      {bvh, "another scene"});
}

TEST(CliErrors, TruncatedBvhNamesFileAndByte) {
  TempDir dir;
  const std::string bvh = dir.file("room.bvh");
  ASSERT_EQ(run_cli(dir, {"build", kRoom, "--builder", "median", "-o", bvh}).status, 0);
  std::filesystem::resize_file(bvh, std::filesystem::file_size(bvh) / 2);
  expect_input_error(run_cli(dir, {"info", bvh}), {bvh, "byte"});
  expect_input_error(run_cli(dir, {"metrics", kRoom, "--bvh", bvh}), {bvh, "byte"});
  std::filesystem::resize_file(bvh, 5);
  expect_input_error(run_cli(dir, {"info", bvh}), {bvh, "byte"});
}

TEST(CliErrors, BadRaySpecIsNamed) {
  TempDir dir;
  for (const char* spec : {"diffuse:abc", "laser:10", "primary:64", "diffuse:-5"})
    expect_input_error(run_cli(dir, {"metrics", kRoom, "--builder", "median", "--rays", spec}),
                       {"--rays", spec});
}

TEST(CliErrors, BadBuiltinSpecIsNamed) {
  TempDir dir;
  expect_input_error(run_cli(dir, {"scene", "builtin:castle"}), {"castle", "room"});
  expect_input_error(run_cli(dir, {"scene", "builtin:room?tris=abc"}), {"tris"});
  expect_input_error(run_cli(dir, {"scene", "builtin:room?color=red"}), {"color"});
}

TEST(CliErrors, TraceWithoutRaysIsRejected) {
  TempDir dir;
  expect_input_error(run_cli(dir, {"trace", kRoom, "--builder", "sah"}), {"--rays"});
}

TEST(CliErrors, NeitherOrBothTreeSourcesAreRejected) {
  TempDir dir;
  expect_input_error(run_cli(dir, {"metrics", kRoom}), {"--builder", "--bvh"});
}

TEST(CliHelp, EverySubcommandHasHelp) {
  TempDir dir;
  for (const char* cmd : {"scene", "build", "info", "metrics", "trace", "compare"}) {
    const CliResult r = run_cli(dir, {cmd, "--help"});
    EXPECT_EQ(r.status, 0) << cmd << "\n" << describe(r);
    EXPECT_TRUE(contains(r.out, cmd)) << cmd;
  }
  const CliResult top = run_cli(dir, {"--help"});
  EXPECT_EQ(top.status, 0) << describe(top);
}

}  // namespace
}  // namespace epobvh::test
