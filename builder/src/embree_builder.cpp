#include "epobvh/builder/embree_builder.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <memory>
#include <stdexcept>

#include "epobvh/builder/embree_device.h"
#include "epobvh/core/clip.h"
#include "epobvh/core/error.h"

namespace epobvh {

namespace {

// The tree exactly as Embree's callbacks hand it over. The callbacks run concurrently on Embree's
// threads, so these nodes live in Embree's thread-local allocator (freed with the RTCBVH) and are
// linked by pointers; `to_bvh` then lays them out in our format in one sequential pass.
struct TmpNode {
  bool leaf;
};

struct TmpInner : TmpNode {
  explicit TmpInner(unsigned child_count_) : TmpNode{false}, child_count(child_count_) {}
  unsigned child_count;
  TmpNode* child[2] = {nullptr, nullptr};
  Boxf bounds[2];
};

struct TmpLeaf : TmpNode {
  TmpLeaf(std::uint32_t count_, std::uint32_t* ids_) : TmpNode{true}, count(count_), ids(ids_) {}
  std::uint32_t count;
  std::uint32_t* ids;  // primIDs, sorted
  Boxf bounds;         // the union of the (fragment) boxes Embree passed
};

Boxf to_box(const RTCBounds& b) {
  return {{b.lower_x, b.lower_y, b.lower_z}, {b.upper_x, b.upper_y, b.upper_z}};
}

Boxf to_box(const RTCBuildPrimitive& p) {
  return {{p.lower_x, p.lower_y, p.lower_z}, {p.upper_x, p.upper_y, p.upper_z}};
}

void to_rtc(const Boxf& b, RTCBounds* out) {
  *out = {b.lo.x, b.lo.y, b.lo.z, 0.0f, b.hi.x, b.hi.y, b.hi.z, 0.0f};
}

template <typename T>
T* allocate(RTCThreadLocalAllocator alloc, std::size_t n = 1) {
  return static_cast<T*>(rtcThreadLocalAlloc(alloc, sizeof(T) * n, alignof(T)));
}

// A null return only follows an allocation failure that Embree has already reported to the
// device's error callback; the build is then discarded.
void* create_node(RTCThreadLocalAllocator alloc, unsigned child_count, void*) {
  TmpInner* n = allocate<TmpInner>(alloc);
  if (n) new (n) TmpInner(child_count);
  return n;
}

// Embree calls this before the children's subtrees exist.
void set_node_bounds(void* node, const RTCBounds** bounds, unsigned child_count, void*) {
  auto* n = static_cast<TmpInner*>(node);
  for (unsigned i = 0; i < std::min(child_count, 2u); ++i) n->bounds[i] = to_box(*bounds[i]);
}

void set_node_children(void* node, void** children, unsigned child_count, void*) {
  auto* n = static_cast<TmpInner*>(node);
  for (unsigned i = 0; i < std::min(child_count, 2u); ++i)
    n->child[i] = static_cast<TmpNode*>(children[i]);
}

// `prims` is Embree's temporary array: copy what we keep.
void* create_leaf(RTCThreadLocalAllocator alloc, const RTCBuildPrimitive* prims, std::size_t count,
                  void*) {
  TmpLeaf* leaf = allocate<TmpLeaf>(alloc);
  std::uint32_t* ids = allocate<std::uint32_t>(alloc, count);
  if (!leaf || !ids) return nullptr;
  new (leaf) TmpLeaf(std::uint32_t(count), ids);
  for (std::size_t i = 0; i < count; ++i) {
    ids[i] = prims[i].primID;
    leaf->bounds.extend(to_box(prims[i]));
  }
  // A canonical order, whatever order Embree's partitioning left the primitives in.
  std::sort(ids, ids + count);
  return leaf;
}

// Embree asks to cut the fragment of triangle `primID` that `prim`'s box bounds at the plane
// x[dim] = pos. Splitting the box itself would keep empty space on both sides; the SBVH way
// (Stich et al. 2009) is to clip the triangle to the fragment box and bound the two pieces.
void split_primitive(const RTCBuildPrimitive* prim, unsigned dim, float pos, RTCBounds* left,
                     RTCBounds* right, void* triangles) {
  const Triangle& t = (*static_cast<const std::vector<Triangle>*>(triangles))[prim->primID];
  const BoxSplit s = split_reference(t, to_box(*prim), int(dim), pos);
  to_rtc(s.left, left);
  to_rtc(s.right, right);
}

RTCBuildQuality rtc_quality(EmbreeQuality q) {
  switch (q) {
    case EmbreeQuality::low:
      return RTC_BUILD_QUALITY_LOW;
    case EmbreeQuality::medium:
      return RTC_BUILD_QUALITY_MEDIUM;
    case EmbreeQuality::high:
      return RTC_BUILD_QUALITY_HIGH;
  }
  throw std::logic_error("unknown EmbreeQuality");
}

std::vector<RTCBuildPrimitive> build_primitives(const std::vector<Triangle>& triangles,
                                                std::size_t capacity) {
  std::vector<RTCBuildPrimitive> prims(capacity);
  for (std::size_t i = 0; i < triangles.size(); ++i) {
    const Boxf b = triangles[i].bounds();
    // geomID stays 0: the spatial-split builder keeps a split counter in its top bits.
    prims[i] = {b.lo.x, b.lo.y, b.lo.z, 0u, b.hi.x, b.hi.y, b.hi.z, std::uint32_t(i)};
  }
  return prims;
}

RTCBuildArguments arguments(EmbreeQuality quality, const BuildOptions& options) {
  RTCBuildArguments a = rtcDefaultBuildArguments();
  a.buildQuality = rtc_quality(quality);
  a.maxBranchingFactor = 2;
  // The default 32 is shallow: within 8 levels of it Embree stops evaluating the SAH.
  a.maxDepth = 1024;
  a.sahBlockSize = 1;
  a.maxLeafSize = unsigned(options.max_leaf);
  // The Morton builder makes a leaf exactly when a node holds at most minLeafSize primitives (it
  // consults maxLeafSize only to cut larger ones); with minLeafSize 1 every leaf would hold one
  // triangle, so LOW gets max_leaf for both.
  a.minLeafSize = unsigned(quality == EmbreeQuality::low ? options.max_leaf : options.min_leaf);
  a.traversalCost = float(options.cost.c_t);
  a.intersectionCost = float(options.cost.c_i);
  a.createNode = create_node;
  a.setNodeBounds = set_node_bounds;
  a.setNodeChildren = set_node_children;
  a.createLeaf = create_leaf;
  if (quality == EmbreeQuality::high) a.splitPrimitive = split_primitive;
  return a;
}

// Embree merges boxes with min/max in an order that depends on its thread schedule, and
// min(-0, +0) returns either argument, so a bound of zero may arrive as -0 or +0 (the only
// difference we have seen between trees built with 1 and 2 threads). Adding +0 maps -0 to +0 and
// leaves every other value unchanged.
Boxf canonical(const Boxf& b) {
  const Vec3f zero(0.0f);
  return {b.lo + zero, b.hi + zero};
}

Boxf root_bounds(const TmpNode* root) {
  if (root->leaf) return static_cast<const TmpLeaf*>(root)->bounds;
  const auto* n = static_cast<const TmpInner*>(root);
  return join(n->bounds[0], n->bounds[1]);
}

// Lays the tree out depth first: an inner node's two children are appended together when the
// node is visited, then the left subtree is laid out before the right one.
Bvh to_bvh(const TmpNode* root, std::uint32_t triangle_count) {
  Bvh bvh;
  bvh.triangle_count = triangle_count;
  bvh.nodes.push_back({canonical(root_bounds(root))});
  struct Item {
    const TmpNode* node;
    std::uint32_t slot;
  };
  std::vector<Item> stack{{root, 0}};
  while (!stack.empty()) {
    const Item it = stack.back();
    stack.pop_back();
    if (it.node->leaf) {
      const auto* leaf = static_cast<const TmpLeaf*>(it.node);
      bvh.nodes[it.slot].bounds = canonical(leaf->bounds);
      bvh.nodes[it.slot].index = std::uint32_t(bvh.refs.size());
      bvh.nodes[it.slot].count = leaf->count;
      bvh.refs.insert(bvh.refs.end(), leaf->ids, leaf->ids + leaf->count);
      continue;
    }
    const auto* n = static_cast<const TmpInner*>(it.node);
    if (n->child_count != 2 || !n->child[0] || !n->child[1])
      throw std::logic_error("Embree produced an inner node without two children");
    const auto first = std::uint32_t(bvh.nodes.size());
    bvh.nodes[it.slot].index = first;
    bvh.nodes.push_back({canonical(n->bounds[0])});
    bvh.nodes.push_back({canonical(n->bounds[1])});
    stack.push_back({n->child[1], first + 1});
    stack.push_back({n->child[0], first});
  }
  return bvh;
}

}  // namespace

Bvh build_embree(const std::vector<Triangle>& triangles, EmbreeQuality quality,
                 const BuildOptions& options) {
  if (triangles.empty()) throw InputError("cannot build a tree over an empty scene");
  detail::EmbreeDevice device(options.threads);
  const std::size_t capacity = triangles.size() * (quality == EmbreeQuality::high ? 2 : 1);
  // A fresh array for every build: Embree reorders it and writes split fragments into it.
  std::vector<RTCBuildPrimitive> prims = build_primitives(triangles, capacity);

  // The temporary nodes live in the RTCBVH's allocator until it is released.
  const std::unique_ptr<RTCBVHTy, void (*)(RTCBVH)> handle(rtcNewBVH(device.get()), rtcReleaseBVH);
  device.check("rtcNewBVH");
  RTCBuildArguments a = arguments(quality, options);
  a.bvh = handle.get();
  a.primitives = prims.data();
  a.primitiveCount = triangles.size();
  a.primitiveArrayCapacity = capacity;
  a.userPtr = const_cast<std::vector<Triangle>*>(&triangles);  // read only, by split_primitive
  const auto* root = static_cast<const TmpNode*>(rtcBuildBVH(&a));
  device.check("rtcBuildBVH");
  if (!root) throw std::runtime_error("rtcBuildBVH returned no tree");
  return to_bvh(root, std::uint32_t(triangles.size()));
}

}  // namespace epobvh
