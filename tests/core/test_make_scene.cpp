// Scenes made from triangles in memory: the same checks, counts and warnings as a loaded file.

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "epobvh/core/builtin_scenes.h"
#include "epobvh/core/error.h"
#include "epobvh/core/scene_io.h"

namespace epobvh {
namespace {

const Triangle kUnit{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
const Triangle kFlat{{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};

TEST(MakeScene, BuiltinEqualsLoadScene) {
  const std::string spec = "builtin:slivers?tris=300&seed=2";
  const Scene made = make_scene(spec, make_builtin(parse_builtin_spec(spec)));
  const Scene loaded = load_scene(spec);
  EXPECT_EQ(made.triangles.size(), loaded.triangles.size());
  EXPECT_EQ(fingerprint(made.triangles), fingerprint(loaded.triangles));
  EXPECT_EQ(made.report.warnings, loaded.report.warnings);
}

TEST(MakeScene, DegenerateDroppedOrKeptAndNamed) {
  const Scene dropped = make_scene("mem", {kUnit, kFlat, kUnit});
  ASSERT_EQ(dropped.triangles.size(), 2u);
  EXPECT_EQ(dropped.report.zero_area, 1u);
  ASSERT_EQ(dropped.report.warnings.size(), 1u);
  EXPECT_NE(
      dropped.report.warnings[0].find("mem: 1 zero-area triangle(s) dropped (first: triangle 1)"),
      std::string::npos)
      << dropped.report.warnings[0];
  EXPECT_EQ(make_scene("mem", {kUnit, kFlat}, {.keep_degenerate = true}).triangles.size(), 2u);
}

TEST(MakeScene, RefusesWhatTheLoadersRefuse) {
  const Triangle far{{0, 0, 0}, {1, 0, 0}, {0, 2e12f, 0}};
  EXPECT_THROW(make_scene("mem", {kUnit, far}), InputError);
  EXPECT_THROW(make_scene("mem", {}), InputError);
  EXPECT_THROW(make_scene("mem", {kFlat}), InputError);
  try {
    make_scene("mem", {kUnit, far});
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("mem: triangle 1: vertex"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace epobvh
