// The --camera parser, and the frame the primary rays are made from: a camera that parses either
// gives a finite frame or is refused by frame() with an InputError.
#include "epobvh/metrics/camera.h"

#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace epobvh;
  fuzz::clear_error_or_valid([&] {
    const Camera c = parse_camera(fuzz::text(data, size), "--camera", Camera{});
    const CameraFrame f = frame(c, 16, 9);
    fuzz::check(is_finite(f.forward) && is_finite(f.right) && is_finite(f.up), "a frame with NaN");
    for (std::uint32_t y : {0u, 8u})
      for (std::uint32_t x : {0u, 15u}) fuzz::check(is_finite(f.direction(x, y)), "a NaN ray");
  });
  return 0;
}
