#include "epobvh/builder/option_table.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <optional>
#include <type_traits>
#include <utility>

#include "epobvh/builder/build.h"
#include "epobvh/builder/reinsertion.h"
#include "epobvh/core/error.h"

namespace epobvh {

namespace {

template <typename T>
OptionValue to_value(T x) {
  if constexpr (std::is_same_v<T, bool>)
    return x;
  else if constexpr (std::is_floating_point_v<T>)
    return double(x);
  else if constexpr (std::is_signed_v<T>)
    return std::int64_t(x);
  else
    return std::uint64_t(x);
}

// The value as a T, when it is of T's kind and T can hold it.
template <typename T>
std::optional<T> fit(const OptionValue& v) {
  if constexpr (std::is_same_v<T, bool>) {
    if (const bool* b = std::get_if<bool>(&v)) return *b;
  } else if constexpr (std::is_floating_point_v<T>) {
    if (const double* d = std::get_if<double>(&v)) return *d;
    if (std::holds_alternative<std::int64_t>(v) || std::holds_alternative<std::uint64_t>(v))
      return to_number(v);
  } else {
    if (const auto* i = std::get_if<std::int64_t>(&v); i && std::in_range<T>(*i)) return T(*i);
    if (const auto* u = std::get_if<std::uint64_t>(&v); u && std::in_range<T>(*u)) return T(*u);
  }
  return std::nullopt;
}

// A field of BuildOptions: a member pointer, or a lambda for a nested one (cost.c_t).
template <typename Field>
OptionAccess field(Field f) {
  using T = std::remove_cvref_t<std::invoke_result_t<Field&, BuildOptions&>>;
  return {[f](const BuildOptions& o) { return to_value(std::invoke(f, o)); },
          [f](BuildOptions& o, const OptionValue& v) {
            const std::optional<T> x = fit<T>(v);
            if (x) std::invoke(f, o) = *x;
            return x.has_value();
          }};
}

// A flag that turns a field that is on by default off (--no-unsplit), so that every flag is off
// unless given.
OptionAccess negated(bool BuildOptions::*f) {
  return {[f](const BuildOptions& o) -> OptionValue { return !(o.*f); },
          [f](BuildOptions& o, const OptionValue& v) {
            const bool* b = std::get_if<bool>(&v);
            if (b) o.*f = !*b;
            return b != nullptr;
          }};
}

using Builders = std::vector<std::string_view>;

BuildOption row(std::string_view key, OptionKind kind, OptionAccess access, OptionRange range,
                Builders builders, std::string_view help) {
  return {.key = key,
          .kind = kind,
          .range = range,
          .builders = std::move(builders),
          .help = help,
          .access = std::move(access)};
}

template <typename Field>
BuildOption integer(std::string_view key, Field f, OptionRange r, Builders b,
                    std::string_view help) {
  return row(key, OptionKind::integer, field(f), r, std::move(b), help);
}

template <typename Field>
BuildOption number(std::string_view key, Field f, OptionRange r, Builders b,
                   std::string_view help) {
  return row(key, OptionKind::number, field(f), r, std::move(b), help);
}

BuildOption flag(std::string_view key, OptionAccess a, Builders b, std::string_view help) {
  return row(key, OptionKind::flag, std::move(a), {}, std::move(b), help);
}

// A choice: the names, in order, and the field's value for each.
template <typename Field, typename T>
BuildOption choice(std::string_view key, Field f,
                   std::vector<std::pair<std::string_view, T>> values, Builders b,
                   std::string_view help) {
  BuildOption r = row(key, OptionKind::choice, {}, {}, std::move(b), help);
  for (const auto& [name, value] : values) r.choices.push_back(name);
  r.access.get = [f, values](const BuildOptions& o) -> OptionValue {
    for (const auto& [name, value] : values)
      if (std::invoke(f, o) == value) return std::string(name);
    return std::string("?");
  };
  r.access.set = [f, values](BuildOptions& o, const OptionValue& v) {
    const std::string* s = std::get_if<std::string>(&v);
    for (const auto& [name, value] : values)
      if (s && *s == name) {
        std::invoke(f, o) = value;
        return true;
      }
    return false;
  };
  return r;
}

BuildOption when(bool (*matters)(std::string_view, const BuildOptions&), BuildOption r) {
  r.matters = matters;
  return r;
}

BuildOption set_in(ConfigTable table, BuildOption r) {
  r.config = table;
  return r;
}

bool spatial(std::string_view builder, const BuildOptions& o) {
  return split_builder_name(builder).base == "sbvh" || o.spatial_splits;
}
// `lookahead` reads the `epo` builder's options with lookahead_cost epo only.
bool epo_cost(std::string_view builder, const BuildOptions& o) {
  return split_builder_name(builder).base != "lookahead" || o.lookahead_epo;
}
bool object_epo(std::string_view builder, const BuildOptions& o) {
  return epo_cost(builder, o) && !o.spatial_splits;
}
bool presplitting(std::string_view builder, const BuildOptions& o) {
  return epo_cost(builder, o) && o.presplit_budget > 0;
}
bool scoring_epo(std::string_view, const BuildOptions& o) { return o.opt_alpha > 0; }
bool wide(std::string_view, const BuildOptions& o) { return o.width > 2; }

// The width: one of its values, and part of a tree's description only when it is not binary.
BuildOption width_row(BuildOption r) {
  r.values = {2, 4, 8};
  r.matters = wide;
  return r;
}

const Builders all = {"all"};
// Every builder with the +opt suffix.
const Builders optimized = {kOptSuffix};
const Builders epo = {"epo", "lookahead"};
const Builders lookahead = {"lookahead"};
const Builders spatial_users = {"sbvh", "epo", "lookahead"};
// median cuts at the object median, embree-low sorts by Morton code: no costs, no bins.
const Builders costed = {"sah",         "sweep", "sbvh",     "embree-medium",
                         "embree-high", "epo",   "lookahead"};
// embree-low takes max_leaf for both of its leaf limits (docs/builders.md).
const Builders min_leaf_users = {"sah",           "sweep",       "median", "sbvh",
                                 "embree-medium", "embree-high", "epo",    "lookahead"};
constexpr OptionRange positive = {.min = 0, .above_min = true};

std::vector<BuildOption> rows() {
  using O = BuildOptions;
  using Weight = std::optional<bool>;
  auto c_t = [](auto& o) -> auto& { return o.cost.c_t; };
  auto c_i = [](auto& o) -> auto& { return o.cost.c_i; };
  return {
      integer("max_leaf", &O::max_leaf, {1, 32}, all,
              "largest leaf, in references (32: Embree's limit)"),
      integer("min_leaf", &O::min_leaf, {1, 32}, min_leaf_users,
              "nodes with at most this many references become leaves without a split search "
              "(at most --max-leaf)"),
      integer("bins", &O::bins, {2, 256}, {"sah", "sbvh", "epo", "lookahead"},
              "bins per axis of the binned search"),
      set_in(ConfigTable::costs,
             number("ct", c_t, positive, costed,
                    "c_t, the cost of visiting an inner node (Aila et al. 2013); also of the "
                    "metrics")),
      set_in(ConfigTable::costs,
             number("ci", c_i, positive, costed,
                    "c_i, the cost of a ray-triangle test; also of the metrics")),
      when(epo_cost, number("alpha", &O::alpha, {0, 1}, epo,
                            "EPO weight of the split cost (0: the sah tree)")),
      flag("spatial_splits", field(&O::spatial_splits), epo,
           "spatial splits (SBVH), EPO-aware under the SAH+EPO cost"),
      when(spatial, number("spatial_price", &O::spatial_price, {0, 1e6}, spatial_users,
                           "what an added reference must save, in units of c_i A(root) / N (one "
                           "price for the whole tree)")),
      when(spatial, number("spatial_overlap", &O::spatial_overlap_threshold, {0, 1}, spatial_users,
                           "try a spatial split where the children's boxes overlap more than this "
                           "fraction of A(root) (SBVH's alpha)")),
      when(spatial, number("max_refs", &O::max_refs, {1, 8, false, "no cap"}, spatial_users,
                           "with spatial splits, at most this many references per triangle; a "
                           "tree over it is built again at a higher price")),
      when(spatial, flag("no_unsplit", negated(&O::spatial_unsplit), spatial_users,
                         "no SBVH reference unsplitting: a straddling reference always goes to "
                         "both sides")),
      when(spatial,
           integer("final_treelet", &O::final_treelet,
                   {kMinTreeletLeaves, kMaxTreeletLeaves, false, "none"}, spatial_users,
                   "with spatial splits, the tree ends with one round of treelet restructuring "
                   "under the SAH (Karras and Aila 2013): the treelet of this many subtrees and "
                   "references below every inner node rebuilt in its best topology")),
      when(epo_cost,
           number("presplit_budget", &O::presplit_budget, {0, 4}, epo,
                  "pre-split triangles up to this many extra references, as a fraction of the "
                  "triangles")),
      when(
          presplitting,
          choice("presplit_priority", &O::presplit_by_overlap,
                 std::vector<std::pair<std::string_view, bool>>{{"overlap", true}, {"area", false}},
                 epo,
                 "which triangles to pre-split first: overlap (most foreign surface in their "
                 "box) or area")),
      when(epo_cost,
           choice(
               "epo_weight", &O::epo_depth_weight,
               std::vector<std::pair<std::string_view, Weight>>{
                   {"auto", std::nullopt}, {"depth", true}, {"plain", false}},
               epo,
               "weight of a child's overlap: depth (depth-aware) or plain (c_i |X|); auto: depth, "
               "plain with spatial splits")),
      when(epo_cost,
           integer("epo_min_refs", &O::epo_min_refs, {1, 1e9, false, "auto"}, epo,
                   "nodes of fewer references are split by the SAH alone, without EPO estimate; "
                   "auto: 32 with object splits, 16 with spatial splits")),
      when(object_epo,
           integer("epo_max_refs", &O::epo_max_refs, {1, 1e9, false, "no limit"}, epo,
                   "with object splits, nodes of at least this many references are split by "
                   "the SAH alone too")),
      integer("lookahead_depth", &O::lookahead_depth, {1, 8}, lookahead,
              "levels of the temporary subtrees a candidate split is scored on (1: the greedy "
              "split)"),
      integer("lookahead_candidates", &O::lookahead_candidates, {1, 32}, lookahead,
              "the cheapest splits of a node scored on temporary subtrees"),
      choice("lookahead_cost", &O::lookahead_epo,
             std::vector<std::pair<std::string_view, bool>>{{"sah", false}, {"epo", true}},
             lookahead,
             "the cost the candidates and their temporary subtrees are scored by: sah, or epo "
             "(the epo builder's, with its options)"),
      choice("lookahead_frontier", &O::lookahead_subtree_frontier,
             std::vector<std::pair<std::string_view, bool>>{{"subtree", true}, {"leaf", false}},
             lookahead,
             "how the temporary subtrees' deepest nodes are priced: subtree (an estimate of "
             "the subtree each will become) or leaf"),
      number("opt_alpha", &O::opt_alpha, {0, 1}, optimized,
             "EPO weight of the predictor p that reinsertion optimises (0: the SAH alone)"),
      integer("opt_iterations", &O::opt_iterations, {1, 1e6}, optimized,
              "at most this many rounds of reinsertion, each over 5% of the nodes, the costliest "
              "first"),
      when(scoring_epo, integer("opt_candidates", &O::opt_candidates, {1, 1024}, optimized,
                                "positions of least SAH per move whose exact p is compared")),
      choice("opt_schedule", &O::opt_schedule,
             std::vector<std::pair<std::string_view, OptSchedule>>{
                 {"sequential", OptSchedule::sequential}, {"batched", OptSchedule::batched}},
             optimized,
             "sequential: moves one after another; batched: each round's best moves searched in "
             "parallel on the same tree, the non-conflicting ones made together (Meister and "
             "Bittner 2018)"),
      integer("opt_treelet", &O::opt_treelet, {kMinTreeletLeaves, kMaxTreeletLeaves, false, "none"},
              optimized,
              "when reinsertion gains no more and in the last round, rebuild the treelet of this "
              "many subtrees and references below every inner node in its topology of least p, "
              "references regrouped into leaves where cheaper (Karras and Aila 2013)"),
      width_row(integer("width", &O::width, {2, 8}, all,
                        "2: the binary tree; 4 or 8: it collapsed into a BVH4 or BVH8 by the "
                        "SAH-optimal programme of Ylitie et al. 2017")),
      when(wide, integer("wide_max_leaf", &O::wide_max_leaf, {1, 32}, all,
                         "largest leaf of the wide tree that merges binary leaves, in references "
                         "(a binary leaf is kept whole at any size)")),
      set_in(ConfigTable::none,
             integer("threads", &O::threads, {0, 65536, false, "all cores"}, {},
                     "worker threads; every tree and result is the same for every value")),
      integer("seed", &O::seed, {.min = 0}, {},
              "seed of everything random (the rays; no builder is random)"),
  };
}

std::string number_text(double x) { return fmt::format("{}", x); }

bool within(const OptionRange& r, double v) {
  return (r.above_min ? v > r.min : v >= r.min) && v <= r.max;
}

// "in [1, 32]", ">= 0", "> 0".
std::string bounds_text(const OptionRange& r) {
  const bool lo = std::isfinite(r.min), hi = std::isfinite(r.max);
  if (lo && hi)
    return fmt::format("in {}{}, {}]", r.above_min ? "(" : "[", number_text(r.min),
                       number_text(r.max));
  if (lo) return fmt::format("{} {}", r.above_min ? ">" : ">=", number_text(r.min));
  return hi ? "<= " + number_text(r.max) : "finite";
}

}  // namespace

std::string to_string(const OptionValue& v) {
  return std::visit(
      [](const auto& x) -> std::string {
        if constexpr (std::is_same_v<std::decay_t<decltype(x)>, std::string>)
          return x;
        else
          return fmt::format("{}", x);
      },
      v);
}

double to_number(const OptionValue& v) {
  return std::visit(
      [](const auto& x) -> double {
        if constexpr (std::is_same_v<std::decay_t<decltype(x)>, std::string>)
          return NAN;
        else
          return double(x);
      },
      v);
}

std::string BuildOption::flag() const {
  std::string f = "--" + std::string(key);
  std::replace(f.begin(), f.end(), '_', '-');
  return f;
}

bool BuildOption::used_by(std::string_view builder) const {
  const BuilderName name = split_builder_name(builder);
  return std::any_of(builders.begin(), builders.end(), [&](std::string_view b) {
    return b == "all" || b == name.base || (b == kOptSuffix && name.optimized);
  });
}

std::string BuildOption::builders_text() const {
  if (builders == optimized) return fmt::format("any with {}", kOptSuffix);
  std::vector<std::string> users, others;
  for (const BuilderInfo& b : epobvh::builders())
    (used_by(b.name) ? users : others).push_back(b.name);
  if (users.empty()) return "none";
  if (others.empty()) return "all";
  if (others.size() < users.size()) return fmt::format("all but {}", fmt::join(others, ", "));
  return fmt::format("{}", fmt::join(users, ", "));
}

void BuildOption::set(BuildOptions& o, const OptionValue& v) const {
  if (access.set(o, v)) return;
  const bool integral =
      std::holds_alternative<std::int64_t>(v) || std::holds_alternative<std::uint64_t>(v);
  bool right_kind = true;
  if (kind == OptionKind::integer) right_kind = integral;
  if (kind == OptionKind::number) right_kind = integral || std::holds_alternative<double>(v);
  // A number of the right kind that the field cannot hold (a negative seed) is out of the range.
  throw error(to_string(v), right_kind ? requirement() : kind_requirement());
}

InputError BuildOption::error(std::string_view value, std::string_view why) const {
  return InputError(fmt::format("option {} = {}: {}", flag(), value, why));
}

std::string BuildOption::text(const BuildOptions& o) const { return to_string(get(o)); }

namespace {

template <typename T>
std::optional<T> parse_whole(std::string_view s, bool* overflow = nullptr) {
  T x{};
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), x);
  if (overflow) *overflow = ec == std::errc::result_out_of_range && end == s.data() + s.size();
  if (ec != std::errc() || end != s.data() + s.size()) return std::nullopt;
  return x;
}

