#pragma once

#include <memory>
#include <utility>
// What the subcommands share: the option names every subcommand spells the same way, loading a
// scene with its warnings, getting a tree (built now or read from a .bvh file), and progress lines.

#include <CLI/CLI.hpp>
#include <chrono>
#include <functional>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "epobvh/builder/option_table.h"
#include "epobvh/builder/options.h"
#include "epobvh/core/bvh.h"
#include "epobvh/core/scene.h"
#include "epobvh/core/scene_io.h"
#include "epobvh/core/wide_bvh.h"

namespace epobvh::cli {

// Every numeric or choice option, of the build table or not, is read by one rule: the text must
// be a value of the option's kind (BuildOption::parse) within its range, else InputError
// "option --FLAG = TEXT: must be ..." while the command line is parsed (exit status 2).
OptionValue checked_value(const BuildOption& row, const std::string& text);
// An option `row.flag()` whose checked value goes to `set`. `row` must outlive the command: a
// table row, or a static row for an option of one command (--worst, --loss-scale).
CLI::Option* add_checked_option(CLI::App& cmd, const BuildOption& row,
                                std::function<void(const OptionValue&)> set,
                                const std::string& help);

// Every option of the table (option_table.h) as its flag. Where the command also reports the
// predictor, --alpha goes to `alpha` instead: it then sets the builder's alpha and the
// predictor's when given, and leaves each its own default otherwise (docs/cli.md).
void add_build_options(CLI::App& cmd, BuildOptions& o, std::optional<double>* alpha = nullptr);
// Only the table's options with these keys, for a command that builds no tree.
void add_build_options(CLI::App& cmd, BuildOptions& o,
                       std::initializer_list<std::string_view> keys);
// --builder NAME, checked against the registry (an unknown name lists the valid ones).
CLI::Option* add_builder_option(CLI::App& cmd, std::string& name);
// --keep-degenerate
void add_load_options(CLI::App& cmd, LoadOptions& o);
// SCENE, required: a scene file or a builtin spec.
CLI::Option* add_scene_argument(CLI::App& cmd, std::string& spec);

// Options that name files the command reads, and files it writes. A command refuses, before it
// runs, to write a file over one it reads (`build scene.obj -o scene.obj`).
CLI::Option* input_path(const CLI::App& cmd, CLI::Option* opt);
CLI::Option* output_path(const CLI::App& cmd, CLI::Option* opt);
// An option naming a folder the command writes `entries` into (files, or folders it writes
// anything under): no input may be one of them or lie under one.
CLI::Option* output_folder(const CLI::App& cmd, CLI::Option* opt,
                           const std::vector<std::string>& entries);
// --json FILE: also write `what` (the command's report, rows, fits) as JSON.
CLI::Option* add_json_output(CLI::App& cmd, std::string& path, const std::string& what);
// Throws InputError where an output option names the same file as an input option of `cmd`.
void refuse_writing_over_inputs(const CLI::App& cmd);

// The builders `cmd` gives its build options to (none: it reads its tree with --bvh). An option
// that changes none of their trees is refused before the command runs, naming the option and
// the builder (`--builder sah --spatial-splits`): it would be ignored.
void builds_with(const CLI::App& cmd, std::function<std::vector<std::string>()> names);
void refuse_unused_options(const CLI::App& cmd);

// A subcommand and the arguments its callback reads, kept alive as long as the command.
template <typename Args>
std::pair<CLI::App*, std::shared_ptr<Args>> add_command(CLI::App& parent, const std::string& name,
                                                        const std::string& help) {
  CLI::App* cmd = parent.add_subcommand(name, help);
  cmd->parse_complete_callback([cmd] {
    refuse_writing_over_inputs(*cmd);
    refuse_unused_options(*cmd);
  });
  return {cmd, std::make_shared<Args>()};
}

// For an output folder: a path that is a folder or does not exist yet.
CLI::Validator folder_or_nothing();

// A required positional argument naming a file that must exist.
CLI::Option* add_input_file(CLI::App& cmd, const std::string& name, std::string& path,
                            const std::string& help);
// SCENE, and --builder NAME or --bvh FILE: the tree built now or read (get_tree() checks that
// exactly one is given).
void add_tree_source(CLI::App& cmd, std::string& spec, std::string& builder, std::string& bvh);

// What every command that builds trees takes: the build options and the scene's load options.
// A command's arguments derive from it.
struct TreeArgs {
  BuildOptions build;
  LoadOptions load;
};
// add_build_options() and add_load_options().
void add_tree_options(CLI::App& cmd, TreeArgs& a, std::optional<double>* alpha = nullptr);

// Loads a scene, printing its load warnings on stderr.
Scene load(const std::string& spec, const LoadOptions& o);

// The tree to measure: built by `builder`, or read from `bvh_path` and checked to belong to the
// scene (same fingerprint) and to pass the validator.
struct Tree {
  Bvh bvh;
  // With --width 4 or 8, or from a wide .bvh file: the wide tree, which the commands measure
  // instead; `bvh` is then the binary tree it was collapsed from (or, read, its expansion).
  std::optional<WideBvh> wide;
  std::string description;  // builder and options, or the file and the builder it records
  // The builder and options that made it: given, or read back from a file's description (empty
  // where a description does not parse, as one written by another program).
  std::string builder;
  std::optional<BuildOptions> options;
  double build_seconds = 0;  // 0 when read from a file; with the collapse
};
Tree get_tree(const Scene& scene, const std::string& builder, const std::string& bvh_path,
              const BuildOptions& o);

// The inverse of describe() (option_table.h): the builder and the options (the others at their
// defaults); nullopt for text that is not such a description.
std::optional<std::pair<std::string, BuildOptions>> parse_description(const std::string& text);

// A progress line on stderr: "epobvh: <what> ..." then "done in 1.23 s" when it finishes.
class Stage {
 public:
  explicit Stage(std::string what);
  ~Stage();
  double seconds() const;

 private:
  std::string what_;
  std::chrono::steady_clock::time_point start_;
};

// Runs f() under a Stage and returns its result.
template <typename F>
auto staged(const std::string& what, F&& f) {
  Stage s(what);
  return f();
}

}  // namespace epobvh::cli
