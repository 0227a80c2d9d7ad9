#include "epobvh/experiments/config.h"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "epobvh/builder/build.h"
#include "epobvh/builder/option_table.h"
#include "epobvh/core/builtin_scenes.h"
#include "epobvh/core/error.h"
#include "epobvh/experiments/measure.h"
#include "epobvh/metrics/camera.h"
#include "epobvh/metrics/rays.h"

namespace epobvh {

namespace {

// The table's options that a TOML table of the config sets: [[builder]] grids or [costs].
std::vector<const BuildOption*> options_of(ConfigTable table) {
  std::vector<const BuildOption*> v;
  for (const BuildOption& row : build_options())
    if (row.config == table) v.push_back(&row);
  return v;
}

// Reads one table of the config and turns every problem into "FILE:LINE: key 'K': ...".
class Reader {
 public:
  Reader(std::string file, const toml::table& table, std::string where)
      : file_(std::move(file)), table_(table), where_(std::move(where)) {}

  // "FILE:LINE: [[kind]] #N, key 'K'": where a message about the key points.
  std::string at(const toml::node* node, std::string_view key) const {
    const auto& src = node ? node->source() : table_.source();
    return fmt::format("{}:{}: {}key '{}'", file_, src.begin.line,
                       where_.empty() ? "" : where_ + ", ", key);
  }

  [[noreturn]] void fail(const toml::node* node, std::string_view key,
                         std::string_view what) const {
    throw InputError(fmt::format("{}: {}", at(node, key), what));
  }

  const toml::node* get(std::string_view key) const { return table_.get(key); }

  std::string string(std::string_view key, std::string fallback, bool required = false) const {
    const toml::node* n = get(key);
    if (!n) {
      if (required) fail(nullptr, key, "missing");
      return fallback;
    }
    if (!n->is_string()) fail(n, key, "must be a string");
    return std::string(n->as_string()->get());
  }

  double number(const toml::node* n, std::string_view key, bool integer) const {
    if (n->is_integer()) return double(n->as_integer()->get());
    if (n->is_floating_point() && !integer) return n->as_floating_point()->get();
    fail(n, key, integer ? "must be an integer" : "must be a number");
  }

  // A TOML value of the option's kind, checked to fit its field (a seed is never negative).
  OptionValue value(const toml::node* n, const BuildOption& row) const {
    OptionValue v;
    if (row.kind == OptionKind::integer && n->is_integer())
      v = std::int64_t(n->as_integer()->get());
    else if (row.kind == OptionKind::number && (n->is_integer() || n->is_floating_point()))
      v = number(n, row.key, false);
    else if (row.kind == OptionKind::flag && n->is_boolean())
      v = n->as_boolean()->get();
    else if (row.kind == OptionKind::choice && n->is_string())
      v = std::string(n->as_string()->get());
    else
      fail(n, row.key, row.kind_requirement());
    try {
      BuildOptions scratch;
      row.set(scratch, v);
    } catch (const InputError& e) {
      fail(n, row.key, e.what());
    }
    return v;
  }

  double number(std::string_view key, double fallback, bool integer) const {
    const toml::node* n = get(key);
    return n ? number(n, key, integer) : fallback;
  }

  bool boolean(std::string_view key, bool fallback) const {
    const toml::node* n = get(key);
    if (!n) return fallback;
    if (!n->is_boolean()) fail(n, key, "must be true or false");
    return n->as_boolean()->get();
  }

  // A scalar or an array of scalars: the values of one grid axis.
  std::vector<OptionValue> axis(const BuildOption& row) const {
    const toml::node* n = get(row.key);
    if (!n->is_array()) return {value(n, row)};
    std::vector<OptionValue> v;
    for (const toml::node& e : *n->as_array()) v.push_back(value(&e, row));
    if (v.empty()) fail(n, row.key, "an empty list gives no trees");
    return v;
  }

  // check(), with its message (which names the CLI flag) pointed at the key that set the option.
  void check_at_key(const BuildOptions& o, std::string_view what) const {
    try {
      check(o);
    } catch (const InputError& e) {
      const std::string msg = e.what();
      std::string_view key = "name";
      for (const BuildOption& row : build_options())
        if (msg.find(row.flag() + " ") != std::string::npos && get(row.key)) key = row.key;
      fail(get(key), key, what.empty() ? msg : fmt::format("{}: {}", what, msg));
    }
  }

