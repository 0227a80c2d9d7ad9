#include "epobvh/metrics/heatmap.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "epobvh/core/error.h"

#define STB_IMAGE_WRITE_IMPLEMENTATION
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wsign-compare"
#include <stb_easy_font.h>
#include <stb_image_write.h>
#pragma GCC diagnostic pop

namespace epobvh {

namespace {

using Rgb = std::array<std::uint8_t, 3>;
constexpr Rgb kBackground{40, 40, 40}, kText{235, 235, 235};
constexpr int kTextScale = 2;
constexpr std::uint32_t kLabelWidth = 200;  // right of the colour bar: tick and mean labels

class Canvas {
 public:
  explicit Canvas(Image& img) : img_(img) {}
  void set(int x, int y, Rgb c) {
    if (x < 0 || y < 0 || x >= int(img_.width) || y >= int(img_.height)) return;
    std::copy(c.begin(), c.end(), img_.rgb.begin() + (std::size_t(y) * img_.width + x) * 3);
  }
  void rect(int x0, int y0, int x1, int y1, Rgb c) {
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) set(x, y, c);
  }
  // stb_easy_font draws text as axis-aligned quads; scaled by kTextScale.
  void text(int x, int y, const std::string& s, Rgb c) {
    static thread_local std::vector<char> buf(64 * 1024);
    std::string copy = s;
    const int quads = stb_easy_font_print(0, 0, copy.data(), nullptr, buf.data(), int(buf.size()));
    for (int q = 0; q < quads; ++q) {
      float lo[2] = {1e9f, 1e9f}, hi[2] = {-1e9f, -1e9f};
      for (int v = 0; v < 4; ++v) {
        const float* p = reinterpret_cast<const float*>(buf.data() + (q * 4 + v) * 16);
        for (int k = 0; k < 2; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
      }
      rect(x + int(lo[0] * kTextScale), y + int(lo[1] * kTextScale), x + int(hi[0] * kTextScale),
           y + int(hi[1] * kTextScale), c);
    }
  }

 private:
  Image& img_;
};

int text_width(const std::string& s) {
  std::string copy = s;
  return stb_easy_font_width(copy.data()) * kTextScale;
}

double mean(const std::vector<float>& v) {
  double s = 0;
  for (float x : v) s += x;
  return v.empty() ? 0 : s / double(v.size());
}

std::string number(double x) { return fmt::format("{:.4g}", x); }

// The top of the shared scale: the 99.5th percentile of all panels' costs, so that a few extreme
// pixels do not turn the rest dark; brighter pixels are clamped and the bar says so (">=").
double scale_top(const std::vector<HeatmapPanel>& panels) {
  std::vector<float> all;
  for (const HeatmapPanel& p : panels) all.insert(all.end(), p.cost.begin(), p.cost.end());
  const std::size_t k = std::min(all.size() - 1, std::size_t(0.995 * double(all.size())));
  std::nth_element(all.begin(), all.begin() + std::ptrdiff_t(k), all.end());
  const double top = all[k];
  return top > 0 ? top : 1.0;
}

void colour_bar(Canvas& c, int x, int y, int h, double top, bool clamped,
                const std::vector<HeatmapPanel>& panels) {
  const HeatmapLayout l = heatmap_layout();
  const int line = 8 * kTextScale;
  for (int row = 0; row < h; ++row)
    c.rect(x, y + row, x + int(l.bar_width), y + row + 1,
           heat_colour(1.0 - (double(row) + 0.5) / double(h)));
  const int tx = x + int(l.bar_width) + 6;
  c.text(tx, y, (clamped ? ">=" : "") + number(top), kText);
  c.text(tx, y + h - 7 * kTextScale, "0", kText);
  // Each panel's mean: a marker across the bar, tagged with the panel's number when there are
  // several; the tags are pushed apart so that they never overlap.
  int next_free = y + line;
  for (std::size_t i = 0; i < panels.size(); ++i) {
    const double m = mean(panels[i].cost);
    const int my = y + int(std::lround(std::min(1.0, m / top) * -(h - 1))) + h - 1;
    c.rect(x - 4, my, tx - 2, my + 2, kText);
    const std::string tag =
        panels.size() > 1 ? fmt::format("mean{} {}", i + 1, number(m)) : "mean " + number(m);
    const int last = y + h - line * int(panels.size() - i + 1);  // room for the rest and "0"
    const int ty = std::max(std::min(my - 6, last), next_free);
    c.text(tx, ty, tag, kText);
    next_free = ty + line;
  }
}

// The title of panel i, no wider than the panel, so that neighbours never overlap: with its mean
// if that fits (the mean is on the colour bar anyway), else the label cut short with "...".
std::string title(const std::vector<HeatmapPanel>& panels, std::size_t i, int width) {
  const std::string tag = panels.size() > 1 ? fmt::format("{}: ", i + 1) : "";
  const std::string& label = panels[i].label;
  const std::string full = fmt::format("{}{} (mean {})", tag, label, number(mean(panels[i].cost)));
  if (text_width(full) <= width) return full;
  if (text_width(tag + label) <= width) return tag + label;
  for (std::size_t n = label.size(); n-- > 0;) {
    const std::string cut = tag + label.substr(0, n) + "...";
    if (text_width(cut) <= width) return cut;
  }
  return "";
}

}  // namespace

HeatmapLayout heatmap_layout() { return {10, 20, 18}; }

std::array<std::uint8_t, 3> heat_colour(double x) {
  static constexpr std::array<Rgb, 9> inferno = {{{0, 0, 4},
                                                  {31, 12, 72},
                                                  {85, 15, 109},
                                                  {136, 34, 106},
                                                  {186, 54, 85},
                                                  {227, 89, 51},
                                                  {249, 140, 10},
                                                  {249, 201, 50},
                                                  {252, 255, 164}}};
  if (!(x > 0)) return inferno.front();
  if (x >= 1) return inferno.back();
  const double s = x * double(inferno.size() - 1);
  const std::size_t i = std::size_t(s);
  const double f = s - double(i);
  Rgb out;
  for (int k = 0; k < 3; ++k)
    out[k] = std::uint8_t(std::lround(inferno[i][k] * (1 - f) + inferno[i + 1][k] * f));
  return out;
}

HeatmapPanel heatmap_panel(const RaySet& primary, const TraceCounts& counts,
                           const CostConstants& cost, std::string label) {
  if (primary.kind != RayKind::primary)
    throw InputError(
        fmt::format("--heatmap needs primary rays, got a {} set", to_string(primary.kind)));
  return {ray_costs(counts, cost), primary.width, primary.height, std::move(label)};
}

Image render_heatmap(const std::vector<HeatmapPanel>& panels) {
  if (panels.empty()) throw InputError("a heat map needs at least one panel");
  const std::uint32_t w = panels[0].width, h = panels[0].height;
  double max = 0;
  for (const HeatmapPanel& p : panels) {
    if (p.width != w || p.height != h || p.cost.size() != std::size_t(w) * h || w == 0)
      throw InputError(fmt::format("heat map panels must share one resolution ({}x{}), got {}x{}",
                                   w, h, p.width, p.height));
    for (float c : p.cost) max = std::max(max, double(c));
  }
  const double top = scale_top(panels);
  const HeatmapLayout l = heatmap_layout();
  Image img;
  img.width = l.panel_x(panels.size(), w) + l.bar_width + 6 + kLabelWidth;
  img.height = l.panel_y() + h + l.margin;
  img.rgb.resize(std::size_t(img.width) * img.height * 3);
  Canvas c(img);
  c.rect(0, 0, int(img.width), int(img.height), kBackground);
  for (std::size_t i = 0; i < panels.size(); ++i) {
    const int x0 = int(l.panel_x(i, w)), y0 = int(l.panel_y());
    c.text(x0, 2, title(panels, i, int(w)), kText);
    for (std::uint32_t y = 0; y < h; ++y)
      for (std::uint32_t x = 0; x < w; ++x)
        c.set(x0 + int(x), y0 + int(y), heat_colour(panels[i].cost[y * w + x] / top));
  }
  colour_bar(c, int(l.panel_x(panels.size(), w)), int(l.panel_y()), int(h), top, max > top, panels);
  return img;
}

void write_png(const std::string& path, const Image& image) {
  if (!stbi_write_png(path.c_str(), int(image.width), int(image.height), 3, image.rgb.data(),
                      int(image.width) * 3))
    throw InputError(fmt::format("{}: cannot write the PNG", path));
}

void write_heatmap(const std::string& path, const std::vector<HeatmapPanel>& panels) {
  write_png(path, render_heatmap(panels));
}

}  // namespace epobvh
