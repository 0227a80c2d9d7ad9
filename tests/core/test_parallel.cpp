// parallel_reduce: fixed chunks folded in chunk order, so the bits do not depend on the threads.

#include <gtest/gtest.h>

#include <bit>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <thread>
#include <vector>

#include "epobvh/core/parallel.h"

namespace epobvh {
namespace {

// Magnitudes from 2^-30 to 2^30 and both signs: a float sum of these depends on how it is
// associated.
std::vector<double> wild_values(std::size_t n) {
  std::vector<double> v(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double mantissa = 1.0 + double(i * 2654435761u % 1000) / 1000.0;
    const int exponent = int(i * 40503u % 61) - 30;
    v[i] = (i % 3 == 0 ? -1.0 : 1.0) * std::ldexp(mantissa, exponent);
  }
  return v;
}

double sum_range(const std::vector<double>& v, std::size_t b, std::size_t e) {
  double s = 0;
  for (std::size_t i = b; i < e; ++i) s += v[i];
  return s;
}

// The reduction written out serially: each chunk summed left to right, the chunk sums added to
// `init` in chunk order.
double chunked_sum(const std::vector<double>& v, std::size_t chunk, double init) {
  for (std::size_t b = 0; b < v.size(); b += chunk)
    init += sum_range(v, b, std::min(v.size(), b + chunk));
  return init;
}

double reduce_sum(const std::vector<double>& v, std::size_t chunk, double init) {
  return parallel_reduce(
      v.size(), chunk, init, [&](std::size_t b, std::size_t e) { return sum_range(v, b, e); },
      [](double& acc, double&& part) { acc += part; });
}

TEST(ParallelReduce, SameBitsForAnyThreadCount) {
  const std::vector<double> v = wild_values(100003);  // the last chunk is short
  const std::size_t chunk = 1000;
  const double expected = chunked_sum(v, chunk, 0.25);
  // The data must be able to tell association orders apart, or the test proves nothing.
  ASSERT_NE(std::bit_cast<std::uint64_t>(expected),
            std::bit_cast<std::uint64_t>(sum_range(v, 0, v.size()) + 0.25));
  ASSERT_NE(std::bit_cast<std::uint64_t>(expected),
            std::bit_cast<std::uint64_t>(chunked_sum(v, chunk / 2, 0.25)));
  for (int threads : {1, 2, 4}) {
    ThreadLimit limit(threads);
    for (int repeat = 0; repeat < 3; ++repeat)
      EXPECT_EQ(std::bit_cast<std::uint64_t>(reduce_sum(v, chunk, 0.25)),
                std::bit_cast<std::uint64_t>(expected))
          << threads << " threads";
    EXPECT_EQ(
        std::bit_cast<std::uint64_t>(deterministic_sum<double>(
            v.size(), chunk, [&](std::size_t b, std::size_t e) { return sum_range(v, b, e); })),
        std::bit_cast<std::uint64_t>(chunked_sum(v, chunk, 0.0)))
        << threads << " threads";
  }
}

TEST(ParallelReduce, CombinesInChunkOrder) {
  const std::size_t n = 10007, chunk = 100;
  for (int threads : {1, 2, 4}) {
    ThreadLimit limit(threads);
    const std::vector<std::size_t> all = parallel_reduce(
        n, chunk, std::vector<std::size_t>{n},
        [&](std::size_t b, std::size_t e) {
          // The first chunk finishes last: folding in completion order would put it late.
          if (b == 0) std::this_thread::sleep_for(std::chrono::milliseconds(20));
          std::vector<std::size_t> part(e - b);
          std::iota(part.begin(), part.end(), b);
          return part;
        },
        [](std::vector<std::size_t>& acc, std::vector<std::size_t>&& part) {
          acc.insert(acc.end(), part.begin(), part.end());
        });
    ASSERT_EQ(all.size(), n + 1) << threads << " threads";
    EXPECT_EQ(all[0], n) << "init comes first";
    for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(all[i + 1], i) << threads << " threads";
  }
}

TEST(ParallelReduce, MapMayReturnAnotherType) {
  // Chunk lengths (a size_t per chunk) folded into a list: 4 full chunks and a short one.
  const std::vector<std::size_t> lengths = parallel_reduce(
      42, 10, std::vector<std::size_t>{}, [](std::size_t b, std::size_t e) { return e - b; },
      [](std::vector<std::size_t>& acc, std::size_t&& len) { acc.push_back(len); });
  EXPECT_EQ(lengths, (std::vector<std::size_t>{10, 10, 10, 10, 2}));
}

TEST(ParallelReduce, OneChunkRunsInlineOnTheCaller) {
  for (std::size_t n : {std::size_t(1), std::size_t(7), std::size_t(64)}) {
    int calls = 0;
    std::thread::id where;
    const double got = parallel_reduce(
        n, 64, 1.5,
        [&](std::size_t b, std::size_t e) {
          ++calls;
          where = std::this_thread::get_id();
          EXPECT_EQ(b, 0u);
          EXPECT_EQ(e, n);
          return double(e - b);
        },
        [](double& acc, double&& part) { acc *= part; });
    EXPECT_EQ(calls, 1);
    EXPECT_EQ(where, std::this_thread::get_id());
    EXPECT_EQ(got, 1.5 * double(n));  // combined into init, not returned instead of it
  }
}

TEST(ParallelReduce, EmptyRangeReturnsInit) {
  int calls = 0;
  const std::vector<int> got = parallel_reduce(
      0, 16, std::vector<int>{3, 4},
      [&](std::size_t, std::size_t) {
        ++calls;
        return std::vector<int>{9};
      },
      [](std::vector<int>& acc, std::vector<int>&& part) {
        acc.insert(acc.end(), part.begin(), part.end());
      });
  EXPECT_EQ(calls, 0);
  EXPECT_EQ(got, (std::vector<int>{3, 4}));
}

}  // namespace
}  // namespace epobvh
