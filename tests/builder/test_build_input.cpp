// build() refuses triangles its callers did not validate: a vertex outside the coordinate range
// (where box areas overflow and every cost is NaN) or not finite, for every builder, naming the
// triangle. Up to the range's edge every builder makes a valid tree.

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "epobvh/builder/build.h"
#include "epobvh/core/builtin_scenes.h"
#include "epobvh/core/coordinate_range.h"
#include "epobvh/core/error.h"
#include "epobvh/core/validate.h"

namespace epobvh {
namespace {

std::string build_error(const std::vector<Triangle>& t, std::string_view builder) {
  try {
    build(t, builder, BuildOptions{});
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(BuildInput, VerticesOutsideTheRangeAreRefusedByEveryBuilder) {
  const std::vector<Triangle> room = make_builtin({"room", 200, 1});
  for (const float bad : {2e38f, -1e13f, INFINITY, NAN}) {
    std::vector<Triangle> t = room;
    t[17].v1.y = bad;
    for (const BuilderInfo& b : builders()) {
      const std::string e = build_error(t, b.name);
      EXPECT_NE(e.find("triangle 17 (0-based)"), std::string::npos) << b.name << ": " << e;
      EXPECT_NE(e.find("coordinate range"), std::string::npos) << b.name << ": " << e;
    }
  }
}

// A scene scaled so that its largest coordinate is the range's limit builds, with every builder.
TEST(BuildInput, TheRangesEdgeBuildsValidTrees) {
  std::vector<Triangle> t = make_builtin({"tilted", 500, 2});
  float m = 0;
  for (const Triangle& x : t)
    for (const Vec3f& v : {x.v0, x.v1, x.v2})
      m = std::max({m, std::fabs(v.x), std::fabs(v.y), std::fabs(v.z)});
  const float s = float(kMaxSceneCoordinate) / m * 0.999f;
  for (Triangle& x : t) {
    x.v0 = x.v0 * s;
    x.v1 = x.v1 * s;
    x.v2 = x.v2 * s;
  }
  for (const BuilderInfo& b : builders()) {
    const Bvh bvh = build(t, b.name, BuildOptions{});
    EXPECT_TRUE(validate(bvh, t).empty()) << b.name;
  }
}

}  // namespace
}  // namespace epobvh
