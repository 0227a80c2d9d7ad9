#pragma once
// Every build option once. The CLI flags, check(), the JSON `options` objects, the experiment
// configs' keys, the results columns and the benchmarks' configs are made from this table, so an
// option has one spelling everywhere: its key (snake_case, the TOML and JSON key and the CSV
// column) and its flag ("--" and the key with '-' for '_'). docs/cli.md lists it.

#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "epobvh/builder/options.h"
#include "epobvh/core/error.h"

namespace epobvh {

enum class OptionKind { integer, number, flag, choice };

// Flags are bool, choices std::string, numbers double; integers std::int64_t, or std::uint64_t for
// a value above INT64_MAX, which a seed may be and a double could not hold exactly.
using OptionValue = std::variant<bool, std::int64_t, std::uint64_t, double, std::string>;

// The valid values of an integer or a number: finite, in [min, max] (or (min, max] with
// above_min). Checked by check(), not by BuildOption::set(), so that a caller can hold a value
// out of range and be told which option it is.
struct OptionRange {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool above_min = false;
  // Not empty: 0 is valid too, with this meaning ("no cap"), even where it is outside [min, max].
  std::string_view zero_means = {};
};

// Which table of an experiment config sets the option: [[builder]] (a grid axis), [costs], or
// none (threads: a run option, which changes no result).
enum class ConfigTable { builder, costs, none };

// Reads and writes one field of BuildOptions. set() returns false for a value of the wrong type or
// one the field cannot hold (a negative seed).
struct OptionAccess {
  std::function<OptionValue(const BuildOptions&)> get;
  std::function<bool(BuildOptions&, const OptionValue&)> set;
};

struct BuildOption {
  std::string_view key = {};
  OptionKind kind = OptionKind::number;
  OptionRange range = {};                      // integer and number
  std::vector<std::string_view> choices = {};  // choice
  // Not empty: an integer that takes only these values (the width: 2, 4, 8), within `range`.
  std::vector<std::int64_t> values = {};
  // The builders whose trees it changes: names, or "all"; none for threads and the seed.
  std::vector<std::string_view> builders = {};
  // Whether the option matters to this builder with these options (spatial_price only with
  // spatial splits); the tree descriptions leave out what does not. nullptr: always.
  bool (*matters)(std::string_view builder, const BuildOptions&) = nullptr;
  ConfigTable config = ConfigTable::builder;
  std::string_view help = {};
  OptionAccess access = {};

  std::string flag() const;
  bool used_by(std::string_view builder) const;
  // "all", "none", "epo", "sah, epo", or "all but median, embree-low" where most builders read it.
  std::string builders_text() const;
  bool numeric() const { return kind == OptionKind::integer || kind == OptionKind::number; }

  OptionValue get(const BuildOptions& o) const { return access.get(o); }
  // Throws InputError "option --FLAG = VALUE: must be ..." for a value of the wrong type or one the
  // field cannot hold; a value out of range is stored, for check() to report.
  void set(BuildOptions& o, const OptionValue& v) const;
  // The value as text, in the form parse() reads back: "4", "0.25", "1e-05", "true", "overlap".
  std::string text(const BuildOptions& o) const;
  // Text to a value of this option's kind; throws InputError for text that is not one (not an
  // integer, not a number, not true/false, not one of the choices).
  OptionValue parse(std::string_view text) const;
  void set_text(BuildOptions& o, std::string_view text) const { set(o, parse(text)); }

  // For a numeric option: whether `v` is in its range.
  bool in_range(double v) const;
  // "must be an integer", "must be a number", or requirement() for flags and choices.
  std::string kind_requirement() const;
  // What a valid value is, for messages and docs: "must be in [1, 32]", "must be one of a, b"
  // (of the choices or the values).
  std::string requirement() const;
  // requirement() for the value `v` that failed it: "must be finite and > 0" for NaN or inf.
  std::string requirement_for(double v) const;
  // InputError "option --FLAG = VALUE: WHY", the form of every message about an option.
  InputError error(std::string_view value, std::string_view why) const;
  // "INT", "FLOAT", "overlap|area": the value's name in the CLI's help.
  std::string value_name() const;
};

// The table, in the order of the CLI's help, docs/cli.md and the results columns.
const std::vector<BuildOption>& build_options();
// The row of `key`, or nullptr.
const BuildOption* find_build_option(std::string_view key);
// "max_leaf, min_leaf, ...": for messages about an unknown key.
std::string build_option_keys();
// Sets one "KEY=VALUE" on `o`, the form of the tree descriptions and the bench configs. Throws
// InputError for an unknown key, a missing value or a value of the wrong kind.
void set_assignment(BuildOptions& o, std::string_view assignment);

// "sah max_leaf=4 min_leaf=1 bins=32 ct=1.2 ci=1": the builder and the options that shape its
// tree (resolved), in the table's order: the tree descriptions of the CLI, the .bvh files and the
// Python module (docs/cli.md).
std::string describe(std::string_view builder, const BuildOptions& options);

std::string to_string(const OptionValue& v);
// As a double: what check() compares with the range (a string is NaN).
double to_number(const OptionValue& v);

// Why `row`, given for `builder` with options `o`, leaves the tree as it would be without it: the
// builder does not read it, or it matters only with another option (spatial_price without spatial
// splits). Empty when the option has an effect, and always for the costs (the metrics use them
// too) and for the options no builder reads (threads, seed: the command's).
std::string unused_reason(const BuildOption& row, std::string_view builder, const BuildOptions& o);

// Options that are each in effect but cancel another's effect: pre-splits that use up the spatial
// splits' reference cap. One message per conflict, naming both options; empty when none.
std::vector<std::string> option_conflicts(std::string_view builder, const BuildOptions& o);

// The options with every `auto` choice replaced by what the builder makes of it: what the JSON,
// the results and the tree descriptions report, since the tree depends on the outcome only.
BuildOptions resolved(BuildOptions o);

}  // namespace epobvh
