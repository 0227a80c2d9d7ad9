#pragma once
// The reinsertion optimiser's working tree and its state, shared by reinsertion.cpp (the moves)
// and treelets.cpp (treelet restructuring): internal to the builder library.

#include <tbb/enumerable_thread_specific.h>

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <vector>

#include "epobvh/builder/reinsertion.h"
#include "epobvh/builder/surface_index.h"

namespace epobvh::reinsertion {

constexpr std::uint32_t kNone = UINT32_MAX;

// The tree with parent links. Node ids are the input's indices; a move reuses P's id for N. The
// leaves a treelet makes append their references to refs.
struct Tree {
  std::vector<Boxf> box;
  std::vector<std::array<std::uint32_t, 2>> child;
  std::vector<std::uint32_t> parent, first, count;  // a leaf's references: refs[first, +count)
  std::vector<std::uint32_t> refs;
  std::uint32_t root = 0;

  bool leaf(std::uint32_t n) const { return count[n] > 0; }
  // A leaf's triangles.
  std::span<const std::uint32_t> leaf_refs(std::uint32_t n) const {
    return {refs.data() + first[n], count[n]};
  }
  int slot(std::uint32_t n) const { return child[parent[n]][0] == n ? 0 : 1; }
  std::uint32_t sibling(std::uint32_t n) const { return child[parent[n]][1 - slot(n)]; }
};

// With room for `spare` more nodes.
Tree to_tree(const Bvh& bvh, std::size_t spare = 0);
// The room the tree's arrays keep for the nodes treelets add: they rarely add many, and the
// arrays are then not moved while they do.
inline std::size_t spare_ids(const Bvh& bvh, const ReinsertionOptions& o) {
  return o.treelet > 0 ? bvh.nodes.size() / 16 : 0;
}
std::vector<std::uint32_t> preorder(const Tree& t);
// Depth-first, children side by side: the layout of core/bvh.h. `ids` receives the tree's node
// id of every slot.
Bvh to_bvh(const Tree& t, const Bvh& input, std::vector<std::uint32_t>& ids);

// A place to insert X: as the sibling of `node`, at SAH cost `sah` (c_t A(N) plus the growth of
// the ancestors, unnormalised).
struct Position {
  std::uint32_t node = kNone;
  double sah = 0;
  double epo = 0;     // the change of the unnormalised EPO sum, when alpha > 0
  double in_box = 0;  // Area(S ∩ B_N)
};

// The working memory of one search at a time: X's removal as an overlay on the shared tree (G's
// child P read as S, the boxes and sums of G..root refit without X), so that the tree is never
// changed to score a move and many moves can be scored at once, one Scratch per thread. A mark
// counts when it carries the current stamp: nothing is cleared between moves.
struct Scratch {
  explicit Scratch(std::size_t n)
      : path_stamp(n, 0), path_slot(n), above_target(n, 0), memo_stamp(n, 0), memo(n) {}

  struct Refit {
    std::uint32_t node;
    Boxf box;
    double own;
  };
  std::uint32_t x = kNone, p = kNone, s = kNone, g = kNone;
  std::vector<Refit> path;  // G..root without X
  std::uint32_t move = 0, candidate = 0;
  std::vector<std::uint32_t> path_stamp, path_slot, above_target, memo_stamp;
  std::vector<double> memo;  // Area(S ∩ B) of the node's box-to-be in this move

  void next_move() {
    if (++move != 0) return;
    std::ranges::fill(path_stamp, 0);
    std::ranges::fill(memo_stamp, 0);
    move = 1;
  }
  void next_candidate() {
    if (++candidate != 0) return;
    std::ranges::fill(above_target, 0);
    candidate = 1;
  }
};

// One Scratch per thread, made on first use.
using Workspace = tbb::enumerable_thread_specific<Scratch>;

// The best move found for X: beside `target`, changing p by `gain` (< 0). `locks`: the nodes the
// move rewires, X, P, S, G, the target and its parent (Meister and Bittner 2018); moves of one
// batch lock disjoint sets.
struct Proposal {
  std::uint32_t x = kNone, target = kNone;
  double gain = 0;
  std::array<std::uint32_t, 6> locks{};
};

class Reinserter {
 public:
  // `in_box`: Area(S ∩ B_n) of the input's boxes (alpha > 0).
  Reinserter(const Bvh& bvh, const std::vector<Triangle>& triangles, const SurfaceIndex* index,
             const std::vector<double>& in_box, const ReinsertionOptions& o);

