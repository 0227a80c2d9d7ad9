#pragma once
// The SAH+EPO split cost of the `epo` builder, the second implementation of SplitCost beside
// SahCost, which it contains. A split of node P into L and R scores
//   (1 - alpha) * SAH term / A_root + alpha * EPO term / A_P
// with the SAH term SahCost's, and the EPO term
//   c_t Area(F_P ∩ B_P) + w(|L|) O_L + w(|R|) O_R,   O_X = Area((S \ Q(X)) ∩ B_X),
// the node's own overlap (exact: F_P is its foreign list) plus the children's, estimated from area
// histograms (epo_slabs.h):
//   O_L ≈ est(F_P, B_L) + est(Q(R), B_L ∩ B_R),   O_R ≈ est(F_P, B_R) + est(Q(L), B_L ∩ B_R),
// est(T, B) = Area(T) * prod_k (fraction of T's area in B's range on axis k). The foreign surface
// has histograms on all three axes; a side has one on the axis of its split only, where the
// overlap B_L ∩ B_R is a thin slab and the spread matters most, and is taken as even over its box
// on the other two (which keeps a bin a third of the size and its sums a third of the work).
// A_root and A_P are the predictor's normalisations (metrics/predictor.h), so alpha means the
// predictor's. The cost is computed times A_root: with alpha = 0 it is SahCost's value to the bit
// (docs/builder.md).
//
// The per-node state is the foreign list: the triangles outside Q(n) with a piece of positive area
// in B_n, and that area. A child's list is built exactly from its parent's plus the sibling's
// triangles, so summing C_n * Area over the nodes of at least `min_refs` references gives their
// exact EPO.

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <utility>
#include <vector>

#include "epobvh/builder/epo_slabs.h"
#include "epobvh/builder/sah_cost.h"
#include "epobvh/core/triangle.h"

namespace epobvh {

// Slabs per axis of the histograms: at most this many (fewer for small nodes, which have few bins).
inline constexpr int kMaxSlabs = 16;

// A surface's area histograms on the three axes of a node's box, h slabs each, and its area.
struct Slabs3 {
  std::array<double, 3 * kMaxSlabs> v{};
  double area = 0;
  std::span<const double> axis(int k, int h) const { return {v.data() + k * h, std::size_t(h)}; }
};

struct ForeignTriangle {
  std::uint32_t tri = 0;
  bool whole = false;  // tri lies in B_n
  double area = 0;     // Area(tri ∩ B_n)
  // The bounds of tri ∩ B_n: a child's box that misses it needs no clipping, and one that contains
  // it holds the same piece, of the same area.
  Boxf piece;
};

// A foreign list in the chunks it was built in, in order: a child's list is scanned from its
// parent's chunk by chunk in parallel, and keeping the chunks spares copying every entry into one
// list (on large nodes that copy, into fresh pages, cost more than the scan).
using ForeignChunk = std::vector<ForeignTriangle>;
struct ForeignList {
  std::vector<ForeignChunk> chunks;

  std::size_t size() const {
    std::size_t n = 0;
    for (const auto& c : chunks) n += c.size();
    return n;
  }
  template <typename F>
  void for_each(F&& f) const {
    for (const auto& c : chunks)
      for (const ForeignTriangle& t : c) f(t);
  }
};

struct EpoState {
  ForeignList foreign;
  double foreign_area = 0;  // Area((S \ Q(n)) ∩ B_n), the sum over `foreign`
  Slabs3 foreign_slabs;     // the foreign surface's histograms on the node's grid, of h slabs
  int h = 0;                // 0: not computed
  double estimate = 0;      // O_n as the parent's search estimated it (exact where none did)
};

// The node's slab grids, and its foreign surface on them.
struct EpoContext {
  SlabGrid grid[3];
  int h = 0;  // 0: alpha = 0, nothing to estimate
  Slabs3 foreign;
};

// A surface's area histogram on one axis of a node's box, and its area.
struct Slabs1 {
  std::array<double, kMaxSlabs> v{};
  double area = 0;
};

// A bin: SahCost's, and the area histogram of the references in it on the bin's axis (-1: none,
// a side of a spatial split).
struct EpoBin : SahBin {
  int axis = -1;
  Slabs1 slabs;
};

// One reference's area in the slabs it reaches: on axis k, v[k][0 .. n[k]) from slab s0[k].
struct EpoItem {
  Boxf box;
  double area = 0;
  int s0[3] = {0, 0, 0}, n[3] = {0, 0, 0};
  double v[3][kMaxSlabs];
};

struct EpoCost {
  using State = EpoState;
  using Context = EpoContext;
  using Bin = EpoBin;
  using Item = EpoItem;
  using Note = double;  // the estimated overlap O_X of a side

