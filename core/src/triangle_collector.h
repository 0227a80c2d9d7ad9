#pragma once
// Where every loader sends its triangles: counts zero-area and non-finite ones, drops what the
// options say to drop, and remembers where the first of each kind came from for the warning.

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "epobvh/core/coordinate_range.h"
#include "epobvh/core/scene.h"
#include "epobvh/core/scene_io.h"

namespace epobvh::detail {

class TriangleCollector {
 public:
  TriangleCollector(const LoadOptions& options, Scene& scene) : options_(options), scene_(scene) {}

  void reserve(std::size_t n) { scene_.triangles.reserve(n); }
  std::size_t size() const { return scene_.triangles.size(); }

  // `where()` names the triangle's source ("line 12", "face 7"); it is called only for the first
  // triangle of each degenerate kind, so loaders can pass a lambda that formats lazily. A finite
  // corner outside kMaxSceneCoordinate is an error: no ray could be traced through it.
  template <typename Where>
  void add(const Triangle& t, Where&& where) {
    ++scene_.report.triangles_read;
    if (!t.finite()) {
      if (scene_.report.non_finite++ == 0) first_non_finite_ = where();
      ++scene_.report.dropped;
      return;
    }
    if (!in_scene_range(t)) out_of_range(t, where());
    if (t.area() == 0.0) {
      if (scene_.report.zero_area++ == 0) first_zero_area_ = where();
      if (!options_.keep_degenerate) {
        ++scene_.report.dropped;
        return;
      }
    }
    scene_.triangles.push_back(t);
  }

  static bool in_scene_range(const Triangle& t) {
    return max_abs(t.v0) <= kMaxSceneCoordinate && max_abs(t.v1) <= kMaxSceneCoordinate &&
           max_abs(t.v2) <= kMaxSceneCoordinate;
  }
  [[noreturn]] void out_of_range(const Triangle& t, const std::string& where) const;

  void warn(std::string warning) { scene_.report.warnings.push_back(std::move(warning)); }

  // Writes the warnings and throws InputError naming `source` when no triangle is left.
  void finish(const std::string& source);

 private:
  const LoadOptions& options_;
  Scene& scene_;
  std::string first_non_finite_, first_zero_area_;
};

}  // namespace epobvh::detail
