// The ray file reader: every ray it returns can go to a traversal (finite origin, a finite
// direction whose squared length is a positive float, 0 <= tmin <= tmax) and a primary set has
// width x height rays.
#include "epobvh/metrics/rays.h"

#include <cmath>

#include "fuzz_support.h"

namespace {

void read(const std::string& path) {
  using namespace epobvh;
  fuzz::clear_error_or_valid([&] {
    for (const RaySet& s : read_rays(path).sets) {
      fuzz::check(s.kind <= RayKind::ao, "an unknown ray kind");
      if (s.kind == RayKind::primary)
        fuzz::check(std::uint64_t(s.width) * s.height == s.rays.size(), "a primary set's size");
      for (const Ray& r : s.rays)
        fuzz::check(is_finite(r.org) && is_finite(r.dir) && dot(r.dir, r.dir) > 0 && r.tmin >= 0 &&
                        !std::isnan(r.tmax) && r.tmax >= r.tmin,
                    "a ray a traversal cannot take");
    }
  });
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace epobvh::fuzz;
  read(write_input(text(data, size), "input.rays"));
  read(write_input(with_checksum(text(data, size)), "fixed.rays"));
  return 0;
}
