#include "epobvh/builder/object_partition.h"

#include <algorithm>

namespace epobvh {

Children partition_by_rank(const NodeInfo& node, int axis, std::size_t k) {
  std::nth_element(
      node.refs.begin(), node.refs.begin() + std::ptrdiff_t(k), node.refs.end(),
      [axis](const Reference& a, const Reference& b) { return rank_less(a, b, axis); });
  return {make_node_info(node.refs.first(k), node.depth + 1),
          make_node_info(node.refs.subspan(k), node.depth + 1),
          {}};
}

}  // namespace epobvh