// int64 where it fits, uint64 above (seeds); `overflow` tells an integer beyond both from text
// that is no integer.
std::optional<OptionValue> parse_integer(std::string_view s, bool& overflow) {
  if (!s.empty() && s[0] == '-') {
    if (auto i = parse_whole<std::int64_t>(s, &overflow)) return *i;
    return std::nullopt;
  }
  const auto u = parse_whole<std::uint64_t>(s, &overflow);
  if (!u) return std::nullopt;
  if (std::in_range<std::int64_t>(*u)) return std::int64_t(*u);
  return *u;
}

}  // namespace

OptionValue BuildOption::parse(std::string_view s) const {
  std::optional<OptionValue> v;
  std::string want = requirement();
  bool overflow = false;
  switch (kind) {
    case OptionKind::integer:
      v = parse_integer(s, overflow);
      if (overflow && !std::isfinite(range.max))
        want = fmt::format("must be at most {}", std::numeric_limits<std::uint64_t>::max());
      else if (!overflow)
        want = kind_requirement();
      break;
    case OptionKind::number:
      if (auto d = parse_whole<double>(s)) v = *d;
      want = kind_requirement();
      break;
    case OptionKind::flag:
      if (s == "true" || s == "false") v = s == "true";
      break;
    case OptionKind::choice:
      if (std::find(choices.begin(), choices.end(), s) != choices.end()) v = std::string(s);
      break;
  }
  if (!v) throw error(s, want);
  return *v;
}

