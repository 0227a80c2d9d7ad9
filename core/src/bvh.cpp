#include "epobvh/core/bvh.h"

#include <cstring>

#include "epobvh/core/hash.h"
#include "epobvh/core/walk.h"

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
  std::vector<std::uint32_t> p(bvh.nodes.size());
  walk_proper_tree(bvh, "bvh", [&](const WalkNode& w) { p[w.index] = w.parent; });
  return p;
}

std::vector<std::uint32_t> depths(const Bvh& bvh) {
  std::vector<std::uint32_t> d(bvh.nodes.size());
  walk_proper_tree(bvh, "bvh", [&](const WalkNode& w) { d[w.index] = w.depth; });
  return d;
}

std::vector<std::uint32_t> subtree_sizes(const Bvh& bvh) {
  // Once the walk has checked that children come after their parent, one backward pass over the
  // array sees every node's children before the node.
  walk_proper_tree(bvh, "bvh", [](const WalkNode&) {});
  std::vector<std::uint32_t> n(bvh.nodes.size(), 0);
  for (std::size_t i = bvh.nodes.size(); i-- > 0;) {
    const BvhNode& x = bvh.nodes[i];
    n[i] = x.is_leaf() ? x.count : n[x.left()] + n[x.right()];
  }
  return n;
}

}  // namespace epobvh
