#include "epobvh/builder/node_info.h"

#include "epobvh/core/parallel.h"

namespace epobvh {

namespace {

struct Bounds {
  Boxf bounds, centers;
};

Bounds bounds_and_centers(std::span<const Reference> refs) {
  Bounds b;
  for (const Reference& r : refs) {
    b.bounds.extend(r.bounds);
    b.centers.extend(r.center());
  }
  return b;
}

}  // namespace

NodeInfo make_node_info(std::span<Reference> refs, int depth) {
  const Bounds b = parallel_reduce(
      refs.size(), 32768, Bounds{},
      [&](std::size_t s, std::size_t e) { return bounds_and_centers(refs.subspan(s, e - s)); },
      [](Bounds& acc, Bounds&& p) {
        acc.bounds.extend(p.bounds);
        acc.centers.extend(p.centers);
      });
  return {refs, b.bounds, b.centers, depth};
}

}  // namespace epobvh