bool BuildOption::in_range(double v) const {
  if (!values.empty())
    return std::find(values.begin(), values.end(), v) != values.end() && within(range, v);
  return std::isfinite(v) && ((!range.zero_means.empty() && v == 0) || within(range, v));
}

std::string BuildOption::kind_requirement() const {
  if (kind == OptionKind::integer) return "must be an integer";
  if (kind == OptionKind::number) return "must be a number";
  return requirement();
}

std::string BuildOption::requirement() const {
  if (kind == OptionKind::flag) return "must be true or false";
  if (kind == OptionKind::choice) return fmt::format("must be one of {}", fmt::join(choices, ", "));
  if (!values.empty()) return fmt::format("must be one of {}", fmt::join(values, ", "));
  const std::string in = bounds_text(range);
  if (range.zero_means.empty()) return "must be " + in;
  if (!within(range, 0)) return fmt::format("must be 0 ({}) or {}", range.zero_means, in);
  return fmt::format("must be {} (0: {})", in, range.zero_means);
}

std::string BuildOption::requirement_for(double v) const {
  const std::string r = requirement();
  if (!numeric() || std::isfinite(v)) return r;
  return "must be finite and " + r.substr(std::string_view("must be ").size());
}

std::string BuildOption::value_name() const {
  switch (kind) {
    case OptionKind::integer:
      return "INT";
    case OptionKind::number:
      return "FLOAT";
    case OptionKind::choice:
      return fmt::format("{}", fmt::join(choices, "|"));
    case OptionKind::flag:
      break;
  }
  return "";
}

