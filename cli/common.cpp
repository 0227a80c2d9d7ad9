#include "common.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <filesystem>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "epobvh/builder/build.h"
#include "epobvh/builder/collapse.h"
#include "epobvh/builder/option_table.h"
#include "epobvh/core/bvh_io.h"
#include "epobvh/core/error.h"

namespace epobvh::cli {

namespace {

std::string help_text(const BuildOption& row) {
  const std::string users = row.builders_text();
  if (users == "all" || users == "none") return std::string(row.help);
  return fmt::format("{}: {}", users, row.help);
}

}  // namespace

OptionValue checked_value(const BuildOption& row, const std::string& text) {
  const OptionValue v = row.parse(text);
  const double x = to_number(v);
  if (row.numeric() && !row.in_range(x)) throw row.error(text, row.requirement_for(x));
  return v;
}

namespace {

// The table's options of each command, and where the command finds the builders it gives them
// to: what refuse_unused_options() compares.
struct TreeOptionUse {
  std::vector<std::pair<const CLI::Option*, const BuildOption*>> given;
  const BuildOptions* values = nullptr;
  std::vector<std::function<std::vector<std::string>()>> builders;
};
std::map<const CLI::App*, TreeOptionUse>& option_use() {
  static std::map<const CLI::App*, TreeOptionUse> u;
  return u;
}

}  // namespace

CLI::Option* add_checked_option(CLI::App& cmd, const BuildOption& row,
                                std::function<void(const OptionValue&)> set,
                                const std::string& help) {
  return cmd
      .add_option_function<std::string>(
          row.flag(), [&row, set](const std::string& s) { set(checked_value(row, s)); }, help)
      ->type_name(row.value_name());
}

namespace {

void add_table_option(CLI::App& cmd, BuildOptions& o, const BuildOption& row) {
  CLI::Option* opt = nullptr;
  if (row.kind == OptionKind::flag)
    opt = cmd.add_flag_function(
        row.flag(), [&o, &row](std::int64_t n) { row.set(o, n > 0); }, help_text(row));
  else
    opt = add_checked_option(
              cmd, row, [&o, &row](const OptionValue& v) { row.set(o, v); }, help_text(row))
              ->default_str(row.text(BuildOptions{}));
  TreeOptionUse& use = option_use()[&cmd];
  use.given.emplace_back(opt, &row);
  use.values = &o;
}

// Why the option changes none of the trees of `names` ("" when it changes one).
std::string unused_by_all(const BuildOption& row, const std::vector<std::string>& names,
                          const BuildOptions& o) {
  if (names.empty())
    return row.config == ConfigTable::costs || row.builders.empty()
               ? ""
               : "no tree is built: a tree read with --bvh keeps the options it was built with";
  std::string first;
  for (const std::string& name : names) {
    const std::string why = unused_reason(row, name, o);
    if (why.empty()) return "";
    if (first.empty()) first = why;
  }
  if (names.size() == 1) return first;
  return fmt::format("no tree of {} depends on it: {}", fmt::join(names, ", "), first);
}

}  // namespace

void builds_with(const CLI::App& cmd, std::function<std::vector<std::string>()> names) {
  option_use()[&cmd].builders.push_back(std::move(names));
}

void refuse_unused_options(const CLI::App& cmd) {
  const auto it = option_use().find(&cmd);
  if (it == option_use().end() || it->second.builders.empty()) return;
  std::vector<std::string> names;
  for (const auto& source : it->second.builders)
    for (std::string& n : source()) names.push_back(std::move(n));
  for (const auto& [opt, row] : it->second.given) {
    if (opt->count() == 0) continue;
    const std::string why = unused_by_all(*row, names, *it->second.values);
    if (!why.empty()) throw row->error(row->text(*it->second.values), why);
  }
}

void add_build_options(CLI::App& cmd, BuildOptions& o, std::optional<double>* alpha) {
  for (const BuildOption& row : build_options()) {
    if (alpha && row.key == "alpha")
      add_checked_option(
          cmd, row, [alpha](const OptionValue& v) { *alpha = to_number(v); },
          "EPO weight of the epo builder's split cost and of the predictor (default: each its "
          "own, docs/cli.md)");
    else
      add_table_option(cmd, o, row);
  }
}

void add_build_options(CLI::App& cmd, BuildOptions& o,
                       std::initializer_list<std::string_view> keys) {
  for (std::string_view key : keys) add_table_option(cmd, o, *find_build_option(key));
}

CLI::Option* add_builder_option(CLI::App& cmd, std::string& name) {
  std::string help = "the builder:";
  for (const BuilderInfo& b : builders())
    help += fmt::format("\n  {:14} {}", b.name, b.description);
  help += fmt::format("\n  NAME{:10} that builder's tree optimised by reinsertion", kOptSuffix);
  builds_with(cmd,
              [&name] { return name.empty() ? std::vector<std::string>{} : std::vector{name}; });
  return cmd.add_option("--builder", name, help)->check(CLI::IsMember(builder_names()));
}

void add_load_options(CLI::App& cmd, LoadOptions& o) {
  cmd.add_flag("--keep-degenerate", o.keep_degenerate,
               "keep zero-area triangles (non-finite ones are always dropped)");
}

namespace {

// The options that name files, by command. Options live as long as their command, which is
// the program's lifetime.
struct Output {
  const CLI::Option* option;
  std::vector<std::string> entries;  // for a folder: what the command writes in it
};
struct Paths {
  std::vector<const CLI::Option*> inputs;
  std::vector<Output> outputs;
};
std::map<const CLI::App*, Paths>& paths() {
  static std::map<const CLI::App*, Paths> p;
  return p;
}

std::vector<std::string> values(const CLI::Option* opt) {
  return opt->count() > 0 ? opt->results() : std::vector<std::string>{};
}

}  // namespace

CLI::Option* input_path(const CLI::App& cmd, CLI::Option* opt) {
  paths()[&cmd].inputs.push_back(opt);
  return opt;
}

CLI::Option* output_path(const CLI::App& cmd, CLI::Option* opt) {
  paths()[&cmd].outputs.push_back({opt, {}});
  return opt;
}

CLI::Option* output_folder(const CLI::App& cmd, CLI::Option* opt,
                           const std::vector<std::string>& entries) {
  paths()[&cmd].outputs.push_back({opt, entries});
  return opt;
}

namespace {

// Whether writing `written` (a file, or a folder and all under it) can replace `input`.
bool writes_over(const std::filesystem::path& written, const std::filesystem::path& input) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(input, ec)) return false;
  const fs::path a = fs::weakly_canonical(input, ec), b = fs::weakly_canonical(written, ec);
  return std::mismatch(b.begin(), b.end(), a.begin(), a.end()).first == b.end();
}

}  // namespace

