#pragma once
// The PLY header: format, elements and their properties, and where the body starts.

#include <cstdint>
#include <string>
#include <vector>

#include "loader_source.h"

namespace epobvh::detail {

enum class PlyType { int8, uint8, int16, uint16, int32, uint32, float32, float64 };
enum class PlyFormat { ascii, binary_little_endian, binary_big_endian };

int ply_type_size(PlyType t);
bool ply_type_is_integer(PlyType t);
const char* ply_format_name(PlyFormat f);

struct PlyProperty {
  std::string name;
  bool is_list = false;
  PlyType count_type = PlyType::uint8;  // lists only
  PlyType type = PlyType::float32;      // the scalar, or the list's item type
};

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> properties;
  std::uint64_t line = 0;  // of the "element" statement, for errors

  // The index of the property called `name`, or -1.
  int find(const std::string& name) const;
};

struct PlyHeader {
  PlyFormat format = PlyFormat::ascii;
  std::vector<PlyElement> elements;
  std::size_t body_offset = 0;     // first byte after "end_header\n"
  std::uint64_t header_lines = 0;  // the body's first line is header_lines + 1
};

// Throws InputError naming the header line for a missing magic, an unknown statement, type or
// format, a bad count, a property outside an element, or a missing end_header.
PlyHeader parse_ply_header(const SourceFile& src);

}  // namespace epobvh::detail
