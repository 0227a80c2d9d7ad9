#include "ply_header.h"

#include <fmt/format.h>

#include <array>
#include <optional>
#include <string_view>
#include <utility>

#include "text_scan.h"

namespace epobvh::detail {

int ply_type_size(PlyType t) {
  static constexpr std::array<int, 8> sizes = {1, 1, 2, 2, 4, 4, 4, 8};
  return sizes[static_cast<int>(t)];
}

bool ply_type_is_integer(PlyType t) { return t != PlyType::float32 && t != PlyType::float64; }

const char* ply_format_name(PlyFormat f) {
  switch (f) {
    case PlyFormat::ascii:
      return "ascii";
    case PlyFormat::binary_little_endian:
      return "binary_little_endian";
    case PlyFormat::binary_big_endian:
      return "binary_big_endian";
  }
  return "?";
}

int PlyElement::find(const std::string& n) const {
  for (std::size_t i = 0; i < properties.size(); ++i)
    if (properties[i].name == n) return static_cast<int>(i);
  return -1;
}

namespace {

std::optional<PlyType> type_from_name(std::string_view s) {
  static const std::pair<std::string_view, PlyType> names[] = {
      {"char", PlyType::int8},      {"int8", PlyType::int8},       {"uchar", PlyType::uint8},
      {"uint8", PlyType::uint8},    {"short", PlyType::int16},     {"int16", PlyType::int16},
      {"ushort", PlyType::uint16},  {"uint16", PlyType::uint16},   {"int", PlyType::int32},
      {"int32", PlyType::int32},    {"uint", PlyType::uint32},     {"uint32", PlyType::uint32},
      {"float", PlyType::float32},  {"float32", PlyType::float32}, {"double", PlyType::float64},
      {"float64", PlyType::float64}};
  for (const auto& [name, type] : names)
    if (name == s) return type;
  return std::nullopt;
}

class HeaderParser {
 public:
  explicit HeaderParser(const SourceFile& src) : src_(src), lines_(src.bytes) {}

  PlyHeader parse() {
    std::string_view text;
    lines_.next(text);
    std::string_view rest = text;
    if (next_token(rest) != "ply" || !next_token(rest).empty())
      src_.fail_line(1, "not a PLY file: the first line must be 'ply'");
    bool have_format = false;
    while (lines_.next(text)) {
      rest = text;
      const std::string_view keyword = next_token(rest);
      if (keyword == "end_header") {
        if (!have_format) fail("the header has no 'format' line");
        header_.body_offset = lines_.consumed(src_.bytes);
        header_.header_lines = lines_.line();
        return std::move(header_);
      }
      if (keyword == "format") {
        if (have_format) fail("a second 'format' line");
        format(rest);
        have_format = true;
      } else if (keyword == "element") {
        element(rest);
      } else if (keyword == "property") {
        property(rest);
      } else if (keyword != "comment" && keyword != "obj_info" && !keyword.empty()) {
        fail(fmt::format("unknown header statement '{:.40}'", keyword));
      }
    }
    fail("the header has no 'end_header' line");
  }

 private:
  [[noreturn]] void fail(std::string_view why) const { src_.fail_line(lines_.line(), why); }

  void no_more(std::string_view rest, std::string_view what) const {
    if (!next_token(rest).empty()) fail(fmt::format("extra words after {}", what));
  }

  void format(std::string_view rest) {
    const std::string_view name = next_token(rest);
    if (name == "ascii") {
      header_.format = PlyFormat::ascii;
    } else if (name == "binary_little_endian") {
      header_.format = PlyFormat::binary_little_endian;
    } else if (name == "binary_big_endian") {
      header_.format = PlyFormat::binary_big_endian;
    } else {
      fail(
          fmt::format("unknown format '{}' (expected ascii, binary_little_endian or "
                      "binary_big_endian)",
                      name));
    }
    if (next_token(rest) != "1.0") fail("unsupported PLY version (expected 1.0)");
    no_more(rest, "the format");
  }

  void element(std::string_view rest) {
    PlyElement e;
    e.name = std::string(next_token(rest));
    const auto count = parse_number<std::uint64_t>(next_token(rest));
    if (e.name.empty() || !count) fail("expected 'element NAME COUNT'");
    for (const PlyElement& other : header_.elements)
      if (other.name == e.name) fail(fmt::format("a second element '{}'", e.name));
    e.count = *count;
    e.line = lines_.line();
    no_more(rest, "the element");
    header_.elements.push_back(std::move(e));
  }

  PlyType type(std::string_view name) const {
    const auto t = type_from_name(name);
    if (!t) fail(fmt::format("unknown property type '{}'", name));
    return *t;
  }

  void property(std::string_view rest) {
    if (header_.elements.empty()) fail("a property before any element");
    PlyProperty p;
    std::string_view word = next_token(rest);
    if (word == "list") {
      p.is_list = true;
      p.count_type = type(next_token(rest));
      if (!ply_type_is_integer(p.count_type)) fail("a list count must have an integer type");
      word = next_token(rest);
    }
    p.type = type(word);
    p.name = std::string(next_token(rest));
    if (p.name.empty()) fail("a property without a name");
    no_more(rest, "the property");
    header_.elements.back().properties.push_back(std::move(p));
  }

  const SourceFile& src_;
  LineReader lines_;
  PlyHeader header_;
};

}  // namespace

PlyHeader parse_ply_header(const SourceFile& src) { return HeaderParser(src).parse(); }

}  // namespace epobvh::detail
