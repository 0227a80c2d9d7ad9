// Which camera a scene's primary rays use: the explicit camera, a camera file, the scene file's
// sidecar, the outside view; and the interior views shipped for the shared scenes.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "epobvh/core/error.h"
#include "epobvh/core/scene_io.h"
#include "epobvh/metrics/camera.h"
#include "test_support.h"

namespace epobvh {
namespace {

std::string error_of(auto&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

void write_file(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

const Boxf kBounds({-1, -1, -1}, {1, 1, 1});

TEST(CameraSidecar, ReplacesTheSceneExtensions) {
  EXPECT_EQ(camera_sidecar_path("a/sibenik.ply.gz"), "a/sibenik.camera");
  EXPECT_EQ(camera_sidecar_path("a/room.obj"), "a/room.camera");
  EXPECT_EQ(camera_sidecar_path("scene.glb"), "scene.camera");
  EXPECT_EQ(camera_sidecar_path("builtin:room?tris=2000"), "");
}

// Each source, present, hides the ones below it; the outside view is default_camera().
TEST(CameraChoice, FollowsThePrecedence) {
  test::TempDir dir;
  const std::string scene = dir.file("s.ply"), file = dir.file("f.camera");
  write_file(dir.file("s.camera"), "eye=0.5,0,0\ntarget=0,0,0\n");
  write_file(file, "eye=0,0.25,0.5 target=0,0,0");
  const Camera outside = default_camera(kBounds);

  EXPECT_EQ(choose_camera({}, scene, kBounds).eye, Vec3f(0.5f, 0, 0));  // the sidecar
  EXPECT_EQ(choose_camera({"", "--camera", file}, scene, kBounds).eye, Vec3f(0, 0.25f, 0.5f));
  const Camera text = choose_camera({"eye=0,0,0.75 target=0,0,0", "--camera", ""}, scene, kBounds);
  EXPECT_EQ(text.eye, Vec3f(0, 0, 0.75f));
  // The text's omitted keys come from the file, the file's from the outside view.
  const Camera both = choose_camera({"fov=30", "--camera", file}, scene, kBounds);
  EXPECT_EQ(both.eye, Vec3f(0, 0.25f, 0.5f));
  EXPECT_EQ(both.fov_y, 30.0f);
  EXPECT_EQ(choose_camera({"", "--camera", file}, scene, kBounds).fov_y, outside.fov_y);

  const Camera asked = choose_camera({"outside", "--camera", ""}, scene, kBounds);
  EXPECT_EQ(asked.eye, outside.eye);
  EXPECT_EQ(asked.target, outside.target);
  // Without a sidecar, and for a built-in spec, the outside view is the default.
  EXPECT_EQ(choose_camera({}, dir.file("other.ply"), kBounds).eye, outside.eye);
  EXPECT_EQ(choose_camera({}, "builtin:room", kBounds).eye, outside.eye);
}

TEST(CameraChoice, OutsideWithAFileIsAnError) {
  test::TempDir dir;
  write_file(dir.file("f.camera"), "eye=0,0,2");
  const std::string e = error_of([&] {
    choose_camera({"outside", "--camera", dir.file("f.camera")}, "", kBounds);
  });
  EXPECT_NE(e.find("f.camera"), std::string::npos) << e;
  EXPECT_NE(e.find("give one"), std::string::npos) << e;
}

TEST(CameraChoice, AMalformedSidecarNamesItsFileAndLine) {
  test::TempDir dir;
  write_file(dir.file("s.camera"), "# interior\neye=0,0,0.5\ntarget=0,0\n");
  const std::string e = error_of([&] { choose_camera({}, dir.file("s.ply.gz"), kBounds); });
  EXPECT_NE(e.find(dir.file("s.camera") + ":3"), std::string::npos) << e;
  // An explicit camera does not read the sidecar at all.
  EXPECT_EQ(choose_camera({"outside", "--camera", ""}, dir.file("s.ply.gz"), kBounds).eye,
            default_camera(kBounds).eye);
}

TEST(CameraEntries, DropCommentsAndSeparators) {
  test::TempDir dir;
  write_file(dir.file("c.camera"), "# view\neye=1,2,3;target=0,0,0  # the altar\n\tfov=50\n");
  EXPECT_EQ(read_camera_entries(dir.file("c.camera"), Camera{}), "eye=1,2,3 target=0,0,0 fov=50");
  write_file(dir.file("bad.camera"), "eye=1,2,3\nzoom=2\n");
  EXPECT_NE(
      error_of([&] { read_camera_entries(dir.file("bad.camera"), Camera{}); }).find("bad.camera:2"),
      std::string::npos);
}

// The interior views shipped in scenes/cameras/ parse and put the eye inside the scene's box;
// the box is computed from the loaded scene, not taken from the README.
TEST(ShippedCameras, PutTheEyeInsideTheScene) {
  const std::filesystem::path dir = std::filesystem::path(EPOBVH_SOURCE_DIR) / "scenes/cameras";
  int checked = 0;
  for (const char* name : {"sibenik", "sponza_dabrovic", "conference", "sanmiguel_partial"}) {
    const std::string camera_file = (dir / (std::string(name) + ".camera")).string();
    ASSERT_TRUE(std::filesystem::exists(camera_file)) << camera_file;
    const std::string scene = test::shared_scene(std::string(name) + ".ply.gz");
    if (scene.empty()) continue;
    const Boxf bounds = summarize(load_scene(scene, {true})).bounds;
    const Camera c = read_camera(camera_file, default_camera(bounds));
    EXPECT_TRUE(bounds.contains(c.eye))
        << name << ": eye " << c.eye.x << "," << c.eye.y << "," << c.eye.z;
    EXPECT_NO_THROW(frame(c, 640, 480)) << name;
    ++checked;
  }
  if (checked == 0) GTEST_SKIP() << "no shared scenes";
}

}  // namespace
}  // namespace epobvh
