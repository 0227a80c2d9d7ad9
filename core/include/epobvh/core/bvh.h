#pragma once
// The one BVH layout every builder produces and every metric reads: a flat array of binary nodes
// in depth-first order (the root first), and a reference array of triangle indices that leaves
// point into. After spatial splits a triangle may be referenced by several leaves.

#include <cstdint>
#include <vector>

#include "epobvh/core/box.h"

namespace epobvh {

struct BvhNode {
  Boxf bounds;
  // Inner node (count == 0): the children are nodes[index] and nodes[index + 1].
  // Leaf (count > 0): its triangles are refs[index .. index + count).
  std::uint32_t index = 0;
  std::uint32_t count = 0;

  bool is_leaf() const { return count > 0; }
  std::uint32_t left() const { return index; }
  std::uint32_t right() const { return index + 1; }
};
static_assert(sizeof(BvhNode) == 32);

struct Bvh {
  std::vector<BvhNode> nodes;
  std::vector<std::uint32_t> refs;
  std::uint32_t triangle_count = 0;  // of the scene it was built for

  const BvhNode& root() const { return nodes.front(); }
  bool operator==(const Bvh& o) const;
};

// A 64-bit hash of the topology, boxes and references: equal trees have equal hashes, which makes
// determinism tests and logs cheap.
std::uint64_t topology_hash(const Bvh& bvh);

// Parent index of every node (the root's is UINT32_MAX) and the depth of every node (root 0).
// These and subtree_sizes throw InputError unless the nodes form a tree (walk_tree, walk.h).
std::vector<std::uint32_t> parents(const Bvh& bvh);
std::vector<std::uint32_t> depths(const Bvh& bvh);
// The number of references in the leaves below every node (a leaf's own count).
std::vector<std::uint32_t> subtree_sizes(const Bvh& bvh);

}  // namespace epobvh
