// The tree walk: the order, parents and depths it reports, and each fault it stops at.

#include <gtest/gtest.h>

#include <tuple>
#include <vector>

#include "epobvh/core/builtin_scenes.h"
#include "epobvh/core/error.h"
#include "epobvh/core/walk.h"
#include "hand_tree.h"

namespace epobvh {
namespace {

using test::hand_tree;
using test::inner;
using Kind = TreeFault::Kind;

std::vector<std::tuple<std::uint32_t, std::uint32_t, std::uint32_t>> visits(
    const Bvh& bvh, std::optional<TreeFault>* fault = nullptr) {
  std::vector<std::tuple<std::uint32_t, std::uint32_t, std::uint32_t>> v;
  const auto f =
      walk_tree(bvh, [&](const WalkNode& w) { v.emplace_back(w.index, w.parent, w.depth); });
  if (fault) *fault = f;
  return v;
}

TEST(WalkTree, VisitsParentsBeforeChildrenAndLeftBeforeRight) {
  std::optional<TreeFault> fault;
  const auto v = visits(hand_tree(), &fault);
  EXPECT_FALSE(fault.has_value());
  using T = std::tuple<std::uint32_t, std::uint32_t, std::uint32_t>;
  EXPECT_EQ(v, (std::vector<T>{{0, kNoParent, 0}, {1, 0, 1}, {2, 0, 1}, {3, 2, 2}, {4, 2, 2}}));
}

// On larger trees, against what the layout says directly: a node's parent is the inner node
// that names it, its depth the number of parent steps to the root, and index_tree hands out the
// references left to right, so a depth-first walk meets the leaves in reference order.
TEST(WalkTree, ParentsDepthsAndLeafOrderMatchTheLayout) {
  for (const std::string& kind : builtin_scene_kinds()) {
    const Bvh bvh = test::index_tree(make_builtin({kind, 3000, 5}));
    std::vector<std::uint32_t> parent(bvh.nodes.size(), kNoParent);
    for (std::uint32_t i = 0; i < bvh.nodes.size(); ++i)
      if (!bvh.nodes[i].is_leaf()) parent[bvh.nodes[i].left()] = parent[bvh.nodes[i].right()] = i;
    std::vector<int> times(bvh.nodes.size(), 0);
    std::uint32_t next_ref = 0;
    const auto fault = walk_tree(bvh, [&](const WalkNode& w) {
      ++times[w.index];
      EXPECT_EQ(w.parent, parent[w.index]) << kind << " node " << w.index;
      std::uint32_t steps = 0;
      for (std::uint32_t p = parent[w.index]; p != kNoParent; p = parent[p]) ++steps;
      EXPECT_EQ(w.depth, steps) << kind << " node " << w.index;
      const BvhNode& node = bvh.nodes[w.index];
      if (node.is_leaf()) {
        EXPECT_EQ(node.index, next_ref) << kind << " leaf " << w.index;
        next_ref = node.index + node.count;
      }
    });
    EXPECT_FALSE(fault.has_value()) << kind;
    EXPECT_EQ(next_ref, bvh.refs.size()) << kind;
    for (std::size_t i = 0; i < times.size(); ++i) ASSERT_EQ(times[i], 1) << kind << " node " << i;
    EXPECT_EQ(parents(bvh), parent) << kind;
    const std::vector<std::uint32_t> d = depths(bvh);
    for (std::uint32_t i = 0; i < bvh.nodes.size(); ++i)
      EXPECT_EQ(d[i], i == 0 ? 0u : d[parent[i]] + 1) << kind << " node " << i;
  }
}

void expect_fault(const Bvh& bvh, Kind kind, std::uint32_t node, const std::string& words,
                  std::size_t visited) {
  std::optional<TreeFault> fault;
  const auto v = visits(bvh, &fault);
  ASSERT_TRUE(fault.has_value()) << words;
  EXPECT_EQ(int(fault->kind), int(kind)) << words;
  EXPECT_EQ(fault->node, node) << words;
  EXPECT_EQ(describe(*fault, bvh), words);
  EXPECT_EQ(v.size(), visited) << words << ": the walk stops at the fault";
  EXPECT_THROW(depths(bvh), InputError) << words;
  EXPECT_THROW(parents(bvh), InputError) << words;
  EXPECT_THROW(subtree_sizes(bvh), InputError) << words;
}

TEST(WalkTree, StopsAtEachKindOfFault) {
  expect_fault(Bvh{}, Kind::no_nodes, 0, "the tree has no nodes", 0);

  Bvh b = hand_tree();
  b.nodes[4].count = 2;  // refs [2, 4) of 3
  expect_fault(b, Kind::leaf_refs, 4, "leaf 4 covers refs [2, 4) beyond the 3 references", 4);

  b = hand_tree();
  b.nodes[2].index = 1;  // nodes 1 and 2: a cycle through node 2
  expect_fault(b, Kind::children, 2, "inner node 2 has children 1 and 2 outside (2, 5)", 2);

  b = hand_tree();
  b.nodes[2].index = 4;  // children 4 and 5 of 5 nodes
  expect_fault(b, Kind::children, 2, "inner node 2 has children 4 and 5 outside (2, 5)", 2);

  // The last index: its right child would wrap to node 0 (a fuzzer's find: the walk read far
  // past the nodes).
  b = hand_tree();
  b.nodes[2].index = 0xffffffffu;
  expect_fault(b, Kind::children, 2,
               "inner node 2 has children 4294967295 and 4294967296 outside (2, 5)", 2);

  b = hand_tree();
  b.nodes[1] = inner({0, 0, 0}, {3, 3, 1}, 3);  // nodes 1 and 2 both have children 3 and 4
  std::optional<TreeFault> fault;
  visits(b, &fault);
  ASSERT_TRUE(fault.has_value());
  EXPECT_EQ(fault->child, 3u);
  expect_fault(b, Kind::reached_twice, 2, "node 3 is reached twice", 4);

  b = hand_tree();
  b.nodes.push_back(b.nodes[1]);
  b.nodes.push_back(b.nodes[1]);
  // The walk is complete (every reachable node visited) before the first missed node is named.
  expect_fault(b, Kind::unreachable, 5, "node 5 is not reachable from the root", 5);
}

TEST(WalkTree, ThrowsWithTheCallersName) {
  Bvh b = hand_tree();
  b.nodes[2].index = 4;
  try {
    walk_proper_tree(b, "cannot trace the tree", [](const WalkNode&) {});
    ADD_FAILURE() << "no exception";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "cannot trace the tree: inner node 2 has children 4 and 5 outside (2, 5)");
  }
}

}  // namespace
}  // namespace epobvh
