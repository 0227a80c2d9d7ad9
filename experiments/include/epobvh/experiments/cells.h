#pragma once
// The finished cells of a run, one JSON file each under OUT/cells/, named by a hash of everything
// that determines the cell's results. A re-run skips every cell whose file is there; a crash or
// Ctrl-C loses nothing finished, because a cell is written to a temporary file and renamed.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "epobvh/experiments/config.h"

namespace epobvh {

// Bumped whenever what a cell holds or how it is measured changes: old cells are then recomputed.
inline constexpr int cell_format_version = 3;

// What a scene holds, for the cell keys: "builtin" for a built-in scene (its spec says it all),
// else "fingerprint=<16 hex>" of fingerprint() of the triangles as loaded.
std::string builtin_content();
std::string fingerprint_content(std::uint64_t fingerprint);

// Everything a cell's results depend on, as text: the format version, the scene (name, spec, load
// options, content, camera), the tree (builder and every option that shapes it), the ray sets
// (type, size, seed), the cost constants and the heat map size when the tree is rendered.
std::string cell_key(const ExperimentConfig& config, const SceneEntry& scene,
                     const std::string& content, const TreeSpec& tree);

// The fingerprints of a run's scene files, each recorded under OUT/scenes/ with the file's size,
// inode, modification and change times: a re-run whose file still has them takes the recorded
// fingerprint instead of loading the scene. A file edited in place changes its times, even when
// its size stays; the runner also compares the recorded fingerprint with the scene's whenever it
// loads the scene, so a stale record is caught before a cell is computed from it.
class SceneFingerprints {
 public:
  explicit SceneFingerprints(std::string out_dir);  // creates OUT/scenes/
  // The recorded fingerprint, when the file is unchanged since it was recorded.
  std::optional<std::uint64_t> recorded(const SceneEntry& scene) const;
  // The file's size, inode and times, taken before the scene is loaded so that a write during
  // the load is not recorded as the state the fingerprint belongs to. "": no such file.
  std::string stamp(const SceneEntry& scene) const;
  void record(const SceneEntry& scene, const std::string& stamp, std::uint64_t fingerprint) const;

 private:
  std::string dir_;
};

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