const std::vector<BuildOption>& build_options() {
  static const std::vector<BuildOption> table = rows();
  return table;
}

const BuildOption* find_build_option(std::string_view key) {
  for (const BuildOption& row : build_options())
    if (row.key == key) return &row;
  return nullptr;
}

void set_assignment(BuildOptions& o, std::string_view assignment) {
  const std::size_t eq = assignment.find('=');
  const std::string_view key = assignment.substr(0, eq);
  const BuildOption* row = find_build_option(key);
  if (!row)
    throw InputError(fmt::format("unknown key '{}'; valid keys: {}", key, build_option_keys()));
  if (eq == std::string_view::npos)
    throw InputError(fmt::format("key '{}' has no value (KEY=VALUE)", key));
  row->set_text(o, assignment.substr(eq + 1));
}

std::string describe(std::string_view builder, const BuildOptions& options) {
  const BuildOptions o = resolved(options);
  std::string s(builder);
  for (const BuildOption& row : build_options())
    if (row.used_by(builder) && (!row.matters || row.matters(builder, o)))
      s += fmt::format(" {}={}", row.key, row.text(o));
  return s;
}

std::string build_option_keys() {
  std::string s;
  for (const BuildOption& row : build_options())
    s += (s.empty() ? "" : ", ") + std::string(row.key);
  return s;
}

