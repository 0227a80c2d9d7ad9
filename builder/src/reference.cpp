#include "epobvh/builder/reference.h"

#include "epobvh/core/parallel.h"

namespace epobvh {

std::vector<Reference> make_references(const std::vector<Triangle>& triangles) {
  std::vector<Reference> refs(triangles.size());
  parallel_chunks(triangles.size(), 16384, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) refs[i] = {triangles[i].bounds(), std::uint32_t(i)};
  });
  return refs;
}

Boxf bounds_of(std::span<const Reference> refs) {
  return parallel_reduce(
      refs.size(), 32768, Boxf{},
      [&](std::size_t b, std::size_t e) {
        Boxf box;
        for (const Reference& r : refs.subspan(b, e - b)) box.extend(r.bounds);
        return box;
      },
      [](Boxf& acc, Boxf&& part) { acc.extend(part); });
}

}  // namespace epobvh
