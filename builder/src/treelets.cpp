#include <algorithm>
#include <bit>
#include <limits>
#include <optional>

#include "epobvh/core/clip.h"
#include "epobvh/core/parallel.h"
#include "objective.h"
#include "reinserter.h"

namespace epobvh::reinsertion {

namespace {
// Whether subset s (nonzero) is one treelet leaf: std::popcount is a library call without -mpopcnt.
bool one_leaf(std::uint32_t s) { return (s & (s - 1)) == 0; }
}  // namespace

// The part of reference `ref` in leaf `leaf`: its box and area (the whole triangle, or the part
// in a clipped leaf box).
Reinserter::TreeletLeaf Reinserter::piece(std::uint32_t leaf, std::uint32_t ref) const {
  const Triangle& tri = (*triangles_)[t_.refs[ref]];
  const Boxf& b = t_.box[leaf];
  if (holds(b, tri)) return {leaf, ref, tri.bounds(), tri.area()};
  const Polygon p = clip(tri, Boxd(b));
  return {leaf, ref, intersect(round_outward(p.bounds()), b), p.area()};
}

// The treelet of `root`: its children, then, while it has fewer than `leaves` leaves, the leaf of
// largest area (ties: the smaller id) that is an inner node replaced by its children, or a leaf
// of the tree opened into its references where they fit (Karras and Aila 2013, whose leaves are
// single triangles).
void Reinserter::treelet(std::uint32_t root, int leaves, Treelet& tl) const {
  const auto whole = [&](std::uint32_t n) { return TreeletLeaf{n, kNone, t_.box[n], own_[n]}; };
  tl.leaves = {whole(t_.child[root][0]), whole(t_.child[root][1])};
  tl.inner = {root};
  tl.opened.clear();
  // An inner node adds one leaf, a leaf of the tree opened one less than its references.
  const auto expandable = [&](const TreeletLeaf& l) {
    const int room = leaves - int(tl.leaves.size());
    if (l.ref != kNone) return false;
    return t_.leaf(l.node) ? t_.count[l.node] >= 2 && int(t_.count[l.node]) - 1 <= room : room > 0;
  };
  while (true) {
    std::size_t best = tl.leaves.size();
    for (std::size_t i = 0; i < tl.leaves.size(); ++i) {
      const std::uint32_t n = tl.leaves[i].node;
      if (!expandable(tl.leaves[i])) continue;
      const std::uint32_t b = best < tl.leaves.size() ? tl.leaves[best].node : kNone;
      if (b == kNone || area(n) > area(b) || (area(n) == area(b) && n < b)) best = i;
    }
    if (best == tl.leaves.size()) break;
    const std::uint32_t n = tl.leaves[best].node;
    tl.leaves.erase(tl.leaves.begin() + std::ptrdiff_t(best));
    if (t_.leaf(n)) {
      tl.opened.push_back(n);
      for (std::uint32_t r = t_.first[n]; r < t_.first[n] + t_.count[n]; ++r)
        tl.leaves.push_back(piece(n, r));
    } else {
      tl.inner.push_back(n);
      tl.leaves.push_back(whole(t_.child[n][0]));
      tl.leaves.push_back(whole(t_.child[n][1]));
    }
  }
}

// Per subset s of a treelet's leaves (bit i: leaf i), the node that would hold them: its box,
// Area(Q(n)), Area(S ∩ B), its references if it were a leaf (0: it cannot be one), the least p of
// a subtree over them, and its best first child (0: a leaf).
struct Reinserter::TreeletScratch {
  std::array<Boxf, 1 << kMaxTreeletLeaves> box;
  std::array<double, 1 << kMaxTreeletLeaves> area, own, in_box, weight, cost;
  std::array<std::uint32_t, 1 << kMaxTreeletLeaves> refs, split;
  std::array<std::uint64_t, 1 << kMaxTreeletLeaves> mask;  // the subset's distinct triangles
  std::vector<std::uint32_t> triangles;                    // the treelet's distinct triangles
  Treelet treelet;
};

// The triangles of the treelet leaves in s, each once, appended to `r`: the pieces of one
// triangle that spatial splits put into two leaves become one reference again.
void Reinserter::distinct_refs(const Treelet& tl, std::uint32_t s,
                               std::vector<std::uint32_t>& r) const {
  const auto from = std::ptrdiff_t(r.size());
  for (; s; s &= s - 1) {
    const TreeletLeaf& l = tl.leaves[std::countr_zero(s)];
    if (l.ref != kNone)
      r.push_back(t_.refs[l.ref]);
    else if (t_.leaf(l.node))
      r.insert(r.end(), t_.leaf_refs(l.node).begin(), t_.leaf_refs(l.node).end());
  }
  std::sort(r.begin() + from, r.end());
  r.erase(std::unique(r.begin() + from, r.end()), r.end());
}

// Every subset's box, Area(Q(n)) and references as a leaf (0: it cannot be one). Its
// Area(S ∩ B) is a lower bound: the largest of its leaves' (a piece's own area for a piece).
void Reinserter::subsets(const Treelet& tl, std::uint32_t root, TreeletScratch& ts) const {
  const std::uint32_t full = (1u << tl.leaves.size()) - 1;
  ts.refs[0] = 0;
  for (std::uint32_t s = 1; s <= full; ++s) {
    const std::uint32_t rest = s & (s - 1);
    const TreeletLeaf& l = tl.leaves[std::countr_zero(s)];
    const double in_box = l.ref != kNone ? l.own : in_box_[l.node];
    const std::uint32_t refs = leaf_size(l);
    ts.box[s] = rest ? join(ts.box[rest], l.box) : l.box;
    ts.own[s] = rest ? ts.own[rest] + l.own : l.own;
    ts.in_box[s] = rest ? std::max(ts.in_box[rest], in_box) : in_box;
    ts.refs[s] = (rest && !ts.refs[rest]) || !refs ? 0 : ts.refs[rest] + refs;
  }
  // The root keeps its box and sums, which its ancestors' are made of (pieces' boxes may be
  // tighter than the leaf boxes they came from).
  ts.box[full] = t_.box[root];
  ts.own[full] = own_[root];
  ts.in_box[full] = in_box_[root];
  for (std::uint32_t s = 1; s <= full; ++s) ts.area[s] = double(ts.box[s].area());
  const std::uint32_t max_leaf = std::uint32_t(o_.max_leaf);
  for (std::uint32_t s = 1; s <= full; ++s)
    if (!one_leaf(s) && ts.refs[s] > 2 * max_leaf) ts.refs[s] = 0;
  distinct_counts(tl, ts);
}

// A subset's references are counted once per triangle where the treelet has a triangle twice
// (pieces from spatial splits): by bit sets over the treelet's triangles when there are at most
// 64, else by listing each subset's.
void Reinserter::distinct_counts(const Treelet& tl, TreeletScratch& ts) const {
  const std::uint32_t full = (1u << tl.leaves.size()) - 1;
  ts.triangles.clear();
  distinct_refs(tl, full, ts.triangles);
  std::uint32_t all = 0;
  for (const TreeletLeaf& l : tl.leaves) all += leaf_size(l);
  if (ts.triangles.size() == all) return;
  const std::vector<std::uint32_t>& tris = ts.triangles;
  if (tris.size() > 64) {
    std::vector<std::uint32_t> r;
    for (std::uint32_t s = 1; s <= full; ++s)
      if (!one_leaf(s) && ts.refs[s] > 0) {
        r.clear();
        distinct_refs(tl, s, r);
        ts.refs[s] = std::uint32_t(r.size());
      }
    return;
  }
  const auto bit = [&](std::uint32_t tri) {
    return std::uint64_t(1) << (std::ranges::lower_bound(tris, tri) - tris.begin());
  };
  for (std::size_t i = 0; i < tl.leaves.size(); ++i) {
    const TreeletLeaf& l = tl.leaves[i];
    std::uint64_t& m = ts.mask[1u << i];
    m = 0;
    if (l.ref != kNone) m = bit(t_.refs[l.ref]);
    if (l.ref == kNone && t_.leaf(l.node))
      for (std::uint32_t tri : t_.leaf_refs(l.node)) m |= bit(tri);
  }
  for (std::uint32_t s = 1; s <= full; ++s) {
    const std::uint32_t low = s & (~s + 1);
    if (s == low) continue;
    ts.mask[s] = ts.mask[s ^ low] | ts.mask[low];
    if (ts.refs[s] > 0) ts.refs[s] = std::uint32_t(std::popcount(ts.mask[s]));
  }
}

// The least p over every subset of k leaves: the cheapest split of s into two, or s as one leaf.
double Reinserter::solve(int k, TreeletScratch& ts) const {
  const std::uint32_t full = (1u << k) - 1, max_leaf = std::uint32_t(o_.max_leaf);
  const double c_t = o_.cost.c_t, c_i = o_.cost.c_i;
  // C_n's weight in p of a node over s: A(B) in the SAH, Area((S \ Q(n)) ∩ B) in EPO.
  const double sah = p_scale_sah(), epo = p_scale_epo();
  for (std::uint32_t s = 1; s <= full; ++s)
    ts.weight[s] = sah * ts.area[s] + epo * (ts.in_box[s] - ts.own[s]);
  for (std::uint32_t s = 1; s <= full; ++s) {
    const std::uint32_t low = s & (~s + 1), rest = s ^ low;
    const double w = ts.weight[s], as_leaf = c_i * ts.refs[s] * w;
    if (!rest) {
      // A subtree stays as it is (its terms are not counted); a leaf, or a reference as a leaf
      // of its own, costs its term.
      ts.cost[s] = ts.refs[s] ? as_leaf : 0.0;
      continue;
    }
    // Each partition once, the lowest leaf in the first part: its other leaves are a proper
    // subset of the rest, largest first.
    const double* cost = ts.cost.data();
    double best = std::numeric_limits<double>::infinity();
    std::uint32_t split = 0;
    for (std::uint32_t t = (rest - 1) & rest;; t = (t - 1) & rest) {
      const std::uint32_t first = t | low;
      const double c = cost[first] + cost[s ^ first];
      split = c < best ? first : split;
      best = c < best ? c : best;
      if (!t) break;
    }
    best += c_t * w;
    if (ts.refs[s] && ts.refs[s] <= max_leaf && as_leaf < best) {
      best = as_leaf;
      split = 0;
    }
    ts.cost[s] = best;
    ts.split[s] = split;
  }
  return ts.cost[full];
}

// The terms of p a treelet replaces: its inner nodes', its opened leaves' and its whole leaves'.
double Reinserter::replaced(const Treelet& tl) const {
  const auto p_term = [&](std::uint32_t n) {
    return p_scale_sah() * c_n(n) * area(n) + p_scale_epo() * term_[n];
  };
  double p = 0;
  for (std::uint32_t n : tl.inner) p += p_term(n);
  for (std::uint32_t n : tl.opened) p += p_term(n);
  for (const TreeletLeaf& l : tl.leaves)
    if (l.ref == kNone && t_.leaf(l.node)) p += p_term(l.node);
  return p;
}

// The solved topology in preorder, with the ids its nodes may take.
Reinserter::Plan Reinserter::plan(const Treelet& tl, const TreeletScratch& ts) const {
  Plan plan;
  plan.ids.assign(tl.inner.begin() + 1, tl.inner.end());
  plan.ids.insert(plan.ids.end(), tl.opened.begin(), tl.opened.end());
  const auto place = [&](const auto& self, std::uint32_t s) -> void {
    const TreeletLeaf& l = tl.leaves[std::countr_zero(s)];
    if (one_leaf(s) && l.ref == kNone) {
      plan.nodes.push_back({.kept = l.node});
      return;
    }
    const bool leaf = one_leaf(s) || ts.split[s] == 0;
    const auto first = std::uint32_t(plan.refs.size());
    if (leaf) distinct_refs(tl, s, plan.refs);
    plan.nodes.push_back({kNone, ts.box[s], ts.own[s], ts.in_box[s], first,
                          std::uint32_t(plan.refs.size()) - first, leaf});
    if (leaf) {
      // Whole leaves of the tree collapsed into this one leave their ids.
      for (std::uint32_t m = s; m; m &= m - 1) {
        const TreeletLeaf& x = tl.leaves[std::countr_zero(m)];
        if (x.ref == kNone) plan.ids.push_back(x.node);
      }
      return;
    }
    self(self, ts.split[s]);
    self(self, s ^ ts.split[s]);
  };
  place(place, (1u << tl.leaves.size()) - 1);
  return plan;
}

// The treelet of `root` in the topology of least p, if it gains: dynamic programming over the
// subsets of its leaves (Karras and Aila 2013). Only the treelet's nodes change their box and
// Q(n), and the root keeps both, so p changes by their terms alone. The tree is only read: the
// plans of many treelets are made in parallel and applied in order.
std::optional<Reinserter::Plan> Reinserter::restructure(std::uint32_t root, int leaves,
                                                        TreeletScratch& ts) const {
  Treelet& tl = ts.treelet;
  treelet(root, leaves, tl);
  const int k = int(tl.leaves.size());
  if (k < 3) return std::nullopt;
  subsets(tl, root, ts);
  const double current = replaced(tl);
  // On the lower bounds first: most treelets cannot gain, and are known so without a query.
  if (!(solve(k, ts) < current - tolerance_)) return std::nullopt;
  if (index_) {
    const std::uint32_t full = (1u << k) - 1;
    for (std::uint32_t s = 1; s < full; ++s)
      if (!one_leaf(s) || tl.leaves[std::countr_zero(s)].ref != kNone)
        ts.in_box[s] = index_->area_in(ts.box[s]);
    if (!(solve(k, ts) < current - tolerance_)) return std::nullopt;
  }
  return plan(tl, ts);
}

// A plan made into nodes: the root keeps its id, the others take the plan's ids, then the free
// ones; the ids left over are free.
void Reinserter::apply_plan(const Plan& plan, std::uint32_t root) {
  std::size_t pos = 0, next = 0;
  const auto take = [&] {
    if (next < plan.ids.size()) return plan.ids[next++];
    if (free_.empty()) return new_id();
    const std::uint32_t id = free_.back();
    free_.pop_back();
    return id;
  };
  const auto make = [&](const auto& self, bool is_root) -> std::uint32_t {
    const PlanNode& pn = plan.nodes[pos++];
    if (pn.kept != kNone) return pn.kept;
    const std::uint32_t id = is_root ? root : take();
    t_.box[id] = pn.box;
    own_[id] = pn.own;
    in_box_[id] = pn.in_box;
    t_.count[id] = pn.count;
    if (pn.leaf) {
      t_.first[id] = std::uint32_t(t_.refs.size());
      t_.refs.insert(t_.refs.end(), plan.refs.begin() + pn.first,
                     plan.refs.begin() + pn.first + pn.count);
    } else {
      for (int c = 0; c < 2; ++c) {
        const std::uint32_t child = self(self, false);
        t_.child[id][c] = child;
        t_.parent[child] = id;
      }
    }
    term_[id] = index_ ? term(id) : 0.0;
    return id;
  };
  make(make, true);
  free_.insert(free_.end(), plan.ids.begin() + std::ptrdiff_t(next), plan.ids.end());
}

// Treelets of nodes of one height are disjoint (no one is the ancestor of another), so their
// plans are made in parallel; a rebuild keeps its root's subtree the same set of triangles, so
// the heights taken at the start keep them disjoint to the end. The plans are applied in order:
// the same tree for any thread count.
std::size_t Reinserter::treelet_round(int leaves) {
  const std::vector<std::uint32_t> order = preorder(t_);
  std::vector<std::uint32_t> height(t_.box.size(), 0);
  std::vector<std::vector<std::uint32_t>> by_height;
  for (auto it = order.rbegin(); it != order.rend(); ++it) {
    if (t_.leaf(*it)) continue;
    const auto [a, b] = t_.child[*it];
    height[*it] = 1 + std::max(height[a], height[b]);
    if (height[*it] >= by_height.size()) by_height.resize(height[*it] + 1);
    by_height[height[*it]].push_back(*it);
  }
  tbb::enumerable_thread_specific<TreeletScratch> scratch;
  std::size_t changed = 0;
  for (std::size_t h = 1; h < by_height.size(); ++h) {
    const std::vector<std::uint32_t>& roots = by_height[h];
    std::vector<std::optional<Plan>> plans(roots.size());
    parallel_chunks(roots.size(), 8, [&](std::size_t b, std::size_t e) {
      TreeletScratch& ts = scratch.local();
      for (std::size_t i = b; i < e; ++i) plans[i] = restructure(roots[i], leaves, ts);
    });
    for (std::size_t i = 0; i < roots.size(); ++i)
      if (plans[i]) {
        apply_plan(*plans[i], roots[i]);
        ++changed;
      }
  }
  resum();
  return changed;
}

}  // namespace epobvh::reinsertion
