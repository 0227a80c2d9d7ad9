#include "epobvh/builder/epo_cost.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "epobvh/builder/binned_search.h"
#include "epobvh/core/clip.h"
#include "epobvh/core/parallel.h"

namespace epobvh {

namespace {

// A mark per triangle, one array per thread, for set membership in O(1) where sorting a node's
// triangles cost more than the rest of its foreign list. Each call hands out two values no
// triangle holds yet. Its user must not wait on other tasks while it reads the marks (a task run
// meanwhile on this thread would take fresh values and overwrite them).
std::uint32_t* fresh_marks(std::size_t triangles, std::uint32_t& first) {
  thread_local std::vector<std::uint32_t> marks;
  thread_local std::uint32_t next = 1;
  if (marks.size() < triangles || next > UINT32_MAX - 2) {
    marks.assign(std::max(triangles, marks.size()), 0);
    next = 1;
  }
  first = next;
  next += 2;
  return marks.data();
}

void grids(const Boxf& b, int h, SlabGrid* grid) {
  for (int k = 0; k < 3; ++k) grid[k] = SlabGrid(b.lo[k], b.hi[k], h);
}

// Adds a triangle's (or a clipped piece's) histograms on the three axes through add(k, slab, a).
template <typename Add>
void triangle_slabs3(const Triangle& t, double area, const SlabGrid* grid, Add&& add) {
  for (int k = 0; k < 3; ++k)
    triangle_slabs(t.v0[k], t.v1[k], t.v2[k], area, grid[k],
                   [&](int s, double a) { add(k, s, a); });
}
// A polygon of known area and bounds: on an axis where it lies in one slab, its area goes there
// whole, and the fan is made only for the axes that need it.
template <typename Add>
void polygon_slabs3(const Polygon& p, double area, const Boxd& bounds, const SlabGrid* grid,
                    Add&& add) {
  std::optional<PolygonFan> fan;
  for (int k = 0; k < 3; ++k) {
    const int s0 = grid[k].slab(bounds.lo[k]);
    if (s0 == grid[k].slab(bounds.hi[k])) {
      add(k, s0, area);
      continue;
    }
    if (!fan) fan.emplace(p);
    polygon_slabs(*fan, k, grid[k], [&](int s, double a) { add(k, s, a); });
  }
}

// est(T, B): T's area times the fractions of it in B's range on each axis.
double estimate(const Slabs3& t, int h, const SlabGrid* grid, const Boxf& b) {
  if (b.empty() || !(t.area > 0)) return 0.0;
  double est = t.area;
  for (int k = 0; k < 3 && est > 0; ++k)
    est *= slab_range(t.axis(k, h), grid[k], b.lo[k], b.hi[k]) / t.area;
  return est;
}

// est(Q(X), B) of a side X: its histogram on its axis, evenly spread over its box on the others.
double estimate(const EpoBin& x, const SlabGrid* grid, const Boxf& b) {
  if (b.empty() || x.axis < 0 || !(x.slabs.area > 0)) return 0.0;
  const int a = x.axis;
  double est =
      slab_range({x.slabs.v.data(), std::size_t(grid[a].slabs)}, grid[a], b.lo[a], b.hi[a]);
  for (int k = 0; k < 3; ++k) {
    const double lo = x.box.lo[k], hi = x.box.hi[k];
    if (k == a || !(hi > lo)) continue;
    const double inside = std::min(double(b.hi[k]), hi) - std::max(double(b.lo[k]), lo);
    est *= std::clamp(inside / (hi - lo), 0.0, 1.0);
  }
  return est;
}

// Whether triangle t (bounds tb) can have positive area in box b, which its bounds overlap: not
// where the overlap is a plane that t crosses (a crossing triangle meets a plane in a segment);
// a triangle lying in that plane keeps its area (boxes are closed).
bool may_have_area(const Boxf& tb, const Boxf& b) {
  for (int k = 0; k < 3; ++k)
    if ((tb.lo[k] == b.hi[k] || tb.hi[k] == b.lo[k]) && tb.lo[k] < tb.hi[k]) return false;
  return true;
}

// A chunk of a foreign list: its triangles and their histograms.
struct ForeignPart {
  std::vector<ForeignTriangle> list;
  Slabs3 slabs;
};

}  // namespace

int EpoCost::slabs_for(std::size_t n) const {
  return alpha > 0 && n >= min_refs ? std::min(bins_for(bins, n), kMaxSlabs) : 0;
}

EpoContext EpoCost::context(const NodeInfo& node, const State& s, int node_bins) const {
  EpoContext ctx;
  if (!(alpha > 0) || node.size() < min_refs) return ctx;
  ctx.h = std::min(node_bins, kMaxSlabs);
  grids(node.bounds, ctx.h, ctx.grid);
  if (s.h == ctx.h) {  // handed down on this node's grid
    ctx.foreign = s.foreign_slabs;
    return ctx;
  }
  ctx.foreign.area = s.foreign_area;
  const Boxd box(node.bounds);
  for (const ForeignTriangle& f : s.foreign)
    polygon_slabs3(clip((*triangles)[f.tri], box), f.area, Boxd(f.piece), ctx.grid,
                   [&](int k, int i, double a) { ctx.foreign.v[std::size_t(k * ctx.h + i)] += a; });
  return ctx;
}

EpoItem EpoCost::measure(const Context& ctx, const Reference& r) const {
  EpoItem item;
  item.box = r.bounds;
  if (ctx.h == 0) return item;
  // A reference to a whole triangle needs no clipping, and no look-up of the triangle on an axis
  // where it lies in one slab; a piece (after a spatial split or a pre-split) is the triangle
  // clipped to the reference's box.
  const Triangle& t = (*triangles)[r.tri];
  const bool own_box = unique_refs || r.bounds == t.bounds();
  const bool whole = own_box || r.bounds.contains(t.bounds());
  Polygon piece;
  if (!whole) piece = clip(t, Boxd(r.bounds));
  std::optional<PolygonFan> fan;
  item.area = whole ? (*areas)[r.tri] : piece.area();
  if (!(item.area > 0)) return item;
  for (int k = 0; k < 3; ++k) {
    const int s0 = item.s0[k] = ctx.grid[k].slab(r.bounds.lo[k]);
    const int last = ctx.grid[k].slab(r.bounds.hi[k]) - s0;
    item.n[k] = last + 1;
    double* v = item.v[k];
    if (last == 0) {
      v[0] = item.area;
    } else if (own_box) {
      // The triangle spans the reference's slabs, each of them once.
      triangle_slabs(t.v0[k], t.v1[k], t.v2[k], item.area, ctx.grid[k],
                     [&](int s, double a) { v[std::clamp(s - s0, 0, last)] = a; });
    } else {
      for (int i = 0; i <= last; ++i) v[i] = 0.0;
      auto add = [&](int s, double a) { v[std::clamp(s - s0, 0, last)] += a; };
      if (whole)
        triangle_slabs(t.v0[k], t.v1[k], t.v2[k], item.area, ctx.grid[k], add);
      else
        polygon_slabs(fan ? *fan : fan.emplace(piece), k, ctx.grid[k], add);
    }
  }
  return item;
}

void EpoCost::add(const Context&, Bin& b, const Item& item) const {
  b.SahBin::add(item.box);
  b.slabs.area += item.area;
  const int k = b.axis;
  double* dst = b.slabs.v.data() + item.s0[k];
  for (int i = 0; i < item.n[k]; ++i) dst[i] += item.v[k][i];
}

void EpoCost::merge(const Context& ctx, Bin& b, const Bin& o) const {
  b.SahBin::merge(o);
  b.slabs.area += o.slabs.area;
  for (int i = 0; i < ctx.h; ++i) b.slabs.v[std::size_t(i)] += o.slabs.v[std::size_t(i)];
}

std::pair<double, double> EpoCost::overlaps(const Context& ctx, const Bin& l, const Bin& r) const {
  if (ctx.h == 0) return {0.0, 0.0};
  const Boxf both = intersect(l.box, r.box);
  return {estimate(ctx.foreign, ctx.h, ctx.grid, l.box) + estimate(r, ctx.grid, both),
          estimate(ctx.foreign, ctx.h, ctx.grid, r.box) + estimate(l, ctx.grid, both)};
}

double EpoCost::weight(std::size_t n) const {
  return depth_weight ? subtree_cost_per_area(n, sah.cost, max_leaf) : sah.cost.c_i * double(n);
}

namespace {

// A candidate of a child's foreign list: a triangle and the bounds of the part of it that can lie
// in the child's box (the piece in the parent's box, or the triangle's box).
struct Candidate {
  std::uint32_t tri;
  bool whole;   // `piece` is the whole triangle
  double area;  // of the piece; 0: not known
  Boxf piece;   // empty: not known
};

std::vector<Candidate> foreign_candidates(const std::vector<double>& areas, const EpoState& parent,
                                          const NodeInfo& child, const NodeInfo& sibling,
                                          bool unique) {
  std::vector<Candidate> cand;
  cand.reserve(parent.foreign.size() + sibling.size());
  for (const ForeignTriangle& f : parent.foreign)
    if (f.piece.overlaps(child.bounds)) cand.push_back({f.tri, f.whole, f.area, f.piece});
  if (unique) {
    // A reference's box is its triangle's.
    for (const Reference& r : sibling.refs)
      if (r.bounds.overlaps(child.bounds)) cand.push_back({r.tri, true, areas[r.tri], r.bounds});
    return cand;
  }
  // In reference order, as in the unique case, so that a tree without duplicated references is
  // the same bits either way. A piece's box may not hold all of the triangle that reaches into the
  // child's box, so the whole triangle is the candidate, once.
  std::uint32_t mine = 0;
  std::uint32_t* mark = fresh_marks(areas.size(), mine);
  const std::uint32_t taken = mine + 1;
  for (const Reference& r : child.refs) mark[r.tri] = mine;
  for (const Reference& r : sibling.refs) {
    if (mark[r.tri] == mine || mark[r.tri] == taken) continue;
    mark[r.tri] = taken;
    cand.push_back({r.tri, false, 0.0, Boxf{}});
  }
  return cand;
}

}  // namespace

namespace {

// Adds a piece of known area that lies in the child's box to its foreign list, if that needs no
// clipping: where the piece lies in one slab on every axis, or is a whole triangle. Returns false
// where the piece must be clipped.
bool add_contained(const Triangle* triangles, const Candidate& c, int h, const SlabGrid* grid,
                   ForeignPart& out) {
  auto add = [&](int k, int j, double x) { out.slabs.v[std::size_t(k * h + j)] += x; };
  int s0[3], single = 0;
  bool one[3];
  for (int k = 0; k < 3 && h > 0; ++k) {
    s0[k] = grid[k].slab(c.piece.lo[k]);
    one[k] = s0[k] == grid[k].slab(c.piece.hi[k]);
    single += one[k];
  }
  if (h > 0 && single < 3 && !c.whole) return false;
  out.list.push_back({c.tri, c.whole, c.area, c.piece});
  if (h == 0) return true;
  const Triangle& t = triangles[c.tri];
  for (int k = 0; k < 3; ++k) {
    if (one[k]) {
      add(k, s0[k], c.area);
      continue;
    }
    triangle_slabs(t.v0[k], t.v1[k], t.v2[k], c.area, grid[k],
                   [&](int s, double a) { add(k, s, a); });
  }
  return true;
}

// Adds the piece of triangle t (candidate c) inside the child's box to the foreign list, clipping
// it, if it has area.
void add_clipped(const Triangle& t, double t_area, const Candidate& c, const Boxf& child, int h,
                 const SlabGrid* grid, ForeignPart& out) {
  const Boxf tb = t.bounds();
  if (!tb.overlaps(child) || !may_have_area(tb, child)) return;
  auto add = [&](int k, int j, double x) { out.slabs.v[std::size_t(k * h + j)] += x; };
  if (child.contains(tb)) {
    const double a = t_area;
    if (!(a > 0)) return;
    out.list.push_back({c.tri, true, a, tb});
    if (h > 0) triangle_slabs3(t, a, grid, add);
    return;
  }
  const Polygon p = clip(t, Boxd(child));
  const double a = p.area();
  if (!(a > 0)) return;
  const Boxd bounds = p.bounds();
  out.list.push_back({c.tri, false, a, round_outward(bounds)});
  if (h > 0) polygon_slabs3(p, a, bounds, grid, add);
}

}  // namespace

EpoState child_foreign(const std::vector<Triangle>& triangles, const std::vector<double>& areas,
                       const EpoState& parent, const NodeInfo& child, const NodeInfo& sibling,
                       bool unique, int h) {
  // Candidates: the parent's foreign triangles, then the sibling's outside Q(child) (for object
  // splits the sides share no triangle; spatial splits put straddling triangles on both).
  const std::vector<Candidate> cand = foreign_candidates(areas, parent, child, sibling, unique);
  EpoState s;
  s.h = h;
  SlabGrid grid[3];
  if (h > 0) grids(child.bounds, h, grid);
  auto scan = [&](std::size_t b, std::size_t e) {
    ForeignPart out;
    out.list.reserve(e - b);
    for (std::size_t i = b; i < e; ++i) {
      const Candidate& c = cand[i];
      const bool inside = !c.piece.empty() && c.area > 0 && child.bounds.contains(c.piece);
      if (!inside || !add_contained(triangles.data(), c, h, grid, out))
        add_clipped(triangles[c.tri], areas[c.tri], c, child.bounds, h, grid, out);
    }
    return out;
  };
  // Chunks scanned in parallel, then joined in chunk order into a list allocated once: growing
  // one list chunk by chunk reallocated it, and faulting in the fresh pages of each copy cost
  // more than the copies.
  constexpr std::size_t kChunk = 4096;
  const std::size_t chunks = (cand.size() + kChunk - 1) / kChunk;
  std::vector<ForeignPart> parts(chunks);
  if (chunks == 1)
    parts[0] = scan(0, cand.size());
  else
    parallel_chunks(cand.size(), kChunk,
                    [&](std::size_t b, std::size_t e) { parts[b / kChunk] = scan(b, e); });
  if (chunks == 1) {
    s.foreign = std::move(parts[0].list);
  } else {
    std::size_t total = 0;
    for (const ForeignPart& p : parts) total += p.list.size();
    s.foreign.reserve(total);
    for (const ForeignPart& p : parts)
      s.foreign.insert(s.foreign.end(), p.list.begin(), p.list.end());
  }
  for (const ForeignPart& p : parts)
    for (std::size_t i = 0; i < s.foreign_slabs.v.size(); ++i) s.foreign_slabs.v[i] += p.slabs.v[i];
  for (const ForeignTriangle& f : s.foreign) s.foreign_area += f.area;
  s.foreign_slabs.area = s.foreign_area;
  return s;
}

std::pair<EpoState, EpoState> EpoCost::child_states(
    const NodeInfo&, const State& s, const Children& c,
    const std::optional<std::pair<Note, Note>>& notes) const {
  auto state = [&](const NodeInfo& child, const NodeInfo& sibling, const Note* note) {
    EpoState x;
    if (child.size() >= min_refs)
      x = child_foreign(*triangles, *areas, s, child, sibling, unique_refs,
                        slabs_for(child.size()));
    x.estimate = note ? *note : x.foreign_area;
    return x;
  };
  return {state(c.left, c.right, notes ? &notes->first : nullptr),
          state(c.right, c.left, notes ? &notes->second : nullptr)};
}

}  // namespace epobvh