namespace {

// What makes a `matters` predicate true, for the message about an option that has no effect.
std::string_view condition(const BuildOption& row, std::string_view builder,
                           const BuildOptions& o) {
  if ((row.matters == epo_cost || row.matters == presplitting || row.matters == object_epo) &&
      !epo_cost(builder, o))
    return "--lookahead-cost epo";
  if (row.matters == object_epo) return "object splits (it is for trees without --spatial-splits)";
  if (row.matters == spatial) return "spatial splits (--spatial-splits, or the sbvh builder)";
  if (row.matters == presplitting) return "a pre-split budget (--presplit-budget > 0)";
  if (row.matters == scoring_epo) return "EPO in the optimised objective (--opt-alpha > 0)";
  if (row.matters == wide) return "a wide tree (--width 4 or 8)";
  return "other options";
}

}  // namespace

std::string unused_reason(const BuildOption& row, std::string_view builder, const BuildOptions& o) {
  if (row.config == ConfigTable::costs || row.builders.empty()) return "";
  // --width 2 asks for the binary tree, which every builder makes.
  if (row.matters == wide && !row.values.empty()) return "";
  if (!row.used_by(builder))
    return fmt::format("the {} builder does not use it (used by: {})", builder,
                       row.builders_text());
  if (row.matters && !row.matters(builder, o))
    return fmt::format("it has no effect on the {} tree without {}", builder,
                       condition(row, builder, o));
  return "";
}

std::vector<std::string> option_conflicts(std::string_view builder, const BuildOptions& o) {
  // Pre-split pieces count against the cap before any spatial split is tried (docs/builder.md),
  // so a cap at or below 1 + budget leaves the spatial splits no reference to add.
  std::vector<std::string> v;
  if (split_builder_name(builder).base == "epo" && o.spatial_splits && o.presplit_budget > 0 &&
      o.max_refs > 0 && o.max_refs <= 1 + o.presplit_budget)
    v.push_back(fmt::format(
        "--max-refs {} leaves no room for spatial splits: the --presplit-budget {} pieces "
        "already make up to {} references per triangle (raise --max-refs above {}, or 0 for no "
        "cap)",
        o.max_refs, o.presplit_budget, 1 + o.presplit_budget, 1 + o.presplit_budget));
  return v;
}

BuildOptions resolved(BuildOptions o) {
  o.epo_depth_weight = uses_depth_weight(o);
  o.epo_min_refs = resolved_epo_min_refs(o);
  return o;
}

}  // namespace epobvh
