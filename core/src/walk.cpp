#include "epobvh/core/walk.h"

#include <fmt/format.h>

#include "epobvh/core/error.h"

namespace epobvh {

std::string describe(const TreeFault& fault, const Bvh& bvh) {
  using Kind = TreeFault::Kind;
  if (fault.kind == Kind::no_nodes) return "the tree has no nodes";
  const BvhNode& node = bvh.nodes.at(fault.node);
  switch (fault.kind) {
    case Kind::no_nodes:
      break;
    case Kind::leaf_refs:
      return fmt::format("leaf {} covers refs [{}, {}) beyond the {} references", fault.node,
                         node.index, std::uint64_t(node.index) + node.count, bvh.refs.size());
    case Kind::children:
      return fmt::format("inner node {} has children {} and {} outside ({}, {})", fault.node,
                         node.left(), std::uint64_t(node.left()) + 1, fault.node, bvh.nodes.size());
    case Kind::reached_twice:
      return fmt::format("node {} is reached twice", fault.child);
    case Kind::unreachable:
      return fmt::format("node {} is not reachable from the root", fault.node);
  }
  return "unknown tree fault";
}

void throw_tree_fault(const TreeFault& fault, const Bvh& bvh, const char* what) {
  throw InputError(fmt::format("{}: {}", what, describe(fault, bvh)));
}

}  // namespace epobvh
