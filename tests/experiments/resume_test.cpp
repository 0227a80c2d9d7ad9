// What a re-run may trust and what it must not: a scene file edited in place (same size), a stale
// fingerprint record, an edited ray cache; what a run refuses before it writes anything: a folder
// of another experiment, an input inside the results folder, a missing or broken scene.

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>

#include "epobvh/builder/build.h"
#include "epobvh/core/error.h"
#include "epobvh/core/scene_io.h"
#include "epobvh/experiments/cells.h"
#include "epobvh/experiments/config.h"
#include "epobvh/experiments/run.h"
#include "epobvh/metrics/rays.h"
#include "epobvh/metrics/sah.h"
#include "test_support.h"

namespace epobvh {
namespace {

namespace fs = std::filesystem;

std::string text_of(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

nlohmann::json rows_of(const std::string& out) {
  std::ifstream in(out + "/results.json");
  return nlohmann::json::parse(in);
}

// 40 unit triangles on a diagonal; `shift` moves the first vertex, which keeps the file's size
// when it is one digit.
std::string write_obj(const std::string& path, char shift) {
  std::string obj = "v 0.00 0.00 0.0" + std::string(1, shift) + "\n";
  for (int i = 0; i < 40; ++i)
    obj += "v " + std::to_string(i % 7) + ".25 " + std::to_string(i % 5) + ".50 " +
           std::to_string(i % 3) + ".75\n";
  for (int i = 1; i + 2 <= 41; ++i)
    obj +=
        "f " + std::to_string(i) + " " + std::to_string(i + 1) + " " + std::to_string(i + 2) + "\n";
  std::ofstream(path, std::ios::binary) << obj;
  return path;
}

std::string config_text(const std::string& scene, const std::string& builders) {
  return "[experiment]\nname = \"t\"\n[[scene]]\nspec = \"" + scene +
         "\"\n[[rays]]\ntype = \"diffuse\"\ncount = 300\n" + builders;
}

const std::string kSah = "[[builder]]\nname = \"sah\"\n";
const std::string kMedian = "[[builder]]\nname = \"median\"\n";
const RunOptions kQuiet{.threads = 1, .progress = nullptr};

// The SAH of the `sah` tree of the file as it is now: what a fresh run must report.
double direct_sah(const std::string& path) {
  const Scene s = load_scene(path);
  return sah(build(s.triangles, "sah", BuildOptions{}), CostConstants{});
}

TEST(ExperimentResume, SceneEditedInPlaceWithTheSameSizeIsMeasuredAgain) {
  test::TempDir dir;
  const std::string obj = write_obj(dir.file("s.obj"), '0'), out = dir.file("out");
  const ExperimentConfig c = parse_config_text(config_text(obj, kSah), dir.file("t.toml"));
  run_experiment(c, out, kQuiet);
  const auto size = fs::file_size(obj);
  write_obj(obj, '9');
  ASSERT_EQ(fs::file_size(obj), size);
  ASSERT_NE(direct_sah(obj), rows_of(out)[0]["sah"].get<double>());  // the edit matters

  const RunSummary again = run_experiment(c, out, kQuiet);
  EXPECT_EQ(again.computed, 1u);
  EXPECT_EQ(rows_of(out)[0]["sah"].get<double>(), direct_sah(obj));
  EXPECT_EQ(run_experiment(c, out, kQuiet).computed, 0u);  // and now it is trusted again
}

// A record whose stamp matches a changed file (as after a restore that kept the times) is
// caught as soon as the scene is loaded, here for a new tree.
TEST(ExperimentResume, StaleFingerprintRecordIsCaughtWhenTheSceneLoads) {
  test::TempDir dir;
  const std::string obj = write_obj(dir.file("s.obj"), '0'), out = dir.file("out");
  const ExperimentConfig c = parse_config_text(config_text(obj, kSah), dir.file("t.toml"));
  run_experiment(c, out, kQuiet);
  const std::uint64_t old_fp = fingerprint(load_scene(obj).triangles);
  write_obj(obj, '9');
  const SceneFingerprints records(out);
  records.record(c.scenes[0], records.stamp(c.scenes[0]), old_fp);

  const ExperimentConfig grown =
      parse_config_text(config_text(obj, kSah + kMedian), dir.file("t.toml"));
  const RunSummary r = run_experiment(grown, out, kQuiet);
  EXPECT_EQ(r.computed, 2u);  // the median tree, and the sah tree of the edited scene
  EXPECT_EQ(r.skipped, 0u);
  EXPECT_EQ(rows_of(out)[0]["sah"].get<double>(), direct_sah(obj));
  EXPECT_EQ(records.recorded(grown.scenes[0]), fingerprint(load_scene(obj).triangles));
}

TEST(ExperimentResume, EditedRayCacheIsGeneratedAgain) {
  test::TempDir dir;
  const std::string out = dir.file("out");
  const ExperimentConfig c =
      parse_config_text(config_text("builtin:room?tris=400&seed=2", kSah), dir.file("t.toml"));
  run_experiment(c, out, kQuiet);
  const nlohmann::json first = rows_of(out);

  std::string cache;
  for (const auto& e : fs::recursive_directory_iterator(out + "/rays"))
    if (e.path().filename() == "rays.bin") cache = e.path().string();
  ASSERT_FALSE(cache.empty());
  // Ray 0's direction becomes +x: still a valid ray, so only the checksum can tell.
  std::string bytes = text_of(cache);
  const float x[3] = {1, 0, 0};
  std::memcpy(bytes.data() + 24 + 32 + 16, x, sizeof x);
  std::ofstream(cache, std::ios::binary) << bytes;
  for (const auto& e : fs::directory_iterator(out + "/cells")) fs::remove(e.path());

  std::FILE* log = std::tmpfile();
  run_experiment(c, out, {.threads = 1, .progress = log});
  std::rewind(log);
  std::string notes(4096, '\0');
  notes.resize(std::fread(notes.data(), 1, notes.size(), log));
  std::fclose(log);
  EXPECT_NE(notes.find("checksum mismatch"), std::string::npos) << notes;
  const nlohmann::json again = rows_of(out);
  for (const char* column : {"nodes_per_ray", "tris_per_ray", "m_mean", "hit_rate"})
    EXPECT_EQ(again[0][column], first[0][column]) << column;
  EXPECT_NO_THROW(read_rays(cache));  // replaced by an intact file
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ExperimentResume, AFolderOfAnotherExperimentIsRefusedUnlessForced) {
  test::TempDir dir;
  const std::string out = dir.file("out");
  const std::string a =
      "[experiment]\nname = \"a\"\n[[scene]]\nspec = \"builtin:room?tris=400\"\n"
      "[[rays]]\ntype = \"diffuse\"\ncount = 100\n" +
      kSah;
  std::string b = a;
  b.replace(b.find("\"a\""), 3, "\"b\"");
  run_experiment(parse_config_text(a, dir.file("a.toml")), out, kQuiet);
  const std::string csv = text_of(out + "/results.csv");

  const ExperimentConfig other = parse_config_text(b + kMedian, dir.file("b.toml"));
  const std::string msg = error_of([&] { run_experiment(other, out, kQuiet); });
  EXPECT_NE(msg.find(out + ": holds the results of experiment 'a'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("--force"), std::string::npos) << msg;
  EXPECT_EQ(text_of(out + "/results.csv"), csv);
  // The same experiment, grown: a resume. Another one with force: replaced.
  EXPECT_EQ(
      run_experiment(parse_config_text(a + kMedian, dir.file("a.toml")), out, kQuiet).computed, 1u);
  EXPECT_EQ(run_experiment(other, out, {.threads = 1, .progress = nullptr, .force = true}).rows,
            2u);

  const std::string stranger = dir.file("stranger");
  fs::create_directories(stranger);
  std::ofstream(stranger + "/notes.txt") << "mine";
  EXPECT_NE(error_of([&] { run_experiment(other, stranger, kQuiet); })
                .find("holds files of no "
                      "experiment"),
            std::string::npos);
}

TEST(ExperimentResume, AnInputInsideTheResultsFolderIsRefused) {
  test::TempDir dir;
  const std::string out = dir.file("out");
  fs::create_directories(out + "/rays");
  const std::string obj = write_obj(out + "/rays/s.obj", '0');
  const ExperimentConfig c = parse_config_text(config_text(obj, kSah), dir.file("t.toml"));
  const std::string msg = error_of([&] { run_experiment(c, out, kQuiet); });
  EXPECT_NE(msg.find("t.toml:4: [[scene]] #1, key 'spec': " + obj + " is inside the results"),
            std::string::npos)
      << msg;
  // The config read from where the run writes its copy.
  const std::string copy = out + "/config.toml";
  std::ofstream(copy) << config_text("builtin:room?tris=400", kSah);
  EXPECT_NE(error_of([&] {
              run_experiment(parse_config(copy), out, kQuiet);
            }).find("the config: " + copy + " is inside the results folder"),
            std::string::npos);
  EXPECT_FALSE(fs::exists(out + "/cells"));
}

TEST(ExperimentResume, EveryScenePassesBeforeTheFirstCell) {
  test::TempDir dir;
  const std::string out = dir.file("out");
  const std::string first = "[[scene]]\nspec = \"builtin:room?tris=400\"\n";
  auto run_with = [&](const std::string& second) {
    const std::string text = "[experiment]\nname = \"t\"\n" + first + "[[scene]]\nspec = \"" +
                             second + "\"\n[[rays]]\ntype = \"diffuse\"\ncount = 100\n" + kSah;
    return error_of(
        [&] { run_experiment(parse_config_text(text, dir.file("t.toml")), out, kQuiet); });
  };
  // Line 6 holds the second scene's spec.
  const std::string missing = run_with(dir.file("nope.obj"));
  EXPECT_NE(missing.find("t.toml:6: [[scene]] #2, key 'spec': " + dir.file("nope.obj") +
                         ": no such file"),
            std::string::npos)
      << missing;
  std::ofstream(dir.file("bad.obj")) << "v 0 0 0\nv 1 0 0\nf 1 2 7\n";
  const std::string broken = run_with(dir.file("bad.obj"));
  EXPECT_NE(broken.find("t.toml:6: [[scene]] #2, key 'spec': "), std::string::npos) << broken;
  EXPECT_NE(broken.find("line 3"), std::string::npos) << broken;
  EXPECT_TRUE(!fs::exists(out + "/cells") || fs::is_empty(out + "/cells"));
}

}  // namespace
}  // namespace epobvh
