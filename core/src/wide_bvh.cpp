#include "epobvh/core/wide_bvh.h"

#include <fmt/format.h>

#include <cstring>
#include <span>

#include "epobvh/core/error.h"
#include "epobvh/core/hash.h"

namespace epobvh {

void WideNode::set(std::uint32_t s, const Boxf& b, std::uint32_t child_or_ref, std::uint32_t n) {
  const Boxf stored = b.empty() ? Boxf({0, 0, 0}, {0, 0, 0}) : b;
  for (int a = 0; a < 3; ++a) {
    lo[a][s] = (&stored.lo.x)[a];
    hi[a][s] = (&stored.hi.x)[a];
  }
  child[s] = child_or_ref;
  count[s] = n;
}

std::uint32_t WideNode::slots() const {
  std::uint32_t n = 0;
  while (n < kMaxWidth && used(n)) ++n;
  return n;
}

bool WideBvh::operator==(const WideBvh& o) const {
  return width == o.width && bounds == o.bounds && triangle_count == o.triangle_count &&
         refs == o.refs && nodes.size() == o.nodes.size() &&
         std::memcmp(nodes.data(), o.nodes.data(), nodes.size() * sizeof(WideNode)) == 0;
}

std::uint64_t topology_hash(const WideBvh& wide) {
  Fnv1a h;
  h.value(wide.width);
  h.value(wide.triangle_count);
  h.bytes(&wide.bounds, sizeof wide.bounds);
  h.bytes(wide.nodes.data(), wide.nodes.size() * sizeof(WideNode));
  h.bytes(wide.refs.data(), wide.refs.size() * sizeof(std::uint32_t));
  return h.h;
}

namespace {

// The fault of node i's own slots, or an empty string.
std::string slot_fault(const WideBvh& w, std::uint32_t i) {
  const WideNode& n = w.nodes[i];
  const std::uint32_t k = n.slots();
  for (std::uint32_t s = k; s < kMaxWidth; ++s)
    if (n.used(s)) return fmt::format("slot {} is used after an empty slot", s);
  if (k > w.width) return fmt::format("{} slots used in a tree of width {}", k, w.width);
  if (k == 0 || (k == 1 && !(i == 0 && n.leaf(0))))
    return fmt::format("{} children (an inner node needs two; the root may hold one leaf)", k);
  for (std::uint32_t s = 0; s < k; ++s) {
    if (n.leaf(s) && std::uint64_t(n.child[s]) + n.count[s] > w.refs.size())
      return fmt::format("slot {} points past the {} references", s, w.refs.size());
    if (!n.leaf(s) && (n.child[s] <= i || n.child[s] >= w.nodes.size()))
      return fmt::format(
          "slot {} points to node {} (children come after their parent, and "
          "there are {} nodes)",
          s, n.child[s], w.nodes.size());
  }
  return "";
}

}  // namespace

std::optional<WideFault> wide_fault(const WideBvh& w) {
  if (!valid_width(w.width)) return WideFault{0, fmt::format("width {} (4 or 8)", w.width)};
  if (w.nodes.empty()) return WideFault{0, "no nodes"};
  std::vector<std::uint8_t> reached(w.nodes.size(), 0);
  reached[0] = 1;
  // Children come after their parent, so one pass in index order sees every parent first.
  for (std::uint32_t i = 0; i < w.nodes.size(); ++i) {
    if (!reached[i]) return WideFault{i, "not reached from the root"};
    if (std::string why = slot_fault(w, i); !why.empty()) return WideFault{i, std::move(why)};
    const WideNode& n = w.nodes[i];
    for (std::uint32_t s = 0; s < n.slots(); ++s)
      if (!n.leaf(s) && reached[n.child[s]]++)
        return WideFault{i, fmt::format("slot {}: node {} is reached twice", s, n.child[s])};
  }
  return std::nullopt;
}

namespace {

struct Expander {
  const WideBvh& wide;
  BinaryExpansion& out;

  std::uint32_t add_pair() {
    const auto c = std::uint32_t(out.bvh.nodes.size());
    out.bvh.nodes.resize(c + 2);
    out.inner.resize(c + 2, 0);
    out.leaf_refs.resize(c + 2, 0);
    return c;
  }

  // Binary node b stands for slot s of wide node w.
  void slot(std::uint32_t b, const WideNode& w, std::uint32_t s) {
    out.bvh.nodes[b].bounds = w.box(s);
    if (w.leaf(s)) {
      out.bvh.nodes[b].index = w.child[s];
      out.bvh.nodes[b].count = w.count[s];
      out.leaf_refs[b] = w.count[s];
      return;
    }
    out.inner[b] = 1;
    children(b, wide.nodes[w.child[s]], 0);
  }

  // Binary node b (its box set) is inner over slots [first, k) of w: the first slot on the left,
  // the rest on the right, through a chain node when more than one is left.
  void children(std::uint32_t b, const WideNode& w, std::uint32_t first) {
    const std::uint32_t k = w.slots();
    const std::uint32_t c = add_pair();
    out.bvh.nodes[b].index = c;
    out.bvh.nodes[b].count = 0;
    slot(c, w, first);
    if (first + 2 == k) return slot(c + 1, w, first + 1);
    Boxf rest;
    for (std::uint32_t s = first + 1; s < k; ++s) rest.extend(w.box(s));
    out.bvh.nodes[c + 1].bounds = rest;
    children(c + 1, w, first + 1);
  }
};

}  // namespace

BinaryExpansion expand_to_binary(const WideBvh& wide) {
  if (const std::optional<WideFault> f = wide_fault(wide))
    throw InputError(fmt::format("wide tree: node {}: {}", f->node, f->why));
  BinaryExpansion out;
  out.bvh.refs = wide.refs;
  out.bvh.triangle_count = wide.triangle_count;
  out.bvh.nodes.resize(1);
  out.inner.assign(1, 1);
  out.leaf_refs.assign(1, 0);
  const WideNode& root = wide.nodes[0];
  out.bvh.nodes[0].bounds = wide.bounds;
  if (root.slots() == 1) {  // a single leaf
    out.bvh.nodes[0].index = root.child[0];
    out.bvh.nodes[0].count = root.count[0];
    out.leaf_refs[0] = root.count[0];
    return out;
  }
  Expander{wide, out}.children(0, root, 0);
  return out;
}

}  // namespace epobvh
