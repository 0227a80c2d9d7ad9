#pragma once
// Object splits: reordering a node's references in place so that one side's references come
// first, and computing both children's boxes in the same pass.

#include <cstddef>

#include "epobvh/builder/node_info.h"

namespace epobvh {

// Hoare partition of node.refs by `goes_left(ref)` (evaluated once per reference), accumulating
// the children's bounds and centre bounds on the way. Deterministic: the result depends only on
// the order of the input.
template <typename GoesLeft>
Children partition_by(const NodeInfo& node, GoesLeft&& goes_left) {
  Reference* l = node.refs.data();
  Reference* r = l + node.refs.size();
  Boxf lb, lc, rb, rc;
  for (;;) {
    while (l < r && goes_left(*l)) {
      lb.extend(l->bounds);
      lc.extend(l->center());
      ++l;
    }
    while (l < r && !goes_left(r[-1])) {
      --r;
      rb.extend(r->bounds);
      rc.extend(r->center());
    }
    // Either the sides met, or *l belongs right and r[-1] left (so they are distinct).
    if (l == r) break;
    --r;
    std::swap(*l, *r);
    lb.extend(l->bounds);
    lc.extend(l->center());
    rb.extend(r->bounds);
    rc.extend(r->center());
    ++l;
  }
  const std::size_t k = std::size_t(l - node.refs.data());
  return {NodeInfo{node.refs.first(k), lb, lc, node.depth + 1},
          NodeInfo{node.refs.subspan(k), rb, rc, node.depth + 1},
          {}};
}

// The rank order on an axis: by box centre (twice it: lo + hi, which orders the same and costs no
// multiply), ties broken by triangle index, so that the order is total for object splits and "the
// k first references" is well defined.
inline float rank_key(const Reference& r, int axis) {
  return r.bounds.lo[axis] + r.bounds.hi[axis];
}
inline bool rank_less(const Reference& a, const Reference& b, int axis) {
  const float ka = rank_key(a, axis), kb = rank_key(b, axis);
  return ka < kb || (ka == kb && a.tri < b.tri);
}

// Moves the k first references in rank order on `axis` to the front (k in [1, size)).
Children partition_by_rank(const NodeInfo& node, int axis, std::size_t k);

}  // namespace epobvh
