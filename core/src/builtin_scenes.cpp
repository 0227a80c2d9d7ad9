// PLACEHOLDER: to be replaced by the real generators.
#include "epobvh/core/builtin_scenes.h"
#include <stdexcept>
namespace epobvh {
const std::vector<std::string>& builtin_scene_kinds() { static std::vector<std::string> k; return k; }
BuiltinSpec parse_builtin_spec(std::string_view) { throw std::logic_error("todo"); }
std::vector<Triangle> make_builtin(const BuiltinSpec&) { throw std::logic_error("todo"); }
}
