#include "epobvh/builder/collapse.h"

#include <fmt/format.h>

#include <array>
#include <limits>
#include <vector>

#include "epobvh/core/error.h"

namespace epobvh {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// What C(n, i) chose: n as a leaf, n as a wide inner node, or n's children over `slots` slots.
struct Choice {
  enum Kind : std::uint8_t { leaf, internal, distribute } kind = leaf;
  std::uint8_t slots = 0;
};

// The cost tables, indexed [n * stride + i] for i in 1..W.
class Programme {
 public:
  Programme(const Bvh& bvh, const CollapseOptions& o)
      : bvh_(bvh), o_(o), W_(o.width), stride_(o.width + 1) {
    const std::size_t n = bvh.nodes.size();
    cost_.assign(n * stride_, kInf);
    choice_.assign(n * stride_, {});
    split_.assign(n * stride_, 0);
    const std::vector<std::uint32_t> size = subtree_sizes(bvh);  // checks it is a proper tree
    // Children come after their parent: a backward pass sees them first.
    for (std::size_t i = n; i-- > 0;) solve(std::uint32_t(i), size[i]);
  }

  double cost(std::uint32_t n, std::uint32_t i) const { return cost_[n * stride_ + i]; }
  Choice choice(std::uint32_t n, std::uint32_t i) const { return choice_[n * stride_ + i]; }
  // The k of C_distribute(n, j): slots of the left child.
  std::uint32_t split(std::uint32_t n, std::uint32_t j) const { return split_[n * stride_ + j]; }

 private:
  void solve(std::uint32_t n, std::uint32_t refs) {
    const BvhNode& node = bvh_.nodes[n];
    const double area = node.bounds.area();
    const double leaf = node.is_leaf() || refs <= o_.max_leaf ? o_.cost.c_i * refs * area : kInf;
    double* c = &cost_[n * stride_];
    Choice* ch = &choice_[n * stride_];
    if (node.is_leaf()) {
      for (std::uint32_t i = 1; i <= W_; ++i) c[i] = leaf, ch[i] = {Choice::leaf, 1};
      return;
    }
    std::array<double, kMaxWidth + 1> dist;
    dist.fill(kInf);
    for (std::uint32_t j = 2; j <= W_; ++j)
      for (std::uint32_t k = 1; k < j; ++k) {
        const double x = cost(node.left(), k) + cost(node.right(), j - k);
        // Strictly less: the first k among equals, so the result is one and the same tree.
        if (x < dist[j]) dist[j] = x, split_[n * stride_ + j] = std::uint8_t(k);
      }
    const double internal = dist[W_] + o_.cost.c_t * area;
    // On ties the choice with fewer nodes and slots wins.
    c[1] = leaf <= internal ? leaf : internal;
    ch[1] = {leaf <= internal ? Choice::leaf : Choice::internal, 1};
    for (std::uint32_t i = 2; i <= W_; ++i) {
      const bool fewer = c[i - 1] <= dist[i];
      c[i] = fewer ? c[i - 1] : dist[i];
      ch[i] = fewer ? ch[i - 1] : Choice{Choice::distribute, std::uint8_t(i)};
    }
  }

  const Bvh& bvh_;
  const CollapseOptions& o_;
  std::uint32_t W_, stride_;
  std::vector<double> cost_;
  std::vector<Choice> choice_;
  std::vector<std::uint8_t> split_;  // k <= W - 1 < 256: a byte per entry on trees of millions
};

struct Slot {
  std::uint32_t node;  // binary node
  bool leaf;
};

class Emitter {
 public:
  Emitter(const Bvh& bvh, const Programme& p, WideBvh& out) : bvh_(bvh), p_(p), out_(out) {}

  // The subtrees C(n, i) chose, in left-to-right order.
  void gather(std::uint32_t n, std::uint32_t i, std::vector<Slot>& slots) const {
    const Choice c = p_.choice(n, i);
    if (c.kind != Choice::distribute) return slots.push_back({n, c.kind == Choice::leaf});
    distribute(n, c.slots, slots);
  }
  void distribute(std::uint32_t n, std::uint32_t j, std::vector<Slot>& slots) const {
    const std::uint32_t k = p_.split(n, j);
    gather(bvh_.nodes[n].left(), k, slots);
    gather(bvh_.nodes[n].right(), j - k, slots);
  }

  // Appends the references of the binary leaves under n, left to right.
  void copy_refs(std::uint32_t n) {
    const BvhNode& node = bvh_.nodes[n];
    if (!node.is_leaf()) {
      copy_refs(node.left());
      return copy_refs(node.right());
    }
    out_.refs.insert(out_.refs.end(), bvh_.refs.begin() + node.index,
                     bvh_.refs.begin() + node.index + node.count);
  }

  // Fills wide node w from binary inner node n; returns the binary nodes of its inner children,
  // in the order their wide nodes were appended.
  std::vector<std::uint32_t> emit(std::uint32_t w, std::uint32_t n) {
    std::vector<Slot> slots;
    distribute(n, out_.width, slots);
    std::vector<std::uint32_t> inner;
    for (std::uint32_t s = 0; s < slots.size(); ++s) {
      const BvhNode& b = bvh_.nodes[slots[s].node];
      if (slots[s].leaf) {
        const auto first = std::uint32_t(out_.refs.size());
        copy_refs(slots[s].node);
        out_.nodes[w].set(s, b.bounds, first, std::uint32_t(out_.refs.size()) - first);
      } else {
        out_.nodes[w].set(s, b.bounds, std::uint32_t(out_.nodes.size()), 0);
        out_.nodes.emplace_back();
        inner.push_back(slots[s].node);
      }
    }
    return inner;
  }

 private:
  const Bvh& bvh_;
  const Programme& p_;
  WideBvh& out_;
};

}  // namespace

WideBvh collapse(const Bvh& bvh, const CollapseOptions& o) {
  if (!valid_width(o.width))
    throw InputError(fmt::format("collapse: width {} (must be 4 or 8)", o.width));
  if (o.max_leaf == 0) throw InputError("collapse: the wide leaf limit must be at least 1");
  const Programme p(bvh, o);
  WideBvh out;
  out.width = o.width;
  out.triangle_count = bvh.triangle_count;
  out.bounds = bvh.root().bounds;
  out.nodes.emplace_back();
  out.refs.reserve(bvh.refs.size());
  Emitter e(bvh, p, out);
  if (bvh.root().is_leaf()) {  // the whole scene in one leaf: a root of one slot
    e.copy_refs(0);
    out.nodes[0].set(0, bvh.root().bounds, 0, std::uint32_t(out.refs.size()));
    return out;
  }
  // Breadth-first: the queue holds (wide node, binary node) pairs, children after parents.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> queue{{0, 0}};
  for (std::size_t q = 0; q < queue.size(); ++q) {
    const auto [w, n] = queue[q];
    const auto first = std::uint32_t(out.nodes.size());
    const std::vector<std::uint32_t> inner = e.emit(w, n);
    for (std::uint32_t k = 0; k < inner.size(); ++k) queue.push_back({first + k, inner[k]});
  }
  return out;
}

CollapseOptions collapse_options(const BuildOptions& o) {
  return {std::uint32_t(o.width), std::uint32_t(o.wide_max_leaf), o.cost};
}

}  // namespace epobvh
