// Builds a tree over a built-in scene through the installed package and checks it.
#include <epobvh/builder/build.h>
#include <epobvh/core/builtin_scenes.h>
#include <epobvh/core/validate.h>
#include <epobvh/metrics/sah.h>

#include <cstdio>

int main() {
  const auto tris = epobvh::make_builtin(epobvh::parse_builtin_spec("builtin:room?tris=2000"));
  const epobvh::Bvh bvh = epobvh::build(tris, "sah", {});
  if (!epobvh::validate(bvh, tris).empty()) return 1;
  std::printf("consumer: %zu triangles, SAH %.3f\n", tris.size(), epobvh::sah(bvh, {}));
  return 0;
}
