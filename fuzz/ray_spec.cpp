// The --rays parser: every set it returns has rays, and a primary set's count is its image size.
#include "epobvh/metrics/rays.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace epobvh;
  fuzz::clear_error_or_valid([&] {
    const auto specs = parse_ray_spec(fuzz::text(data, size));
    fuzz::check(!specs.empty(), "no ray sets");
    for (const RaySetSpec& s : specs) {
      fuzz::check(s.count > 0, "an empty ray set");
      if (s.kind == RayKind::primary)
        fuzz::check(std::uint64_t(s.width) * s.height == s.count, "a primary set's size");
    }
  });
  return 0;
}
