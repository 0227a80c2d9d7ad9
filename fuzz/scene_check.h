#pragma once
// The promise of load_scene() to a caller: a scene it returns has at least one triangle, and,
// unless degenerate triangles were asked for, every one is finite with a non-zero area, and the
// report's counts add up.

#include "epobvh/core/scene_io.h"
#include "fuzz_support.h"

namespace epobvh::fuzz {

inline void check_scene(const Scene& s) {
  check(!s.triangles.empty(), "a scene without triangles");
  for (const Triangle& t : s.triangles)
    for (int k = 0; k < 3; ++k) check(is_finite(t[k]), "a non-finite corner");
  check(s.report.triangles_read == s.triangles.size() + s.report.dropped,
        "triangles_read != kept + dropped");
  check(s.report.dropped == s.report.zero_area + s.report.non_finite,
        "dropped != zero_area + non_finite");
}

inline void load_and_check(const std::string& path) {
  clear_error_or_valid([&] { check_scene(load_scene(path)); });
}

}  // namespace epobvh::fuzz
