#pragma once
// The bytes of one scene file (gunzipped when the file starts with the gzip magic) and the error
// messages that point into them. Errors name the line (text) or the byte offset (binary); for a
// gzipped file the offset is into the decompressed stream, and the message says so.

#include <cstdint>
#include <string>
#include <string_view>

namespace epobvh::detail {

struct SourceFile {
  std::string path;
  std::string bytes;  // decompressed
  bool gzipped = false;

  // "scene.obj: line 12: why"
  [[noreturn]] void fail_line(std::uint64_t line, std::string_view why) const;
  // "scene.ply: byte 1234: why" or "scene.ply.gz: byte 1234 of the decompressed data: why"
  [[noreturn]] void fail_byte(std::uint64_t offset, std::string_view why) const;
  // "scene.gltf: why"
  [[noreturn]] void fail(std::string_view why) const;
  std::string byte_location(std::uint64_t offset) const;
};

// Reads the whole file, inflating gzip (possibly several concatenated members). Throws InputError
// for a missing, unreadable, empty or corrupt file.
SourceFile read_source(const std::string& path);

// The file name's extension in lower case without ".gz": "ply" for "a/b.PLY.gz".
std::string format_extension(const std::string& path);

}  // namespace epobvh::detail
