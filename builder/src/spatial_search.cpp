#include "epobvh/builder/spatial_search.h"

#include <algorithm>

#include "epobvh/builder/median_split.h"
#include "epobvh/core/clip.h"
#include "epobvh/core/parallel.h"

namespace epobvh {

void SpatialLog::add(Entry e) {
  std::lock_guard lock(m_);
  entries_.push_back(e);
}

std::vector<SpatialLog::Entry> SpatialLog::sorted() const {
  std::lock_guard lock(m_);
  std::vector<Entry> v = entries_;
  std::sort(v.begin(), v.end(), [](const Entry& a, const Entry& b) { return b < a; });
  return v;
}

namespace {

// The bin of coordinate x, computed in double so that an extent near the float range's end
// cannot overflow into an undefined conversion.
int bin_of(const SpatialBins& b, int bins, float x) {
  const double u = (double(x) - double(b.lo)) / double(b.width);
  return int(std::clamp(u, 0.0, double(bins - 1)));
}

SpatialBins empty_bins(const SpatialBins& grid, int bins) {
  SpatialBins b = grid;
  b.bounds.assign(std::size_t(bins), Boxf{});
  b.enter.assign(std::size_t(bins), 0);
  b.exit.assign(std::size_t(bins), 0);
  return b;
}

// The bounds of a piece, rounded outward to float and kept inside the reference box.
Boxf piece_bounds(const Boxd& piece, const Boxf& box) {
  return intersect(round_outward(piece), box);
}

// The bounds of the pieces of a convex polygon p between the planes of bins b0 .. b1 on `axis`:
// a piece's extreme points are p's corners inside its slab and the points where p's edges cross
// its two planes. So each corner is placed once and each edge meets the planes it crosses, which
// is O(corners + planes) where splitting p plane after plane is O(corners * planes). A corner
// on a plane belongs to both slabs; `piece[b - b0]` receives slab b's bounds.
void slab_bounds(const Polygon& p, const SpatialBins& grid, int axis, int b0, int b1, Boxd* piece) {
  // The slab of x among b0 .. b1: the division's guess, corrected by comparing with the planes
  // themselves (the division can round across one); and whether x lies on the slab's low plane.
  const double inv_width = 1.0 / double(grid.width);  // the guess only: the planes decide
  auto slab = [&](double x, bool& on_plane) {
    const double u = (x - double(grid.lo)) * inv_width;
    int b = int(std::clamp(u, double(b0), double(b1)));
    while (b > b0 && x < double(grid.plane(b))) --b;
    while (b < b1 && x >= double(grid.plane(b + 1))) ++b;
    on_plane = b > b0 && x == double(grid.plane(b));
    return b;
  };
  int s[Polygon::kMaxCorners];
  for (int i = 0; i < p.n; ++i) {
    bool on = false;
    s[i] = slab(p.v[i][axis], on);
    piece[s[i] - b0].extend(p.v[i]);
    if (on) piece[s[i] - 1 - b0].extend(p.v[i]);
  }
  for (int i = 0; i < p.n; ++i) {
    const int j = i + 1 == p.n ? 0 : i + 1;
    if (s[i] == s[j]) continue;
    const Vec3d &a = s[i] < s[j] ? p.v[i] : p.v[j], &c = s[i] < s[j] ? p.v[j] : p.v[i];
    for (int b = std::min(s[i], s[j]) + 1; b <= std::max(s[i], s[j]); ++b) {
      const double plane = grid.plane(b), da = a[axis] - plane, dc = c[axis] - plane;
      if (!(da < 0 && dc > 0)) continue;  // a corner on the plane is placed already
      Vec3d x = a + (c - a) * (da / (da - dc));
      x[axis] = plane;
      piece[b - 1 - b0].extend(x);
      piece[b - b0].extend(x);
    }
  }
}

// Chops each reference at the bin planes it crosses: the piece of its triangle inside the
// reference box (one clip), then that piece's bounds in each slab.
void bin_pieces(std::span<const Reference> refs, const std::vector<Triangle>& tris, int axis,
                int bins, SpatialBins& out) {
  std::vector<Boxd> piece(static_cast<std::size_t>(bins));
  for (const Reference& r : refs) {
    const int b0 = bin_of(out, bins, r.bounds.lo[axis]), b1 = bin_of(out, bins, r.bounds.hi[axis]);
    ++out.enter[std::size_t(b0)];
    ++out.exit[std::size_t(b1)];
    if (b0 == b1) {
      out.bounds[std::size_t(b0)].extend(r.bounds);
      continue;
    }
    const Triangle& t = tris[r.tri];
    const Polygon p = r.bounds.contains(t.bounds()) ? to_polygon(t) : clip(t, Boxd(r.bounds));
    std::fill_n(piece.begin(), b1 - b0 + 1, Boxd{});
    slab_bounds(p, out, axis, b0, b1, piece.data());
    for (int b = b0; b <= b1; ++b) {
      Boxf box = piece_bounds(piece[std::size_t(b - b0)], r.bounds);
      if (b > b0) box.lo[axis] = std::max(box.lo[axis], out.plane(b));
      if (b < b1) box.hi[axis] = std::min(box.hi[axis], out.plane(b + 1));
      out.bounds[std::size_t(b)].extend(box);
    }
  }
}

}  // namespace

std::optional<SpatialBins> spatial_bins(const NodeInfo& node, const std::vector<Triangle>& tris,
                                        int axis, int bins) {
  SpatialBins grid;
  grid.lo = node.bounds.lo[axis];
  const float extent = node.bounds.hi[axis] - grid.lo;
  grid.width = extent / float(bins);
  if (!std::isfinite(extent) || !(grid.width > 0) || !std::isfinite(1.0f / grid.width))
    return std::nullopt;
  auto fill = [&](std::size_t b, std::size_t e) {
    SpatialBins out = empty_bins(grid, bins);
    bin_pieces(node.refs.subspan(b, e - b), tris, axis, bins, out);
    return out;
  };
  constexpr std::size_t kChunk = 16384;
  if (node.size() <= 2 * kChunk) return fill(0, node.size());
  return parallel_reduce(node.size(), kChunk, empty_bins(grid, bins), fill,
                         [&](SpatialBins& acc, SpatialBins&& p) {
                           for (std::size_t i = 0; i < std::size_t(bins); ++i) {
                             acc.bounds[i].extend(p.bounds[i]);
                             acc.enter[i] += p.enter[i];
                             acc.exit[i] += p.exit[i];
                           }
                         });
}

namespace {

using Straddler = std::pair<Reference, BoxSplit>;  // a reference and its pieces on both sides

// SBVH reference unsplitting (Stich et al. 2009, sec. 4.4): a reference that crosses the plane
// goes whole to one side when that costs less SAH than a piece on each. The paper's greedy pass:
// each straddler is weighed against the sides as they stand after the ones before it. Where the
// plane barely cuts a triangle this saves the reference and, often, box area.
void place_straddlers(const std::vector<Straddler>& straddlers, bool unsplit,
                      std::vector<Reference>& left, std::vector<Reference>& right) {
  Boxf bl, br;
  for (const Reference& r : left) bl.extend(r.bounds);
  for (const Reference& r : right) br.extend(r.bounds);
  for (const auto& [whole, piece] : straddlers) {
    bl.extend(piece.left);
    br.extend(piece.right);
  }
  double nl = double(left.size() + straddlers.size()),
         nr = double(right.size() + straddlers.size());
  auto area = [](const Boxf& b) { return double(b.area()); };
  for (const auto& [whole, piece] : straddlers) {
    const double split = area(bl) * nl + area(br) * nr;
    const double to_left = area(Boxf(bl).extend(whole.bounds)) * nl + area(br) * (nr - 1);
    const double to_right = area(bl) * (nl - 1) + area(Boxf(br).extend(whole.bounds)) * nr;
    if (unsplit && to_left < split && to_left <= to_right) {
      left.push_back(whole);
      bl.extend(whole.bounds);
      nr -= 1;
    } else if (unsplit && to_right < split) {
      right.push_back(whole);
      br.extend(whole.bounds);
      nl -= 1;
    } else {
      left.push_back({piece.left, whole.tri});
      right.push_back({piece.right, whole.tri});
    }
  }
}

}  // namespace

Children spatial_partition(const NodeInfo& node, const std::vector<Triangle>& tris,
                           const SpatialPlane& plane, bool unsplit) {
  const int axis = plane.axis;
  const float pos = plane.pos;
  std::vector<Reference> left, right;
  std::vector<Straddler> straddlers;
  for (const Reference& r : node.refs) {
    if (r.bounds.hi[axis] <= pos) {
      left.push_back(r);
    } else if (r.bounds.lo[axis] >= pos) {
      right.push_back(r);
    } else {
      const BoxSplit s = split_reference(tris[r.tri], r.bounds, axis, pos);
      if (!s.left.empty() && !s.right.empty())
        straddlers.push_back({r, s});
      else if (!s.left.empty())
        left.push_back({s.left, r.tri});
      else if (!s.right.empty())
        right.push_back({s.right, r.tri});
    }
  }
  place_straddlers(straddlers, unsplit, left, right);
  // Rounding can leave a side empty; the median split always makes progress.
  if (left.empty() || right.empty()) {
    const MedianSplit m = median_split(node);
    return partition_by_rank(node, m.axis, m.rank);
  }
  Children c;
  c.storage = std::move(left);
  const std::size_t k = c.storage.size();
  c.storage.insert(c.storage.end(), right.begin(), right.end());
  const std::span<Reference> all(c.storage);
  c.left = make_node_info(all.first(k), node.depth + 1);
  c.right = make_node_info(all.subspan(k), node.depth + 1);
  return c;
}

}  // namespace epobvh
