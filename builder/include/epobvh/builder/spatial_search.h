#pragma once
// Spatial splits as a layer over any object split search, as Embree's HeuristicArraySpatialSAH
// wraps its object binner: SBVH (Stich, Friedrich and Dietrich 2009) under whatever SplitCost the
// object search uses. With SahCost it is the `sbvh` baseline; with EpoCost the `epo` builder's
// spatial mode.
//
// Spatial splits are tried where the best object split's children boxes overlap by more than
// `overlap_threshold` of A(root) (SBVH's alpha), on equal bins of the node's box; each reference
// is chopped into the bins it crosses with split_reference (exact clipping). A spatial split adds
// the references that straddle its plane, and pays `price` for each in the comparison with the
// object split: one price for the whole tree, so duplicates go where they reduce the cost most per
// reference wherever that is in the tree (docs/builder.md, "Reference price"). Applying it, a
// straddling reference may go whole to one side (SBVH's reference unsplitting).

#include <cmath>
#include <cstdint>
#include <mutex>
#include <optional>
#include <utility>
#include <vector>

#include "epobvh/builder/binned_search.h"
#include "epobvh/core/triangle.h"

namespace epobvh {

struct SpatialOptions {
  double overlap_threshold = 1e-5;  // of A(root)
  double price = 0;                 // per added reference, in the cost's (area-weighted) units
  bool unsplit = true;
};

// The spatial splits one build applied: each one's cost reduction per added reference (before the
// price) and the references it added. Filled concurrently, read sorted, so it is the same for any
// thread count.
class SpatialLog {
 public:
  struct Entry {
    double gain_per_ref;
    std::uint32_t added;
    auto operator<=>(const Entry&) const = default;
  };
  void add(Entry e);
  std::vector<Entry> sorted() const;  // by decreasing gain

 private:
  mutable std::mutex m_;
  std::vector<Entry> entries_;
};

struct SpatialPlane {
  int axis = 0;
  float pos = 0;
};

// SBVH's spatial bins on one axis of a node's box: the bounds of the pieces of the references in
// each bin, and how many references start and end in each.
struct SpatialBins {
  std::vector<Boxf> bounds;
  std::vector<std::uint32_t> enter, exit;
  float lo = 0, width = 0;

  float plane(int i) const { return lo + width * float(i); }
};

// The spatial bins of `node` on `axis` (nullopt where the axis cannot be cut into `bins`).
std::optional<SpatialBins> spatial_bins(const NodeInfo& node, const std::vector<Triangle>& tris,
                                        int axis, int bins);

// Splits `node` at `plane`, re-clipping the straddling references; with `unsplit`, a straddling
// reference goes whole to one side where that costs less SAH. Falls back to the median split if
// rounding leaves a side empty.
Children spatial_partition(const NodeInfo& node, const std::vector<Triangle>& tris,
                           const SpatialPlane& plane, bool unsplit);

template <SplitCost C, typename Object = BinnedSearch<C>>
struct SpatialSearch {
  using Note = typename C::Note;
  Object object;
  SpatialOptions options;
  double root_area = 0;
  const std::vector<Triangle>* triangles = nullptr;
  SpatialLog* log = nullptr;  // optional

  struct Split {
    typename Object::Split object;      // applied unless a spatial split won
    std::optional<SpatialPlane> plane;  // the spatial split that won
    double cost = 0;
    std::pair<Note, Note> notes;
    double gain_per_ref = 0;
  };

  // The same layer, with the same options and log, over the object search under another cost.
  template <SplitCost F>
  requires requires(const Object& o) { o.template rebind<F>(); }
  auto rebind() const {
    auto o = object.template rebind<F>();
    return SpatialSearch<F, decltype(o)>{o, options, root_area, triangles, log};
  }

  std::optional<Split> find(const NodeInfo& node, const C& cost,
                            const typename C::State& state) const {
    BinVector<Split> best = candidates(node, cost, state, 1);
    if (best.empty()) return std::nullopt;
    return std::move(best.front());
  }

  // The k cheapest object splits and the best spatial split, if it beats the best object split:
  // at most k, cheapest first, the first what find() returns.
  BinVector<Split> candidates(const NodeInfo& node, const C& cost, const typename C::State& state,
                              std::size_t k) const {
    const typename C::Context ctx = cost.context(node, state, object.bins_for(node.size()));
    BinVector<Split> out;
    auto take = [&](const typename Object::Split& o) {
      out.push_back(Split{o, std::nullopt, o.cost, o.notes});
    };
    if (k == 1) {  // the builders' hot path
      if (auto o = object.find(node, cost, state, ctx)) take(*o);
    } else {
      for (const auto& o : object.candidates(node, cost, state, ctx, k)) take(o);
    }
    if (out.empty()) return out;
    Split s = out.front();
    // SBVH's test: spatial splits pay where the best object split's boxes overlap.
    const double overlap = double(intersect(s.object.left, s.object.right).area());
    if (node.size() > 1 && overlap > options.overlap_threshold * root_area)
      for (int axis = 0; axis < 3; ++axis) try_axis(node, cost, state, ctx, axis, s);
    if (s.plane) {
      if (out.size() == k) out.pop_back();
      out.insert(out.begin(), std::move(s));
    }
    return out;
  }

  Children partition(const NodeInfo& node, const Split& split) const {
    if (!split.plane) return object.partition(node, split.object);
    Children c = spatial_partition(node, *triangles, *split.plane, options.unsplit);
    const std::size_t total = c.left.size() + c.right.size();
    if (log && total > node.size())
      log->add({split.gain_per_ref, std::uint32_t(total - node.size())});
    return c;
  }

 private:
  // Scores the planes of one axis and keeps the best in `s` if it beats what `s` holds.
  void try_axis(const NodeInfo& node, const C& cost, const typename C::State& state,
                const typename C::Context& ctx, int axis, Split& s) const {
    const int nb = object.bins_for(node.size());
    const std::optional<SpatialBins> b = spatial_bins(node, *triangles, axis, nb);
    if (!b) return;
    std::vector<Boxf> suffix(static_cast<std::size_t>(nb));
    std::vector<std::size_t> suffix_exit(static_cast<std::size_t>(nb));
    Boxf acc;
    std::size_t n = 0;
    for (int i = nb - 1; i > 0; --i) {
      suffix[std::size_t(i)] = acc.extend(b->bounds[std::size_t(i)]);
      suffix_exit[std::size_t(i)] = n += b->exit[std::size_t(i)];
    }
    Boxf left;
    std::size_t left_count = 0;
    for (int i = 1; i < nb; ++i) {
      left.extend(b->bounds[std::size_t(i - 1)]);
      left_count += b->enter[std::size_t(i - 1)];
      const std::size_t right_count = suffix_exit[std::size_t(i)];
      if (left_count == 0 || right_count == 0) continue;
      const typename C::Bin l = cost.piece_side(ctx, left, left_count);
      const typename C::Bin r = cost.piece_side(ctx, suffix[std::size_t(i)], right_count);
      const double added = double(left_count + right_count - node.size());
      const double raw = cost.split_cost(node, state, ctx, l, r);
      const double priced = raw + options.price * added;
      if (!(priced < s.cost)) continue;
      s.plane = SpatialPlane{axis, b->plane(i)};
      s.cost = priced;
      s.notes = cost.notes(node, state, ctx, l, r);
      s.gain_per_ref = added > 0 ? (s.object.cost - raw) / added : INFINITY;
    }
  }
};

}  // namespace epobvh