  SahCost sah;
  double alpha = 0;
  double scale = 0;          // A_root / A_P: the EPO term's weight relative to the SAH term's
  bool depth_weight = true;  // w(|X|) depth-aware (else c_i |X|)
  int max_leaf = 4;
  // Nodes of fewer references are split by the SAH term alone: they carry no foreign list and
  // score no overlap (their estimates steer little and cost the most, being the most numerous).
  std::size_t min_refs = 1;
  // Nodes of at least this many are scored by the SAH term alone too, but keep their foreign list
  // (without histograms) for their descendants: with object splits the estimate steers the
  // splits of the smaller nodes only, and the large ones' references are the most to measure.
  std::size_t large_refs = SIZE_MAX;
  int bins = 32;            // the search's, which sizes the histograms
  bool unique_refs = true;  // one reference per triangle (no pre-splits, no spatial splits)
  const std::vector<Triangle>* triangles = nullptr;
  const std::vector<double>* areas = nullptr;  // of the triangles

  // Below min_refs the cost is the SAH term alone, to the bit: the recursion hands such nodes to
  // that cheaper cost (top_down.h).
  using Handoff = ScaledSahCost;
  bool hands_off(const NodeInfo& node) const { return node.size() < min_refs; }
  Handoff handoff() const {
    Handoff h;
    h.sah = sah;
    h.share = 1 - alpha;
    return h;
  }

  bool scores_epo(std::size_t n) const { return alpha > 0 && n >= min_refs && n < large_refs; }

  State root_state(const NodeInfo&) const { return {}; }
  Context context(const NodeInfo& node, const State& s, int bins) const;
  Bin empty_bin(const Context&, int axis) const {
    Bin b;
    b.axis = axis;
    return b;
  }
  Item measure(const Context& ctx, const Reference& r) const;
  void add(const Context& ctx, Bin& b, const Item& item) const;
  void merge(const Context& ctx, Bin& b, const Bin& o) const;
  // A spatial split's sides share the straddling triangles, and the pieces of a triangle that only
  // one side references lie on that side of the plane: neither side holds surface of the other in
  // the other's box, so a side's overlap is est(F_P, B_X) alone (no reference histogram).
  Bin piece_side(const Context&, const Boxf& box, std::size_t n) const {
    Bin b;
    b.box = box;
    b.count = std::uint32_t(n);
    return b;
  }

  double leaf_cost(const NodeInfo& node, const State& s) const {
    const double c = sah.cost.c_i * double(node.size());
    return (1 - alpha) * sah.leaf_cost(node) + alpha * scale * c * s.foreign_area;
  }
  double split_cost(const NodeInfo& node, const State& s, const Context& ctx, const Bin& l,
                    const Bin& r) const {
    const double epo = ctx.h == 0 ? 0.0 : epo_term(s, ctx, l, r);
    return (1 - alpha) * sah.split_cost(node, l, r) + alpha * scale * epo;
  }
  std::pair<Note, Note> notes(const NodeInfo&, const State&, const Context& ctx, const Bin& l,
                              const Bin& r) const {
    return overlaps(ctx, l, r);
  }
  std::pair<State, State> child_states(const NodeInfo& node, const State& s, const Children& c,
                                       const std::optional<std::pair<Note, Note>>& notes) const;

  // The weight of a child's overlap: c_i |X| if it were a leaf. A large child is no leaf, and a
  // ray through its overlap visits about a root-to-leaf path of it, whence the depth-aware weight
  // min(c_i |X|, c_t (1 + 2 log2(|X| / L)) + c_i L) (L = max leaf).
  double weight(std::size_t n) const;
  // The histograms' slabs per axis of a node of n references (0: alpha = 0, none).
  int slabs_for(std::size_t n) const;

 private:
  std::pair<double, double> overlaps(const Context& ctx, const Bin& l, const Bin& r) const;
  double epo_term(const State& s, const Context& ctx, const Bin& l, const Bin& r) const {
    const auto [ol, orr] = overlaps(ctx, l, r);
    return sah.cost.c_t * s.foreign_area + weight(l.count) * ol + weight(r.count) * orr;
  }
};
static_assert(SplitCost<EpoCost>);

inline const SahCost& sah_part(const EpoCost& c) { return c.sah; }
inline double sah_share(const EpoCost& c) { return 1 - c.alpha; }

// The foreign list of `child` (sibling of `sibling`) under a parent with foreign list `parent`:
// the parent's foreign triangles and the sibling's triangles outside Q(child), each kept when its
// piece in the child's box has positive area, with that piece's histograms on a grid of h slabs
// of the child's box. `areas`: the triangles'. `unique`: every triangle has one reference, so the
// sides share none.
// Deterministic, in parallel for long lists.
EpoState child_foreign(const std::vector<Triangle>& triangles, const std::vector<double>& areas,
                       const EpoState& parent, const NodeInfo& child, const NodeInfo& sibling,
                       bool unique, int h);

}  // namespace epobvh
