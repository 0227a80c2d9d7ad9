#include "epobvh/core/builtin_scenes.h"

#include <fmt/format.h>

#include <charconv>

#include "builtin/common.h"
#include "epobvh/core/error.h"

namespace epobvh {

namespace {

using Generator = std::vector<Triangle> (*)(std::size_t, std::uint64_t);

struct Kind {
  std::string name;
  std::size_t default_tris;
  Generator generate;
};

const std::vector<Kind>& registry() {
  static const std::vector<Kind> kinds = {
      {"room", 100'000, builtin::room},       {"spheres", 100'000, builtin::spheres},
      {"slivers", 100'000, builtin::slivers}, {"soup", 100'000, builtin::soup},
      {"foliage", 100'000, builtin::foliage}, {"tilted", 100'000, builtin::tilted},
  };
  return kinds;
}

constexpr std::string_view kPrefix = "builtin:";
constexpr const char* kParameters = "tris, seed";

// Throws naming the kind and the valid ones.
const Kind& find_kind(std::string_view name, std::string_view context) {
  for (const Kind& k : registry())
    if (k.name == name) return k;
  throw InputError(fmt::format("{}: unknown kind '{}' (valid kinds: {})", context, name,
                               fmt::join(builtin_scene_kinds(), ", ")));
}

void check_tris(std::uint64_t tris, std::string_view context) {
  if (tris != 0 && (tris < kBuiltinMinTris || tris > kBuiltinMaxTris))
    throw InputError(fmt::format("{}: tris = {} is out of range (0 for the default, or {} to {})",
                                 context, tris, kBuiltinMinTris, kBuiltinMaxTris));
}

std::uint64_t parse_number(std::string_view name, std::string_view value,
                           std::string_view context) {
  std::uint64_t v = 0;
  const auto [end, ec] = std::from_chars(value.data(), value.data() + value.size(), v);
  if (value.empty() || ec != std::errc() || end != value.data() + value.size())
    throw InputError(
        fmt::format("{}: {} = '{}' is not an integer in [0, 2^64)", context, name, value));
  return v;
}

}  // namespace

const std::vector<std::string>& builtin_scene_kinds() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const Kind& k : registry()) v.push_back(k.name);
    return v;
  }();
  return names;
}

std::size_t builtin_default_tris(std::string_view kind) {
  return find_kind(kind, "builtin scene").default_tris;
}

BuiltinSpec parse_builtin_spec(std::string_view spec) {
  const std::string context = fmt::format("builtin scene '{}'", spec);
  if (!spec.starts_with(kPrefix))
    throw InputError(fmt::format("{}: does not start with '{}' (expected {}KIND?tris=N&seed=S)",
                                 context, kPrefix, kPrefix));
  spec.remove_prefix(kPrefix.size());
  const std::size_t q = spec.find('?');
  BuiltinSpec out;
  out.kind = std::string(spec.substr(0, q));
  find_kind(out.kind, context);
  bool seen_tris = false, seen_seed = false;
  auto parameter = [&](std::string_view param) {
    const std::size_t eq = param.find('=');
    if (eq == std::string_view::npos)
      throw InputError(fmt::format("{}: parameter '{}' is not NAME=VALUE (valid parameters: {})",
                                   context, param, kParameters));
    const std::string_view name = param.substr(0, eq), value = param.substr(eq + 1);
    bool* seen = name == "tris" ? &seen_tris : name == "seed" ? &seen_seed : nullptr;
    if (!seen)
      throw InputError(fmt::format("{}: unknown parameter '{}' (valid parameters: {})", context,
                                   name, kParameters));
    if (*seen) throw InputError(fmt::format("{}: parameter '{}' given twice", context, name));
    *seen = true;
    const std::uint64_t v = parse_number(name, value, context);
    if (name == "seed") {
      out.seed = v;
    } else {
      check_tris(v, context);
      out.tris = std::size_t(v);
    }
  };
  // Every '&'-separated part must be a parameter: "builtin:room?" and "...&" are mistakes.
  for (std::string_view query = spec.substr(q == std::string_view::npos ? spec.size() : q + 1);
       q != std::string_view::npos;) {
    const std::size_t amp = query.find('&');
    parameter(query.substr(0, amp));
    if (amp == std::string_view::npos) break;
    query.remove_prefix(amp + 1);
  }
  return out;
}

std::string builtin_spec_string(const BuiltinSpec& spec) {
  const Kind& k = find_kind(spec.kind, "builtin scene");
  return fmt::format("{}{}?tris={}&seed={}", kPrefix, k.name,
                     spec.tris ? spec.tris : k.default_tris, spec.seed);
}

std::vector<Triangle> make_builtin(const BuiltinSpec& spec) {
  const Kind& k = find_kind(spec.kind, "builtin scene");
  check_tris(spec.tris, fmt::format("builtin scene '{}'", spec.kind));
  return k.generate(spec.tris ? spec.tris : k.default_tris, spec.seed);
}

}  // namespace epobvh
