#pragma once
// The wide layout: a BVH4 or BVH8 as the collapse (builder/collapse.h) makes it and the wide
// metrics read it. Every node has up to `width` child slots, each with the child's box and either
// an inner node's index or a leaf's reference range; a wide leaf is a slot, not a node. The boxes
// are stored as a structure of arrays so that a traversal can test all children of a node at once.
// The binary Bvh (bvh.h) is a separate type: most of the project reads binary trees only.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "epobvh/core/box.h"
#include "epobvh/core/bvh.h"

namespace epobvh {

inline constexpr std::uint32_t kMaxWidth = 8;
// The child of an unused slot. Used slots come first in a node.
inline constexpr std::uint32_t kEmptySlot = UINT32_MAX;

struct WideNode {
  // lo[axis][slot], hi[axis][slot]: the children's boxes, axis-major.
  float lo[3][kMaxWidth] = {};
  float hi[3][kMaxWidth] = {};
  // Slot s holds an inner node (count[s] == 0): nodes[child[s]]; a leaf (count[s] > 0):
  // refs[child[s] .. child[s] + count[s]); nothing: child[s] == kEmptySlot and count[s] == 0.
  std::uint32_t child[kMaxWidth] = {kEmptySlot, kEmptySlot, kEmptySlot, kEmptySlot,
                                    kEmptySlot, kEmptySlot, kEmptySlot, kEmptySlot};
  std::uint32_t count[kMaxWidth] = {};

  bool used(std::uint32_t s) const { return !(child[s] == kEmptySlot && count[s] == 0); }
  bool leaf(std::uint32_t s) const { return count[s] > 0; }
  Boxf box(std::uint32_t s) const {
    return {{lo[0][s], lo[1][s], lo[2][s]}, {hi[0][s], hi[1][s], hi[2][s]}};
  }
  // Fills slot s; an empty box is stored as all zeros so that equal trees have equal bytes.
  void set(std::uint32_t s, const Boxf& b, std::uint32_t child_or_ref, std::uint32_t n);
  // The number of used slots (they come first).
  std::uint32_t slots() const;
};
static_assert(sizeof(WideNode) == 256);

struct WideBvh {
  std::uint32_t width = 4;      // 4 or 8: the slots a node may use
  Boxf bounds;                  // the root's box (the others are in their parents' slots)
  std::vector<WideNode> nodes;  // the root first; every child after its parent
  std::vector<std::uint32_t> refs;
  std::uint32_t triangle_count = 0;  // of the scene it was built for

  bool operator==(const WideBvh& o) const;
};

inline bool valid_width(std::uint32_t w) { return w == 4 || w == 8; }

// The first reason `wide` is not a proper wide tree, with the node it concerns: a width other than
// 4 or 8, a slot used past the width or after an empty one, an inner node with fewer than two
// children (the root may hold a single leaf), a child before its parent or past the last node or
// reached twice, a leaf past the end of refs, a node not reached from the root. nullopt: a tree.
struct WideFault {
  std::uint32_t node = 0;
  std::string why;
};
std::optional<WideFault> wide_fault(const WideBvh& wide);

// The same tree as a binary Bvh, for what needs binary nodes (the validator, exact EPO): every
// wide node of k children becomes a binary node over its first child and a chain of k - 2
// binary nodes over the others, each with the box of the children below it; leaves keep their
// reference ranges (`refs` is the wide tree's). `inner[i]` is 1 where binary node i stands for a
// wide inner node, `leaf_refs[i]` the references of the wide leaf it stands for (a root that is a
// single leaf stands for both); the chain nodes stand for nothing. Throws InputError with
// wide_fault()'s reason unless `wide` is a proper wide tree.
struct BinaryExpansion {
  Bvh bvh;
  std::vector<std::uint8_t> inner;
  std::vector<std::uint32_t> leaf_refs;
};
BinaryExpansion expand_to_binary(const WideBvh& wide);

std::uint64_t topology_hash(const WideBvh& wide);

}  // namespace epobvh
