#pragma once
// Values of the build options for tests that set every option from the table (CLI, configs).

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>

#include "epobvh/builder/option_table.h"

namespace epobvh::test {

// A valid value other than the default, as text() writes it: the next choice, true, the default
// plus one for an integer (or its range's least value; the next of its values where it has a list),
// a number halfway from the default to the top of the range.
inline std::string other_value(const BuildOption& row) {
  const BuildOptions d;
  if (row.kind == OptionKind::flag) return "true";
  if (row.kind == OptionKind::choice) {
    for (std::string_view c : row.choices)
      if (c != row.text(d)) return std::string(c);
  }
  const double x = to_number(row.get(d));
  for (std::int64_t v : row.values)
    if (double(v) > x) return fmt::format("{}", v);
  // Past a default of 0 that means "none" below the range: the range's first value.
  if (row.kind == OptionKind::integer) {
    const std::int64_t next = std::int64_t(x) + 1;
    return fmt::format(
        "{}", std::isfinite(row.range.min) ? std::max(next, std::int64_t(row.range.min)) : next);
  }
  const double top = std::isfinite(row.range.max) ? row.range.max : 2 * x + 2;
  return fmt::format("{}", (x + top) / 2);
}

}  // namespace epobvh::test
