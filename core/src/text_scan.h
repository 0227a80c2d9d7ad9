#pragma once
// Splitting text into lines and whitespace-separated tokens, and strict number parsing, shared by
// the OBJ parser and the ASCII PLY body. std::from_chars rounds decimal to float correctly and
// does not depend on the locale.

#include <charconv>
#include <cstdint>
#include <optional>
#include <string_view>
#include <type_traits>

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

// Whether a decimal number that from_chars found out of range is below 1 in magnitude (it
// underflowed) rather than above (it overflowed): the position of its first non-zero digit
// relative to the point, plus its exponent.
inline bool magnitude_below_one(std::string_view t) {
  std::size_t i = (!t.empty() && (t[0] == '+' || t[0] == '-')) ? 1 : 0;
  std::int64_t lead = 0;  // decimal exponent of the first non-zero digit
  bool seen_point = false, seen_digit = false;
  std::int64_t before_point = 0, zeros_after_point = 0;
  for (; i < t.size() && t[i] != 'e' && t[i] != 'E'; ++i) {
    if (t[i] == '.') {
      seen_point = true;
    } else if (!seen_digit && t[i] == '0') {
      if (seen_point) ++zeros_after_point;
    } else {
      if (!seen_digit && seen_point) lead = -zeros_after_point - 1;
      if (!seen_point) ++before_point;
      seen_digit = true;
    }
  }
  if (before_point > 0) lead = before_point - 1;
  std::int64_t exponent = 0;
  if (i < t.size()) {
    std::string_view e = t.substr(i + 1);
    if (!e.empty() && e[0] == '+') e.remove_prefix(1);
    const auto [end, ec] = std::from_chars(e.data(), e.data() + e.size(), exponent);
    // An exponent beyond int64 decides alone.
    if (ec == std::errc::result_out_of_range) return e[0] == '-';
  }
  return lead + exponent < 0;
}

enum class NumberError { none, syntax, range };

// The whole token as a number of type T, or nullopt with the reason in `why`: not a number
// (trailing junk included), or beyond the type's range. A float that underflows is a valid
// number and rounds to zero, as IEEE rounding would. A leading '+' is accepted, as strtod does;
// "nan" and "inf" are accepted for floats.
template <typename T>
std::optional<T> parse_number(std::string_view t, NumberError* why = nullptr) {
  if (t.size() > 1 && t[0] == '+' && t[1] != '-') t.remove_prefix(1);
  T v{};
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  NumberError e = NumberError::none;
  if (end != t.data() + t.size() || (ec != std::errc() && ec != std::errc::result_out_of_range))
    e = NumberError::syntax;
  else if (ec == std::errc::result_out_of_range) {
    if constexpr (std::is_floating_point_v<T>)
      if (magnitude_below_one(t)) return t[0] == '-' ? -T(0) : T(0);
    e = NumberError::range;
  }
  if (why) *why = e;
  if (e != NumberError::none) return std::nullopt;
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
