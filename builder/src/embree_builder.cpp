// PLACEHOLDER: to be replaced by the real builder.
#include "epobvh/builder/embree_builder.h"
#include <stdexcept>
namespace epobvh {
Bvh build_embree(const std::vector<Triangle>&, EmbreeQuality, const BuildOptions&) { throw std::logic_error("todo"); }
}
