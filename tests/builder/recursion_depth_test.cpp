// The top-down recursion's depth and stack: a search that peels one reference per node would make
// a chain as deep as the scene is large; past TopDown::kMaxSearchDepth the median takes over, so
// the tree is at most about kMaxSearchDepth + log2(n) deep, and each level's frame is small
// enough for a thread with a 1 MB stack (a TBB worker has 4 MB). Checked with the real binned
// search on the stack, so that its bins count in the frames.

#include <gtest/gtest.h>
#include <pthread.h>

#include <cmath>
#include <functional>
#include <vector>

#include "epobvh/builder/binned_search.h"
#include "epobvh/builder/object_partition.h"
#include "epobvh/builder/reference.h"
#include "epobvh/builder/sah_cost.h"
#include "epobvh/builder/top_down.h"
#include "epobvh/core/bvh.h"
#include "epobvh/core/parallel.h"

namespace epobvh {
namespace {

// Binned SAH's search, then a split that peels off the reference of largest x: the worst chain.
struct PeelSearch {
  BinnedSearch<SahCost> binned{32};
  using Split = BinnedSearch<SahCost>::Split;
  std::optional<Split> find(const NodeInfo& node, const SahCost& cost,
                            const StatelessCost::State& s) const {
    return binned.find(node, cost, s);
  }
  Children partition(const NodeInfo& node, const Split&) const {
    return partition_by_rank(node, 0, node.size() - 1);
  }
};

int depth_of(const Bvh& bvh, std::uint32_t i = 0, int d = 0) {
  const BvhNode& n = bvh.nodes[i];
  if (n.is_leaf()) return d;
  return std::max(depth_of(bvh, n.left(), d + 1), depth_of(bvh, n.left() + 1, d + 1));
}

// Runs f on a thread of `stack` bytes; a frame too large for it would crash the test binary.
void on_small_stack(std::size_t stack, const std::function<void()>& f) {
  pthread_attr_t attr;
  pthread_attr_init(&attr);
  ASSERT_EQ(pthread_attr_setstacksize(&attr, stack), 0);
  pthread_t t;
  auto run = [](void* p) -> void* {
    (*static_cast<const std::function<void()>*>(p))();
    return nullptr;
  };
  ASSERT_EQ(pthread_create(&t, &attr, run, const_cast<std::function<void()>*>(&f)), 0);
  pthread_join(t, nullptr);
  pthread_attr_destroy(&attr);
}

TEST(TopDownDepth, APeelingSearchStopsAtTheMedianBoundOnASmallStack) {
  const std::size_t n = 4000;
  std::vector<Triangle> tris;
  for (std::size_t i = 0; i < n; ++i) {
    const float x = float(i);
    tris.push_back({{x, 0, 0}, {x + 0.5f, 1, 0}, {x, 0, 1}});
  }
  Bvh bvh;
  on_small_stack(1 << 20, [&] {
    const ThreadLimit one(1);  // the whole recursion on this thread
    bvh = TopDown<SahCost, PeelSearch>(SahCost{}, PeelSearch{}, LeafLimits{1, 1})
              .build(make_references(tris), std::uint32_t(n));
  });
  ASSERT_EQ(bvh.nodes.size(), 2 * n - 1);
  using Builder = TopDown<SahCost, PeelSearch>;
  const int depth = depth_of(bvh);
  EXPECT_GT(depth, Builder::kMaxSearchDepth) << "the chain reached the bound";
  EXPECT_LE(depth, Builder::kMaxSearchDepth + int(std::ceil(std::log2(double(n)))));
}

}  // namespace
}  // namespace epobvh
