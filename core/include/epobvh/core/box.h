#pragma once
// Axis-aligned bounding box. An empty box has lo = +inf, hi = -inf so that extending it by a
// point or a box needs no special case.

#include <limits>

#include "epobvh/core/vec3.h"

namespace epobvh {

template <typename T>
struct Box3 {
  Vec3<T> lo{std::numeric_limits<T>::infinity()};
  Vec3<T> hi{-std::numeric_limits<T>::infinity()};

  constexpr Box3() = default;
  constexpr Box3(const Vec3<T>& lo_, const Vec3<T>& hi_) : lo(lo_), hi(hi_) {}
  template <typename U>
  constexpr explicit Box3(const Box3<U>& o) : lo(Vec3<T>(o.lo)), hi(Vec3<T>(o.hi)) {}

  constexpr bool empty() const { return lo.x > hi.x || lo.y > hi.y || lo.z > hi.z; }
  constexpr Vec3<T> extent() const { return hi - lo; }
  constexpr Vec3<T> center() const { return (lo + hi) * T(0.5); }

  constexpr Box3& extend(const Vec3<T>& p) {
    lo = min(lo, p);
    hi = max(hi, p);
    return *this;
  }
  constexpr Box3& extend(const Box3& b) {
    lo = min(lo, b.lo);
    hi = max(hi, b.hi);
    return *this;
  }

  // Surface area A(n) of the SAH; 0 for an empty box.
  constexpr T area() const {
    if (empty()) return T(0);
    const Vec3<T> e = extent();
    return T(2) * (e.x * e.y + e.y * e.z + e.z * e.x);
  }

  constexpr int largest_axis() const {
    const Vec3<T> e = extent();
    return (e.x >= e.y && e.x >= e.z) ? 0 : (e.y >= e.z ? 1 : 2);
  }

  constexpr bool contains(const Vec3<T>& p) const {
    return p.x >= lo.x && p.x <= hi.x && p.y >= lo.y && p.y <= hi.y && p.z >= lo.z && p.z <= hi.z;
  }
  constexpr bool contains(const Box3& b) const {
    return b.empty() || (contains(b.lo) && contains(b.hi));
  }
  // Closed-interval overlap: boxes that only touch overlap.
  constexpr bool overlaps(const Box3& b) const {
    return lo.x <= b.hi.x && b.lo.x <= hi.x && lo.y <= b.hi.y && b.lo.y <= hi.y && lo.z <= b.hi.z &&
           b.lo.z <= hi.z;
  }
  constexpr bool operator==(const Box3&) const = default;
};

template <typename T>
constexpr Box3<T> join(Box3<T> a, const Box3<T>& b) {
  return a.extend(b);
}
template <typename T>
constexpr Box3<T> intersect(const Box3<T>& a, const Box3<T>& b) {
  return {max(a.lo, b.lo), min(a.hi, b.hi)};
}

using Boxf = Box3<float>;
using Boxd = Box3<double>;

}  // namespace epobvh
