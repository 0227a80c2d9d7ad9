#pragma once
// splitmix64 (Steele, Lea and Flood 2014): the one generator behind every random draw of
// epobvh (built-in scenes, rays, the fit's bootstrap). Its output is fixed by its definition,
// unlike the std:: distributions, so results are the same bits with every standard library.

#include <cstdint>

namespace epobvh {

// The golden-ratio increment of the state.
inline constexpr std::uint64_t kSplitMixGamma = 0x9E3779B97F4A7C15ull;

// The output function: a bijective mix of 64 bits.
constexpr std::uint64_t splitmix_mix(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// The next draw of the sequence whose state is `state`.
constexpr std::uint64_t splitmix_next(std::uint64_t& state) {
  return splitmix_mix(state += kSplitMixGamma);
}

}  // namespace epobvh
