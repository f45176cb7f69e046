// Private deterministic parallel loop: work split into fixed chunks that
// threads take in any order; each chunk writes only its own pre-sized outputs,
// so results never depend on the thread count.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <thread>
#include <vector>

namespace thermo::hw::internal {

// The number of threads to use for `requested` (0 = hardware concurrency).
inline int ResolveThreads(int requested) {
  if (requested > 0) return requested;
  const unsigned hw = std::thread::hardware_concurrency();
  return hw == 0 ? 1 : static_cast<int>(hw);
}

// Calls body(begin, end) for consecutive chunks of [0, count) of chunk items.
template <typename Body>
void ParallelForChunks(std::size_t count, std::size_t chunk, int threads, const Body& body) {
  if (count == 0) return;
  chunk = std::max<std::size_t>(chunk, 1);
  const std::size_t chunks = (count + chunk - 1) / chunk;
  const int workers = static_cast<int>(std::min<std::size_t>(
      chunks, static_cast<std::size_t>(std::max(1, ResolveThreads(threads)))));
  std::atomic<std::size_t> next{0};
  auto work = [&]() {
    for (std::size_t c = next++; c < chunks; c = next++)
      body(c * chunk, std::min(count, (c + 1) * chunk));
  };
  if (workers <= 1) {
    work();
    return;
  }
  std::vector<std::thread> pool;
  pool.reserve(static_cast<std::size_t>(workers - 1));
  for (int t = 1; t < workers; ++t) pool.emplace_back(work);
  work();
  for (auto& thread : pool) thread.join();
}

}  // namespace thermo::hw::internal
