#pragma once
// Procedural scenes written here, the demo's default and the core tests' data. Each has a target
// triangle count and a seed, and the same spec gives the same triangles on every machine (the
// generators use their own integer PRNG, never std:: distributions, whose output is unspecified).
//
//   room     an interior: walls, floor, ceiling, furniture-like boxes and panels of very different sizes
//   spheres  a grid of tessellated spheres (scan-like, small uniform triangles)
//   slivers  long thin diagonal triangles (the worst case for axis-aligned boxes)
//   soup     random intersecting triangles (heavy overlap)
//   foliage  many small randomly oriented quads clustered into trees over a ground plane
//   tilted   the room rotated off the axes

#include <string>
#include <string_view>
#include <vector>

#include "epobvh/core/scene.h"

namespace epobvh {

struct BuiltinSpec {
  std::string kind;  // one of builtin_scene_kinds()
  std::size_t tris = 0;  // 0: the kind's default size
  std::uint64_t seed = 1;
};

const std::vector<std::string>& builtin_scene_kinds();

// Parses "builtin:KIND?tris=N&seed=S" (both parameters optional); throws InputError naming the
// bad part and listing the valid kinds.
BuiltinSpec parse_builtin_spec(std::string_view spec);

// Generates the scene; the triangle count is close to spec.tris (within a few percent).
std::vector<Triangle> make_builtin(const BuiltinSpec& spec);

}  // namespace epobvh