  // Removes X and inserts it where p drops most; false (and the tree unchanged) when no place
  // is better than its own.
  bool move(std::uint32_t x, Scratch& sc);
  // move() of each node in turn until `stop` says so; the moves made.
  std::size_t sequential_round(std::span<const std::uint32_t> nodes, Scratch& sc,
                               const std::function<bool()>& stop);
  // Meister and Bittner 2018: every node's best move on the same tree, in parallel, then the
  // non-conflicting ones by gain; the nodes of the others again on the changed tree, until none
  // is left (or options.batch_passes). A batch that does not lower p is undone and its nodes
  // moved sequentially. Into log.moves, .proposed, .batches and .fell_back.
  void batched_round(std::span<const std::uint32_t> nodes, Workspace& w, ReinsertionRound& log,
                     const std::function<bool()>& stop);
  // Treelet restructuring (Karras and Aila 2013) under p: every inner node, lowest first, is the
  // root of a treelet of up to `leaves` subtrees and opened leaves' references, rebuilt in its
  // topology of least p; the treelets changed.
  std::size_t treelet_round(int leaves);
  // The nodes to move in a round: the largest terms of p first.
  std::vector<std::uint32_t> costliest(std::size_t k) const;
  Objective tracked() const;
  const Tree& tree() const { return t_; }
  double area_in_box(std::uint32_t n) const { return in_box_[n]; }

 private:
  double c_n(std::uint32_t n) const { return t_.leaf(n) ? o_.cost.c_i * t_.count[n] : o_.cost.c_t; }
  // C_n (Area(S ∩ B_n) - Area(Q(n) ∩ B_n)) from the node's current sums.
  double term(std::uint32_t n) const { return c_n(n) * (in_box_[n] - own_[n]); }
  double area(std::uint32_t n) const { return double(t_.box[n].area()); }
  // The tree as if sc.x were removed.
  const Boxf& box(std::uint32_t n, const Scratch& sc) const {
    return sc.path_stamp[n] == sc.move ? sc.path[sc.path_slot[n]].box : t_.box[n];
  }
  double own(std::uint32_t n, const Scratch& sc) const {
    return sc.path_stamp[n] == sc.move ? sc.path[sc.path_slot[n]].own : own_[n];
  }
  double area(std::uint32_t n, const Scratch& sc) const { return double(box(n, sc).area()); }
  std::uint32_t parent(std::uint32_t n, const Scratch& sc) const {
    return n == sc.s ? sc.g : t_.parent[n];
  }
  std::uint32_t child(std::uint32_t n, int i, const Scratch& sc) const {
    const std::uint32_t c = t_.child[n][i];
    return c == sc.p ? sc.s : c;
  }
  void remove(std::uint32_t x, Scratch& sc) const;
  std::vector<Position> search(std::uint32_t x, const Scratch& sc) const;
  double position_sah(std::uint32_t x, std::uint32_t target, const Scratch& sc) const;
  struct Change {
    std::uint32_t node;
    double in_box;
  };
  void score_epo(std::uint32_t x, Position& pos, Scratch& sc,
                 std::vector<Change>* changes = nullptr) const;
  double query(std::uint32_t n, const Boxf& b, Scratch& sc) const;
  Proposal propose(std::uint32_t x, Scratch& sc, std::vector<Change>* changes) const;

