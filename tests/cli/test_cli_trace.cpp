// `trace` writes a side-by-side heat map of two trees; the PNG is decoded with stb_image.

#define STB_IMAGE_IMPLEMENTATION
#define STBI_ONLY_PNG
#include <stb/stb_image.h>

#include <fstream>
#include <memory>
#include <set>

#include "cli_run.h"
#include "epobvh/metrics/heatmap.h"

namespace epobvh::test {
namespace {

TEST(CliTrace, HeatmapOfTwoTreesIsAPngOfTheLayoutsSize) {
  TempDir dir;
  const std::string png = dir.file("out.png");
  const CliResult r = run_cli(dir, {"trace", kRoom, "--builder", "sah", "--rays", "primary:64x48",
                                    "--heatmap", png, "--compare-builder", "median"});
  ASSERT_EQ(r.status, 0) << describe(r);
  EXPECT_NE(r.out.find(png), std::string::npos) << r.out;

  const std::string bytes = read_text(png);
  ASSERT_GE(bytes.size(), 24u);
  EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));

  int w = 0, h = 0, channels = 0;
  const std::unique_ptr<stbi_uc, void (*)(void*)> pixels(
      stbi_load(png.c_str(), &w, &h, &channels, 3), &stbi_image_free);
  ASSERT_TRUE(pixels) << stbi_failure_reason();
  // Two 64x48 panels side by side: the layout's own rule for the image size.
  const HeatmapLayout l = heatmap_layout();
  EXPECT_GE(w, int(l.panel_x(1, 64) + 64));
  EXPECT_EQ(h, int(l.panel_y() + 48 + l.margin));

  // Both panels show a real image (costs vary across pixels), not a flat fill.
  for (std::size_t panel = 0; panel < 2; ++panel) {
    std::set<int> colours;
    for (int y = 0; y < 48; ++y)
      for (int x = 0; x < 64; ++x) {
        const stbi_uc* p =
            pixels.get() + (std::size_t(l.panel_y() + y) * w + l.panel_x(panel, 64) + x) * 3;
        colours.insert(p[0] << 16 | p[1] << 8 | p[2]);
      }
    EXPECT_GT(colours.size(), 4u) << "panel " << panel;
  }
}

TEST(CliTrace, TimedReportsTheTimingKernelBesideTheCounts) {
  TempDir dir;
  const std::string json = dir.file("t.json");
  const CliResult r = run_cli(dir, {"trace", kRoom, "--builder", "sah", "--rays",
                                    "diffuse:2000,ao:2000", "--timed", "3", "--json", json});
  ASSERT_EQ(r.status, 0) << describe(r);
  EXPECT_NE(r.out.find("timing kernel, median of 3 runs"), std::string::npos) << r.out;
  const nlohmann::json sets = read_json(json)["trees"][0]["rays"];
  ASSERT_EQ(sets.size(), 2u);
  for (const auto& s : sets) {
    EXPECT_EQ(s["timed"]["repeats"], 3);
    EXPECT_GT(s["timed"]["ns_per_ray_1t"].get<double>(), 0);
    EXPECT_GT(s["timed"]["ns_per_ray"].get<double>(), 0);
  }
  const CliResult untimed =
      run_cli(dir, {"trace", kRoom, "--builder", "sah", "--rays", "ao:100", "--json", json});
  ASSERT_EQ(untimed.status, 0) << describe(untimed);
  EXPECT_TRUE(read_json(json)["trees"][0]["rays"][0]["timed"].is_null());
  const CliResult zero =
      run_cli(dir, {"trace", kRoom, "--builder", "sah", "--rays", "ao:100", "--timed", "0"});
  EXPECT_NE(zero.status, 0);
  EXPECT_NE(zero.err.find("--timed"), std::string::npos) << zero.err;
}

TEST(CliTrace, HeatmapWithoutPrimaryRaysIsRejected) {
  TempDir dir;
  const CliResult r = run_cli(dir, {"trace", kRoom, "--builder", "sah", "--rays", "diffuse:100",
                                    "--heatmap", dir.file("x.png")});
  EXPECT_EQ(r.status, 2) << describe(r);
  EXPECT_NE(r.err.find("--heatmap"), std::string::npos) << r.err;
}

// A saved ray file edited so that every ray stays valid is refused by its checksum, naming the file
// and the byte, before any ray is traced.
TEST(CliTrace, AnEditedRayFileIsRefused) {
  TempDir dir;
  const std::string rays = dir.file("rays.bin");
  const CliResult saved = run_cli(
      dir, {"trace", kRoom, "--builder", "sah", "--rays", "diffuse:100", "--save-rays", rays});
  ASSERT_EQ(saved.status, 0) << describe(saved);
  std::string bytes = read_text(rays);
  ASSERT_EQ(bytes.size(), 24u + 32 + 100 * 32 + 8);
  bytes[24 + 32 + 5 * 32 + 1] ^= 1;  // a low mantissa bit of ray 5's origin
  std::ofstream(rays, std::ios::binary) << bytes;
  const CliResult r = run_cli(dir, {"trace", kRoom, "--builder", "sah", "--ray-file", rays});
  EXPECT_EQ(r.status, 2) << describe(r);
  EXPECT_NE(
      r.err.find(rays + ": byte " + std::to_string(24 + 32 + 100 * 32) + ": checksum mismatch"),
      std::string::npos)
      << r.err;
}

}  // namespace
}  // namespace epobvh::test
