#pragma once
// Heat maps of the per-pixel traversal cost of primary rays: one or more panels of the same view
// side by side, one shared colour scale from 0 to the 99.5th percentile of all panels' costs
// (brighter pixels are clamped, and the bar's top label says ">="), and a colour bar that shows
// the scale and every panel's mean (also in the panel titles).

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "epobvh/core/cost.h"
#include "epobvh/metrics/rays.h"
#include "epobvh/metrics/trace.h"

namespace epobvh {

struct HeatmapPanel {
  std::vector<float> cost;  // per pixel, row 0 at the top
  std::uint32_t width = 0, height = 0;
  std::string label;  // drawn above the panel, e.g. the builder's name
};

// The panel of a traced primary set (InputError for any other kind).
HeatmapPanel heatmap_panel(const RaySet& primary, const TraceCounts& counts,
                           const CostConstants& cost, std::string label);

struct Image {
  std::uint32_t width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  // row-major, 3 bytes per pixel
};

// The colour of x in [0, 1] (clamped): an approximation of matplotlib's "inferno", whose
// lightness rises monotonically, so a brighter pixel always costs more.
std::array<std::uint8_t, 3> heat_colour(double x);

// The panels must share one resolution. Throws InputError otherwise.
Image render_heatmap(const std::vector<HeatmapPanel>& panels);
// Throws InputError naming the path when it cannot be written.
void write_png(const std::string& path, const Image& image);
void write_heatmap(const std::string& path, const std::vector<HeatmapPanel>& panels);

// Where render_heatmap puts panel i's pixel (0, 0), for tests and annotations.
struct HeatmapLayout {
  std::uint32_t margin, title, bar_width;
  std::uint32_t panel_x(std::size_t i, std::uint32_t panel_width) const {
    return margin + std::uint32_t(i) * (panel_width + margin);
  }
  std::uint32_t panel_y() const { return margin + title; }
};
HeatmapLayout heatmap_layout();

}  // namespace epobvh
