#include "epobvh/metrics/epo.h"

#include <fmt/format.h>

#include "epo_index.h"
#include "epo_worst.h"
#include "epobvh/core/clip.h"
#include "epobvh/core/error.h"
#include "epobvh/core/parallel.h"
#include "epobvh/core/scene.h"

namespace epobvh {

double epo_node_cost(const BvhNode& node, const CostConstants& cost) {
  return node.is_leaf() ? cost.c_i * double(node.count) : cost.c_t;
}

namespace {

// The piece of one triangle inside a node's box, t ∩ B_n, and its bounds.
struct Piece {
  Polygon poly;
  Boxd bounds;
  bool whole = false;                        // the triangle itself: its area is already known
  bool empty() const { return poly.n < 3; }  // a point or a segment has no area
};

// out = p ∩ b, clipping only against the planes that cut p's bounds, alternating between `out`
// and a scratch polygon so that the last plane writes into `out`. False when nothing of positive
// area is left.
bool clip_piece(const Piece& p, const Boxd& b, Piece& out) {
  if (!b.overlaps(p.bounds)) return false;
  struct Plane {
    int axis;
    double pos, sign;
  };
  Plane planes[6];
  int m = 0;
  for (int a = 0; a < 3; ++a) {
    if (p.bounds.lo[a] < b.lo[a]) planes[m++] = {a, b.lo[a], +1.0};
    if (p.bounds.hi[a] > b.hi[a]) planes[m++] = {a, b.hi[a], -1.0};
  }
  Polygon scratch;
  const Polygon* src = &p.poly;
  for (int i = 0; i < m; ++i) {
    Polygon& dst = (m - 1 - i) % 2 == 0 ? out.poly : scratch;
    clip_half(*src, planes[i].axis, planes[i].pos, planes[i].sign, dst);
    if (dst.n < 3) return false;
    src = &dst;
  }
  out.whole = false;
  out.bounds = out.poly.bounds();
  return true;
}

struct NodeArea {
  std::uint32_t node;
  double area;
};

// A node still to visit. Its piece is computed when it is visited, from the piece in its parent
// (pieces[parent]); pieces above `mark` belong to nodes whose subtrees are done by then.
struct Frame {
  std::uint32_t node, parent, mark;
  bool outside;  // t ∉ Q(parent), hence t ∉ Q(node)
};

// Scratch space of one walk, reused across the triangles of a chunk.
struct Walker {
  std::vector<Frame> stack;
  std::vector<Piece> pieces;  // 0: the whole triangle, 1: empty, then a stack of clipped pieces
};

constexpr std::uint32_t kWhole = 0, kEmpty = 1;

// Appends (n, Area(t ∩ B_n)) for every node n with t ∉ Q(n) whose box holds a piece of t of
// positive area, in a fixed depth-first order. The piece in a child is clipped from the piece in
// its parent (the child's box lies inside), shared with it when the box holds it all, and the
// subtree is pruned when the piece is empty.
void walk(const Bvh& bvh, const detail::EpoIndex& index, std::uint32_t t, const Triangle& tri,
          double area, Walker& w, std::vector<NodeArea>& out) {
  std::vector<Piece>& pieces = w.pieces;
  pieces.resize(std::max<std::size_t>(pieces.size(), 2));
  pieces[kWhole].poly = to_polygon(tri);
  pieces[kWhole].bounds = pieces[kWhole].poly.bounds();
  pieces[kWhole].whole = true;
  pieces[kEmpty] = Piece{};
  w.stack.push_back({0, kWhole, 2, false});
  while (!w.stack.empty()) {
    const Frame f = w.stack.back();
    w.stack.pop_back();
    const BvhNode& node = bvh.nodes[f.node];
    const Boxd box(node.bounds);
    // A box sticking out of its parent's may hold more of t than the parent's piece.
    const std::uint32_t from = index.nested(f.node) ? f.parent : kWhole;
    std::uint32_t piece = from, top = f.mark;
    if (!box.contains(pieces[from].bounds)) {
      if (pieces.size() <= top) pieces.resize(top + 1);
      piece = clip_piece(pieces[from], box, pieces[top]) ? top++ : kEmpty;
    }
    if (piece == kEmpty && !index.loose_below(f.node)) continue;
    const bool outside = f.outside || !index.in_subtree(f.node, t);
    if (outside && piece != kEmpty) {
      const double a = pieces[piece].whole ? area : pieces[piece].poly.area();
      if (a > 0) out.push_back({f.node, a});
    }
    if (node.is_leaf()) continue;
    w.stack.push_back({node.right(), piece, top, outside});
    w.stack.push_back({node.left(), piece, top, outside});
  }
}

// The (node, area) records of one chunk of triangles, added into the per-node totals in chunk
// order: the same bits for any thread count.
std::vector<double> node_areas(const Bvh& bvh, const std::vector<Triangle>& triangles,
                               const detail::EpoIndex& index) {
  const auto walk_chunk = [&](std::size_t b, std::size_t e) {
    std::vector<NodeArea> out;
    Walker walker;
    for (std::size_t t = b; t < e; ++t) {
      const double area = triangles[t].area();
      // Zero-area triangles contribute nothing.
      if (area > 0) walk(bvh, index, std::uint32_t(t), triangles[t], area, walker, out);
    }
    return out;
  };
  const auto add = [](std::vector<double>& node_area, std::vector<NodeArea>&& out) {
    for (const NodeArea& p : out) node_area[p.node] += p.area;
  };
  return parallel_reduce(triangles.size(), 1024, std::vector<double>(bvh.nodes.size(), 0.0),
                         walk_chunk, add);
}

// The totals, by kind and by depth, summed over the nodes in index order.
void sum_terms(const Bvh& bvh, const detail::EpoIndex& index, EpoResult& r) {
  double inner = 0, leaves = 0;
  for (std::size_t i = 0; i < bvh.nodes.size(); ++i) {
    const double term = epo_node_cost(bvh.nodes[i], r.cost) * r.node_area[i];
    const std::uint32_t d = index.depth()[i];
    if (r.by_depth.size() <= d) r.by_depth.resize(d + 1);
    (bvh.nodes[i].is_leaf() ? leaves : inner) += term;
    (bvh.nodes[i].is_leaf() ? r.by_depth[d].leaves : r.by_depth[d].inner) += term;
  }
  const double scale = r.surface_area > 0 ? 1.0 / r.surface_area : 0.0;
  r.epo = (inner + leaves) * scale;
  r.inner = inner * scale;
  r.leaves = leaves * scale;
  for (EpoDepth& d : r.by_depth) {
    d.inner *= scale;
    d.leaves *= scale;
  }
}

}  // namespace

EpoResult epo(const Bvh& bvh, const std::vector<Triangle>& triangles, const EpoOptions& options) {
  if (bvh.triangle_count != triangles.size())
    throw InputError(fmt::format("bvh: the tree was built for {} triangles, the scene has {}",
                                 bvh.triangle_count, triangles.size()));
  const detail::EpoIndex index(bvh, triangles.size());
  EpoResult r;
  r.cost = options.cost;
  r.surface_area = total_area(triangles);
  r.node_area = node_areas(bvh, triangles, index);
  sum_terms(bvh, index, r);
  r.worst = detail::worst_nodes(bvh, triangles, index, r, options);
  return r;
}

}  // namespace epobvh
