#pragma once
// The SAH+EPO split cost of the `epo` builder (issue 5): the second implementation of SplitCost,
// beside SahCost. A split of node P into L and R scores
//   (1 - alpha) * SAH term / A_root + alpha * EPO term / A_P
// with the SAH term SahCost's, c_t A(P) + c_i (A(L)|L| + A(R)|R|), and the EPO term
//   c_t Area(F_P ∩ B_P) + w(|L|) Area((S \ Q(L)) ∩ B_L) + w(|R|) Area((S \ Q(R)) ∩ B_R),
// the node's own overlap (exact: F_P is its foreign list) plus the children's (estimated by the
// search, EpoCandidate). A_root and A_P are the predictor's normalisations (metrics/predictor.h),
// so alpha means the predictor's. The cost is computed times A_root, which keeps alpha = 0 the same
// bits as SahCost (docs/builder.md derives it and lists the approximations).
//
// The per-node state is the foreign list: the triangles outside Q(n) with a piece of positive area
// in B_n, and that area. A child's list is built exactly from its parent's plus the sibling's
// triangles, so summing C_n * Area over the tree gives the exact EPO.

#include <cstdint>
#include <memory>
#include <mutex>
#include <utility>
#include <vector>

#include "epobvh/builder/split_cost.h"
#include "epobvh/core/cost.h"
#include "epobvh/core/triangle.h"

namespace epobvh {

struct ForeignTriangle {
  std::uint32_t tri = 0;
  double area = 0;  // Area(tri ∩ B_n)
};

struct EpoState {
  std::vector<ForeignTriangle> foreign;
  double foreign_area = 0;  // Area((S \ Q(n)) ∩ B_n), the sum over `foreign`
  // References this subtree may still add by spatial splits: the root gets the whole budget and
  // every split shares what is left between the children by their sizes (Embree's scheme), which
  // keeps the tree independent of the order in which parallel subtrees are built.
  double budget = 0;
};

// A candidate with the search's estimates of the children's overlap, Area((S \ Q(X)) ∩ B_X).
struct EpoCandidate : Candidate {
  double left_overlap = 0, right_overlap = 0;
};

// What the builder records per node, for reporting its estimate beside the exact EPO: the overlap
// the search estimated when it chose the split that made the node, and the exact overlap of its
// foreign list. Nodes are identified by (box, reference count).
class EpoLog {
 public:
  struct Entry {
    Boxf bounds;
    std::uint32_t size = 0;
    double value = 0;
  };
  void add_estimate(const Boxf& b, std::size_t size, double v);
  void add_exact(const Boxf& b, std::size_t size, double v, std::size_t foreign);
  // Sorted by (box, size) for lookups.
  std::vector<Entry> estimates() const;
  std::vector<Entry> exact() const;
  std::size_t foreign_entries() const { return foreign_total_; }

 private:
  mutable std::mutex m_;
  std::vector<Entry> estimates_, exact_;
  std::size_t foreign_total_ = 0;
};

// The value logged for (box, size), or nullptr.
const EpoLog::Entry* find_entry(const std::vector<EpoLog::Entry>& sorted, const Boxf& b,
                                std::uint32_t size);

struct EpoCost {
  using State = EpoState;

  CostConstants cost;
  double alpha = 0;
  double scale = 0;          // A_root / A_P: the EPO term's weight relative to the SAH term's
  bool depth_weight = true;  // w(|X|) depth-aware (else c_i |X|)
  int max_leaf = 4;
  double budget = 0;        // extra references spatial splits may add to the whole tree
  bool unique_refs = true;  // one reference per triangle (no pre-splits, no spatial splits)
  const std::vector<Triangle>* triangles = nullptr;
  EpoLog* log = nullptr;  // optional

  State root_state(const NodeInfo&) const { return {{}, 0.0, budget}; }

  double leaf_cost(const NodeInfo& node, const State& s) const {
    const double c = cost.c_i * double(node.size());
    return (1 - alpha) * c * double(node.bounds.area()) + alpha * scale * c * s.foreign_area;
  }

  // Without an overlap estimate the children's terms count as zero.
  double split_cost(const NodeInfo& node, const State& s, const Candidate& c) const {
    return split_cost(node, s, EpoCandidate{c});
  }

  double split_cost(const NodeInfo& node, const State& s, const EpoCandidate& c) const {
    const double sah = cost.c_t * double(node.bounds.area()) +
                       cost.c_i * (double(c.left.area()) * double(c.left_count) +
                                   double(c.right.area()) * double(c.right_count));
    const double epo = cost.c_t * s.foreign_area + weight(c.left_count) * c.left_overlap +
                       weight(c.right_count) * c.right_overlap;
    return (1 - alpha) * sah + alpha * scale * epo;
  }

  // The weight of a child's overlap: c_i |X| if it were a leaf. A large child is no leaf, and a
  // ray through its overlap visits about a root-to-leaf path of it, whence the depth-aware weight
  // min(c_i |X|, c_t (1 + 2 log2(|X| / L)) + c_i L) of issue 5 (L = max leaf).
  double weight(std::size_t n) const;

  std::pair<State, State> child_states(const NodeInfo& node, const State& s,
                                       const Children& children) const;
};
static_assert(SplitCost<EpoCost>);

// The foreign list of `child` (sibling of `sibling`) under a parent with foreign list `parent`:
// the parent's foreign triangles and the sibling's triangles outside Q(child), each kept when its
// piece in the child's box has positive area. `unique`: every triangle has one reference, so the
// sides share none. Deterministic, in parallel for long lists.
EpoState child_foreign(const std::vector<Triangle>& triangles, const EpoState& parent,
                       const NodeInfo& child, const NodeInfo& sibling, bool unique);

}  // namespace epobvh
