#include "epobvh/builder/reinsertion.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <queue>

#include "epobvh/builder/surface_index.h"
#include "epobvh/core/clip.h"
#include "epobvh/core/parallel.h"
#include "objective.h"

namespace epobvh {

namespace {

constexpr std::uint32_t kNone = UINT32_MAX;

// The tree with parent links. Node ids are the input's indices; a move reuses P's id for N.
struct Tree {
  std::vector<Boxf> box;
  std::vector<std::array<std::uint32_t, 2>> child;
  std::vector<std::uint32_t> parent, first, count;  // a leaf's references: refs[first, +count)
  std::uint32_t root = 0;

  bool leaf(std::uint32_t n) const { return count[n] > 0; }
  int slot(std::uint32_t n) const { return child[parent[n]][0] == n ? 0 : 1; }
  std::uint32_t sibling(std::uint32_t n) const { return child[parent[n]][1 - slot(n)]; }
};

Tree to_tree(const Bvh& bvh) {
  Tree t;
  const std::size_t n = bvh.nodes.size();
  t.box.resize(n);
  t.child.assign(n, {kNone, kNone});
  t.parent.assign(n, kNone);
  t.first.resize(n);
  t.count.resize(n);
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

// Depth-first, children side by side: the layout of core/bvh.h. `ids` receives the tree's node
// id of every slot.
Bvh to_bvh(const Tree& t, const Bvh& input, std::vector<std::uint32_t>& ids) {
  Bvh out;
  ids.assign(t.box.size(), kNone);
  out.triangle_count = input.triangle_count;
  out.nodes.reserve(t.box.size());
  out.refs.reserve(input.refs.size());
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
      out.refs.insert(out.refs.end(), input.refs.begin() + t.first[n],
                      input.refs.begin() + t.first[n] + t.count[n]);
      continue;
    }
    const std::uint32_t c = std::uint32_t(out.nodes.size());
    node.index = c;
    out.nodes.push_back({t.box[t.child[n][0]], 0, 0});
    out.nodes.push_back({t.box[t.child[n][1]], 0, 0});
    stack.push_back({t.child[n][1], c + 1});
    stack.push_back({t.child[n][0], c});
  }
  return out;
}

// A place to insert X: as the sibling of `node`, at SAH cost `sah` (c_t A(N) plus the growth of
// the ancestors, unnormalised).
struct Position {
  std::uint32_t node = kNone;
  double sah = 0;
  double epo = 0;     // the change of the unnormalised EPO sum, when alpha > 0
  double in_box = 0;  // Area(S ∩ B_N)
};

class Reinserter {
 public:
  // `in_box`: Area(S ∩ B_n) of the input's boxes (alpha > 0).
  Reinserter(const Bvh& bvh, const std::vector<Triangle>& triangles, const SurfaceIndex* index,
             const std::vector<double>& in_box, const ReinsertionOptions& o);

  // Removes X and inserts it where p drops most; false (and the tree unchanged) when no place
  // is better than its own.
  bool move(std::uint32_t x);
  // The nodes to move in a round: the largest terms of p first.
  std::vector<std::uint32_t> costliest(std::size_t k) const;
  Objective tracked() const;
  const Tree& tree() const { return t_; }
  double area_in_box(std::uint32_t n) const { return in_box_[n]; }

 private:
  double c_n(std::uint32_t n) const { return t_.leaf(n) ? o_.cost.c_i * t_.count[n] : o_.cost.c_t; }
  double area(std::uint32_t n) const { return double(t_.box[n].area()); }
  void refit_up(std::uint32_t from);
  void detach(std::uint32_t x);
  void attach(std::uint32_t x, std::uint32_t target);
  void undo(std::uint32_t x);
  std::vector<Position> search(std::uint32_t x, std::uint32_t s) const;
  double position_sah(std::uint32_t x, std::uint32_t target) const;
  struct Change {
    std::uint32_t node;
    double in_box;
  };
  void score_epo(std::uint32_t x, Position& pos, std::vector<Change>* changes = nullptr);
  double query(std::uint32_t n, const Boxf& b);
  void apply(const std::vector<Change>& changes);
  double p_scale_sah() const { return root_area_ > 0 ? (1 - o_.alpha) / root_area_ : 0.0; }
  double p_scale_epo() const {
    return index_ && index_->total() > 0 ? o_.alpha / index_->total() : 0.0;
  }

