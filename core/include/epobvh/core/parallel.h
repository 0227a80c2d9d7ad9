#pragma once
// Thread control and deterministic parallel reductions. Every parallel loop in epobvh cuts its
// range into chunks whose boundaries depend only on the range (never on the thread count) and
// combines the chunk results in index order, so results are the same bits for any --threads.

#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_pipeline.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cassert>
#include <cstddef>
#include <memory>
#include <type_traits>
#include <utility>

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
  assert(chunk > 0);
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
//
// map may also return another type P that combine(T&, P&&) takes: a sparse chunk result folded
// into a dense total (the EPO walk's per-node areas) then needs no T per chunk.
//
// The fold runs while later chunks are still mapped, and at most a few chunks per thread wait
// for it, so memory is bounded however many chunks there are (each chunk of the EPO walk holds
// one record per triangle and node it reaches).
template <typename T, typename Map, typename Combine>
T parallel_reduce(std::size_t n, std::size_t chunk, T init, Map&& map, Combine&& combine) {
  using Part = std::decay_t<std::invoke_result_t<Map&, std::size_t, std::size_t>>;
  assert(chunk > 0);
  const std::size_t chunks = (n + chunk - 1) / chunk;
  if (chunks == 0) return init;
  if (chunks == 1) {
    combine(init, map(std::size_t(0), n));
    return init;
  }
  std::size_t next = 0;
  const auto source = [&](tbb::flow_control& fc) -> std::size_t {
    if (next == chunks) {
      fc.stop();
      return 0;
    }
    return next++;
  };
  const auto work = [&](std::size_t c) -> Part {
    const std::size_t b = c * chunk;
    return map(b, std::min(n, b + chunk));
  };
  const auto fold = [&](Part&& part) { combine(init, std::move(part)); };
  tbb::parallel_pipeline(
      4 * std::size_t(tbb::this_task_arena::max_concurrency()),
      tbb::make_filter<void, std::size_t>(tbb::filter_mode::serial_in_order, source) &
          tbb::make_filter<std::size_t, Part>(tbb::filter_mode::parallel, work) &
          tbb::make_filter<Part, void>(tbb::filter_mode::serial_in_order, fold));
  return init;
}

// Sum of f(begin, end) over fixed chunks of [0, n), added in chunk order: deterministic.
template <typename T, typename F>
T deterministic_sum(std::size_t n, std::size_t chunk, F&& f) {
  return parallel_reduce(n, chunk, T{}, f, [](T& total, T&& part) { total += part; });
}

}  // namespace epobvh
