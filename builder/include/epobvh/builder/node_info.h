#pragma once
// A node of the top-down recursion before it is decided whether it becomes a leaf: its references
// and the two boxes every split search needs, the union of the reference boxes and the bounds of
// their centres.

#include <span>
#include <vector>

#include "epobvh/builder/reference.h"

namespace epobvh {

struct NodeInfo {
  std::span<Reference> refs;
  Boxf bounds;   // union of refs[i].bounds: the node's box in the tree
  Boxf centers;  // bounds of refs[i].center(): what binning and the median split work on
  int depth = 0;

  std::size_t size() const { return refs.size(); }
};

// Bounds and centre bounds of `refs` (in parallel for large spans; min and max are exact, so the
// result does not depend on the thread count).
NodeInfo make_node_info(std::span<Reference> refs, int depth);

// The two children a split produces. An object split reorders the parent's references in place and
// leaves `storage` empty; a split that duplicates references (a spatial split) writes both
// children's references into `storage`, which the recursion keeps alive until both subtrees are
// built. This is how the set of references grows without the recursion knowing about clipping.
struct Children {
  NodeInfo left, right;
  std::vector<Reference> storage;
};

}  // namespace epobvh