  void only(const std::set<std::string_view>& allowed) const {
    for (const auto& [k, v] : table_) {
      if (allowed.count(k.str())) continue;
      std::string list;
      for (std::string_view a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
      fail(&v, k.str(), fmt::format("unknown; valid keys here: {}", list));
    }
  }

 private:
  std::string file_;
  const toml::table& table_;
  std::string where_;
};

// The array of tables `key` ([[scene]], [[rays]], [[builder]]), each with its source line.
std::vector<const toml::table*> tables(const Reader& top, std::string_view key, bool required) {
  const toml::node* n = top.get(key);
  if (!n) {
    if (required) top.fail(nullptr, key, fmt::format("missing: add at least one [[{}]]", key));
    return {};
  }
  const toml::array* a = n->as_array();
  if (!a || !a->is_array_of_tables())
    top.fail(n, key, fmt::format("must be an array of tables, written [[{}]]", key));
  std::vector<const toml::table*> out;
  for (const toml::node& e : *a) out.push_back(e.as_table());
  return out;
}

const toml::table* subtable(const Reader& top, std::string_view key) {
  const toml::node* n = top.get(key);
  if (n && !n->is_table()) top.fail(n, key, fmt::format("must be a table, written [{}]", key));
  return n ? n->as_table() : nullptr;
}

std::string where(std::string_view kind, std::size_t i) {
  return fmt::format("[[{}]] #{}", kind, i + 1);
}

std::string scene_label(const std::string& spec) {
  constexpr std::string_view builtin = "builtin:";
  if (spec.rfind(builtin, 0) == 0)
    return spec.substr(builtin.size(), spec.find('?') - builtin.size());
  std::string stem = std::filesystem::path(spec).filename().string();
  return stem.substr(0, stem.find('.'));
}

// The scene's camera as parse_camera() text, by the precedence of docs/experiments.md: `camera`
// (or "outside"), `camera_file` (relative to the config), the scene file's sidecar, the outside
// view (""). A file's entries are copied into the text, so that the cells' keys change with them.
void read_scene_camera(const Reader& r, const std::string& file, SceneEntry& s) {
  const std::string text = r.string("camera", "");
  const std::string camera_file = r.string("camera_file", "");
  if (!text.empty() && !camera_file.empty())
    r.fail(r.get("camera_file"), "camera_file", "give camera or camera_file, not both");
  if (text == kOutsideCamera) return;
  if (!text.empty()) {
    try {
      parse_camera(text, "camera", Camera{});
    } catch (const InputError& e) {
      r.fail(r.get("camera"), "camera", e.what());
    }
    s.camera = text;
    return;
  }
  std::string path = camera_sidecar_path(s.path);
  std::error_code ec;
  if (!camera_file.empty()) {
    const std::filesystem::path p(camera_file);
    path = p.is_absolute() ? camera_file : (std::filesystem::path(file).parent_path() / p).string();
    if (!std::filesystem::is_regular_file(path, ec))
      r.fail(r.get("camera_file"), "camera_file", fmt::format("{}: no such file", path));
  } else if (path.empty() || !std::filesystem::is_regular_file(path, ec)) {
    return;
  }
  s.camera = read_camera_entries(path, Camera{});
  s.camera_file = path;
}

SceneEntry read_scene(const std::string& file, const toml::table& t, std::size_t i) {
  Reader r(file, t, where("scene", i));
  r.only({"name", "spec", "keep_degenerate", "camera", "camera_file"});
  SceneEntry s;
  s.spec = r.string("spec", "", true);
  s.name = r.string("name", scene_label(s.spec));
  s.load.keep_degenerate = r.boolean("keep_degenerate", false);
  s.origin = r.at(r.get("spec"), "spec");
  s.path = s.spec;
  if (s.spec.rfind("builtin:", 0) == 0) {
    try {
      parse_builtin_spec(s.spec);
    } catch (const InputError& e) {
      r.fail(r.get("spec"), "spec", e.what());
    }
  } else {
    const std::filesystem::path p(s.spec);
    s.path = p.is_absolute() ? s.spec : (std::filesystem::path(file).parent_path() / p).string();
  }
  read_scene_camera(r, file, s);
  return s;
}

RaySetEntry read_rays(const std::string& file, const toml::table& t, std::size_t i) {
  Reader r(file, t, where("rays", i));
  r.only({"type", "count", "width", "height", "seed"});
  RaySetEntry e;
  e.type = r.string("type", "", true);
  const auto& types = ray_set_types();
  if (std::find(types.begin(), types.end(), e.type) == types.end())
    r.fail(r.get("type"), "type",
           fmt::format("unknown ray type '{}'; valid: {}", e.type, fmt::join(types, ", ")));
  if (e.type == "primary") {
    for (const char* key : {"width", "height"}) {
      const double v = r.number(key, 0, true);
      if (v < 1 || v > kMaxImageSide)
        r.fail(r.get(key), key, fmt::format("primary rays need it, in [1, {}]", kMaxImageSide));
      (key[0] == 'w' ? e.width : e.height) = std::uint32_t(v);
    }
    if (r.get("count")) r.fail(r.get("count"), "count", "primary rays take width and height");
    e.count = std::uint64_t(e.width) * e.height;
  } else {
    for (const char* key : {"width", "height"})
      if (r.get(key)) r.fail(r.get(key), key, "only primary rays have an image size");
    const double count = r.number("count", 0, true);
    if (count < 1 || count > double(kMaxRays))
      r.fail(r.get("count"), "count", fmt::format("must be in [1, {}]", kMaxRays));
    e.count = std::uint64_t(count);
  }
  // The option table's rule, as for --seed: an integer in [0, 2^64 - 1], never through a double,
  // which would round seeds above 2^53.
  if (const toml::node* n = r.get("seed")) {
    const BuildOption& seed = *find_build_option("seed");
    BuildOptions scratch;
    seed.set(scratch, r.value(n, seed));
    e.seed = scratch.seed;
  }
  return e;
}

// The table's options that a [[builder]] table writes, in the order it writes them.
std::vector<const BuildOption*> written_options(const Reader& r) {
  std::vector<const BuildOption*> rows;
  for (const BuildOption* row : options_of(ConfigTable::builder))
    if (r.get(row->key)) rows.push_back(row);
  auto position = [&](const BuildOption* row) {
    const auto& b = r.get(row->key)->source().begin;
    return std::make_pair(b.line, b.column);
  };
  std::stable_sort(rows.begin(), rows.end(), [&](const BuildOption* a, const BuildOption* b) {
    return position(a) < position(b);
  });
  return rows;
}

void check_builder_name(const Reader& r, const std::string& name) {
  std::vector<std::string> names;
  for (const BuilderInfo& b : builders()) names.push_back(b.name);
  const std::vector<std::string>& valid = builder_names();
  if (std::find(valid.begin(), valid.end(), name) == valid.end())
    r.fail(r.get("name"), "name",
           fmt::format("unknown builder '{}'; valid: {}, each optionally with {}", name,
                       fmt::join(names, ", "), kOptSuffix));
}

// An option that changes no tree of the grid would only multiply identical trees: an error.
// One that changes some (spatial_price where spatial_splits is a list) is kept; the trees it
// does not change are dropped as duplicates later.
void refuse_unused(const Reader& r, const std::vector<const BuildOption*>& written,
                   const std::vector<TreeSpec>& grid) {
  for (const BuildOption* row : written) {
    std::string why;
    for (const TreeSpec& s : grid) {
      why = unused_reason(*row, s.builder, s.options);
      if (why.empty()) break;
    }
    if (!why.empty()) r.fail(r.get(row->key), row->key, why);
  }
}

// Expands one [[builder]] table into its grid, checking every point's options.
void read_builder(const std::string& file, const toml::table& t, std::size_t i,
                  const CostConstants& cost, std::vector<TreeSpec>& trees,
                  std::vector<std::string>& warnings) {
  Reader r(file, t, where("builder", i));
  std::set<std::string_view> allowed = {"name"};
  for (const BuildOption* row : options_of(ConfigTable::builder)) allowed.insert(row->key);
  r.only(allowed);
  const std::string name = r.string("name", "", true);
  check_builder_name(r, name);

  std::vector<TreeSpec> grid(1);
  grid[0].builder = name;
  grid[0].options.cost = cost;
  const std::vector<const BuildOption*> written = written_options(r);
  for (const BuildOption* row : options_of(ConfigTable::builder)) {
    if (!r.get(row->key)) continue;
    std::vector<TreeSpec> next;
    for (const TreeSpec& base : grid)
      for (const OptionValue& v : r.axis(*row)) {
        TreeSpec s = base;
        row->set(s.options, v);
        next.push_back(std::move(s));
      }
    grid = std::move(next);
  }
  refuse_unused(r, written, grid);
  for (TreeSpec& s : grid) {
    s.label = name;
    for (const BuildOption* row : written)
      s.label += fmt::format(" {}={}", row->key, row->text(s.options));
    r.check_at_key(s.options, fmt::format("tree '{}'", s.label));
    for (const std::string& w : option_conflicts(name, s.options))
      warnings.push_back(fmt::format("{}: tree '{}': {}", r.at(r.get("name"), "name"), s.label, w));
    trees.push_back(std::move(s));
  }
}

CostConstants read_costs(const std::string& file, const toml::table& t) {
  Reader r(file, t, "[costs]");
  std::set<std::string_view> allowed;
  for (const BuildOption* row : options_of(ConfigTable::costs)) allowed.insert(row->key);
  r.only(allowed);
  BuildOptions o;
  for (const BuildOption* row : options_of(ConfigTable::costs))
    if (const toml::node* n = r.get(row->key)) row->set(o, r.value(n, *row));
  r.check_at_key(o, "");
  return o.cost;
}

HeatmapConfig read_heatmap(const std::string& file, const toml::table& t,
                           const std::vector<TreeSpec>& trees) {
  Reader r(file, t, "[heatmap]");
  r.only({"trees", "width", "height"});
  HeatmapConfig h;
  h.width = int(r.number("width", 256, true));
  h.height = int(r.number("height", 192, true));
  if (h.width < 8 || h.width > 4096) r.fail(r.get("width"), "width", "must be in [8, 4096]");
  if (h.height < 8 || h.height > 4096) r.fail(r.get("height"), "height", "must be in [8, 4096]");
  const toml::node* n = r.get("trees");
  if (!n) r.fail(nullptr, "trees", "missing: list the labels of the trees to render");
  if (!n->is_array()) r.fail(n, "trees", "must be a list of tree labels");
  for (const toml::node& e : *n->as_array()) {
    if (!e.is_string()) r.fail(&e, "trees", "must be a list of tree labels");
    const std::string label(e.as_string()->get());
    const auto found = std::find_if(trees.begin(), trees.end(),
                                    [&](const TreeSpec& s) { return same_label(s.label, label); });
    if (found == trees.end())
      r.fail(&e, "trees",
             fmt::format("no tree labelled '{}' (labels are the builder name and the grid "
                         "parameters of its [[builder]] table, e.g. 'sah max_leaf=4')",
                         label));
    h.trees.push_back(found->label);
  }
  return h;
}

int read_timing(const std::string& file, const toml::table& t) {
  Reader r(file, t, "[timing]");
  r.only({"repeats"});
  const double repeats = r.number("repeats", 3, true);
  if (repeats < 0 || repeats > 100)
    r.fail(r.get("repeats"), "repeats", "must be in [0, 100] (0: no timing)");
  return int(repeats);
}

}  // namespace

std::string TreeSpec::canonical() const {
  // Resolved: an `auto` and the value it stands for give one tree, and so one cell.
  const BuildOptions o = resolved(options);
  std::string s = "builder=" + builder;
  // A row that does not matter here is left out even where it is not refused: width 2, the
  // binary tree every cell had before there were wide ones, keeps their keys.
  for (const BuildOption* row : recorded_options())
    if (unused_reason(*row, builder, o).empty() && (!row->matters || row->matters(builder, o)))
      s += fmt::format(";{}={}", row->key, row->text(o));
  return s;
}

bool same_label(std::string_view a, std::string_view b) {
  auto words = [](std::string_view l) {
    std::vector<std::string> w;
    std::istringstream in{std::string(l)};
    for (std::string x; in >> x;) w.push_back(x);
    if (!w.empty()) std::sort(w.begin() + 1, w.end());
    return w;
  };
  return words(a) == words(b);
}

void check_scene_files(const ExperimentConfig& config) {
  namespace fs = std::filesystem;
  for (const SceneEntry& s : config.scenes) {
    if (s.path.rfind("builtin:", 0) == 0) continue;
    std::error_code ec;
    if (!fs::exists(s.path, ec))
      throw InputError(fmt::format("{}: {}: no such file", s.origin, s.path));
    if (!fs::is_regular_file(s.path, ec))
      throw InputError(fmt::format("{}: {}: not a regular file", s.origin, s.path));
  }
}

const std::vector<std::string>& grid_parameters() {
  static const std::vector<std::string> keys = [] {
    std::vector<std::string> k;
    for (const BuildOption* row : options_of(ConfigTable::builder)) k.emplace_back(row->key);
    return k;
  }();
  return keys;
}

const std::vector<const BuildOption*>& recorded_options() {
  static const std::vector<const BuildOption*> rows = [] {
    std::vector<const BuildOption*> v;
    for (const BuildOption& row : build_options())
      if (row.config != ConfigTable::none) v.push_back(&row);
    return v;
  }();
  return rows;
}

ExperimentConfig parse_config_text(std::string_view text, const std::string& file) {
  toml::table root;
  try {
    root = toml::parse(text, file);
  } catch (const toml::parse_error& e) {
    throw InputError(fmt::format("{}:{}:{}: {}", file, e.source().begin.line,
                                 e.source().begin.column, e.description()));
  }
  const Reader top(file, root, "");
  top.only({"experiment", "costs", "scene", "rays", "builder", "heatmap", "timing"});

  ExperimentConfig c;
  c.file = file;
  c.name = std::filesystem::path(file).stem().string();
  if (const toml::table* t = subtable(top, "experiment")) {
    Reader r(file, *t, "[experiment]");
    r.only({"name", "description"});
    c.name = r.string("name", c.name);
    c.description = r.string("description", "");
  }
  if (const toml::table* t = subtable(top, "costs")) c.cost = read_costs(file, *t);

  std::set<std::string> scene_names;
  const auto scenes = tables(top, "scene", true);
  for (std::size_t i = 0; i < scenes.size(); ++i) {
    c.scenes.push_back(read_scene(file, *scenes[i], i));
    if (!scene_names.insert(c.scenes.back().name).second)
      Reader(file, *scenes[i], where("scene", i))
          .fail(scenes[i]->get("name"), "name",
                fmt::format("duplicate scene name '{}'", c.scenes.back().name));
  }

  // Results are keyed by ray type and seed; primary rays go through the pixel centres, so a seed
  // would not make a second primary set differ.
  std::set<std::pair<std::string, std::uint64_t>> ray_keys;
  const auto rays = tables(top, "rays", true);
  for (std::size_t i = 0; i < rays.size(); ++i) {
    c.rays.push_back(read_rays(file, *rays[i], i));
    const RaySetEntry& e = c.rays.back();
    if (!ray_keys.insert({e.type, e.type == "primary" ? 0 : e.seed}).second)
      Reader(file, *rays[i], where("rays", i))
          .fail(rays[i]->get("type"), "type",
                e.type == "primary"
                    ? std::string("a second primary ray set: primary rays have no seed to vary")
                    : fmt::format("a second ray set of type '{}' with seed {}: results are "
                                  "keyed by ray type and seed",
                                  e.type, e.seed));
  }

  std::vector<TreeSpec> all;
  const auto builders_ = tables(top, "builder", true);
  for (std::size_t i = 0; i < builders_.size(); ++i)
    read_builder(file, *builders_[i], i, c.cost, all, c.warnings);
  std::map<std::string, std::string> seen;  // canonical form -> the label kept
  for (TreeSpec& s : all) {
    const auto [it, fresh] = seen.try_emplace(s.canonical(), s.label);
    if (fresh)
      c.trees.push_back(std::move(s));
    else if (it->second != s.label)
      c.warnings.push_back(
          fmt::format("{}: tree '{}' is the tree '{}' (the options that differ "
                      "do not change it): measured once, as '{}'",
                      file, s.label, it->second, it->second));
  }

  if (const toml::table* t = subtable(top, "heatmap")) c.heatmap = read_heatmap(file, *t, c.trees);
  if (const toml::table* t = subtable(top, "timing")) c.timing_repeats = read_timing(file, *t);
  return c;
}

ExperimentConfig parse_config(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(fmt::format("{}: cannot open the experiment config", path));
  std::ostringstream text;
  text << in.rdbuf();
  return parse_config_text(text.str(), path);
}

}  // namespace epobvh
