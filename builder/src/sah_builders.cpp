// PLACEHOLDER: to be replaced by the real builders.
#include "epobvh/builder/sah_builders.h"
#include <stdexcept>
namespace epobvh {
Bvh build_binned_sah(const std::vector<Triangle>&, const BuildOptions&) { throw std::logic_error("todo"); }
Bvh build_sweep_sah(const std::vector<Triangle>&, const BuildOptions&) { throw std::logic_error("todo"); }
Bvh build_median(const std::vector<Triangle>&, const BuildOptions&) { throw std::logic_error("todo"); }
}