  // A treelet's leaves are subtrees of the tree kept whole, or single references of the tree's
  // leaves it opened; its inner nodes (inner[0] its root) and opened leaves give their ids to the
  // nodes it is rebuilt with.
  struct TreeletLeaf {
    std::uint32_t node = kNone;  // a subtree, or the leaf the reference came from
    std::uint32_t ref = kNone;   // an opened leaf's reference: its index in t_.refs
    Boxf box;
    double own = 0;
  };
  // The references a treelet leaf would bring to a leaf: 1 for a piece, a leaf's count, 0 for
  // an inner subtree (which cannot join one).
  std::uint32_t leaf_size(const TreeletLeaf& l) const {
    return l.ref != kNone ? 1 : t_.leaf(l.node) ? t_.count[l.node] : 0;
  }
  struct Treelet {
    std::vector<TreeletLeaf> leaves;
    std::vector<std::uint32_t> inner, opened;
  };
  // A treelet's new topology in preorder: kept subtrees, new inner nodes and new leaves.
  struct PlanNode {
    std::uint32_t kept = kNone;  // a subtree placed as it is
    Boxf box = {};
    double own = 0, in_box = 0;
    std::uint32_t first = 0, count = 0;  // a new leaf's references: Plan::refs[first, +count)
    bool leaf = false;
  };
  struct Plan {
    std::vector<PlanNode> nodes;
    std::vector<std::uint32_t> refs;
    std::vector<std::uint32_t> ids;  // the ids the rebuilt nodes may take
  };
  struct TreeletScratch;
  void treelet(std::uint32_t root, int leaves, Treelet& tl) const;
  TreeletLeaf piece(std::uint32_t leaf, std::uint32_t ref) const;
  void subsets(const Treelet& tl, std::uint32_t root, TreeletScratch& ts) const;
  double solve(int k, TreeletScratch& ts) const;
  double replaced(const Treelet& tl) const;
  Plan plan(const Treelet& tl, const TreeletScratch& ts) const;
  std::optional<Plan> restructure(std::uint32_t root, int leaves, TreeletScratch& ts) const;
  void apply_plan(const Plan& plan, std::uint32_t root);
  void distinct_refs(const Treelet& tl, std::uint32_t s, std::vector<std::uint32_t>& r) const;
  void distinct_counts(const Treelet& tl, TreeletScratch& ts) const;

  void reserve_ids(std::size_t more);  // of own_, in_box_ and term_
  std::uint32_t new_id();

  void refit_up(std::uint32_t from);
  void detach(std::uint32_t x);
  void attach(std::uint32_t x, std::uint32_t target);
  void apply(const std::vector<Change>& changes);

  // A batch's nodes as they were before it, to find what changed and to undo it.
  struct Saved {
    std::uint32_t node;
    Boxf box;
    std::array<std::uint32_t, 2> child;
    std::uint32_t parent;
    double own, in_box, term;
  };
  std::vector<Proposal> independent(std::vector<Proposal> proposals, std::size_t& gaining,
                                    std::vector<std::uint32_t>& blocked) const;
  std::vector<std::uint32_t> batch(std::span<const std::uint32_t> nodes, Workspace& w,
                                   ReinsertionRound& log, const std::function<bool()>& stop);
  bool still_valid(const Proposal& pr) const;
  void journal(const Proposal& pr, std::vector<Saved>& saved, std::vector<bool>& seen) const;
  void refresh(const std::vector<Saved>& saved);
  void restore(const std::vector<Saved>& saved);
  void resum();

  double p_scale_sah() const { return root_area_ > 0 ? (1 - o_.alpha) / root_area_ : 0.0; }
  double p_scale_epo() const {
    return index_ && index_->total() > 0 ? o_.alpha / index_->total() : 0.0;
  }

  const SurfaceIndex* index_;
  const std::vector<Triangle>* triangles_;
  ReinsertionOptions o_;
  Tree t_;
  std::vector<std::uint32_t> free_;  // ids treelets left without a node, taken before new ones
  std::vector<double> own_;          // sum of the areas of the reference pieces below each node
  std::vector<double> in_box_;       // Area(S ∩ B_n) of the current box
  std::vector<double> term_;         // C_n (Area(S ∩ B_n) - own_[n]), unnormalised EPO term
  double sah_sum_ = 0, epo_sum_ = 0, root_area_ = 0;
  double tolerance_ = 0;  // what a move must gain: more than rounding can
};

}  // namespace epobvh::reinsertion
