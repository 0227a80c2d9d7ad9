#include "epobvh/core/validate.h"

#include <fmt/format.h>

#include "epobvh/core/clip.h"
#include "epobvh/core/walk.h"

namespace epobvh {

namespace {

class Checker {
 public:
  Checker(const Bvh& bvh, const std::vector<Triangle>& tris, std::size_t max)
      : bvh_(bvh), tris_(tris), max_(max) {}

  std::vector<std::string> run() {
    if (bvh_.nodes.empty()) return {describe({TreeFault::Kind::no_nodes}, bvh_)};
    if (bvh_.triangle_count != tris_.size())
      fail("the tree was built for {} triangles, the scene has {}", bvh_.triangle_count,
           tris_.size());
    if (!structure()) return out_;
    containment();
    coverage();
    return out_;
  }

 private:
  template <typename... A>
  void fail(fmt::format_string<A...> f, A&&... a) {
    if (out_.size() < max_) out_.push_back(fmt::format(f, std::forward<A>(a)...));
  }

  // Every node reached exactly once from the root, children after their parent, leaf ranges in
  // the reference array and references naming real triangles.
  bool structure() {
    std::vector<std::uint8_t> seen(bvh_.nodes.size(), 0);
    const std::optional<TreeFault> fault =
        walk_tree(bvh_, [&](const WalkNode& w) { seen[w.index] = 1; });
    if (fault && fault->kind != TreeFault::Kind::unreachable) {
      fail("{}", describe(*fault, bvh_));
      return false;
    }
    if (fault)  // every node the walk missed, not only the first
      for (std::uint32_t i = 0; i < seen.size(); ++i)
        if (!seen[i]) fail("{}", describe({TreeFault::Kind::unreachable, i}, bvh_));
    for (std::size_t r = 0; r < bvh_.refs.size(); ++r)
      if (bvh_.refs[r] >= tris_.size()) {
        fail("reference {} names triangle {} of {}", r, bvh_.refs[r], tris_.size());
        return false;
      }
    return out_.empty();
  }

  void containment() {
    for (std::uint32_t i = 0; i < bvh_.nodes.size(); ++i) {
      const BvhNode& node = bvh_.nodes[i];
      if (node.is_leaf()) continue;
      for (std::uint32_t c : {node.left(), node.right()})
        if (!node.bounds.contains(bvh_.nodes[c].bounds))
          fail("child {} leaves the box of {}", c, i);
    }
  }

  // Every triangle of positive area is referenced, and the pieces of it that its leaves hold
  // cover all of it. A triangle referenced once must lie wholly in its leaf's box.
  void coverage() {
    std::vector<std::uint32_t> times(tris_.size(), 0);
    for (std::uint32_t r : bvh_.refs) ++times[r];
    std::vector<double> covered(tris_.size(), 0.0);
    for (std::uint32_t i = 0; i < bvh_.nodes.size(); ++i) {
      const BvhNode& node = bvh_.nodes[i];
      for (std::uint32_t k = 0; k < node.count; ++k) {
        const std::uint32_t t = bvh_.refs[node.index + k];
        if (times[t] == 1) {
          if (!node.bounds.contains(tris_[t].bounds()))
            fail("triangle {} is not inside the box of its leaf {}", t, i);
        } else {
          covered[t] += clipped_area(tris_[t], Boxd(node.bounds));
        }
      }
    }
    for (std::size_t t = 0; t < tris_.size(); ++t) {
      const double a = tris_[t].area();
      if (a == 0.0) continue;
      if (times[t] == 0)
        fail("triangle {} (area {}) is not referenced", t, a);
      else if (times[t] > 1 && covered[t] < a * (1 - 1e-4))
        fail("the leaves of triangle {} cover {} of its area {}", t, covered[t], a);
    }
  }

  const Bvh& bvh_;
  const std::vector<Triangle>& tris_;
  std::size_t max_;
  std::vector<std::string> out_;
};

}  // namespace

std::vector<std::string> validate(const Bvh& bvh, const std::vector<Triangle>& triangles,
                                  std::size_t max_messages) {
  return Checker(bvh, triangles, max_messages).run();
}

}  // namespace epobvh
