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
  ForeignChunk list;
  Slabs3 slabs;
};

}  // namespace

int EpoCost::slabs_for(std::size_t n) const {
  return scores_epo(n) ? std::min(bins_for(bins, n), kMaxSlabs) : 0;
}

EpoContext EpoCost::context(const NodeInfo& node, const State& s, int node_bins) const {
  EpoContext ctx;
  if (!scores_epo(node.size())) return ctx;
  ctx.h = std::min(node_bins, kMaxSlabs);
  grids(node.bounds, ctx.h, ctx.grid);
  if (s.h == ctx.h) {  // handed down on this node's grid
    ctx.foreign = s.foreign_slabs;
    return ctx;
  }
  ctx.foreign.area = s.foreign_area;
  const Boxd box(node.bounds);
  s.foreign.for_each([&](const ForeignTriangle& f) {
    polygon_slabs3(clip((*triangles)[f.tri], box), f.area, Boxd(f.piece), ctx.grid,
                   [&](int k, int i, double a) { ctx.foreign.v[std::size_t(k * ctx.h + i)] += a; });
  });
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

// The candidates of a child's foreign list, in order: the parent's foreign pieces that reach into
// the child's box, then the sibling's triangles outside Q(child) that may (for object splits the
// sides share no triangle; spatial splits put straddling triangles on both). Indexed by position
// in the parent's list and then in the sibling's, so that fixed ranges of it can be scanned in
// parallel without gathering the candidates first.
class Candidates {
 public:
  Candidates(const std::vector<double>& areas, const EpoState& parent, const NodeInfo& child,
             const NodeInfo& sibling, bool unique)
      : areas_(areas),
        parent_(parent.foreign),
        child_(child.bounds),
        sibling_(sibling),
        unique_(unique) {
    std::size_t n = 0;
    for (const auto& c : parent_.chunks) {
      start_.push_back(n);
      n += c.size();
    }
    start_.push_back(n);
    if (!unique) shared_out(child);
  }

  std::size_t size() const {
    return start_.back() + (unique_ ? sibling_.size() : sibling_tris_.size());
  }

  // f(candidate) for the candidates of positions [b, e).
  template <typename F>
  void scan(std::size_t b, std::size_t e, F&& f) const {
    const std::size_t parts = parent_.chunks.size();
    std::size_t c =
        std::size_t(std::upper_bound(start_.begin(), start_.end(), b) - start_.begin()) - 1;
    for (std::size_t i = b; i < e && c < parts; ++c)
      for (const std::size_t end = std::min(e, start_[c + 1]); i < end; ++i) {
        const ForeignTriangle& t = parent_.chunks[c][i - start_[c]];
        if (t.piece.overlaps(child_)) f(Candidate{t.tri, t.whole, t.area, t.piece});
      }
    const std::size_t base = start_.back();
    for (std::size_t i = std::max(b, base); i < e; ++i) {
      if (!unique_) {
        f(Candidate{sibling_tris_[i - base], false, 0.0, Boxf{}});
        continue;
      }
      const Reference& r = sibling_.refs[i - base];  // a reference's box is its triangle's
      if (r.bounds.overlaps(child_)) f(Candidate{r.tri, true, areas_[r.tri], r.bounds});
    }
  }

 private:
  // The sibling's triangles outside Q(child), each once, in reference order (as in the unique
  // case, so that a tree without duplicated references is the same bits either way). A piece's box
  // may not hold all of the triangle that reaches into the child's box, so the whole triangle is
  // the candidate.
  void shared_out(const NodeInfo& child) {
    std::uint32_t mine = 0;
    std::uint32_t* mark = fresh_marks(areas_.size(), mine);
    const std::uint32_t taken = mine + 1;
    for (const Reference& r : child.refs) mark[r.tri] = mine;
    for (const Reference& r : sibling_.refs) {
      if (mark[r.tri] == mine || mark[r.tri] == taken) continue;
      mark[r.tri] = taken;
      sibling_tris_.push_back(r.tri);
    }
  }

  const std::vector<double>& areas_;
  const ForeignList& parent_;
  Boxf child_;
  const NodeInfo& sibling_;
  bool unique_;
  std::vector<std::size_t> start_;  // of the parent's chunks, and then of the sibling's part
  std::vector<std::uint32_t> sibling_tris_;
};

// Adds a piece of known area that lies in the child's box to its foreign list, without clipping
// it again: a whole triangle's histograms are exact, a clipped piece's are spread evenly over its
// box on the axes where it spans slabs (a clip per piece and child cost more than the estimate
// gained from it).
void add_contained(const Triangle* triangles, const Candidate& c, int h, const SlabGrid* grid,
                   ForeignPart& out) {
  out.list.push_back({c.tri, c.whole, c.area, c.piece});
  for (int k = 0; k < 3 && h > 0; ++k) {
    auto add = [&](int s, double a) { out.slabs.v[std::size_t(k * h + s)] += a; };
    const double lo = c.piece.lo[k], hi = c.piece.hi[k];
    if (!c.whole) {
      interval_slabs(lo, hi, c.area, grid[k], add);
      continue;
    }
    // A whole triangle in one slab needs no look-up of its corners.
    const int s0 = grid[k].slab(lo);
    if (s0 == grid[k].slab(hi)) {
      add(s0, c.area);
    } else {
      const Triangle& t = triangles[c.tri];
      triangle_slabs(t.v0[k], t.v1[k], t.v2[k], c.area, grid[k], add);
    }
  }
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
  const Candidates cand(areas, parent, child, sibling, unique);
  EpoState s;
  s.h = h;
  SlabGrid grid[3];
  if (h > 0) grids(child.bounds, h, grid);
  auto scan = [&](std::size_t b, std::size_t e) {
    ForeignPart out;
    out.list.reserve(e - b);
    cand.scan(b, e, [&](const Candidate& c) {
      if (!c.piece.empty() && c.area > 0 && child.bounds.contains(c.piece))
        add_contained(triangles.data(), c, h, grid, out);
      else
        add_clipped(triangles[c.tri], areas[c.tri], c, child.bounds, h, grid, out);
    });
    return out;
  };
  // Fixed ranges of the candidates, scanned in parallel; each range's part of the list becomes a
  // chunk of the child's.
  constexpr std::size_t kChunk = 1024;
  const std::size_t n = cand.size(), ranges = (n + kChunk - 1) / kChunk;
  std::vector<ForeignPart> parts(ranges);
  if (ranges == 1)
    parts[0] = scan(0, n);
  else
    parallel_chunks(n, kChunk,
                    [&](std::size_t b, std::size_t e) { parts[b / kChunk] = scan(b, e); });
  for (ForeignPart& p : parts) {
    for (std::size_t i = 0; i < s.foreign_slabs.v.size(); ++i) s.foreign_slabs.v[i] += p.slabs.v[i];
    for (const ForeignTriangle& f : p.list) s.foreign_area += f.area;
    if (!p.list.empty()) s.foreign.chunks.push_back(std::move(p.list));
  }
  s.foreign_slabs.area = s.foreign_area;
  return s;
}

std::pair<EpoState, EpoState> EpoCost::child_states(
    const NodeInfo& node, const State& s, const Children& c,
    const std::optional<std::pair<Note, Note>>& scored) const {
  // A node scored by the SAH term alone estimated no overlap for its children.
  const auto& notes = scores_epo(node.size()) ? scored : std::nullopt;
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
