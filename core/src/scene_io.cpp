// PLACEHOLDER: to be replaced by the real loaders.
#include "epobvh/core/scene_io.h"
#include "epobvh/core/builtin_scenes.h"
#include <stdexcept>
namespace epobvh {
Scene load_scene(const std::string& spec, const LoadOptions&) {
  Scene s; s.name = spec; s.triangles = make_builtin(parse_builtin_spec(spec)); return s; }
}
