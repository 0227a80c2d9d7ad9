#include "epobvh/builder/epo_search.h"

#include <algorithm>
#include <cmath>
#include <span>

#include "epobvh/builder/epo_slabs.h"
#include "epobvh/core/parallel.h"

namespace epobvh {

// A surface's chopped area histograms on the three axes of a node's box.
struct Slabs3 {
  int h = 0;
  const double* v = nullptr;  // [k][s], 3 * h values
  std::span<const double> axis(int k) const { return {v + k * h, std::size_t(h)}; }
};

namespace {

// The node's histograms: per candidate axis a and centre bin b, the chopped areas of the
// references in that bin on every axis k; and those of the node's foreign surface.
struct NodeSlabs {
  SlabGrid grid[3];
  int bins = 0, h = 0;
  std::vector<double> refs;     // [a][b][k][s]
  std::vector<double> foreign;  // [k][s]

  // Slabs per axis: fewer than bins, since every slab plane a triangle crosses costs two clips.
  static constexpr int kMaxSlabs = 16;

  NodeSlabs(const NodeInfo& node, int bins_) : bins(bins_), h(std::min(bins_, kMaxSlabs)) {
    for (int k = 0; k < 3; ++k) grid[k] = SlabGrid(node.bounds.lo[k], node.bounds.hi[k], h);
    refs.assign(std::size_t(3 * bins * 3 * h), 0.0);
    foreign.assign(std::size_t(3 * h), 0.0);
  }
  std::size_t at(int a, int b, int k, int s) const {
    return std::size_t(((a * bins + b) * 3 + k) * h + s);
  }
};

// Chops one piece of surface on the three axes of `grid`, calling add(k, s, area).
template <typename GetPolygon, typename Add>
void chop3(GetPolygon&& polygon, double area, const Boxd& b, const SlabGrid* grid, Add&& add) {
  for (int k = 0; k < 3; ++k)
    chop(polygon, area, b.lo[k], b.hi[k], k, grid[k], [&](int s, double x) { add(k, s, x); });
}

void add_refs(std::span<const Reference> refs, const std::vector<Triangle>& tris,
              const BinMapping& map, NodeSlabs& ns, std::vector<double>& out) {
  Polygon p;
  for (const Reference& r : refs) {
    const Triangle& t = tris[r.tri];
    // A reference to a whole triangle needs no clipping; a piece (after a spatial split or a
    // pre-split) is the triangle clipped to the reference's box.
    const bool whole = r.bounds.contains(t.bounds());
    bool have = false;
    auto polygon = [&]() -> const Polygon& {
      if (!have) p = whole ? to_polygon(t) : clip(t, Boxd(r.bounds));
      have = true;
      return p;
    };
    const double area = whole ? t.area() : polygon().area();
    if (area <= 0) continue;
    const int bin[3] = {map.bin(r, 0), map.bin(r, 1), map.bin(r, 2)};
    chop3(polygon, area, Boxd(r.bounds), ns.grid, [&](int k, int s, double x) {
      for (int a = 0; a < 3; ++a) out[ns.at(a, bin[a], k, s)] += x;
    });
  }
}

void fill(const NodeInfo& node, const EpoState& state, const std::vector<Triangle>& tris,
          const BinMapping& map, NodeSlabs& ns) {
  constexpr std::size_t kChunk = 16384;
  const std::size_t n = node.size();
  if (n <= 2 * kChunk) {
    add_refs(node.refs, tris, map, ns, ns.refs);
  } else {
    std::vector<std::vector<double>> part((n + kChunk - 1) / kChunk,
                                          std::vector<double>(ns.refs.size(), 0.0));
    parallel_chunks(n, kChunk, [&](std::size_t b, std::size_t e) {
      add_refs(node.refs.subspan(b, e - b), tris, map, ns, part[b / kChunk]);
    });
    for (const auto& p : part)
      for (std::size_t i = 0; i < p.size(); ++i) ns.refs[i] += p[i];
  }
  const Boxd box(node.bounds);
  for (const ForeignTriangle& f : state.foreign) {
    const Polygon p = clip(tris[f.tri], box);
    chop3([&]() -> const Polygon& { return p; }, f.area, p.bounds(), ns.grid,
          [&](int k, int s, double x) { ns.foreign[std::size_t(k * ns.h + s)] += x; });
  }
}

// est(T, B): T's area times the fractions of it in B's range on each axis.
double estimate(const Slabs3& t, const SlabGrid* grid, const Boxf& b) {
  if (b.empty()) return 0.0;
  double total = 0, est = 1;
  for (int k = 0; k < 3; ++k) {
    double tk = 0;
    for (double x : t.axis(k)) tk += x;
    if (!(tk > 0)) return 0.0;
    if (k == 0) total = tk;
    est *= slab_range(t.axis(k), grid[k], b.lo[k], b.hi[k]) / tk;
  }
  return total * est;
}

// SBVH's spatial bins on one axis: the bounds of the pieces of the references in each bin, and
// how many references start and end in each.
struct SpatialBins {
  BinArray<Boxf> bounds;
  BinArray<std::uint32_t> enter, exit;

