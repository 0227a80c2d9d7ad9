#include "epobvh/builder/binning.h"

#include <cmath>
#include <vector>

#include "epobvh/core/parallel.h"

namespace epobvh {

BinMapping::BinMapping(const NodeInfo& node, int bins_) : bins(bins_) {
  for (int a = 0; a < 3; ++a) {
    const float lo = 2.0f * node.centers.lo[a];
    const float extent = 2.0f * node.centers.hi[a] - lo;
    const float s = extent > 0.0f ? float(bins) / extent : 0.0f;
    offset[a] = lo;
    // A denormal extent overflows the scale; such an axis cannot be binned.
    scale[a] = std::isfinite(s) ? s : 0.0f;
  }
}

Bins::Bins(int bins) {
  for (int a = 0; a < 3; ++a)
    for (int i = 0; i < bins; ++i) {
      bounds[a][i] = Boxf{};
      count[a][i] = 0;
    }
}

void Bins::merge(const Bins& o, int bins) {
  for (int a = 0; a < 3; ++a)
    for (int i = 0; i < bins; ++i) {
      bounds[a][i].extend(o.bounds[a][i]);
      count[a][i] += o.count[a][i];
    }
}

namespace {

// The builder's hottest loop: one pass over the references, three bins touched per reference.
void bin_serial(std::span<const Reference> refs, const BinMapping& map, Bins& bins) {
  for (const Reference& r : refs) {
    for (int a = 0; a < 3; ++a) {
      const int b = map.bin(r, a);
      bins.bounds[a][b].extend(r.bounds);
      ++bins.count[a][b];
    }
  }
}

}  // namespace

void bin_references(const NodeInfo& node, const BinMapping& map, Bins& bins) {
  constexpr std::size_t kChunk = 16384;
  const std::size_t n = node.size();
  if (n <= 2 * kChunk) return bin_serial(node.refs, map, bins);
  std::vector<Bins> partial((n + kChunk - 1) / kChunk, Bins(map.bins));
  parallel_chunks(n, kChunk, [&](std::size_t b, std::size_t e) {
    bin_serial(node.refs.subspan(b, e - b), map, partial[b / kChunk]);
  });
  for (const Bins& p : partial) bins.merge(p, map.bins);
}

}  // namespace epobvh
