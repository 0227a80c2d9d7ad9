#pragma once
// The experiment configuration (docs/experiments.md): which scenes, which trees (builders with
// parameter grids), which ray sets, which cost constants. A config expands into a matrix of cells,
// one per scene x tree; every cell is measured with every ray set of the config.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "epobvh/builder/option_table.h"
#include "epobvh/builder/options.h"
#include "epobvh/core/cost.h"
#include "epobvh/core/scene_io.h"

namespace epobvh {

struct SceneEntry {
  std::string name;  // the label in the results ("room", "bunny")
  std::string spec;  // as written in the config: a path (relative to the config) or "builtin:..."
  std::string path;  // what load_scene receives: the resolved path, or the builtin spec
  LoadOptions load;
  // Of the primary rays and heat maps, in parse_camera()'s syntax; "": the outside view. From the
  // `camera` key, or the entries of `camera_file` or of the scene file's sidecar.
  std::string camera;
  std::string camera_file;  // the file `camera` was read from; "" for the key or the outside view
  // "FILE:LINE: [[scene]] #N, key 'spec'": where the config names it, the prefix of any error
  // about the scene found later (a missing file, one that does not load).
  std::string origin;
};

struct RaySetEntry {
  std::string type;                     // one of ray_set_types() (measure.h)
  std::uint64_t count = 0;              // primary: width * height
  std::uint32_t width = 0, height = 0;  // primary only: the image the camera rays cover
  std::uint64_t seed = 1;
};

// One tree of the matrix: a builder and a point of its parameter grid.
struct TreeSpec {
  std::string builder;
  BuildOptions options;  // options.cost is the config's; options.threads is the run's, not here

  // "sah max_leaf=4 bins=32": the builder and the parameters its [[builder]] table writes, in the
  // table's order.
  std::string label;
  // Every parameter that shapes the tree, including the defaults: what identifies the tree, and
  // so its cell. Options the builder ignores with these options are left out, so trees that
  // differ only in those are one tree.
  std::string canonical() const;
};

// The trees whose per-pixel traversal cost is rendered, side by side, in the report.
struct HeatmapConfig {
  std::vector<std::string> trees;  // TreeSpec labels; empty: no heat maps
  int width = 0, height = 0;
};

struct ExperimentConfig {
  std::string file;  // the config file, for messages
  std::string name;
  std::string description;
  CostConstants cost;
  std::vector<SceneEntry> scenes;
  std::vector<RaySetEntry> rays;
  std::vector<TreeSpec> trees;  // the expanded grids in config order, duplicates removed
  HeatmapConfig heatmap;
  // [timing] repeats: every ray set is also timed with the timing kernel, the median of this
  // many runs on one thread and on all (timed_trace.h); 0: not timed.
  int timing_repeats = 3;
  // "FILE:LINE: ...: warning text": options that cancel each other, trees left out as duplicates.
  std::vector<std::string> warnings;
};

// The parameters a [[builder]] table may vary: the table's options (option_table.h) but the costs
// (the config's [costs]) and the thread count (a run option).
const std::vector<std::string>& grid_parameters();
// The options that identify a tree, in the table's order: the grid's and the costs. The cells'
// keys and the results' columns hold them.
const std::vector<const BuildOption*>& recorded_options();

// Throws InputError "FILE:LINE: key 'K': problem" for a syntax error, an unknown or missing key, a
// wrong type, an unknown builder, ray type or built-in scene spec, an option out of range, or one
// the builder does not use. Scene files are not opened here: check_scene_files() does that.
ExperimentConfig parse_config(const std::string& path);
// Throws InputError "FILE:LINE: [[scene]] #N, key 'spec': ..." for the first scene file that does
// not exist or is no regular file, so that a run fails before its first cell, not at its scene.
void check_scene_files(const ExperimentConfig& config);

// Whether two tree labels name the same parameters, in any order ("sah bins=8 max_leaf=2" and
// "sah max_leaf=2 bins=8").
bool same_label(std::string_view a, std::string_view b);

// The same for a config held in memory; `file` names it in messages and is the base of relative
// scene paths.
ExperimentConfig parse_config_text(std::string_view text, const std::string& file);

}  // namespace epobvh
