#pragma once
// Splitting text into lines and whitespace-separated tokens, and strict number parsing, shared by
// the OBJ parser and the ASCII PLY body. std::from_chars rounds decimal to float correctly and
// does not depend on the locale.

#include <charconv>
#include <cstdint>
#include <optional>
#include <string_view>

namespace epobvh::detail {

inline bool is_blank(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v';
}

// Cuts the next whitespace-separated token off the front of `s` ("" at the end).
inline std::string_view next_token(std::string_view& s) {
  std::size_t b = 0;
  while (b < s.size() && is_blank(s[b])) ++b;
  std::size_t e = b;
  while (e < s.size() && !is_blank(s[e])) ++e;
  const std::string_view t = s.substr(b, e - b);
  s.remove_prefix(e);
  return t;
}

// The whole token as a number of type T, or nullopt (also for trailing junk or out of range).
// A leading '+' is accepted, as strtod does; "nan" and "inf" are accepted for floats.
template <typename T>
std::optional<T> parse_number(std::string_view t) {
  if (t.size() > 1 && t[0] == '+' && t[1] != '-') t.remove_prefix(1);
  T v{};
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (ec != std::errc() || end != t.data() + t.size()) return std::nullopt;
  return v;
}

// Iterates the lines of a text; `line` is 1-based.
class LineReader {
 public:
  // A UTF-8 byte order mark before the first line is no part of it (editors on Windows write one).
  explicit LineReader(std::string_view text) : rest_(text) {
    if (rest_.starts_with("\xEF\xBB\xBF")) rest_.remove_prefix(3);
  }
  // A final newline does not start another line.
  bool next(std::string_view& out) {
    if (done_ || (rest_.empty() && line_ > 0)) return false;
    const std::size_t nl = rest_.find('\n');
    out = rest_.substr(0, nl);
    if (nl == std::string_view::npos) {
      done_ = true;
    } else {
      rest_.remove_prefix(nl + 1);
    }
    ++line_;
    return true;
  }
  std::uint64_t line() const { return line_; }
  // Byte offset of the first byte after the last line returned.
  std::size_t consumed(std::string_view text) const {
    return done_ ? text.size() : text.size() - rest_.size();
  }

 private:
  std::string_view rest_;
  std::uint64_t line_ = 0;
  bool done_ = false;
};

}  // namespace epobvh::detail
