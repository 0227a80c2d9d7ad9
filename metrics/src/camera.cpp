#include "epobvh/metrics/camera.h"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <utility>

#include "epobvh/core/coordinate_range.h"
#include "epobvh/core/error.h"

namespace epobvh {

Camera default_camera(const Boxf& bounds) {
  Camera c;
  const Vec3d lo(bounds.lo), hi(bounds.hi);
  const Vec3d centre = (lo + hi) * 0.5;
  const double radius = std::max(0.5 * length(hi - lo), 1e-6);
  const double fov = 60.0;
  const double dist = radius / std::sin(0.5 * fov * std::numbers::pi / 180.0);
  const Vec3d from = normalize(Vec3d(0.3, 0.4, 1.0));
  c.eye = Vec3f(centre + from * dist);
  c.target = Vec3f(centre);
  c.up = Vec3f(0, 1, 0);
  c.fov_y = float(fov);
  return c;
}

namespace {

Vec3f parse_vec(std::string_view value, const std::string& where) {
  Vec3f v;
  std::size_t start = 0;
  for (int i = 0; i < 3; ++i) {
    const std::size_t comma = i < 2 ? value.find(',', start) : value.size();
    if (comma == std::string_view::npos)
      throw InputError(fmt::format("{}: '{}' needs three comma-separated numbers", where, value));
    const std::string_view part = value.substr(start, comma - start);
    float x = 0;
    const auto [p, ec] = std::from_chars(part.data(), part.data() + part.size(), x);
    if (ec != std::errc() || p != part.data() + part.size() || !std::isfinite(x))
      throw InputError(fmt::format("{}: '{}' is not a number", where, part));
    (i == 0 ? v.x : (i == 1 ? v.y : v.z)) = x;
    start = comma + 1;
  }
  return v;
}

// The keys given so far: each at most once, wherever it is in the text.
struct SeenKeys {
  std::string names;
  void add(std::string_view key, const std::string& where) {
    const std::string tagged = " " + std::string(key) + " ";
    if (names.find(tagged) != std::string::npos)
      throw InputError(fmt::format("{}: key '{}' given twice", where, key));
    names += tagged;
  }
};

void parse_entry(std::string_view entry, const std::string& where, Camera& c, SeenKeys& seen) {
  const std::size_t eq = entry.find('=');
  if (eq == std::string_view::npos)
    throw InputError(
        fmt::format("{}: '{}' is not KEY=VALUE (keys: eye, target, up, fov)", where, entry));
  const std::string_view key = entry.substr(0, eq), value = entry.substr(eq + 1);
  if (key == "eye" || key == "target" || key == "up" || key == "fov") seen.add(key, where);
  if (key == "eye")
    c.eye = parse_vec(value, where);
  else if (key == "target")
    c.target = parse_vec(value, where);
  else if (key == "up")
    c.up = parse_vec(value, where);
  else if (key == "fov") {
    const auto [p, ec] = std::from_chars(value.data(), value.data() + value.size(), c.fov_y);
    if (ec != std::errc() || p != value.data() + value.size())
      throw InputError(fmt::format("{}: fov '{}' is not a number", where, value));
  } else {
    throw InputError(fmt::format("{}: unknown key '{}' (keys: eye, target, up, fov)", where, key));
  }
}

}  // namespace

Camera parse_camera(std::string_view text, std::string_view source, const Camera& base) {
  Camera c = base;
  SeenKeys seen;
  std::size_t line_start = 0;
  for (int line = 1; line_start <= text.size(); ++line) {
    std::size_t end = text.find('\n', line_start);
    if (end == std::string_view::npos) end = text.size();
    std::string_view l = text.substr(line_start, end - line_start);
    l = l.substr(0, l.find('#'));
    const std::string where = text.find('\n') == std::string_view::npos
                                  ? std::string(source)
                                  : fmt::format("{}:{}", source, line);
    std::size_t i = 0;
    while (i < l.size()) {
      const std::size_t j = l.find_first_of(" \t\r;", i);
      const std::size_t stop = j == std::string_view::npos ? l.size() : j;
      if (stop > i) parse_entry(l.substr(i, stop - i), where, c, seen);
      i = stop + 1;
    }
    line_start = end + 1;
  }
  try {
    frame(c, 1, 1);  // validates
  } catch (const InputError& e) {
    throw InputError(fmt::format("{}: {}", source, e.what()));
  }
  return c;
}

namespace {

std::string camera_file_text(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(fmt::format("{}: cannot open camera file", path));
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str() + "\n";  // line numbers in errors also for a one-line file
}

}  // namespace

Camera read_camera(const std::string& path, const Camera& base) {
  return parse_camera(camera_file_text(path), path, base);
}

std::string read_camera_entries(const std::string& path, const Camera& base) {
  const std::string text = camera_file_text(path);
  parse_camera(text, path, base);
  std::string entries;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    line = line.substr(0, line.find('#'));
    std::replace(line.begin(), line.end(), ';', ' ');
    std::istringstream words(line);
    for (std::string w; words >> w;) entries += (entries.empty() ? "" : " ") + w;
  }
  return entries;
}

