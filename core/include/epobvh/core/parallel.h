#pragma once
// Thread control and deterministic parallel reductions. Every parallel loop in epobvh cuts its
// range into chunks whose boundaries depend only on the range (never on the thread count) and
// combines the chunk results in index order, so results are the same bits for any --threads.

#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <cstddef>
#include <memory>
#include <optional>
#include <vector>

namespace epobvh {

// Limits TBB to `threads` worker threads while alive (0: all cores).
class ThreadLimit {
 public:
  explicit ThreadLimit(int threads);
  int threads() const { return threads_; }

 private:
  int threads_;
  std::unique_ptr<tbb::global_control> control_;
};

// f(begin, end) on fixed chunks of [0, n), in parallel.
template <typename F>
void parallel_chunks(std::size_t n, std::size_t chunk, F&& f) {
  const std::size_t chunks = (n + chunk - 1) / chunk;
  tbb::parallel_for(std::size_t(0), chunks, [&](std::size_t c) {
    const std::size_t b = c * chunk;
    f(b, std::min(n, b + chunk));
  });
}

// Reduces [0, n) over fixed chunks of `chunk` elements (boundaries depend on n and chunk only,
// never on the thread count): map(begin, end) -> T runs per chunk in parallel, then the chunk
// results are folded into `init` in chunk order with combine(T& acc, T&& part). One chunk runs
// inline, without allocating. The same bits for any thread count.
template <typename T, typename Map, typename Combine>
T parallel_reduce(std::size_t n, std::size_t chunk, T init, Map&& map, Combine&& combine) {
  const std::size_t chunks = (n + chunk - 1) / chunk;
  if (chunks <= 1) {
    if (n > 0) combine(init, map(std::size_t(0), n));
    return init;
  }
  std::vector<std::optional<T>> partial(chunks);
  tbb::parallel_for(std::size_t(0), chunks, [&](std::size_t c) {
    const std::size_t b = c * chunk;
    partial[c].emplace(map(b, std::min(n, b + chunk)));
  });
  for (std::optional<T>& p : partial) combine(init, std::move(*p));
  return init;
}

// Sum of f(begin, end) over fixed chunks of [0, n), added in chunk order: deterministic.
template <typename T, typename F>
T deterministic_sum(std::size_t n, std::size_t chunk, F&& f) {
  const std::size_t chunks = (n + chunk - 1) / chunk;
  std::vector<T> partial(chunks, T{});
  tbb::parallel_for(std::size_t(0), chunks, [&](std::size_t c) {
    const std::size_t b = c * chunk;
    partial[c] = f(b, std::min(n, b + chunk));
  });
  T total{};
  for (const T& p : partial) total += p;
  return total;
}

}  // namespace epobvh
