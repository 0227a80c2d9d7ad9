// The glTF reader: a GLB container when the input starts with its magic, else glTF JSON (whose
// buffers are data: URIs, or files that do not exist).
#include "scene_check.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace epobvh::fuzz;
  const std::string_view bytes = text(data, size);
  load_and_check(write_input(bytes, bytes.starts_with("glTF") ? "input.glb" : "input.gltf"));
  return 0;
}
