// The GLB container is checked here before assimp sees it: assimp allocates (and clears) what a
// chunk's length field claims before it finds the file too short, so a damaged length of 600 MB
// in a 900-byte file cost seconds and the memory.

#include <fmt/format.h>

#include <cstdint>
#include <cstring>

#include "loaders.h"

namespace epobvh::detail {
namespace {

std::uint32_t u32(const std::string& b, std::size_t at) {
  std::uint32_t v;
  std::memcpy(&v, b.data() + at, 4);  // GLB is little endian, as is every host we build for
  return v;
}

}  // namespace

void check_glb_container(const SourceFile& src) {
  const std::string& b = src.bytes;
  const std::size_t header = b.size() >= 8 && u32(b, 4) == 1 ? 20 : 12;
  if (b.size() < header)
    src.fail_byte(0, fmt::format("GLB header: {} bytes needed, the file has {}", header, b.size()));
  if (u32(b, 8) != b.size())
    src.fail_byte(8, fmt::format("GLB header: the file's length is given as {} bytes, it has {}",
                                 u32(b, 8), b.size()));
  const std::uint32_t version = u32(b, 4);
  if (version == 1) {  // glTF 1.0: one content block of the given length after the header
    if (u32(b, 12) > b.size() - header)
      src.fail_byte(12, fmt::format("GLB content of {} bytes, {} follow the header", u32(b, 12),
                                    b.size() - header));
    return;
  }
  if (version != 2) return;  // assimp names the version it does not read
  // glTF 2.0: chunks of (length, type, data) that fill the file, the JSON chunk first.
  for (std::size_t at = header; at < b.size();) {
    if (b.size() - at < 8)
      src.fail_byte(at, fmt::format("GLB chunk header: 8 bytes needed, {} left", b.size() - at));
    const std::uint32_t length = u32(b, at);
    if (at == header && u32(b, at + 4) != 0x4E4F534Au)
      src.fail_byte(at + 4, "GLB: the first chunk is not the JSON chunk");
    if (length > b.size() - at - 8)
      src.fail_byte(
          at, fmt::format("GLB chunk of {} bytes, {} left in the file", length, b.size() - at - 8));
    at += 8 + std::size_t(length);
  }
}

}  // namespace epobvh::detail
