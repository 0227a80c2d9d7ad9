#include "epobvh/builder/node_info.h"

#include "epobvh/core/parallel.h"

namespace epobvh {

namespace {

struct Bounds {
  Boxf bounds, centers;
};

Bounds bounds_of(std::span<const Reference> refs) {
  Bounds b;
  for (const Reference& r : refs) {
    b.bounds.extend(r.bounds);
    b.centers.extend(r.center());
  }
  return b;
}

}  // namespace

NodeInfo make_node_info(std::span<Reference> refs, int depth) {
  constexpr std::size_t kChunk = 32768;
  Bounds b;
  if (refs.size() <= kChunk) {
    b = bounds_of(refs);
  } else {
    std::vector<Bounds> partial((refs.size() + kChunk - 1) / kChunk);
    parallel_chunks(refs.size(), kChunk, [&](std::size_t s, std::size_t e) {
      partial[s / kChunk] = bounds_of(refs.subspan(s, e - s));
    });
    for (const Bounds& p : partial) {
      b.bounds.extend(p.bounds);
      b.centers.extend(p.centers);
    }
  }
  return {refs, b.bounds, b.centers, depth};
}

}  // namespace epobvh