std::string camera_sidecar_path(std::string_view scene_spec) {
  if (scene_spec.empty() || scene_spec.rfind("builtin:", 0) == 0) return "";
  std::filesystem::path p{std::string(scene_spec)};
  if (p.extension() == ".gz") p.replace_extension();
  return p.replace_extension(".camera").string();
}

Camera choose_camera(const CameraChoice& choice, std::string_view scene_spec, const Boxf& bounds) {
  const Camera outside = default_camera(bounds);
  if (choice.text == kOutsideCamera) {
    if (!choice.file.empty())
      throw InputError(fmt::format("{} {} and the camera file {}: give one", choice.text_source,
                                   kOutsideCamera, choice.file));
    return outside;
  }
  if (!choice.file.empty() || !choice.text.empty()) {
    const Camera base = choice.file.empty() ? outside : read_camera(choice.file, outside);
    return choice.text.empty() ? base : parse_camera(choice.text, choice.text_source, base);
  }
  const std::string sidecar = camera_sidecar_path(scene_spec);
  std::error_code ec;
  if (!sidecar.empty() && std::filesystem::is_regular_file(sidecar, ec))
    return read_camera(sidecar, outside);
  return outside;
}

namespace {

// The eye and the target within the ray range, and far enough apart, in float steps at their
// coordinates, that the view direction is known to 1/1024 rad: a camera beside a scene far from
// the origin (a unit quad at x = 1e9) would otherwise collapse into the scene's plane.
void check_placement(const Camera& c) {
  for (const auto& [name, p] : {std::pair{"eye", c.eye}, std::pair{"target", c.target}})
    if (!within(p, kMaxRayCoordinate))
      throw InputError(
          fmt::format("{} {} is outside the coordinate range [-{:g}, {:g}] "
                      "(docs/formats.md)",
                      name, point_text(p), kMaxRayCoordinate, kMaxRayCoordinate));
  const double distance = length(Vec3d(c.target) - Vec3d(c.eye));
  const double spacing = float_spacing(std::max(max_abs(c.eye), max_abs(c.target)));
  if (distance > 0 && distance < 1024 * spacing)
    throw InputError(fmt::format(
        "eye {} and target {} are {:g} apart, less than 1024 float steps ({:g} each) "
        "at their coordinates: the view direction cannot be resolved (docs/traversal.md, "
        "\"Float resolution\")",
        point_text(c.eye), point_text(c.target), distance, spacing));
}

}  // namespace

CameraFrame frame(const Camera& c, std::uint32_t width, std::uint32_t height) {
  if (!(c.fov_y > 0 && c.fov_y < 180))
    throw InputError(fmt::format("fov = {} must be in (0, 180) degrees", c.fov_y));
  check_placement(c);
  const Vec3d eye(c.eye), view = Vec3d(c.target) - eye;
  if (!(length(view) > 0)) throw InputError("eye and target coincide");
  const Vec3d f = normalize(view);
  const Vec3d r = cross(f, Vec3d(c.up));
  if (!(length(r) > 1e-9 * length(Vec3d(c.up))) || !(length(Vec3d(c.up)) > 0))
    throw InputError("up is zero or parallel to the view direction");
  const double tan_half = std::tan(0.5 * double(c.fov_y) * std::numbers::pi / 180.0);
  const double aspect = double(width) / double(height);
  CameraFrame fr;
  fr.eye = c.eye;
  fr.forward = Vec3f(f);
  fr.right = Vec3f(normalize(r) * (tan_half * aspect));
  fr.up = Vec3f(normalize(cross(r, f)) * tan_half);
  fr.width = float(width);
  fr.height = float(height);
  return fr;
}

Vec3f CameraFrame::direction(std::uint32_t x, std::uint32_t y) const {
  const double u = 2.0 * (double(x) + 0.5) / double(width) - 1.0;
  const double v = 1.0 - 2.0 * (double(y) + 0.5) / double(height);
  const Vec3d d = Vec3d(forward) + Vec3d(right) * u + Vec3d(up) * v;
  return Vec3f(normalize(d));
}

}  // namespace epobvh
