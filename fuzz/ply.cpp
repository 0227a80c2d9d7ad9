// The PLY reader, ascii and binary (both byte orders): the format is in the input's header.
#include "scene_check.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace epobvh::fuzz;
  load_and_check(write_input(text(data, size), "input.ply"));
  return 0;
}
