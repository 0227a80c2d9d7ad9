// The validator: a valid tree passes, and each broken invariant is named.

#include <gtest/gtest.h>

#include "epobvh/core/builtin_scenes.h"
#include "epobvh/core/validate.h"
#include "hand_tree.h"

namespace epobvh {
namespace {

using test::hand_scene;
using test::hand_tree;
using test::inner;
using test::leaf;

// The one message validate() gives, or a failure.
std::string only_message(const Bvh& bvh, const std::vector<Triangle>& tris) {
  const std::vector<std::string> m = validate(bvh, tris);
  if (m.size() != 1) {
    ADD_FAILURE() << m.size() << " messages" << (m.empty() ? "" : ", first: " + m[0]);
    return "";
  }
  return m[0];
}

#define EXPECT_HAS(msg, part) EXPECT_NE((msg).find(part), std::string::npos) << (msg)

TEST(Validate, ValidTreesGiveNoMessages) {
  EXPECT_TRUE(validate(hand_tree(), hand_scene()).empty());
  for (const std::string& kind : builtin_scene_kinds()) {
    const std::vector<Triangle> tris = make_builtin({kind, 2000, 3});
    const std::vector<std::string> m = validate(test::index_tree(tris), tris);
    EXPECT_TRUE(m.empty()) << kind << ": " << m.front();
  }
}

TEST(Validate, UnreferencedTriangle) {
  std::vector<Triangle> tris = hand_scene();
  tris.push_back({{5, 5, 5}, {6, 5, 5}, {5, 6, 5}});
  Bvh b = hand_tree();
  b.triangle_count = 4;
  EXPECT_HAS(only_message(b, tris), "triangle 3 (area 0.5) is not referenced");
  // A zero-area triangle need not be referenced: it cannot be hit.
  tris.back() = {{5, 5, 5}, {6, 5, 5}, {7, 5, 5}};
  EXPECT_TRUE(validate(b, tris).empty());
}

TEST(Validate, ChildBoxOutsideItsParent) {
  Bvh b = hand_tree();
  b.nodes[0].bounds.hi.x = 2.5f;
  EXPECT_HAS(only_message(b, hand_scene()), "child 2 leaves the box of 0");
}

TEST(Validate, TriangleOutsideItsLeafBox) {
  Bvh b = hand_tree();
  b.nodes[3].bounds.hi.z = 0.5f;  // triangle 1 reaches z = 1
  EXPECT_HAS(only_message(b, hand_scene()), "triangle 1 is not inside the box of its leaf 3");
}

TEST(Validate, UnreachableNode) {
  Bvh b = hand_tree();
  b.nodes.push_back(leaf({0, 0, 0}, {1, 1, 0}, 0, 1));
  EXPECT_HAS(only_message(b, hand_scene()), "node 5 is not reachable from the root");
  b.nodes.push_back(b.nodes.back());
  EXPECT_EQ(validate(b, hand_scene()),
            (std::vector<std::string>{"node 5 is not reachable from the root",
                                      "node 6 is not reachable from the root"}));
}

TEST(Validate, BrokenStructure) {
  Bvh twice = hand_tree();
  twice.nodes[1] = inner({0, 0, 0}, {3, 3, 1}, 3);  // nodes 1 and 2 share children 3 and 4
  EXPECT_HAS(only_message(twice, hand_scene()), "is reached twice");

  Bvh backwards = hand_tree();
  backwards.nodes[2].index = 1;
  EXPECT_HAS(only_message(backwards, hand_scene()), "inner node 2 has children 1 and 2");

  Bvh beyond = hand_tree();
  beyond.nodes[4].count = 5;
  EXPECT_HAS(only_message(beyond, hand_scene()), "leaf 4 covers refs [2, 7)");

  Bvh ref = hand_tree();
  ref.refs[2] = 9;
  EXPECT_HAS(only_message(ref, hand_scene()), "reference 2 names triangle 9 of 3");

  EXPECT_HAS(only_message(Bvh{}, hand_scene()), "no nodes");
}

TEST(Validate, TreeForAnotherScene) {
  Bvh b = hand_tree();
  b.triangle_count = 4;
  EXPECT_HAS(validate(b, hand_scene()).front(), "built for 4 triangles, the scene has 3");
  std::vector<Triangle> tris = hand_scene();
  tris.pop_back();
  EXPECT_HAS(validate(hand_tree(), tris).front(), "built for 3 triangles, the scene has 2");
}

// Triangle (0,0,0), (2,0,0), (0,2,0) (area 2), referenced by two leaves: x <= 1 holds 2 - 0.5 =
// 1.5 of it, and x >= 1 the corner triangle of legs 1, area 0.5, which lies in y <= 1.
Bvh split_tree(float right_lo_x) {
  Bvh b;
  b.nodes = {inner({0, 0, 0}, {2, 2, 0}, 1), leaf({0, 0, 0}, {1, 2, 0}, 0, 1),
             leaf({right_lo_x, 0, 0}, {2, 1, 0}, 1, 1)};
  b.refs = {0, 0};
  b.triangle_count = 1;
  return b;
}

TEST(Validate, SplitTrianglePiecesMustCoverIt) {
  const std::vector<Triangle> tris = {{{0, 0, 0}, {2, 0, 0}, {0, 2, 0}}};
  EXPECT_TRUE(validate(split_tree(1.0f), tris).empty());
  // From x = 1.5 the right leaf holds only legs 0.5, area 0.125: 1.625 of 2 is covered.
  EXPECT_HAS(only_message(split_tree(1.5f), tris),
             "the leaves of triangle 0 cover 1.625 of its area 2");
}

TEST(Validate, MessagesAreCapped) {
  std::vector<Triangle> tris = hand_scene();
  for (int i = 0; i < 30; ++i)
    tris.push_back({{float(i), 5, 5}, {float(i) + 1, 5, 5}, {float(i), 6, 5}});
  Bvh b = hand_tree();
  b.triangle_count = std::uint32_t(tris.size());
  EXPECT_EQ(validate(b, tris).size(), 20u);
  EXPECT_EQ(validate(b, tris, 5).size(), 5u);
}

}  // namespace
}  // namespace epobvh
