#pragma once
// Reinsertion optimisation of any tree (Bittner, Hapala and Havran 2013) steered by the predictor
// p = (1 - alpha) SAH + alpha EPO instead of the SAH alone: remove a node X (its parent P goes, its
// sibling takes P's place) and insert it as the sibling of the node T where p drops most, under a
// new node N. The SAH's branch and bound on the induced cost finds the best few positions T; with
// alpha > 0 the exact change of p picks among them, so EPO enters where a subtree goes, not only
// whether a move is kept. Only the nodes between the two positions and their lowest common
// ancestor, N and P change their box or Q(n), so a move's EPO change is a few exact area queries
// (SurfaceIndex). docs/builder.md has the details.
//
// With `treelet`, treelet restructuring (Karras and Aila 2013) under the same p takes over when
// reinsertion gains no more: small treelets of subtrees and of the references of the leaves they
// open rebuilt in their best topology, references regrouped into leaves where that is cheaper
// (docs/builder.md, "Treelets").
//
// The moves are made one after another in a fixed order (OptSchedule::sequential), or in batches
// (OptSchedule::batched, Meister and Bittner 2018): every node of a round is given its best move
// on the same tree, in parallel, and the moves that rewire disjoint nodes are made together, the
// best first; the blocked ones are searched again on the changed tree, in further batches. A
// batch that does not lower p is undone and its nodes moved sequentially. Either way the tree
// is the same for any thread count, unless a time limit stops the run (then it depends on the
// machine's speed).

#include <cmath>
#include <cstddef>
#include <functional>
#include <vector>

#include "epobvh/builder/options.h"
#include "epobvh/core/bvh.h"
#include "epobvh/core/cost.h"
#include "epobvh/core/triangle.h"

namespace epobvh {

// Treelet sizes: 3, the least with a topology to change; 8, whose dynamic programme holds 2^8
// subsets.
inline constexpr int kMinTreeletLeaves = 3, kMaxTreeletLeaves = 8;

struct ReinsertionOptions {
  CostConstants cost;
  double alpha = 0.5;  // 0: the SAH alone, with no EPO work at all
  int iterations = 8;  // rounds at most
  int candidates = 4;  // positions of least SAH whose exact p is compared (alpha > 0)
  OptSchedule schedule = OptSchedule::sequential;
  // Batched: batches per round at most. After a batch, the nodes whose moves conflicted with
  // better ones are searched again on the changed tree and batched again; 0: until none is left,
  // 1: the single batch of Meister and Bittner.
  int batch_passes = 0;
  // A round removes and reinserts a slice of this share of the nodes, ranked by their terms of p,
  // the costliest first. A round that gains less than min_gain of p moves on to the next slice;
  // after the last slice the optimiser stops.
  double batch = 0.05;
  double min_gain = 1e-3;
  // Treelet restructuring (Karras and Aila 2013) under p, 0: none. When reinsertion has gained
  // little on every slice, and in the last round, a round rebuilds the treelet of up to this many
  // subtrees and opened leaves' references (3 to 8) below every inner node in its best topology,
  // references regrouped into leaves of at most max_leaf; if that gains, reinsertion starts
  // again from the costliest slice.
  int treelet = 0;
  int max_leaf = 4;
  double time_limit = 0;  // seconds; 0: none. A limit makes the tree depend on the machine.
  // The measured-cost acceptance: when set, a round is kept only if this cost of the tree (the
  // caller's measurement, say the counting traversal's cost on a training ray set) drops below
  // the last kept tree's; otherwise the round is undone and the next slice of nodes is tried.
  // The builder cannot trace rays (it does not depend on metrics/), hence a callback.
  std::function<double(const Bvh&)> measured_cost;
};

// The objective's terms. epo is 0 when alpha is 0 (not computed).
struct Objective {
  double sah = 0, epo = 0, p = 0;
};

struct ReinsertionRound {
  int round = 0;          // 1-based
  std::size_t moves = 0;  // or, in a treelet round, the treelets rebuilt
  bool treelets = false;
  Objective objective;  // the optimiser's bookkeeping after the round (or its undoing)
  double seconds = 0;   // since the start
  // With measured_cost: the round's tree's measured cost, and whether the round was kept.
  double measured = NAN;
  bool accepted = true;
  // Batched: the batches made, the proposals that gained in them (of which a batch makes those
  // that lock no node a better one locked and are still valid), and fell_back: a batch did not
  // lower p, so it was undone and its nodes moved one by one (among the `moves`).
  std::size_t batches = 0, proposed = 0;
  bool fell_back = false;
};

struct ReinsertionResult {
  Bvh bvh;
  Objective input, output;  // exact, of the input tree and of the tree returned
  // The optimiser's incremental bookkeeping of its last tree: output's terms, where every
  // triangle lies whole in the one leaf that references it (with duplicated or clipped references
  // the moves are scored as if each reference's piece were a triangle of its own).
  Objective tracked;
  std::vector<ReinsertionRound> rounds;
  std::size_t moves = 0;  // of the rounds kept
  // With measured_cost: the measured cost of the input and of the tree returned.
  double input_measured = NAN, output_measured = NAN;
  bool kept_input = false;  // the optimised tree was not better (floating error): bvh is the input
};

// `progress` is called after every round.
ReinsertionResult optimize_reinsertion(
    const Bvh& bvh, const std::vector<Triangle>& triangles, const ReinsertionOptions& options,
    const std::function<void(const ReinsertionRound&)>& progress = nullptr);

// The reinsertion options of the build options (opt_alpha, opt_iterations, opt_candidates,
// opt_schedule).
ReinsertionOptions reinsertion_options(const BuildOptions& o);

// One treelet round under the SAH alone, on treelets of `leaves` subtrees and references: the
// last step of the spatial builders (final_treelet). The SAH needs no area queries, so it costs
// a fraction of the build.
Bvh final_treelet_round(const Bvh& bvh, const std::vector<Triangle>& triangles,
                        const CostConstants& cost, int leaves, int max_leaf);

}  // namespace epobvh
