#pragma once
// Procedural scenes written here, the demo's default and the core tests' data. Each has a target
// triangle count and a seed, and the same spec gives the same triangles on every machine (the
// generators use their own integer PRNG, never std:: distributions, whose output is unspecified).
// docs/scenes.md describes each kind.
//
//   room     an interior: walls, floor, ceiling, furniture-like boxes and panels of very different
//   sizes spheres  a grid of tessellated spheres (scan-like, small uniform triangles) slivers  long
//   thin diagonal triangles (the worst case for axis-aligned boxes) soup     random intersecting
//   triangles (heavy overlap) foliage  many small randomly oriented quads clustered into trees over
//   a ground plane tilted   the room rotated off the axes

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "epobvh/core/scene.h"

namespace epobvh {

struct BuiltinSpec {
  std::string kind;      // one of builtin_scene_kinds()
  std::size_t tris = 0;  // 0: the kind's default size (builtin_default_tris)
  std::uint64_t seed = 1;
};

// A spec's `tris` is 0 or in [kBuiltinMinTris, kBuiltinMaxTris].
inline constexpr std::size_t kBuiltinMinTris = 100;
inline constexpr std::size_t kBuiltinMaxTris = 50'000'000;

const std::vector<std::string>& builtin_scene_kinds();

// The size a spec with tris = 0 gets; throws InputError for an unknown kind.
std::size_t builtin_default_tris(std::string_view kind);

// Parses "builtin:KIND?tris=N&seed=S" (both parameters optional); throws InputError naming the
// bad part and listing the valid kinds or parameters.
BuiltinSpec parse_builtin_spec(std::string_view spec);

// The canonical spec with the size resolved, e.g. "builtin:room?tris=100000&seed=1".
std::string builtin_spec_string(const BuiltinSpec& spec);

// Generates the scene; the triangle count is within a few percent of spec.tris (for `foliage` an
// odd count is rounded down to even). Throws InputError for an unknown kind or a size out of range.
std::vector<Triangle> make_builtin(const BuiltinSpec& spec);

}  // namespace epobvh
