// A config scene's camera: the `camera` key, `camera_file` (relative to the config), the scene
// file's sidecar, or the outside view; `camera = "outside"` skips the sidecar.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "epobvh/core/error.h"
#include "epobvh/experiments/config.h"
#include "epobvh/metrics/camera.h"
#include "test_support.h"

namespace epobvh {
namespace {

const std::string kRays = "[[rays]]\ntype = \"primary\"\nwidth = 8\nheight = 4\n";
const std::string kBuilder = "[[builder]]\nname = \"sah\"\n";

std::string scene_table(const std::string& keys) {
  return "[[scene]]\nspec = \"room.ply\"\n" + keys + "\n" + kRays + kBuilder;
}

struct Files {
  test::TempDir dir;
  std::string config = dir.file("exp.toml");
  Files() {
    std::ofstream(dir.file("room.camera")) << "# from the door\neye=1,2,3\ntarget=0,1,0 # table\n";
    std::ofstream(dir.file("view.camera")) << "eye=4,5,6;fov=40";
  }
  SceneEntry scene(const std::string& keys) const {
    std::ofstream(config) << scene_table(keys);
    return parse_config(config).scenes.at(0);
  }
};

TEST(ConfigCamera, TheSidecarIsTheDefault) {
  const Files f;
  const SceneEntry s = f.scene("");
  EXPECT_EQ(s.camera, "eye=1,2,3 target=0,1,0");
  EXPECT_EQ(s.camera_file, f.dir.file("room.camera"));
}

TEST(ConfigCamera, KeysOverrideTheSidecar) {
  const Files f;
  EXPECT_EQ(f.scene("camera = \"eye=7,8,9\"").camera, "eye=7,8,9");
  const SceneEntry file = f.scene("camera_file = \"view.camera\"");
  EXPECT_EQ(file.camera, "eye=4,5,6 fov=40");
  EXPECT_EQ(file.camera_file, f.dir.file("view.camera"));
  const SceneEntry outside = f.scene("camera = \"outside\"");
  EXPECT_EQ(outside.camera, "");
  EXPECT_EQ(outside.camera_file, "");
}

TEST(ConfigCamera, ProblemsNameTheFileAndLine) {
  const Files f;
  std::ofstream(f.dir.file("room.camera")) << "eye=1,2,3\nzoom=2\n";
  auto error = [&](const std::string& keys) {
    try {
      f.scene(keys);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string sidecar = error("");
  EXPECT_NE(sidecar.find(f.dir.file("room.camera") + ":2"), std::string::npos) << sidecar;
  const std::string missing = error("camera_file = \"nope.camera\"");
  EXPECT_NE(missing.find("exp.toml:3: [[scene]] #1, key 'camera_file'"), std::string::npos)
      << missing;
  const std::string both = error("camera = \"eye=1,1,1\"\ncamera_file = \"view.camera\"");
  EXPECT_NE(both.find("not both"), std::string::npos) << both;
}

// paper.toml names the shipped interior views (scenes/cameras/) for every interior scene, and
// leaves the bunny, an object, to the outside view.
TEST(ConfigCamera, ThePaperUsesTheShippedInteriorViews) {
  const std::string source = EPOBVH_SOURCE_DIR;
  const ExperimentConfig paper = parse_config(source + "/experiments/paper.toml");
  for (const SceneEntry& s : paper.scenes) {
    if (s.name == "bunny") {
      EXPECT_EQ(s.camera, "");
      continue;
    }
    const std::string shipped = source + "/scenes/cameras/" + s.name + ".camera";
    EXPECT_TRUE(std::filesystem::equivalent(s.camera_file, shipped)) << s.camera_file;
    EXPECT_EQ(s.camera, read_camera_entries(shipped, Camera{})) << s.name;
  }
}

}  // namespace
}  // namespace epobvh
