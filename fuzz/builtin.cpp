// The builtin: scene spec parser. A spec that parses prints as a canonical spec that parses back
// to the same scene; small scenes are also generated, over any seed, and must load.
#include <optional>

#include "epobvh/core/builtin_scenes.h"
#include "scene_check.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace epobvh;
  std::optional<BuiltinSpec> s;
  fuzz::clear_error_or_valid([&] { s = parse_builtin_spec(fuzz::text(data, size)); });
  if (!s) return 0;
  try {
    const std::string canonical = builtin_spec_string(*s);
    const BuiltinSpec back = parse_builtin_spec(canonical);
    const std::size_t tris = s->tris ? s->tris : builtin_default_tris(s->kind);
    fuzz::check(back.kind == s->kind && back.tris == tris && back.seed == s->seed,
                "the canonical spec names another scene");
    // Generating is the generators' test more than the parser's: only sizes that keep it fast.
    if (tris <= 2000) fuzz::check_scene(load_scene(canonical));
  } catch (const std::exception& e) {
    fuzz::finding("a spec that parsed does not load:", e.what());
  }
  return 0;
}
