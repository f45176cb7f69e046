// The project's one way to run work in parallel: a loop over fixed chunks of
// an index range, and a reduction that combines per-chunk results in chunk
// order. Chunk boundaries depend on the range and the chunk size alone, never
// on the thread count, so a body that writes only its own chunk's outputs (and
// a reduction through ParallelReduce) gives bitwise the same result for any
// number of threads.
//
// Threads: `threads` <= 0 means the hardware concurrency (at least 1). The
// calling thread works too; no pool outlives a call.
//
// Exceptions: once a body throws, no further chunk starts (chunks already
// running finish); after every thread has joined, the exception of the
// lowest-index chunk that threw is rethrown. Chunks start in increasing index
// order, so that chunk is the same for any thread count.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

namespace thermo::base {

// The number of threads for a request: requested <= 0 means the hardware
// concurrency (1 when unknown).
inline int ResolveThreads(int requested) {
  if (requested > 0) return requested;
  const unsigned hardware = std::thread::hardware_concurrency();
  return hardware == 0 ? 1 : static_cast<int>(hardware);
}

// Runs worker(w) for w = 0 .. workers−1, each on its own thread (w = 0 on the
// calling thread), and joins them all. For schedulers that hand out work
// themselves (the scanner's ordered column stream); everything else uses
// ParallelFor. An exception from a worker is rethrown after the join (the
// lowest worker index's when several throw).
template <typename Worker>
void RunWorkers(int workers, const Worker& worker) {
  workers = std::max(1, workers);
  if (workers == 1) {
    worker(0);
    return;
  }
  std::vector<std::exception_ptr> failures(static_cast<std::size_t>(workers));
  auto guarded = [&](int w) {
    try {
      worker(w);
    } catch (...) {
      failures[static_cast<std::size_t>(w)] = std::current_exception();
    }
  };
  std::vector<std::thread> pool;
  pool.reserve(static_cast<std::size_t>(workers - 1));
  for (int w = 1; w < workers; ++w) pool.emplace_back(guarded, w);
  guarded(0);
  for (std::thread& thread : pool) thread.join();
  for (const std::exception_ptr& failure : failures) {
    if (failure) std::rethrow_exception(failure);
  }
}

// Calls body(begin, end) for every chunk [c·chunk, min(count, (c+1)·chunk))
// of [0, count), c = 0, 1, …, on up to `threads` threads that take the chunks
// in increasing order. chunk 0 is taken as 1.
template <typename Body>
void ParallelFor(std::size_t count, std::size_t chunk, int threads, const Body& body) {
  if (count == 0) return;
  chunk = std::max<std::size_t>(chunk, 1);
  const std::size_t chunks = (count + chunk - 1) / chunk;
  const int workers = static_cast<int>(
      std::min<std::size_t>(chunks, static_cast<std::size_t>(ResolveThreads(threads))));
  if (workers == 1) {
    for (std::size_t c = 0; c < chunks; ++c) body(c * chunk, std::min(count, (c + 1) * chunk));
    return;
  }
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::mutex failure_mutex;
  std::size_t failed_chunk = chunks;
  std::exception_ptr failure;
  RunWorkers(workers, [&](int) {
    for (std::size_t c = next++; c < chunks && !failed.load(); c = next++) {
      try {
        body(c * chunk, std::min(count, (c + 1) * chunk));
      } catch (...) {
        std::lock_guard<std::mutex> lock(failure_mutex);
        if (c < failed_chunk) {
          failed_chunk = c;
          failure = std::current_exception();
        }
        failed.store(true);
      }
    }
  });
  if (failure) std::rethrow_exception(failure);
}

// map(begin, end) -> T for every chunk of [0, count) as in ParallelFor, then
// result = combine(…combine(combine(init, T_0), T_1)…, T_last): the partial
// results are combined in chunk order on the calling thread, so a
// floating-point reduction is the same for any thread count.
template <typename T, typename Map, typename Combine>
T ParallelReduce(std::size_t count, std::size_t chunk, int threads, T init, const Map& map,
                 const Combine& combine) {
  if (count == 0) return init;
  chunk = std::max<std::size_t>(chunk, 1);
  std::vector<T> partial((count + chunk - 1) / chunk, init);
  ParallelFor(count, chunk, threads, [&](std::size_t begin, std::size_t end) {
    partial[begin / chunk] = map(begin, end);
  });
  T result = std::move(init);
  for (T& value : partial) result = combine(std::move(result), std::move(value));
  return result;
}

}  // namespace thermo::base
