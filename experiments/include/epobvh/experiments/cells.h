#pragma once
// The finished cells of a run, one JSON file each under OUT/cells/, named by a hash of everything
// that determines the cell's results. A re-run skips every cell whose file is there; a crash or
// Ctrl-C loses nothing finished, because a cell is written to a temporary file and renamed.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "epobvh/experiments/config.h"

namespace epobvh {

// Bumped whenever what a cell holds or how it is measured changes: old cells are then recomputed.
inline constexpr int cell_format_version = 1;

// Everything a cell's results depend on, as text: the format version, the scene (name, spec, load
// options, file size, camera), the tree (builder and every option), the ray sets (type, size,
// seed), the cost constants and the heat map size when the tree is rendered.
std::string cell_key(const ExperimentConfig& config, const SceneEntry& scene, const TreeSpec& tree);

// 16 hex digits of a 64-bit FNV-1a hash of the key: the cell's file name.
std::string cell_id(const std::string& key);

class CellStore {
 public:
  explicit CellStore(std::string out_dir);  // creates OUT/cells/

  std::string path(const std::string& key) const;
  // The stored cell, or nothing when it is absent, unreadable or holds another key (a hash
  // collision or a file edited by hand): such a cell is recomputed.
  std::optional<nlohmann::ordered_json> load(const std::string& key) const;
  // Stores {"key": key, ...cell} atomically.
  void store(const std::string& key, nlohmann::ordered_json cell) const;

 private:
  std::string dir_;
};

}  // namespace epobvh
