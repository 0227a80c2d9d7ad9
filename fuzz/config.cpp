// The experiment config reader: a config it returns has scenes, ray sets and trees, and no two
// trees are the same tree (duplicates are removed with a warning).
#include "epobvh/experiments/config.h"

#include <set>

#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace epobvh;
  // Relative scene paths resolve against a folder that does not exist: nothing is opened.
  fuzz::clear_error_or_valid([&] {
    const ExperimentConfig c = parse_config_text(fuzz::text(data, size), "/nonexistent/fuzz.toml");
    fuzz::check(!c.scenes.empty() && !c.rays.empty() && !c.trees.empty(), "an empty matrix");
    std::set<std::string> trees;
    for (const TreeSpec& t : c.trees) {
      fuzz::check(trees.insert(t.canonical()).second, "a tree listed twice");
      fuzz::check(same_label(t.label, t.label), "a label unlike itself");
    }
  });
  return 0;
}
