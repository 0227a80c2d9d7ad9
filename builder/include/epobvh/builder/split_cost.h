#pragma once
// The split cost: the pluggable part of the top-down recursion, as the cost model is a template
// parameter of Mitsuba 3's kd-tree builder. A cost owns the data its candidates are scored on:
//
//   State    handed from a node to its children (the EPO cost: the foreign triangles in the box);
//   Context  built once per node before its candidates are scored (what bins are measured against);
//   Item     one reference measured once, then added to a bin on every axis;
//   Bin      what a bin, a prefix or a suffix of bins accumulates; it extends SahBin, so every
//            search can read a side's box and size, and it merges exactly (deterministic sums).
//            A bin belongs to the axis it was made for: what it holds about its references'
//            spread may be along that axis only;
//   Note     what the chosen split tells each child's State (the EPO cost: its estimated overlap).
//
// A split search (binned_search.h, spatial_search.h, sweep.h, median_split.h) enumerates the
// candidate sides and asks split_cost(); the recursion compares the best with leaf_cost().
// Costs are area-weighted, a node's contribution to the unnormalised SAH sum of Aila et al. 2013
// eq. 1, so no division by a node's area is needed and a node of zero area compares cleanly.

#include <concepts>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <utility>

#include "epobvh/builder/node_info.h"

namespace epobvh {

// The part of a bin every cost has: the union of the reference boxes and their number.
struct SahBin {
  Boxf box;
  std::uint32_t count = 0;

  void add(const Boxf& b) {
    box.extend(b);
    ++count;
  }
  void merge(const SahBin& o) {
    box.extend(o.box);
    count += o.count;
  }
};

struct NoState {};
struct NoContext {};
struct NoNote {};

template <typename C>
concept SplitCost = std::copy_constructible<C> && std::movable<typename C::State> &&
    std::derived_from<typename C::Bin, SahBin> && std::copyable<typename C::Bin> &&
    requires(const C& cost, const NodeInfo& node, const typename C::State& state,
             const typename C::Context& ctx, typename C::Bin& bin, const typename C::Bin& side,
             const typename C::Item& item, const Reference& ref, const Children& children,
             const std::optional<std::pair<typename C::Note, typename C::Note>>& notes, int slabs,
             int axis) {
  { cost.root_state(node) } -> std::same_as<typename C::State>;
  // `slabs` is the search's bin count for this node: a cost may size its histograms by it.
  { cost.context(node, state, slabs) } -> std::same_as<typename C::Context>;
  { cost.empty_bin(ctx, axis) } -> std::same_as<typename C::Bin>;
  { cost.measure(ctx, ref) } -> std::same_as<typename C::Item>;
  cost.add(ctx, bin, item);
  cost.merge(ctx, bin, side);
  // A side of a spatial split, known only by its box and size (its references are pieces).
  { cost.piece_side(ctx, side.box, std::size_t(side.count)) } -> std::same_as<typename C::Bin>;
  { cost.leaf_cost(node, state) } -> std::convertible_to<double>;
  { cost.split_cost(node, state, ctx, side, side) } -> std::convertible_to<double>;
  {
    cost.notes(node, state, ctx, side, side)
    } -> std::same_as<std::pair<typename C::Note, typename C::Note>>;
  // The children's states once the split is applied; `notes` is empty for a fallback split
  // that no candidate scored.
  {
    cost.child_states(node, state, children, notes)
    } -> std::same_as<std::pair<typename C::State, typename C::State>>;
};

// A cost whose bins are plain SahBins: the searches that enumerate candidates by sorting (sweep,
// median) can only feed such a cost, so pairing them with the EPO cost does not compile.
template <typename C>
concept BoxCountCost = SplitCost<C> && std::same_as<typename C::Bin, SahBin>;

// The members of a cost without state, context or notes: a cost derives from it and adds its own
// leaf_cost and split_cost.
struct StatelessCost {
  using State = NoState;
  using Context = NoContext;
  using Note = NoNote;
  using Bin = SahBin;
  using Item = Boxf;

  State root_state(const NodeInfo&) const { return {}; }
  Context context(const NodeInfo&, const State&, int) const { return {}; }
  Bin empty_bin(const Context&, int) const { return {}; }
  Item measure(const Context&, const Reference& r) const { return r.bounds; }
  void add(const Context&, Bin& b, const Item& box) const { b.add(box); }
  void merge(const Context&, Bin& b, const Bin& o) const { b.merge(o); }
  Bin piece_side(const Context&, const Boxf& box, std::size_t n) const {
    return {box, std::uint32_t(n)};
  }
  std::pair<Note, Note> notes(const NodeInfo&, const State&, const Context&, const Bin&,
                              const Bin&) const {
    return {};
  }
  std::pair<State, State> child_states(const NodeInfo&, const State&, const Children&,
                                       const std::optional<std::pair<Note, Note>>&) const {
    return {};
  }
};

}  // namespace epobvh
