#pragma once
// FNV-1a 64 over bytes: fingerprints, topology hashes, checksums and cache keys need stability
// across runs and machines, not cryptography.

#include <cstdint>
#include <cstring>

namespace epobvh {

struct Fnv1a {
  std::uint64_t h = 14695981039346656037ull;  // 0xcbf29ce484222325
  void bytes(const void* p, std::size_t n) {
    const auto* c = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ c[i]) * 1099511628211ull;
  }
  template <typename T>
  void value(const T& v) {
    bytes(&v, sizeof v);
  }
};

}  // namespace epobvh