void refuse_writing_over_inputs(const CLI::App& cmd) {
  const auto it = paths().find(&cmd);
  if (it == paths().end()) return;
  for (const auto& [out, entries] : it->second.outputs)
    for (const std::string& o : values(out))
      for (const CLI::Option* in : it->second.inputs)
        for (const std::string& i : values(in)) {
          if (entries.empty() && writes_over(o, i))
            throw InputError(fmt::format("{} {}: that is the input {}; refusing to write over it",
                                         out->get_name(), o, in->get_name()));
          for (const std::string& e : entries)
            if (writes_over(std::filesystem::path(o) / e, i))
              throw InputError(fmt::format(
                  "{} {}: the command writes {} there, which holds the input {} {}; refusing to "
                  "write over it",
                  out->get_name(), o, e, in->get_name(), i));
        }
}

CLI::Option* add_json_output(CLI::App& cmd, std::string& path, const std::string& what) {
  return output_path(cmd, cmd.add_option("--json", path, "also write " + what + " as JSON"));
}

CLI::Validator folder_or_nothing() {
  return CLI::Validator(
      [](const std::string& path) {
        std::error_code ec;
        const auto st = std::filesystem::status(path, ec);
        if (std::filesystem::exists(st) && !std::filesystem::is_directory(st))
          return fmt::format("{} exists and is not a folder", path);
        return std::string();
      },
      "FOLDER");
}

CLI::Option* add_input_file(CLI::App& cmd, const std::string& name, std::string& path,
                            const std::string& help) {
  return input_path(cmd, cmd.add_option(name, path, help)->required()->check(CLI::ExistingFile));
}

CLI::Option* add_scene_argument(CLI::App& cmd, std::string& spec) {
  return input_path(
      cmd,
      cmd.add_option(
             "SCENE", spec,
             "a scene file (.obj .ply .gltf .glb, optionally .gz) or builtin:KIND?tris=N&seed=S")
          ->required());
}

void add_tree_source(CLI::App& cmd, std::string& spec, std::string& builder, std::string& bvh) {
  add_scene_argument(cmd, spec);
  add_builder_option(cmd, builder);
  input_path(cmd,
             cmd.add_option("--bvh", bvh, "a .bvh file built for SCENE")->check(CLI::ExistingFile));
}

void add_tree_options(CLI::App& cmd, TreeArgs& a, std::optional<double>* alpha) {
  add_build_options(cmd, a.build, alpha);
  add_load_options(cmd, a.load);
}

Scene load(const std::string& spec, const LoadOptions& o) {
  Scene s = staged("loading " + spec, [&] { return load_scene(spec, o); });
  for (const std::string& w : s.report.warnings) fmt::print(stderr, "epobvh: warning: {}\n", w);
  return s;
}

Tree get_tree(const Scene& scene, const std::string& builder, const std::string& bvh_path,
              const BuildOptions& o) {
  if (builder.empty() == bvh_path.empty())
    throw InputError("give exactly one of --builder NAME and --bvh FILE");
  Tree t;
  if (!builder.empty()) {
    for (const std::string& w : option_conflicts(builder, o))
      fmt::print(stderr, "epobvh: warning: {}\n", w);
    Stage s("building " + builder);
    t.bvh = build(scene.triangles, builder, o);
    if (o.width > 2) t.wide = collapse(t.bvh, collapse_options(o));
    t.build_seconds = s.seconds();
    t.description = describe(builder, o);
    t.builder = builder;
    t.options = o;
    return t;
  }
  BvhFile f = staged("reading " + bvh_path, [&] { return read_bvh(bvh_path); });
  check_bvh_for(f, bvh_path, scene);
  t.bvh = std::move(f.bvh);
  t.wide = std::move(f.wide);
  t.description = f.builder;
  if (auto d = parse_description(f.builder)) {
    t.builder = d->first;
    t.options = d->second;
  }
  return t;
}

std::optional<std::pair<std::string, BuildOptions>> parse_description(const std::string& text) {
  std::istringstream in(text);
  std::pair<std::string, BuildOptions> d;
  if (!(in >> d.first)) return std::nullopt;
  for (std::string word; in >> word;) {
    try {
      set_assignment(d.second, word);
    } catch (const InputError&) {
      return std::nullopt;
    }
  }
  return d;
}

Stage::Stage(std::string what) : what_(std::move(what)), start_(std::chrono::steady_clock::now()) {
  fmt::print(stderr, "epobvh: {} ...\n", what_);
}

Stage::~Stage() { fmt::print(stderr, "epobvh: {}: {:.2f} s\n", what_, seconds()); }

double Stage::seconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

}  // namespace epobvh::cli
