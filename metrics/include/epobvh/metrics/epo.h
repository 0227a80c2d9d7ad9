#pragma once
// Exact end-point overlap (Aila, Karras and Laine 2013):
//   EPO = (1/A_P) * sum over all nodes n of C_n * Area((S_P \ Q(n)) ∩ B_n)
// C_n = c_t for inner nodes, c_i * |n| for leaves; A_P is the total triangle area, Q(n) the
// triangles referenced under n, B_n the node's box. Triangles are taken as not overlapping each
// other, so the area of the union is the sum of the clipped areas. After spatial splits a triangle
// belongs to Q(n) when any of its references lies under n (docs/metrics.md).

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "epobvh/core/bvh.h"
#include "epobvh/core/cost.h"
#include "epobvh/core/triangle.h"

namespace epobvh {

struct EpoOptions {
  CostConstants cost;
  std::size_t worst = 10;           // how many of the worst nodes to report
  std::size_t worst_triangles = 8;  // per worst node, the triangles overlapping it most
};

// One triangle outside Q(n) that overlaps a node's box, and the area of its piece in the box.
struct EpoOverlap {
  std::uint32_t triangle = 0;
  double area = 0;
};

struct EpoNode {
  std::uint32_t node = 0;  // index in Bvh::nodes
  std::uint32_t depth = 0;
  bool leaf = false;
  Boxf bounds;
  double c_n = 0;                     // c_t, or c_i * |n|
  double area = 0;                    // Area((S_P \ Q(n)) ∩ B_n)
  double contribution = 0;            // C_n * area / A_P: this node's share of EPO
  std::uint64_t overlapping = 0;      // triangles outside Q(n) with a piece of positive area in B_n
  std::vector<EpoOverlap> triangles;  // the largest of those pieces, largest first
};

// The EPO terms of the nodes at one depth.
struct EpoDepth {
  double inner = 0, leaves = 0;
};

struct EpoResult {
  double epo = 0;                  // inner + leaves
  double inner = 0;                // the terms of inner nodes
  double leaves = 0;               // the terms of leaves
  double surface_area = 0;         // A_P
  std::vector<EpoDepth> by_depth;  // by_depth[d]: the terms of the nodes at depth d (root 0)
  std::vector<double> node_area;   // Area((S_P \ Q(n)) ∩ B_n) for every node, by node index
  std::vector<EpoNode> worst;      // the largest contributions, largest first
  CostConstants cost;              // the constants it was computed with
};

// Exact EPO of `bvh` over the triangles it was built for, in parallel under the caller's
// ThreadLimit; the same bits for any thread count. Throws InputError when the tree does not fit
// the triangles or is not a proper tree in the layout of core/bvh.h.
EpoResult epo(const Bvh& bvh, const std::vector<Triangle>& triangles,
              const EpoOptions& options = {});

// C_n of one node.
double epo_node_cost(const BvhNode& node, const CostConstants& cost);

// Writes one CSV line per node (node, depth, kind, box, c_n, area, contribution); throws
// InputError naming the file when it cannot be written.
void write_epo_breakdown(const std::string& path, const Bvh& bvh, const EpoResult& result);

}  // namespace epobvh
