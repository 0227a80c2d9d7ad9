#include "epobvh/core/coordinate_range.h"

#include <fmt/format.h>

namespace epobvh {

std::string point_text(const Vec3f& v) { return fmt::format("({:g}, {:g}, {:g})", v.x, v.y, v.z); }

}  // namespace epobvh
