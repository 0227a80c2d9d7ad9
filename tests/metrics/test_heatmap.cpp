// Heat maps: written PNGs read back with stb_image; panels share one scale.

#include <gtest/gtest.h>

#define STB_IMAGE_IMPLEMENTATION
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wsign-compare"
#include <stb/stb_image.h>
#pragma GCC diagnostic pop

#include "epobvh/core/error.h"
#include "epobvh/metrics/heatmap.h"
#include "test_support.h"

namespace epobvh {
namespace {

HeatmapPanel ramp(std::uint32_t w, std::uint32_t h, float scale, const std::string& label) {
  HeatmapPanel p{{}, w, h, label};
  for (std::uint32_t y = 0; y < h; ++y)
    for (std::uint32_t x = 0; x < w; ++x) p.cost.push_back(scale * float(x));
  return p;
}

std::array<std::uint8_t, 3> pixel(const unsigned char* img, int width, int x, int y) {
  const unsigned char* p = img + (std::size_t(y) * width + x) * 3;
  return {p[0], p[1], p[2]};
}

double lightness(std::array<std::uint8_t, 3> c) {
  return 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2];
}

TEST(Heatmap, ColourRisesInLightness) {
  double last = -1;
  for (int i = 0; i <= 64; ++i) {
    const double l = lightness(heat_colour(i / 64.0));
    EXPECT_GT(l, last);
    last = l;
  }
  EXPECT_EQ(heat_colour(-1), heat_colour(0));
  EXPECT_EQ(heat_colour(7), heat_colour(1));
}

TEST(Heatmap, TwoPanelsShareOneScale) {
  test::TempDir dir;
  const std::uint32_t w = 64, h = 48;
  // The right tree costs twice as much per pixel: the same cost must get the same colour.
  const std::vector<HeatmapPanel> panels = {ramp(w, h, 1, "sah"), ramp(w, h, 2, "median")};
  const std::string path = dir.file("pair.png");
  write_heatmap(path, panels);
  int iw = 0, ih = 0, n = 0;
  unsigned char* img = stbi_load(path.c_str(), &iw, &ih, &n, 3);
  ASSERT_NE(img, nullptr);
  const HeatmapLayout l = heatmap_layout();
  EXPECT_GT(iw, int(2 * w + l.bar_width));
  EXPECT_EQ(ih, int(l.panel_y() + h + l.margin));
  const int y = int(l.panel_y()) + 20;
  const int left = int(l.panel_x(0, w)), right = int(l.panel_x(1, w));
  // Cost 40 is pixel 40 on the left and pixel 20 on the right; the top of the scale is 126.
  EXPECT_EQ(pixel(img, iw, left + 40, y), pixel(img, iw, right + 20, y));
  EXPECT_EQ(pixel(img, iw, left + 40, y), heat_colour(40.0 / 126.0));
  EXPECT_EQ(pixel(img, iw, right + 63, y), heat_colour(1.0));
  EXPECT_EQ(pixel(img, iw, left, y), heat_colour(0.0));
  // The colour bar runs from the top of the scale (top row) to 0 (bottom row).
  const int bar = int(l.panel_x(2, w)) + 4;
  EXPECT_GT(lightness(pixel(img, iw, bar, int(l.panel_y()))),
            lightness(pixel(img, iw, bar, int(l.panel_y() + h - 1))));
  stbi_image_free(img);
}

// Two 320x240 panels whose labels are full tree descriptions, far wider than a panel: every
// pixel of the title band drawn in the text colour lies over its own panel, and each panel has
// a title.
TEST(Heatmap, TitlesStayOverTheirPanels) {
  const std::uint32_t w = 320, h = 240;
  const std::string a =
      "epo max_leaf=4 min_leaf=1 bins=32 ct=1.2 ci=1 alpha=0.25 spatial_splits=true "
      "spatial_price=1 spatial_overlap=1e-05 max_refs=1.5 no_unsplit=false presplit_budget=0 "
      "epo_weight=plain";
  const std::string b = "sah max_leaf=4 min_leaf=1 bins=32 ct=1.2 ci=1 and more words here";
  const Image img = render_heatmap({ramp(w, h, 1, a), ramp(w, h, 2, b)});
  const HeatmapLayout l = heatmap_layout();
  std::size_t inside[2] = {0, 0}, outside = 0;
  for (std::uint32_t y = 0; y < l.panel_y(); ++y)
    for (std::uint32_t x = 0; x < img.width; ++x) {
      const std::uint8_t* p = &img.rgb[(std::size_t(y) * img.width + x) * 3];
      if (p[0] != 235 || p[1] != 235 || p[2] != 235) continue;  // not text
      bool over = false;
      for (std::size_t i = 0; i < 2; ++i)
        if (x >= l.panel_x(i, w) && x < l.panel_x(i, w) + w) ++inside[i], over = true;
      outside += !over;
    }
  EXPECT_EQ(outside, 0u);
  EXPECT_GT(inside[0], 0u);
  EXPECT_GT(inside[1], 0u);
}

TEST(Heatmap, RejectsMismatchedPanelsAndUnwritablePaths) {
  EXPECT_THROW(render_heatmap({ramp(8, 8, 1, "a"), ramp(8, 9, 1, "b")}), InputError);
  EXPECT_THROW(write_heatmap("/nonexistent/dir/x.png", {ramp(8, 8, 1, "a")}), InputError);
  RaySet diffuse;
  EXPECT_THROW(heatmap_panel(diffuse, TraceCounts{}, CostConstants{}, "x"), InputError);
}

}  // namespace
}  // namespace epobvh
