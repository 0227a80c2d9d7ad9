#include "epobvh/builder/median_split.h"

#include <algorithm>
#include <vector>

namespace epobvh {

MedianSplit median_split(const NodeInfo& node) {
  return {node.centers.largest_axis(), node.size() / 2};
}

std::pair<SahBin, SahBin> median_sides(const NodeInfo& node, const MedianSplit& split) {
  std::vector<Reference> copy(node.refs.begin(), node.refs.end());
  const auto k = std::ptrdiff_t(split.rank);
  std::nth_element(
      copy.begin(), copy.begin() + k, copy.end(),
      [&](const Reference& a, const Reference& b) { return rank_less(a, b, split.axis); });
  std::pair<SahBin, SahBin> sides;
  for (std::ptrdiff_t i = 0; i < std::ptrdiff_t(copy.size()); ++i)
    (i < k ? sides.first : sides.second).add(copy[std::size_t(i)].bounds);
  return sides;
}

}  // namespace epobvh
