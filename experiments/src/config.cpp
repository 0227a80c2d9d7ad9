#include "epobvh/experiments/config.h"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>

#include "epobvh/builder/build.h"
#include "epobvh/core/error.h"
#include "epobvh/experiments/measure.h"
#include "epobvh/metrics/camera.h"

namespace epobvh {

namespace {

// A grid parameter: its key, what values it takes, and where it goes in BuildOptions. Adding a
// builder option to the grids is one line here (and one in TreeSpec::canonical()).
enum class Kind { integer, number, boolean };

struct Param {
  std::string_view key;
  std::string_view flag;  // the CLI flag, which check() names in its messages
  Kind kind;
  std::function<void(BuildOptions&, double)> set;  // booleans arrive as 0 or 1
};

const std::vector<Param>& params() {
  static const std::vector<Param> p = {
      {"max_leaf", "--max-leaf", Kind::integer,
       [](BuildOptions& o, double v) { o.max_leaf = int(v); }},
      {"min_leaf", "--min-leaf", Kind::integer,
       [](BuildOptions& o, double v) { o.min_leaf = int(v); }},
      {"bins", "--bins", Kind::integer, [](BuildOptions& o, double v) { o.bins = int(v); }},
      {"alpha", "--alpha", Kind::number, [](BuildOptions& o, double v) { o.alpha = v; }},
      {"spatial_splits", "--spatial-splits", Kind::boolean,
       [](BuildOptions& o, double v) { o.spatial_splits = v != 0; }},
      {"spatial_price", "--spatial-price", Kind::number,
       [](BuildOptions& o, double v) { o.spatial_price = v; }},
      {"spatial_overlap", "--spatial-overlap", Kind::number,
       [](BuildOptions& o, double v) { o.spatial_overlap_threshold = v; }},
      {"presplit_budget", "--presplit", Kind::number,
       [](BuildOptions& o, double v) { o.presplit_budget = v; }},
      {"max_refs", "--max-refs", Kind::number, [](BuildOptions& o, double v) { o.max_refs = v; }},
      {"spatial_unsplit", "--no-unsplit", Kind::boolean,
       [](BuildOptions& o, double v) { o.spatial_unsplit = v != 0; }},
      {"epo_depth_weight", "--epo-weight", Kind::boolean,
       [](BuildOptions& o, double v) { o.epo_depth_weight = v != 0; }},
      {"seed", "--seed", Kind::integer,
       [](BuildOptions& o, double v) { o.seed = std::uint64_t(v); }},
  };
  return p;
}

// Reads one table of the config and turns every problem into "FILE:LINE: key 'K': ...".
class Reader {
 public:
  Reader(std::string file, const toml::table& table, std::string where)
      : file_(std::move(file)), table_(table), where_(std::move(where)) {}

