#pragma once
// The two ways a PLY body stores values: whitespace-separated text and packed binary of either
// byte order. Both offer the same calls so that the element reader is written once.

#include <fmt/format.h>

#include <bit>
#include <cstdint>
#include <cstring>
#include <string_view>

#include "loader_source.h"
#include "ply_header.h"
#include "text_scan.h"

namespace epobvh::detail {

static_assert(std::endian::native == std::endian::little,
              "the PLY reader byte-swaps big-endian data for a little-endian host");

// Which record and property is being read, for the error messages.
struct PlyContext {
  const PlyElement* element = nullptr;
  std::uint64_t record = 0;
  const PlyProperty* property = nullptr;

  std::string describe() const {
    return fmt::format("element '{}' record {} property '{}'", element->name, record,
                       property->name);
  }
};

class PlyBinaryValues {
 public:
  PlyBinaryValues(const SourceFile& src, std::size_t offset, bool big_endian)
      : src_(src),
        data_(reinterpret_cast<const unsigned char*>(src.bytes.data())),
        size_(src.bytes.size()),
        pos_(offset),
        swap_(big_endian) {}

  PlyContext context;

  double real(PlyType t) {
    switch (t) {
      case PlyType::float32:
        return load<float, std::uint32_t>();
      case PlyType::float64:
        return load<double, std::uint64_t>();
      default:
        return double(integer(t));
    }
  }
  std::int64_t integer(PlyType t) {
    switch (t) {
      case PlyType::int8:
        return load<std::int8_t, std::uint8_t>();
      case PlyType::uint8:
        return load<std::uint8_t, std::uint8_t>();
      case PlyType::int16:
        return load<std::int16_t, std::uint16_t>();
      case PlyType::uint16:
        return load<std::uint16_t, std::uint16_t>();
      case PlyType::int32:
        return load<std::int32_t, std::uint32_t>();
      case PlyType::uint32:
        return load<std::uint32_t, std::uint32_t>();
      default:
        fail_last("not an integer type");  // excluded by the header checks
    }
  }
  void skip(PlyType t, std::uint64_t n = 1) {
    const std::uint64_t bytes = n * std::uint64_t(ply_type_size(t));
    need(bytes);
    last_ = pos_;
    pos_ += bytes;
  }
  // Fails at the start of the value read last.
  [[noreturn]] void fail_last(std::string_view why) const {
    src_.fail_byte(last_, fmt::format("{}: {}", context.describe(), why));
  }
  // What follows the last element: a warning, since a wrong count in the header is the usual
  // cause but the elements themselves were complete.
  std::string trailing() const {
    if (pos_ == size_) return {};
    return fmt::format("{}: {} bytes after the last element (from {}) were ignored", src_.path,
                       size_ - pos_, src_.byte_location(pos_));
  }

 private:
  void need(std::uint64_t n) const {
    if (size_ - pos_ < n)
      src_.fail_byte(pos_, fmt::format("the data ends inside {}: {} more bytes needed, {} left",
                                       context.describe(), n, size_ - pos_));
  }

  template <typename T, typename Bits>
  T load() {
    need(sizeof(T));
    Bits bits;
    std::memcpy(&bits, data_ + pos_, sizeof bits);
    if (swap_) bits = byteswap(bits);
    last_ = pos_;
    pos_ += sizeof bits;
    return std::bit_cast<T>(bits);
  }

  static std::uint8_t byteswap(std::uint8_t v) { return v; }
  static std::uint16_t byteswap(std::uint16_t v) { return __builtin_bswap16(v); }
  static std::uint32_t byteswap(std::uint32_t v) { return __builtin_bswap32(v); }
  static std::uint64_t byteswap(std::uint64_t v) { return __builtin_bswap64(v); }

  const SourceFile& src_;
  const unsigned char* data_;
  std::size_t size_, pos_, last_ = 0;
  bool swap_;
};

class PlyAsciiValues {
 public:
  PlyAsciiValues(const SourceFile& src, std::size_t offset, std::uint64_t first_line)
      : src_(src),
        text_(std::string_view(src.bytes).substr(offset)),
        line_(first_line),
        last_line_(first_line - 1) {}

  PlyContext context;

  double real(PlyType t) {
    const std::string_view tok = token();
    if (t == PlyType::float32) return checked(parse_number<float>(tok), tok);
    if (t == PlyType::float64) return checked(parse_number<double>(tok), tok);
    return double(checked(parse_number<std::int64_t>(tok), tok));
  }
  std::int64_t integer(PlyType) {
    const std::string_view tok = token();
    return checked(parse_number<std::int64_t>(tok), tok);
  }
  void skip(PlyType, std::uint64_t n = 1) {
    for (std::uint64_t i = 0; i < n; ++i) token();
  }
  [[noreturn]] void fail_last(std::string_view why) const {
    src_.fail_line(last_line_, fmt::format("{}: {}", context.describe(), why));
  }
  std::string trailing() {
    skip_space();
    if (pos_ == text_.size()) return {};
    return fmt::format("{}: line {}: text after the last element was ignored", src_.path, line_);
  }

 private:
  void skip_space() {
    for (; pos_ < text_.size() && (is_blank(text_[pos_]) || text_[pos_] == '\n'); ++pos_)
      if (text_[pos_] == '\n') ++line_;
  }
  std::string_view token() {
    skip_space();
    if (pos_ == text_.size())
      src_.fail_line(last_line_, fmt::format("the file ends inside {}", context.describe()));
    const std::size_t b = pos_;
    while (pos_ < text_.size() && !is_blank(text_[pos_]) && text_[pos_] != '\n') ++pos_;
    last_line_ = line_;
    return text_.substr(b, pos_ - b);
  }
  template <typename T>
  T checked(const std::optional<T>& v, std::string_view tok) const {
    if (!v) fail_last(fmt::format("bad number '{:.40}'", tok));
    return *v;
  }

  const SourceFile& src_;
  std::string_view text_;
  std::size_t pos_ = 0;
  std::uint64_t line_, last_line_;  // last_line_: of the last token read
};

}  // namespace epobvh::detail