  explicit SpatialBins(int bins) {
    for (int i = 0; i < bins; ++i) {
      bounds[i] = Boxf{};
      enter[i] = exit[i] = 0;
    }
  }
  void merge(const SpatialBins& o, int bins) {
    for (int i = 0; i < bins; ++i) {
      bounds[i].extend(o.bounds[i]);
      enter[i] += o.enter[i];
      exit[i] += o.exit[i];
    }
  }
};

struct SpatialGrid {
  float lo = 0, width = 0;
  int bins = 0;
  float plane(int i) const { return lo + width * float(i); }
  int bin(float x) const { return std::clamp(int((x - lo) / width), 0, bins - 1); }
};

void spatial_bin(std::span<const Reference> refs, const std::vector<Triangle>& tris, int axis,
                 const SpatialGrid& g, SpatialBins& out) {
  for (const Reference& r : refs) {
    const int b0 = g.bin(r.bounds.lo[axis]), b1 = g.bin(r.bounds.hi[axis]);
    ++out.enter[b0];
    ++out.exit[b1];
    Boxf cur = r.bounds;
    for (int b = b0; b < b1; ++b) {
      const BoxSplit s = split_reference(tris[r.tri], cur, axis, g.plane(b + 1));
      out.bounds[b].extend(s.left);
      cur = s.right;
    }
    out.bounds[b1].extend(cur);
  }
}

SpatialBins spatial_bins(const NodeInfo& node, const std::vector<Triangle>& tris, int axis,
                         const SpatialGrid& g) {
  constexpr std::size_t kChunk = 16384;
  SpatialBins bins(g.bins);
  const std::size_t n = node.size();
  if (n <= 2 * kChunk) {
    spatial_bin(node.refs, tris, axis, g, bins);
    return bins;
  }
  std::vector<SpatialBins> part((n + kChunk - 1) / kChunk, SpatialBins(g.bins));
  parallel_chunks(n, kChunk, [&](std::size_t b, std::size_t e) {
    spatial_bin(node.refs.subspan(b, e - b), tris, axis, g, part[b / kChunk]);
  });
  for (const SpatialBins& p : part) bins.merge(p, g.bins);
  return bins;
}

}  // namespace

void EpoSearch::find_spatial(const NodeInfo& node, const EpoCost& cost, const EpoState& state,
                             const Slabs3* foreign, const SlabGrid* grid,
                             std::optional<Split>& best) const {
  const int nb = bins_for(node.size());
  for (int axis = 0; axis < 3; ++axis) {
    const float lo = node.bounds.lo[axis], extent = node.bounds.hi[axis] - lo;
    const SpatialGrid g{lo, extent / float(nb), nb};
    if (!(g.width > 0) || !std::isfinite(1.0f / g.width)) continue;
    const SpatialBins b = spatial_bins(node, *triangles, axis, g);
    BinArray<Boxf> suffix;
    BinArray<std::size_t> suffix_exit;
    Boxf acc;
    std::size_t n = 0;
    for (int i = nb - 1; i > 0; --i) {
      suffix[i] = acc.extend(b.bounds[i]);
      suffix_exit[i] = n += b.exit[i];
    }
    EpoCandidate c;
    for (int i = 1; i < nb; ++i) {
      c.left.extend(b.bounds[i - 1]);
      c.left_count += b.enter[i - 1];
      c.right = suffix[i];
      c.right_count = suffix_exit[i];
      if (c.left_count == 0 || c.right_count == 0) continue;
      if (double(c.left_count + c.right_count - node.size()) > state.budget) continue;
      if (foreign) {
        c.left_overlap = estimate(*foreign, grid, c.left);
        c.right_overlap = estimate(*foreign, grid, c.right);
      }
      const double s = cost.split_cost(node, state, c);
      if (!best || s < best->cost) {
        best = Split{BinMapping(node, 1), axis, 0, s, c.left_overlap, c.right_overlap};
        best->spatial_split = true;
        best->pos = g.plane(i);
      }
    }
  }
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

Children EpoSearch::partition_spatial(const NodeInfo& node, const Split& split) const {
  const int axis = split.axis;
  const float pos = split.pos;
  std::vector<Reference> left, right;
  std::vector<Straddler> straddlers;
  for (const Reference& r : node.refs) {
    if (r.bounds.hi[axis] <= pos) {
      left.push_back(r);
    } else if (r.bounds.lo[axis] >= pos) {
      right.push_back(r);
    } else {
      const BoxSplit s = split_reference((*triangles)[r.tri], r.bounds, axis, pos);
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
    const int a = node.centers.largest_axis();
    return partition_by_rank(node, a, node.size() / 2);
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

std::optional<EpoSearch::Split> EpoSearch::find(const NodeInfo& node, const EpoCost& cost,
                                                const EpoState& state) const {
  const BinMapping map(node, bins_for(node.size()));
  Bins b(map.bins);
  bin_references(node, map, b);
  // alpha = 0 scores the SAH alone: the histograms are not needed.
  const bool epo = cost.alpha > 0;
  std::optional<NodeSlabs> ns;
  if (epo) {
    ns.emplace(node, map.bins);
    fill(node, state, *triangles, map, *ns);
  }
  const int h = epo ? ns->h : 0, h3 = 3 * h;
  const Slabs3 foreign{h, epo ? ns->foreign.data() : nullptr};
  std::vector<double> suffix_slabs(epo ? std::size_t(map.bins * h3) : 0), prefix(h3);
  std::optional<Split> best;
  Boxf best_left, best_right;
  for (int axis = 0; axis < 3; ++axis) {
    if (map.scale[axis] == 0.0f) continue;
    // The candidates of BinnedSearch, and the EPO histograms summed over the same suffixes.
    const BinSweep sw(b, axis, map.bins);
    const int m = sw.m;
    for (int j = m - 1; epo && j > 0; --j) {
      double* sj = &suffix_slabs[std::size_t(j * h3)];
      const double* bin = &ns->refs[ns->at(axis, sw.used[j], 0, 0)];
      for (int i = 0; i < h3; ++i) sj[i] = bin[i] + (j + 1 < m ? sj[i + h3] : 0.0);
    }
    std::fill(prefix.begin(), prefix.end(), 0.0);
    EpoCandidate c;
    for (int j = 1; j < m; ++j) {
      c.left.extend(b.bounds[axis][sw.used[j - 1]]);
      c.left_count += b.count[axis][sw.used[j - 1]];
      c.right = sw.suffix[j];
      c.right_count = sw.suffix_count[j];
      if (epo) {
        const double* bin = &ns->refs[ns->at(axis, sw.used[j - 1], 0, 0)];
        for (int i = 0; i < h3; ++i) prefix[std::size_t(i)] += bin[i];
        const Boxf both = intersect(c.left, c.right);
        const Slabs3 right{h, &suffix_slabs[std::size_t(j * h3)]};
        const Slabs3 left{h, prefix.data()};
        c.left_overlap = estimate(foreign, ns->grid, c.left) + estimate(right, ns->grid, both);
        c.right_overlap = estimate(foreign, ns->grid, c.right) + estimate(left, ns->grid, both);
      }
      const double s = cost.split_cost(node, state, c);
      if (!best || s < best->cost) {
        best = Split{map, axis, sw.used[j], s, c.left_overlap, c.right_overlap};
        best_left = c.left;
        best_right = c.right;
      }
    }
  }
  if (spatial && best && state.budget >= 1 && node.size() > 1) {
    // SBVH's test: spatial splits pay where the best object split's boxes overlap.
    if (double(intersect(best_left, best_right).area()) > overlap_threshold * root_area)
      find_spatial(node, cost, state, epo ? &foreign : nullptr, epo ? ns->grid : nullptr, best);
  }
  return best;
}

Children EpoSearch::partition(const NodeInfo& node, const Split& split) const {
  Children c = split.spatial_split ? partition_spatial(node, split)
                                   : partition_by(node, [&](const Reference& r) {
                                       return split.map.bin(r, split.axis) < split.bin;
                                     });
  if (log) {
    log->add_estimate(c.left.bounds, c.left.size(), split.left_overlap);
    log->add_estimate(c.right.bounds, c.right.size(), split.right_overlap);
  }
  return c;
}

}  // namespace epobvh
