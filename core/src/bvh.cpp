#include "epobvh/core/bvh.h"

#include <cstring>
#include <limits>

#include "epobvh/core/hash.h"

namespace epobvh {

bool Bvh::operator==(const Bvh& o) const {
  return triangle_count == o.triangle_count && refs == o.refs && nodes.size() == o.nodes.size() &&
         std::memcmp(nodes.data(), o.nodes.data(), nodes.size() * sizeof(BvhNode)) == 0;
}

std::uint64_t topology_hash(const Bvh& bvh) {
  Fnv1a h;
  h.value(bvh.triangle_count);
  h.bytes(bvh.nodes.data(), bvh.nodes.size() * sizeof(BvhNode));
  h.bytes(bvh.refs.data(), bvh.refs.size() * sizeof(std::uint32_t));
  return h.h;
}

std::vector<std::uint32_t> parents(const Bvh& bvh) {
  std::vector<std::uint32_t> p(bvh.nodes.size(), std::numeric_limits<std::uint32_t>::max());
  for (std::uint32_t i = 0; i < bvh.nodes.size(); ++i) {
    const BvhNode& n = bvh.nodes[i];
    if (!n.is_leaf()) p[n.left()] = p[n.right()] = i;
  }
  return p;
}

std::vector<std::uint32_t> depths(const Bvh& bvh) {
  // Children always come after their parent in the layout, so one forward pass suffices.
  std::vector<std::uint32_t> d(bvh.nodes.size(), 0);
  for (std::uint32_t i = 0; i < bvh.nodes.size(); ++i) {
    const BvhNode& n = bvh.nodes[i];
    if (!n.is_leaf()) d[n.left()] = d[n.right()] = d[i] + 1;
  }
  return d;
}

std::vector<std::uint32_t> subtree_sizes(const Bvh& bvh) {
  // Children come after their parent: one backward pass sees them first.
  std::vector<std::uint32_t> n(bvh.nodes.size(), 0);
  for (std::size_t i = bvh.nodes.size(); i-- > 0;) {
    const BvhNode& x = bvh.nodes[i];
    n[i] = x.is_leaf() ? x.count : n[x.left()] + n[x.right()];
  }
  return n;
}

}  // namespace epobvh
