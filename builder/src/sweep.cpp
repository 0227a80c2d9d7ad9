#include "epobvh/builder/sweep.h"

#include <algorithm>

namespace epobvh {

void sweep_order(const NodeInfo& node, int axis, SweepOrder& out) {
  const std::size_t n = node.size();
  // Sorting (key, triangle, position) records rather than positions keeps the comparisons in
  // cache; the order is rank_less's.
  struct Key {
    float key;
    std::uint32_t tri, pos;
  };
  std::vector<Key> keys(n);
  for (std::size_t i = 0; i < n; ++i)
    keys[i] = {rank_key(node.refs[i], axis), node.refs[i].tri, std::uint32_t(i)};
  std::sort(keys.begin(), keys.end(), [](const Key& a, const Key& b) {
    return a.key < b.key || (a.key == b.key && a.tri < b.tri);
  });
  out.order.resize(n);
  out.suffix.resize(n);
  Boxf acc;
  for (std::size_t i = n; i-- > 0;) {
    out.order[i] = keys[i].pos;
    out.suffix[i] = acc.extend(node.refs[keys[i].pos].bounds);
  }
}

}  // namespace epobvh