  [[noreturn]] void fail(const toml::node* node, std::string_view key,
                         std::string_view what) const {
    const auto& src = node ? node->source() : table_.source();
    throw InputError(fmt::format("{}:{}: {}key '{}': {}", file_, src.begin.line,
                                 where_.empty() ? "" : where_ + ", ", key, what));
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

  double value(const toml::node* n, std::string_view key, Kind kind) const {
    if (kind == Kind::number) return number(n, key, false);
    if (kind == Kind::integer) {
      const double v = number(n, key, true);
      if (v < 0) fail(n, key, "must be >= 0");
      return v;
    }
    if (!n->is_boolean()) fail(n, key, "must be true or false");
    return n->as_boolean()->get() ? 1 : 0;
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
  std::vector<double> axis(std::string_view key, Kind kind) const {
    const toml::node* n = get(key);
    if (!n->is_array()) return {value(n, key, kind)};
    std::vector<double> v;
    for (const toml::node& e : *n->as_array()) v.push_back(value(&e, key, kind));
    if (v.empty()) fail(n, key, "an empty list gives no trees");
    return v;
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

SceneEntry read_scene(const std::string& file, const toml::table& t, std::size_t i) {
  Reader r(file, t, where("scene", i));
  r.only({"name", "spec", "keep_degenerate", "camera"});
  SceneEntry s;
  s.spec = r.string("spec", "", true);
  s.name = r.string("name", scene_label(s.spec));
  s.load.keep_degenerate = r.boolean("keep_degenerate", false);
  s.camera = r.string("camera", "");
  if (!s.camera.empty()) {
    try {
      parse_camera(s.camera, "camera", Camera{});
    } catch (const InputError& e) {
      r.fail(r.get("camera"), "camera", e.what());
    }
  }
  s.path = s.spec;
  if (s.spec.rfind("builtin:", 0) != 0) {
    const std::filesystem::path p(s.spec);
    s.path = p.is_absolute() ? s.spec : (std::filesystem::path(file).parent_path() / p).string();
  }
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
      if (v < 1 || v > 16384) r.fail(r.get(key), key, "primary rays need it, in [1, 16384]");
      (key[0] == 'w' ? e.width : e.height) = std::uint32_t(v);
    }
    if (r.get("count")) r.fail(r.get("count"), "count", "primary rays take width and height");
    e.count = std::uint64_t(e.width) * e.height;
  } else {
    for (const char* key : {"width", "height"})
      if (r.get(key)) r.fail(r.get(key), key, "only primary rays have an image size");
    const double count = r.number("count", 0, true);
    if (count < 1) r.fail(r.get("count"), "count", "missing or < 1");
    e.count = std::uint64_t(count);
  }
  const double seed = r.number("seed", 1, true);
  if (seed < 0) r.fail(r.get("seed"), "seed", "must be >= 0");
  e.seed = std::uint64_t(seed);
  return e;
}

// Expands one [[builder]] table into its grid, checking every point's options.
void read_builder(const std::string& file, const toml::table& t, std::size_t i,
                  const CostConstants& cost, std::vector<TreeSpec>& trees) {
  Reader r(file, t, where("builder", i));
  std::set<std::string_view> allowed = {"name"};
  for (const Param& p : params()) allowed.insert(p.key);
  r.only(allowed);
  const std::string name = r.string("name", "", true);
  bool known = false;
  std::vector<std::string> names;
  for (const BuilderInfo& b : builders()) {
    names.push_back(b.name);
    known = known || b.name == name;
  }
  if (!known)
    r.fail(r.get("name"), "name",
           fmt::format("unknown builder '{}'; valid: {}", name, fmt::join(names, ", ")));

  std::vector<TreeSpec> grid(1);
  grid[0].builder = name;
  grid[0].options.cost = cost;
  grid[0].label = name;
  for (const Param& p : params()) {
    if (!r.get(p.key)) continue;
    std::vector<TreeSpec> next;
    for (const TreeSpec& base : grid) {
      for (double v : r.axis(p.key, p.kind)) {
        TreeSpec s = base;
        p.set(s.options, v);
        if (p.kind == Kind::boolean)
          s.label += fmt::format(" {}={}", p.key, v != 0);
        else
          s.label += fmt::format(" {}={}", p.key, v);
        next.push_back(std::move(s));
      }
    }
    grid = std::move(next);
  }
  for (TreeSpec& s : grid) {
    try {
      check(s.options);
    } catch (const InputError& e) {
      // check() names the CLI flag (--max-leaf); point at the config key that set it.
      const std::string msg = e.what();
      std::string key = "name";
      for (const Param& p : params())
        if (msg.find(std::string(p.flag) + " ") != std::string::npos && r.get(p.key)) key = p.key;
      r.fail(r.get(key), key, fmt::format("tree '{}': {}", s.label, msg));
    }
    trees.push_back(std::move(s));
  }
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
    const bool found = std::any_of(trees.begin(), trees.end(),
                                   [&](const TreeSpec& s) { return s.label == label; });
    if (!found)
      r.fail(&e, "trees",
             fmt::format("no tree labelled '{}' (labels are the builder name and the grid "
                         "parameters of its [[builder]] table, e.g. 'sah max_leaf=4')",
                         label));
    h.trees.push_back(label);
  }
  return h;
}

}  // namespace

std::string TreeSpec::canonical() const {
  const BuildOptions& o = options;
  return fmt::format(
      "builder={};max_leaf={};min_leaf={};bins={};alpha={};spatial_splits={};spatial_price={};"
      "spatial_overlap={};max_refs={};spatial_unsplit={};presplit_budget={};epo_depth_weight={};"
      "seed={};c_t={};c_i={}",
      builder, o.max_leaf, o.min_leaf, o.bins, o.alpha, o.spatial_splits, o.spatial_price,
      o.spatial_overlap_threshold, o.max_refs, o.spatial_unsplit, o.presplit_budget,
      uses_depth_weight(o), o.seed, o.cost.c_t, o.cost.c_i);
}

const std::vector<std::string>& grid_parameters() {
  static const std::vector<std::string> keys = [] {
    std::vector<std::string> k;
    for (const Param& p : params()) k.emplace_back(p.key);
    return k;
  }();
  return keys;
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
  top.only({"experiment", "costs", "scene", "rays", "builder", "heatmap"});

  ExperimentConfig c;
  c.file = file;
  c.name = std::filesystem::path(file).stem().string();
  if (const toml::table* t = subtable(top, "experiment")) {
    Reader r(file, *t, "[experiment]");
    r.only({"name", "description"});
    c.name = r.string("name", c.name);
    c.description = r.string("description", "");
  }
  if (const toml::table* t = subtable(top, "costs")) {
    Reader r(file, *t, "[costs]");
    r.only({"c_t", "c_i"});
    c.cost.c_t = r.number("c_t", c.cost.c_t, false);
    c.cost.c_i = r.number("c_i", c.cost.c_i, false);
    if (!(c.cost.c_t > 0)) r.fail(r.get("c_t"), "c_t", "must be > 0");
    if (!(c.cost.c_i > 0)) r.fail(r.get("c_i"), "c_i", "must be > 0");
  }

  std::set<std::string> scene_names;
  const auto scenes = tables(top, "scene", true);
  for (std::size_t i = 0; i < scenes.size(); ++i) {
    c.scenes.push_back(read_scene(file, *scenes[i], i));
    if (!scene_names.insert(c.scenes.back().name).second)
      Reader(file, *scenes[i], where("scene", i))
          .fail(scenes[i]->get("name"), "name",
                fmt::format("duplicate scene name '{}'", c.scenes.back().name));
  }

  std::set<std::string> ray_types;
  const auto rays = tables(top, "rays", true);
  for (std::size_t i = 0; i < rays.size(); ++i) {
    c.rays.push_back(read_rays(file, *rays[i], i));
    if (!ray_types.insert(c.rays.back().type).second)
      Reader(file, *rays[i], where("rays", i))
          .fail(rays[i]->get("type"), "type",
                fmt::format("a second ray set of type '{}': results are keyed by ray type",
                            c.rays.back().type));
  }

  std::vector<TreeSpec> all;
  const auto builders_ = tables(top, "builder", true);
  for (std::size_t i = 0; i < builders_.size(); ++i)
    read_builder(file, *builders_[i], i, c.cost, all);
  std::set<std::string> seen;
  for (TreeSpec& s : all)
    if (seen.insert(s.canonical()).second) c.trees.push_back(std::move(s));

  if (const toml::table* t = subtable(top, "heatmap")) c.heatmap = read_heatmap(file, *t, c.trees);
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
