// The camera of `trace` and `metrics`: a scene file's sidecar SCENE.camera by default, under an
// explicit --camera or --camera-file, and "--camera outside" for the view from outside. Compared
// through the saved ray files, whose bytes are the rays.

#include <filesystem>
#include <fstream>

#include "cli_run.h"

namespace epobvh::test {
namespace {

const std::string kInside = "eye=2,1.7,2 target=18,1.2,18 fov=70";

// room.ply beside room.camera (kInside), and a copy of the scene without a sidecar.
struct SceneFiles {
  explicit SceneFiles(const TempDir& dir)
      : with(dir.file("room.ply")), without(dir.file("bare.ply")) {
    const CliResult r = run_cli(dir, {"scene", kRoom, "-o", with});
    EXPECT_EQ(r.status, 0) << describe(r);
    std::filesystem::copy_file(with, without);
    std::ofstream(dir.file("room.camera")) << "# the room from a corner\n" << kInside << "\n";
  }
  std::string with, without;
};

// The primary rays `trace` generates for these arguments, as the bytes of the saved ray file.
std::string primary_rays(const TempDir& dir, const std::string& scene,
                         std::vector<std::string> extra) {
  const std::string out = dir.file("rays.bin");
  std::vector<std::string> args{"trace",  scene,           "--builder",   "sah",
                                "--rays", "primary:32x24", "--save-rays", out};
  args.insert(args.end(), extra.begin(), extra.end());
  const CliResult r = run_cli(dir, args);
  EXPECT_EQ(r.status, 0) << describe(r);
  const std::string bytes = read_text(out);
  std::filesystem::remove(out);
  return bytes;
}

TEST(CliCamera, TheSidecarIsTheDefault) {
  TempDir dir;
  const SceneFiles s(dir);
  const std::string sidecar = primary_rays(dir, s.with, {});
  ASSERT_FALSE(sidecar.empty());
  EXPECT_EQ(sidecar, primary_rays(dir, s.without, {"--camera", kInside}));
  // The outside view differs, so the comparison above can fail.
  EXPECT_NE(sidecar, primary_rays(dir, s.without, {}));
}

TEST(CliCamera, ExplicitCamerasAndOutsideOverrideTheSidecar) {
  TempDir dir;
  const SceneFiles s(dir);
  const std::string other = "eye=10,1.5,3 target=10,1.5,18 fov=50";
  EXPECT_EQ(primary_rays(dir, s.with, {"--camera", other}),
            primary_rays(dir, s.without, {"--camera", other}));
  std::ofstream(dir.file("other.camera")) << other;
  EXPECT_EQ(primary_rays(dir, s.with, {"--camera-file", dir.file("other.camera")}),
            primary_rays(dir, s.without, {"--camera", other}));
  EXPECT_EQ(primary_rays(dir, s.with, {"--camera", "outside"}), primary_rays(dir, s.without, {}));
}

TEST(CliCamera, AMalformedSidecarNamesItsFileAndLine) {
  TempDir dir;
  const SceneFiles s(dir);
  std::ofstream(dir.file("room.camera")) << "eye=2,1.7,2\nfov=wide\n";
  const CliResult r = run_cli(dir, {"trace", s.with, "--builder", "sah", "--rays", "primary:8x6"});
  EXPECT_EQ(r.status, 2) << describe(r);
  EXPECT_NE(r.err.find(dir.file("room.camera") + ":2"), std::string::npos) << r.err;
  // Rays without a camera do not read it.
  const CliResult diffuse =
      run_cli(dir, {"trace", s.with, "--builder", "sah", "--rays", "diffuse:100"});
  EXPECT_EQ(diffuse.status, 0) << describe(diffuse);
}

}  // namespace
}  // namespace epobvh::test
