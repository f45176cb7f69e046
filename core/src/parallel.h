// Internal helper: deterministic parallel loops over fixed index chunks. Each
// chunk writes only its own slots of pre-sized outputs, so results do not
// depend on the thread count.
#pragma once

#include <algorithm>
#include <cstddef>
#include <thread>
#include <vector>

namespace thermo::core::internal {

// Number of worker threads for a request: threads <= 0 means the hardware
// concurrency (at least 1).
inline int ResolveThreads(int threads) {
  if (threads > 0) return threads;
  const unsigned hardware = std::thread::hardware_concurrency();
  return hardware == 0 ? 1 : static_cast<int>(hardware);
}

// Calls body(begin, end) over [0, count) split into contiguous chunks, one per
// thread. body must be safe to run concurrently on disjoint ranges.
template <class Body>
void ParallelFor(std::size_t count, int threads, const Body& body) {
  const std::size_t workers =
      std::max<std::size_t>(1, std::min<std::size_t>(ResolveThreads(threads), count / 1024 + 1));
  if (workers == 1) {
    body(std::size_t{0}, count);
    return;
  }
  std::vector<std::thread> pool;
  pool.reserve(workers);
  const std::size_t chunk = (count + workers - 1) / workers;
  for (std::size_t w = 0; w < workers; ++w) {
    const std::size_t begin = std::min(count, w * chunk);
    const std::size_t end = std::min(count, begin + chunk);
    pool.emplace_back([&body, begin, end] { body(begin, end); });
  }
  for (std::thread& thread : pool) thread.join();
}

}  // namespace thermo::core::internal