  const SurfaceIndex* index_;
  ReinsertionOptions o_;
  Tree t_;
  std::vector<double> own_;     // sum of the areas of the reference pieces below each node
  std::vector<double> in_box_;  // Area(S ∩ B_n) of the current box
  std::vector<double> term_;    // C_n (Area(S ∩ B_n) - own_[n]), unnormalised EPO term
  double sah_sum_ = 0, epo_sum_ = 0, root_area_ = 0;
  double tolerance_ = 0;  // what a move must gain: more than rounding can
  // Of the move under way: the path G..root above X's old place, with its boxes and areas
  // before the move, and per-node marks.
  struct Saved {
    std::uint32_t node;
    double own;
  };
  std::vector<Saved> path_;
  double saved_sah_ = 0;
  std::uint32_t move_id_ = 0;
  std::uint32_t candidate_id_ = 0;
  std::vector<std::uint32_t> on_path_, above_target_, memo_stamp_;
  std::vector<Boxf> saved_box_, memo_box_;
  std::vector<double> memo_in_box_;
};

Reinserter::Reinserter(const Bvh& bvh, const std::vector<Triangle>& triangles,
                       const SurfaceIndex* index, const std::vector<double>& in_box,
                       const ReinsertionOptions& o)
    : index_(index), o_(o), t_(to_tree(bvh)) {
  const std::size_t n = t_.box.size();
  own_.assign(n, 0.0);
  in_box_.assign(n, 0.0);
  term_.assign(n, 0.0);
  on_path_.assign(n, 0);
  above_target_.assign(n, 0);
  memo_stamp_.assign(n, 0);
  saved_box_.resize(n);
  memo_box_.resize(n);
  memo_in_box_.resize(n);
  const std::vector<std::uint32_t> order = preorder(t_);
  for (auto it = order.rbegin(); it != order.rend(); ++it) {
    const std::uint32_t i = *it;
    if (t_.leaf(i)) {
      // A reference's piece: the whole triangle, or the part in a clipped leaf box.
      for (std::uint32_t r = t_.first[i]; r < t_.first[i] + t_.count[i]; ++r) {
        const Triangle& tri = triangles[bvh.refs[r]];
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
  }
  for (std::uint32_t i : order) {
    sah_sum_ += c_n(i) * area(i);
    if (!index_) continue;
    term_[i] = c_n(i) * (in_box_[i] - own_[i]);
    epo_sum_ += term_[i];
  }
  root_area_ = area(t_.root);
  tolerance_ = 1e-12 * std::abs(tracked().p);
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
  saved_sah_ = sah_sum_;
  ++move_id_;
  path_.clear();
  for (std::uint32_t a = g; a != kNone; a = t_.parent[a]) {
    path_.push_back({a, own_[a]});
    saved_box_[a] = t_.box[a];
    on_path_[a] = move_id_;
  }
  t_.child[g][t_.slot(p)] = s;
  t_.parent[s] = g;
  sah_sum_ -= o_.cost.c_t * area(p);
  refit_up(g);
}

// The inverse of detach(): the same boxes and sums, bit for bit.
void Reinserter::undo(std::uint32_t x) {
  const std::uint32_t p = t_.parent[x], s = t_.sibling(x), g = path_.front().node;
  t_.child[g][t_.child[g][0] == s ? 0 : 1] = p;
  t_.parent[s] = p;
  for (const Saved& v : path_) {
    t_.box[v.node] = saved_box_[v.node];
    own_[v.node] = v.own;
  }
  sah_sum_ = saved_sah_;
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

double Reinserter::position_sah(std::uint32_t x, std::uint32_t target) const {
  const Boxf& bx = t_.box[x];
  double cost = o_.cost.c_t * join(t_.box[target], bx).area();
  for (std::uint32_t a = t_.parent[target]; a != kNone; a = t_.parent[a])
    cost += o_.cost.c_t * (double(join(t_.box[a], bx).area()) - area(a));
  return cost;
}

// Branch and bound on the induced cost (Bittner et al. 2013): the cheapest positions other than
// S, X's own, cheapest first; `candidates` of them when EPO is to choose, else one.
std::vector<Position> Reinserter::search(std::uint32_t x, std::uint32_t s) const {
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
    const double joined = join(t_.box[e.node], bx).area();
    const double cost = c_t * joined + e.induced;
    if (e.node != s && cost < bound()) {
      const Position pos{e.node, cost};
      best.insert(
          std::upper_bound(best.begin(), best.end(), pos,
                           [](const Position& a, const Position& b) { return a.sah < b.sah; }),
          pos);
      if (best.size() > k) best.pop_back();
    }
    if (t_.leaf(e.node)) continue;
    const double induced = e.induced + c_t * (joined - area(e.node));
    if (induced + floor < bound())
      for (std::uint32_t c : t_.child[e.node]) queue.push({induced + floor, induced, c});
  }
  return best;
}

// Area(S ∩ b) for node n's box-to-be `b`: its current value when unchanged, else a query kept for
// the rest of the move.
double Reinserter::query(std::uint32_t n, const Boxf& b) {
  if (b == (on_path_[n] == move_id_ ? saved_box_[n] : t_.box[n])) return in_box_[n];
  if (memo_stamp_[n] == move_id_ && memo_box_[n] == b) return memo_in_box_[n];
  const double a = index_->area_in(b);
  memo_stamp_[n] = move_id_;
  memo_box_[n] = b;
  memo_in_box_[n] = a;
  return a;
}

// The change of the unnormalised EPO sum if X goes beside pos.node, into pos.epo: the nodes
// above the target gain X's triangles (up to the lowest common ancestor with G, X's old place),
// those of G's path below it lose them, N comes and P goes. `changes` receives their new
// Area(S ∩ B).
void Reinserter::score_epo(std::uint32_t x, Position& pos, std::vector<Change>* changes) {
  const Boxf& bx = t_.box[x];
  const double c_t = o_.cost.c_t;
  ++candidate_id_;
  double delta = 0;
  std::uint32_t a = t_.parent[pos.node];
  for (; a != kNone && on_path_[a] != move_id_; a = t_.parent[a]) {
    const double q = query(a, join(t_.box[a], bx));
    delta += c_t * (q - own_[a] - own_[x]) - term_[a];
    if (changes) changes->push_back({a, q});
  }
  for (; a != kNone; a = t_.parent[a]) above_target_[a] = candidate_id_;
  for (const Saved& v : path_) {
    if (above_target_[v.node] == candidate_id_) continue;
    const double q = query(v.node, t_.box[v.node]);
    delta += c_t * (q - own_[v.node]) - term_[v.node];
    if (changes) changes->push_back({v.node, q});
  }
  if (!changes) pos.in_box = index_->area_in(join(t_.box[pos.node], bx));
  const std::uint32_t n = t_.parent[x];
  delta += c_t * (pos.in_box - own_[pos.node] - own_[x]) - term_[n];
  if (changes) changes->push_back({n, pos.in_box});
  pos.epo = delta;
}

// After attach(): the new terms of the nodes that changed, and of those above the common
// ancestor, whose sums were refit.
void Reinserter::apply(const std::vector<Change>& changes) {
  const auto set = [&](std::uint32_t n, double q) {
    in_box_[n] = q;
    const double term = c_n(n) * (q - own_[n]);
    epo_sum_ += term - term_[n];
    term_[n] = term;
  };
  for (const Change& c : changes) set(c.node, c.in_box);
  for (const Saved& v : path_)
    if (above_target_[v.node] == candidate_id_) set(v.node, in_box_[v.node]);
}

bool Reinserter::move(std::uint32_t x) {
  if (x == t_.root || t_.parent[x] == t_.root) return false;
  const std::uint32_t s = t_.sibling(x);
  detach(x);
  const double own_place = position_sah(x, s);
  std::vector<Position> places = search(x, s);
  std::size_t best = places.size();
  double best_gain = -tolerance_;
  for (std::size_t i = 0; i < places.size(); ++i) {
    Position& pos = places[i];
    double gain = p_scale_sah() * (pos.sah - own_place);
    if (index_) {
      score_epo(x, pos);
      gain += p_scale_epo() * pos.epo;
    }
    if (gain < best_gain) {
      best_gain = gain;
      best = i;
    }
  }
  if (best == places.size()) {
    undo(x);
    return false;
  }
  std::vector<Change> changes;
  if (index_) score_epo(x, places[best], &changes);
  attach(x, places[best].node);
  if (index_) apply(changes);
  return true;
}

}  // namespace

ReinsertionResult optimize_reinsertion(
    const Bvh& bvh, const std::vector<Triangle>& triangles, const ReinsertionOptions& options,
    const std::function<void(const ReinsertionRound&)>& progress) {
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
  for (int round = 1; round <= options.iterations && !out_of_time; ++round) {
    const std::vector<std::uint32_t> ranked = opt.costliest((slice + 1) * batch);
    if (ranked.size() <= slice * batch) break;
    ReinsertionRound log;
    log.round = round;
    std::optional<Reinserter> before;
    if (measuring) before = opt;
    for (std::size_t i = slice * batch; i < ranked.size(); ++i) {
      if (timed && (out_of_time = seconds() > options.time_limit)) break;
      log.moves += opt.move(ranked[i]);
    }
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
    if (!log.accepted || p - log.objective.p < options.min_gain * std::abs(p)) ++slice;
    p = log.objective.p;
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

ReinsertionOptions reinsertion_options(const BuildOptions& o) {
  ReinsertionOptions r;
  r.cost = o.cost;
  r.alpha = o.opt_alpha;
  r.iterations = o.opt_iterations;
  r.candidates = o.opt_candidates;
  return r;
}

}  // namespace epobvh
