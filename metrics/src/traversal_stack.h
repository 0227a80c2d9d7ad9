#pragma once
// The traversal stack of the kernels: an array on the machine stack for all but freak trees, a
// heap one beyond. Entries must be trivially constructible, so that the array costs nothing per
// ray.

#include <cstddef>
#include <type_traits>
#include <vector>

namespace epobvh::detail {

// f(Entry* stack) with room for `capacity` entries.
template <typename Entry, std::size_t kFixed, typename F>
auto with_stack(std::size_t capacity, F&& f) {
  static_assert(std::is_trivially_default_constructible_v<Entry>);
  if (capacity <= kFixed) {
    Entry stack[kFixed];
    return f(stack);
  }
  std::vector<Entry> stack(capacity);
  return f(stack.data());
}

}  // namespace epobvh::detail
