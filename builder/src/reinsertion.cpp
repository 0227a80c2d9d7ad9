#include "epobvh/builder/reinsertion.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <queue>
#include <span>

#include "epobvh/core/clip.h"
#include "epobvh/core/error.h"
#include "epobvh/core/parallel.h"
#include "objective.h"
#include "reinserter.h"

namespace epobvh {

namespace reinsertion {

Tree to_tree(const Bvh& bvh, std::size_t spare) {
  Tree t;
  const std::size_t n = bvh.nodes.size();
  t.box.reserve(n + spare);
  t.child.reserve(n + spare);
  t.parent.reserve(n + spare);
  t.first.reserve(n + spare);
  t.count.reserve(n + spare);
  t.box.resize(n);
  t.child.assign(n, {kNone, kNone});
  t.parent.assign(n, kNone);
  t.first.resize(n);
  t.count.resize(n);
  t.refs = bvh.refs;
  for (std::uint32_t i = 0; i < n; ++i) {
    const BvhNode& node = bvh.nodes[i];
    t.box[i] = node.bounds;
    t.count[i] = node.count;
    t.first[i] = node.index;
    if (node.is_leaf()) continue;
    t.child[i] = {node.left(), node.right()};
    t.parent[node.left()] = t.parent[node.right()] = i;
  }
  return t;
}

std::vector<std::uint32_t> preorder(const Tree& t) {
  std::vector<std::uint32_t> order, stack = {t.root};
  order.reserve(t.box.size());
  while (!stack.empty()) {
    const std::uint32_t n = stack.back();
    stack.pop_back();
    order.push_back(n);
    if (!t.leaf(n)) stack.insert(stack.end(), {t.child[n][1], t.child[n][0]});
  }
  return order;
}

Bvh to_bvh(const Tree& t, const Bvh& input, std::vector<std::uint32_t>& ids) {
  Bvh out;
  ids.assign(t.box.size(), kNone);
  out.triangle_count = input.triangle_count;
  out.nodes.reserve(t.box.size());
  out.refs.reserve(t.refs.size());
  out.nodes.push_back({t.box[t.root], 0, 0});
  std::vector<std::pair<std::uint32_t, std::uint32_t>> stack = {{t.root, 0}};  // (id, slot)
  while (!stack.empty()) {
    const auto [n, slot] = stack.back();
    stack.pop_back();
    ids[slot] = n;
    BvhNode& node = out.nodes[slot];
    if (t.leaf(n)) {
      node.index = std::uint32_t(out.refs.size());
      node.count = t.count[n];
      out.refs.insert(out.refs.end(), t.refs.begin() + t.first[n],
                      t.refs.begin() + t.first[n] + t.count[n]);
      continue;
    }
    const std::uint32_t c = std::uint32_t(out.nodes.size());
    node.index = c;
    out.nodes.push_back({t.box[t.child[n][0]], 0, 0});
    out.nodes.push_back({t.box[t.child[n][1]], 0, 0});
    stack.push_back({t.child[n][1], c + 1});
    stack.push_back({t.child[n][0], c});
  }
  ids.resize(out.nodes.size());  // collapsed leaves leave ids unused
  return out;
}

Reinserter::Reinserter(const Bvh& bvh, const std::vector<Triangle>& triangles,
                       const SurfaceIndex* index, const std::vector<double>& in_box,
                       const ReinsertionOptions& o)
    : index_(index), triangles_(&triangles), o_(o), t_(to_tree(bvh, spare_ids(bvh, o))) {
  const std::size_t n = t_.box.size();
  reserve_ids(spare_ids(bvh, o));
  own_.assign(n, 0.0);
  in_box_.assign(n, 0.0);
  term_.assign(n, 0.0);
  const std::vector<std::uint32_t> order = preorder(t_);
  for (auto it = order.rbegin(); it != order.rend(); ++it) {
    const std::uint32_t i = *it;
    if (t_.leaf(i)) {
      // A reference's piece: the whole triangle, or the part in a clipped leaf box. Only EPO
      // reads Area(Q(n)).
      if (!index_) continue;
      for (std::uint32_t ref : t_.leaf_refs(i)) {
        const Triangle& tri = triangles[ref];
        own_[i] += holds(t_.box[i], tri) ? tri.area() : clipped_area(tri, Boxd(t_.box[i]));
      }
    } else {
      // Inner boxes are the unions of their children's, as every move keeps them.
      t_.box[i] = join(t_.box[t_.child[i][0]], t_.box[t_.child[i][1]]);
      own_[i] = own_[t_.child[i][0]] + own_[t_.child[i][1]];
    }
  }
  if (index_) {
    in_box_ = in_box;
    // Only boxes the refit shrank need a query.
    parallel_chunks(n, 256, [&](std::size_t b, std::size_t e) {
      for (std::size_t i = b; i < e; ++i)
        if (!(t_.box[i] == bvh.nodes[i].bounds)) in_box_[i] = index_->area_in(t_.box[i]);
    });
    for (std::uint32_t i : order) term_[i] = term(i);
  }
  resum();
  root_area_ = area(t_.root);
  tolerance_ = 1e-12 * std::abs(tracked().p);
}

// Room for `more` ids without moving the arrays.
void Reinserter::reserve_ids(std::size_t more) {
  const std::size_t n = t_.box.size() + more;
  own_.reserve(n);
  in_box_.reserve(n);
  term_.reserve(n);
}

// Treelets that open leaves may make more nodes than they had: an id no node has yet.
std::uint32_t Reinserter::new_id() {
  const auto id = std::uint32_t(t_.box.size());
  t_.box.emplace_back();
  t_.child.push_back({kNone, kNone});
  t_.parent.push_back(kNone);
  t_.first.push_back(0);
  t_.count.push_back(0);
  own_.push_back(0.0);
  in_box_.push_back(0.0);
  term_.push_back(0.0);
  return id;
}

// The sums in a fixed order: the same bits however the terms came about.
void Reinserter::resum() {
  sah_sum_ = epo_sum_ = 0;
  for (std::uint32_t i : preorder(t_)) {
    sah_sum_ += c_n(i) * area(i);
    if (index_) epo_sum_ += term_[i];
  }
}

Objective Reinserter::tracked() const {
  Objective r;
  r.sah = root_area_ > 0 ? sah_sum_ / root_area_ : 0.0;
  if (index_ && index_->total() > 0) r.epo = epo_sum_ / index_->total();
  r.p = (1 - o_.alpha) * r.sah + o_.alpha * r.epo;
  return r;
}

std::vector<std::uint32_t> Reinserter::costliest(std::size_t k) const {
  const double sah_scale = p_scale_sah(), epo_scale = p_scale_epo();
  std::vector<std::pair<double, std::uint32_t>> score;
  for (std::uint32_t n : preorder(t_))
    if (n != t_.root && t_.parent[n] != t_.root)
      score.push_back({sah_scale * c_n(n) * area(n) + epo_scale * term_[n], n});
  k = std::min(k, score.size());
  // Ties go to the smaller id: the order depends on the tree only.
  std::partial_sort(score.begin(), score.begin() + k, score.end(),
                    [](const auto& a, const auto& b) {
                      return a.first != b.first ? a.first > b.first : a.second < b.second;
                    });
  std::vector<std::uint32_t> v;
  for (std::size_t i = 0; i < k; ++i) v.push_back(score[i].second);
  return v;
}

// The overlay of X's removal: the boxes and sums refit_up() would give G..root after detach().
void Reinserter::remove(std::uint32_t x, Scratch& sc) const {
  sc.next_move();
  sc.x = x;
  sc.p = t_.parent[x];
  sc.s = t_.sibling(x);
  sc.g = t_.parent[sc.p];
  sc.path.clear();
  for (std::uint32_t a = sc.g; a != kNone; a = t_.parent[a]) {
    const std::uint32_t c0 = child(a, 0, sc), c1 = child(a, 1, sc);
    sc.path.push_back({a, join(box(c0, sc), box(c1, sc)), own(c0, sc) + own(c1, sc)});
    sc.path_slot[a] = std::uint32_t(sc.path.size() - 1);
    sc.path_stamp[a] = sc.move;
  }
}

double Reinserter::position_sah(std::uint32_t x, std::uint32_t target, const Scratch& sc) const {
  const Boxf& bx = t_.box[x];
  double cost = o_.cost.c_t * join(box(target, sc), bx).area();
  for (std::uint32_t a = parent(target, sc); a != kNone; a = parent(a, sc))
    cost += o_.cost.c_t * (double(join(box(a, sc), bx).area()) - area(a, sc));
  return cost;
}

// Branch and bound on the induced cost (Bittner et al. 2013): the cheapest positions other than
// S, X's own, cheapest first; `candidates` of them when EPO is to choose, else one.
std::vector<Position> Reinserter::search(std::uint32_t x, const Scratch& sc) const {
  const std::size_t k = index_ ? std::size_t(std::max(1, o_.candidates)) : 1;
  const Boxf& bx = t_.box[x];
  const double c_t = o_.cost.c_t, floor = c_t * bx.area();
  std::vector<Position> best;  // sorted by sah
  const auto bound = [&] {
    return best.size() < k ? std::numeric_limits<double>::infinity() : best.back().sah;
  };
  struct Entry {
    double lower, induced;
    std::uint32_t node;
    bool operator<(const Entry& e) const {
      return lower != e.lower ? lower > e.lower : node > e.node;
    }
  };
  std::priority_queue<Entry> queue;
  queue.push({floor, 0.0, t_.root});
  while (!queue.empty() && queue.top().lower < bound()) {
    const Entry e = queue.top();
    queue.pop();
    const double joined = join(box(e.node, sc), bx).area();
    const double cost = c_t * joined + e.induced;
    if (e.node != sc.s && cost < bound()) {
      const Position pos{e.node, cost};
      best.insert(
          std::upper_bound(best.begin(), best.end(), pos,
                           [](const Position& a, const Position& b) { return a.sah < b.sah; }),
          pos);
      if (best.size() > k) best.pop_back();
    }
    if (t_.leaf(e.node)) continue;
    const double induced = e.induced + c_t * (joined - area(e.node, sc));
    if (induced + floor < bound())
      for (int i = 0; i < 2; ++i) queue.push({induced + floor, induced, child(e.node, i, sc)});
  }
  return best;
}

// Area(S ∩ b) for node n's box-to-be `b`: its current value when unchanged, else a query kept for
// the rest of the move. A node has one box-to-be per move (grown by X above the target, shrunk
// on G's path), so the memo needs no key but the stamp.
double Reinserter::query(std::uint32_t n, const Boxf& b, Scratch& sc) const {
  if (b == t_.box[n]) return in_box_[n];
  if (sc.memo_stamp[n] == sc.move) return sc.memo[n];
  const double a = index_->area_in(b);
  sc.memo_stamp[n] = sc.move;
  sc.memo[n] = a;
  return a;
}

// The change of the unnormalised EPO sum if X goes beside pos.node, into pos.epo: the nodes
// above the target gain X's triangles (up to the lowest common ancestor with G, X's old place),
// those of G's path below it lose them, N comes and P goes. `changes` receives the new
// Area(S ∩ B) of every node whose term changes, in the order apply() sums them.
void Reinserter::score_epo(std::uint32_t x, Position& pos, Scratch& sc,
                           std::vector<Change>* changes) const {
  const Boxf& bx = t_.box[x];
  const double c_t = o_.cost.c_t;
  sc.next_candidate();
  double delta = 0;
  std::uint32_t a = parent(pos.node, sc);
  for (; a != kNone && sc.path_stamp[a] != sc.move; a = parent(a, sc)) {
    const double q = query(a, join(t_.box[a], bx), sc);
    delta += c_t * (q - own_[a] - own_[x]) - term_[a];
    if (changes) changes->push_back({a, q});
  }
  for (; a != kNone; a = t_.parent[a]) sc.above_target[a] = sc.candidate;
  for (const Scratch::Refit& v : sc.path) {
    if (sc.above_target[v.node] == sc.candidate) continue;
    const double q = query(v.node, v.box, sc);
    delta += c_t * (q - v.own) - term_[v.node];
    if (changes) changes->push_back({v.node, q});
  }
  if (!changes) pos.in_box = index_->area_in(join(box(pos.node, sc), bx));
  delta += c_t * (pos.in_box - own(pos.node, sc) - own_[x]) - term_[sc.p];
  pos.epo = delta;
  if (!changes) return;
  changes->push_back({sc.p, pos.in_box});
  // From the common ancestor up the boxes stay, but the sums of the areas are refit.
  for (const Scratch::Refit& v : sc.path)
    if (sc.above_target[v.node] == sc.candidate) changes->push_back({v.node, in_box_[v.node]});
}

// X's best move on the tree as it is, which stays untouched. `changes` (alpha > 0): the move's
// new Area(S ∩ B), for apply().
Proposal Reinserter::propose(std::uint32_t x, Scratch& sc, std::vector<Change>* changes) const {
  Proposal r{x};
  if (x == t_.root || t_.parent[x] == t_.root) return r;
  remove(x, sc);
  const double own_place = position_sah(x, sc.s, sc);
  std::vector<Position> places = search(x, sc);
  std::size_t best = places.size();
  double best_gain = -tolerance_;
  for (std::size_t i = 0; i < places.size(); ++i) {
    Position& pos = places[i];
    double gain = p_scale_sah() * (pos.sah - own_place);
    if (index_) {
      score_epo(x, pos, sc);
      gain += p_scale_epo() * pos.epo;
    }
    if (gain < best_gain) {
      best_gain = gain;
      best = i;
    }
  }
  if (best == places.size()) return r;
  r.target = places[best].node;
  r.gain = best_gain;
  r.locks = {x, sc.p, sc.s, sc.g, r.target, parent(r.target, sc)};
  if (changes && index_) score_epo(x, places[best], sc, changes);
  return r;
}

void Reinserter::refit_up(std::uint32_t from) {
  for (std::uint32_t a = from; a != kNone; a = t_.parent[a]) {
    const double before = area(a);
    t_.box[a] = join(t_.box[t_.child[a][0]], t_.box[t_.child[a][1]]);
    own_[a] = own_[t_.child[a][0]] + own_[t_.child[a][1]];
    sah_sum_ += o_.cost.c_t * (area(a) - before);
  }
}

// X's sibling S takes its parent P's place under G; G and above are refit.
void Reinserter::detach(std::uint32_t x) {
  const std::uint32_t p = t_.parent[x], s = t_.sibling(x), g = t_.parent[p];
  t_.child[g][t_.slot(p)] = s;
  t_.parent[s] = g;
  sah_sum_ -= o_.cost.c_t * area(p);
  refit_up(g);
}

// X goes under N (P's id, which detach() freed) beside `target`.
void Reinserter::attach(std::uint32_t x, std::uint32_t target) {
  const std::uint32_t n = t_.parent[x], above = t_.parent[target];
  if (above == kNone)
    t_.root = n;
  else
    t_.child[above][t_.slot(target)] = n;
  t_.parent[n] = above;
  t_.child[n] = {target, x};
  t_.parent[target] = n;
  sah_sum_ += o_.cost.c_t * area(n);  // refit_up adds the change from P's box to N's
  refit_up(n);
}

// After attach(): the new terms of the nodes that changed.
void Reinserter::apply(const std::vector<Change>& changes) {
  for (const Change& c : changes) {
    in_box_[c.node] = c.in_box;
    const double t = term(c.node);
    epo_sum_ += t - term_[c.node];
    term_[c.node] = t;
  }
}

bool Reinserter::move(std::uint32_t x, Scratch& sc) {
  std::vector<Change> changes;
  const Proposal pr = propose(x, sc, &changes);
  if (pr.target == kNone) return false;
  detach(x);
  attach(x, pr.target);
  if (index_) apply(changes);
  return true;
}

std::size_t Reinserter::sequential_round(std::span<const std::uint32_t> nodes, Scratch& sc,
                                         const std::function<bool()>& stop) {
  std::size_t moves = 0;
  for (std::uint32_t x : nodes) {
    if (stop()) break;
    moves += move(x, sc);
  }
  return moves;
}

// The gaining proposals by gain (ties by node id), each taken when it locks no node an earlier
// one took: the batch depends on the tree only.
std::vector<Proposal> Reinserter::independent(std::vector<Proposal> proposals, std::size_t& gaining,
                                              std::vector<std::uint32_t>& blocked) const {
  std::erase_if(proposals, [](const Proposal& p) { return p.target == kNone; });
  gaining += proposals.size();
  std::ranges::sort(proposals, [](const Proposal& a, const Proposal& b) {
    return a.gain != b.gain ? a.gain < b.gain : a.x < b.x;
  });
  std::vector<bool> locked(t_.box.size());
  std::vector<Proposal> taken;
  for (const Proposal& pr : proposals) {
    const auto free = [&](std::uint32_t n) { return n == kNone || !locked[n]; };
    if (!std::ranges::all_of(pr.locks, free)) {
      blocked.push_back(pr.x);
      continue;
    }
    for (std::uint32_t n : pr.locks)
      if (n != kNone) locked[n] = true;
    taken.push_back(pr);
  }
  return taken;
}

// Disjoint locks keep every move's own nodes as they were searched, but an earlier move may have
// carried an ancestor of the target into X's subtree.
bool Reinserter::still_valid(const Proposal& pr) const {
  const std::uint32_t x = pr.x;
  if (x == t_.root || t_.parent[x] == t_.root) return false;
  if (pr.target == t_.parent[x] || pr.target == t_.sibling(x)) return false;
  for (std::uint32_t a = pr.target; a != kNone; a = t_.parent[a])
    if (a == x) return false;
  return true;
}

// Saves, once per batch, every node the move's detach() and attach() will change: P, S and the
// paths from G and from the target to the root.
void Reinserter::journal(const Proposal& pr, std::vector<Saved>& saved,
                         std::vector<bool>& seen) const {
  const auto keep = [&](std::uint32_t n) {
    if (seen[n]) return;
    seen[n] = true;
    saved.push_back({n, t_.box[n], t_.child[n], t_.parent[n], own_[n], in_box_[n], term_[n]});
  };
  const std::uint32_t p = t_.parent[pr.x];
  keep(p);
  keep(t_.sibling(pr.x));
  for (std::uint32_t a = t_.parent[p]; a != kNone; a = t_.parent[a]) keep(a);
  for (std::uint32_t a = pr.target; a != kNone; a = t_.parent[a]) keep(a);
}

// After a batch: Area(S ∩ B_n) queried again, in parallel, where a box changed, and the terms of
// every node a move touched. detach() and attach() kept the SAH sum.
void Reinserter::refresh(const std::vector<Saved>& saved) {
  if (index_) {
    std::vector<std::uint32_t> changed;
    for (const Saved& v : saved)
      if (!(t_.box[v.node] == v.box)) changed.push_back(v.node);
    parallel_chunks(changed.size(), 16, [&](std::size_t b, std::size_t e) {
      for (std::size_t i = b; i < e; ++i) in_box_[changed[i]] = index_->area_in(t_.box[changed[i]]);
    });
    for (const Saved& v : saved) {
      term_[v.node] = term(v.node);
      epo_sum_ += term_[v.node] - v.term;
    }
  }
}

void Reinserter::restore(const std::vector<Saved>& saved) {
  for (const Saved& v : saved) {
    t_.box[v.node] = v.box;
    t_.child[v.node] = v.child;
    t_.parent[v.node] = v.parent;
    own_[v.node] = v.own;
    in_box_[v.node] = v.in_box;
    term_[v.node] = v.term;
  }
}

// One batch: the proposals of `nodes` on the tree as it is, then the independent ones made. The
// nodes whose gaining proposal a better one blocked, or an earlier move of the batch made invalid,
// are returned to be searched again on the changed tree. A batch that does not lower p is undone
// and its nodes moved sequentially (none returned).
std::vector<std::uint32_t> Reinserter::batch(std::span<const std::uint32_t> nodes, Workspace& w,
                                             ReinsertionRound& log,
                                             const std::function<bool()>& stop) {
  std::vector<Proposal> proposals(nodes.size());
  parallel_chunks(nodes.size(), 16, [&](std::size_t b, std::size_t e) {
    Scratch& sc = w.local();
    for (std::size_t i = b; i < e; ++i) proposals[i] = propose(nodes[i], sc, nullptr);
  });
  const double p = tracked().p, sah_sum = sah_sum_, epo_sum = epo_sum_;
  const std::uint32_t root = t_.root;
  std::vector<Saved> saved;
  std::vector<bool> seen(t_.box.size());
  std::vector<std::uint32_t> again;
  std::size_t moves = 0;
  ++log.batches;
  for (const Proposal& pr : independent(std::move(proposals), log.proposed, again)) {
    if (!still_valid(pr)) {
      again.push_back(pr.x);
      continue;
    }
    journal(pr, saved, seen);
    detach(pr.x);
    attach(pr.x, pr.target);
    ++moves;
  }
  refresh(saved);
  // Each gain was measured alone; together the moves could lose (they share the ancestors'
  // boxes). Then the nodes are moved one by one, each move gaining.
  if (moves == 0 || tracked().p < p - tolerance_) {
    log.moves += moves;
    return again;
  }
  restore(saved);
  t_.root = root;
  sah_sum_ = sah_sum;
  epo_sum_ = epo_sum;
  log.fell_back = true;
  log.moves += sequential_round(nodes, w.local(), stop);
  return {};
}

void Reinserter::batched_round(std::span<const std::uint32_t> nodes, Workspace& w,
                               ReinsertionRound& log, const std::function<bool()>& stop) {
  std::vector<std::uint32_t> todo(nodes.begin(), nodes.end());
  for (int pass = 0; !todo.empty() && (o_.batch_passes == 0 || pass < o_.batch_passes); ++pass) {
    if (pass > 0 && stop()) break;
    todo = batch(todo, w, log, stop);
  }
}
}  // namespace reinsertion

using reinsertion::Reinserter;
using reinsertion::Scratch;
using reinsertion::Workspace;

ReinsertionResult optimize_reinsertion(
    const Bvh& bvh, const std::vector<Triangle>& triangles, const ReinsertionOptions& options,
    const std::function<void(const ReinsertionRound&)>& progress) {
  if (options.treelet != 0 &&
      (options.treelet < kMinTreeletLeaves || options.treelet > kMaxTreeletLeaves))
    throw InputError(fmt::format("reinsertion: treelet {} (must be 0, none, or in [{}, {}])",
                                 options.treelet, kMinTreeletLeaves, kMaxTreeletLeaves));
  if (options.treelet != 0 && options.max_leaf < 1)
    throw InputError("reinsertion: treelets need a largest leaf of at least 1 reference");
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  const auto seconds = [&] { return std::chrono::duration<double>(Clock::now() - start).count(); };
  const bool timed = options.time_limit > 0;
  std::unique_ptr<SurfaceIndex> index;
  if (options.alpha > 0) index = std::make_unique<SurfaceIndex>(triangles);
  ReinsertionResult r;
  const std::vector<double> in_box = index ? areas_in_boxes(bvh, *index) : std::vector<double>();
  r.input = exact_objective(bvh, triangles, index.get(), in_box, options.cost, options.alpha);
  Reinserter opt(bvh, triangles, index.get(), in_box, options);
  const std::size_t batch =
      std::max<std::size_t>(1, std::size_t(options.batch * double(bvh.nodes.size())));
  // A round takes a slice of the nodes ranked costliest first, the next slice once the round
  // gains little: every node gets its turn before the optimiser gives up.
  double p = opt.tracked().p;
  const bool measuring = bool(options.measured_cost);
  if (measuring) r.input_measured = r.output_measured = options.measured_cost(bvh);
  std::size_t slice = 0;
  bool out_of_time = false;
  const auto stop = [&] { return timed && (out_of_time = seconds() > options.time_limit); };
  const bool batched = options.schedule == OptSchedule::batched;
  // Sized for the tree's ids, which treelets may add to.
  std::size_t id_count = opt.tree().box.size();
  Workspace workspace([&id_count] { return Scratch(id_count); });
  for (int round = 1; round <= options.iterations && !out_of_time; ++round) {
    // A batch is made whole: the time is checked before it.
    if (batched && stop()) break;
    ReinsertionRound log;
    log.round = round;
    // Treelets when reinsertion has gained little on every slice, and in the last round.
    const bool last_treelets = options.treelet > 0 && round == options.iterations;
    const std::vector<std::uint32_t> ranked =
        last_treelets ? std::vector<std::uint32_t>() : opt.costliest((slice + 1) * batch);
    const bool exhausted = !last_treelets && ranked.size() <= slice * batch;
    if (exhausted && options.treelet == 0) break;
    log.treelets = last_treelets || (options.treelet > 0 && exhausted);
    // A treelet round is made whole: the time is checked before it.
    if (log.treelets && stop()) break;
    std::optional<Reinserter> before;
    if (measuring) before = opt;
    const std::span<const std::uint32_t> nodes(
        ranked.begin() + std::min(slice * batch, ranked.size()), ranked.end());
    if (log.treelets) {
      log.moves = opt.treelet_round(options.treelet);
      if (opt.tree().box.size() > id_count) {
        id_count = opt.tree().box.size();
        workspace.clear();
      }
    } else if (batched)
      opt.batched_round(nodes, workspace, log, stop);
    else
      log.moves = opt.sequential_round(nodes, workspace.local(), stop);
    if (measuring && log.moves > 0) {
      std::vector<std::uint32_t> ids;
      log.measured = options.measured_cost(to_bvh(opt.tree(), bvh, ids));
      log.accepted = log.measured < r.output_measured;
      if (log.accepted)
        r.output_measured = log.measured;
      else
        opt = std::move(*before);
    }
    if (log.accepted) r.moves += log.moves;
    log.objective = opt.tracked();
    log.seconds = seconds();
    r.rounds.push_back(log);
    if (progress) progress(log);
    const bool gained = log.accepted && p - log.objective.p >= options.min_gain * std::abs(p);
    p = log.objective.p;
    if (log.treelets && !gained) break;
    slice = log.treelets ? 0 : slice + !gained;
  }
  r.tracked = opt.tracked();
  std::vector<std::uint32_t> ids;
  r.bvh = to_bvh(opt.tree(), bvh, ids);
  std::vector<double> out_in_box;
  for (std::uint32_t id : ids)
    if (index) out_in_box.push_back(opt.area_in_box(id));
  r.output =
      exact_objective(r.bvh, triangles, index.get(), out_in_box, options.cost, options.alpha);
  if (!(r.output.p <= r.input.p)) {
    r.bvh = bvh;
    r.output = r.input;
    r.output_measured = r.input_measured;
    r.kept_input = true;
  }
  return r;
}

Bvh final_treelet_round(const Bvh& bvh, const std::vector<Triangle>& triangles,
                        const CostConstants& cost, int leaves, int max_leaf) {
  ReinsertionOptions r;
  r.cost = cost;
  r.alpha = 0;
  r.iterations = 1;
  r.treelet = leaves;
  r.max_leaf = max_leaf;
  return optimize_reinsertion(bvh, triangles, r).bvh;
}

ReinsertionOptions reinsertion_options(const BuildOptions& o) {
  ReinsertionOptions r;
  r.cost = o.cost;
  r.alpha = o.opt_alpha;
  r.iterations = o.opt_iterations;
  r.candidates = o.opt_candidates;
  r.schedule = o.opt_schedule;
  r.treelet = o.opt_treelet;
  r.max_leaf = o.max_leaf;
  return r;
}

}  // namespace epobvh
