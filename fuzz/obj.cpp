// The OBJ reader: any bytes give a valid scene or an InputError.
#include "scene_check.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace epobvh::fuzz;
  load_and_check(write_input(text(data, size), "input.obj"));
  return 0;
}
