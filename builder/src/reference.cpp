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

}  // namespace epobvh
