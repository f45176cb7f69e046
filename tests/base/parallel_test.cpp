// thermo/base/parallel.h: fixed chunks whatever the thread count, every index
// exactly once, reductions in chunk order, the lowest failing chunk's
// exception.
#include "thermo/base/parallel.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstddef>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace {

using thermo::base::ParallelFor;
using thermo::base::ParallelReduce;
using thermo::base::ResolveThreads;
using thermo::base::RunWorkers;

// The chunks a ParallelFor call hands out, sorted.
std::set<std::pair<std::size_t, std::size_t>> Chunks(std::size_t count, std::size_t chunk,
                                                     int threads) {
  std::mutex mutex;
  std::set<std::pair<std::size_t, std::size_t>> chunks;
  ParallelFor(count, chunk, threads, [&](std::size_t begin, std::size_t end) {
    std::lock_guard<std::mutex> lock(mutex);
    chunks.emplace(begin, end);
  });
  return chunks;
}

TEST(ParallelFor, ChunksDependOnCountAndChunkOnly) {
  const auto expected = Chunks(1000, 64, 1);
  ASSERT_EQ(expected.size(), 16u);
  EXPECT_EQ(*expected.begin(), std::make_pair(std::size_t{0}, std::size_t{64}));
  EXPECT_EQ(*expected.rbegin(), std::make_pair(std::size_t{960}, std::size_t{1000}));
  for (int threads : {2, 3, 8, 0}) EXPECT_EQ(Chunks(1000, 64, threads), expected) << threads;
  EXPECT_TRUE(Chunks(0, 64, 3).empty());
  EXPECT_EQ(Chunks(5, 0, 3).size(), 5u);  // chunk 0 is taken as 1
}

TEST(ParallelFor, VisitsEveryIndexOnce) {
  for (int threads : {1, 2, 3, 7}) {
    std::vector<std::atomic<int>> visits(10007);
    ParallelFor(visits.size(), 100, threads, [&](std::size_t begin, std::size_t end) {
      for (std::size_t i = begin; i < end; ++i) ++visits[i];
    });
    for (std::size_t i = 0; i < visits.size(); ++i) ASSERT_EQ(visits[i].load(), 1) << i;
  }
}

TEST(ParallelFor, UsesSeveralThreads) {
  // Every chunk waits (at most 10 s) until both chunks have started: two
  // distinct threads are seen only if the loop runs chunks concurrently.
  std::mutex mutex;
  std::set<std::thread::id> seen;
  std::atomic<int> entered{0};
  ParallelFor(2, 1, 2, [&](std::size_t, std::size_t) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      seen.insert(std::this_thread::get_id());
    }
    ++entered;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (entered.load() < 2 && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::yield();
    }
  });
  EXPECT_EQ(seen.size(), 2u);
}

// A sum whose value depends on the order of its floating-point additions.
double OrderSensitiveSum(int threads) {
  std::vector<double> values(5000);
  for (std::size_t i = 0; i < values.size(); ++i) {
    values[i] =
        (i % 3 == 0 ? 1e16 : 1.0) * (i % 2 == 0 ? 1.0 : -1.0) + 0.1 * static_cast<double>(i);
  }
  return ParallelReduce(
      values.size(), 37, threads, 0.0,
      [&](std::size_t begin, std::size_t end) {
        double sum = 0.0;
        for (std::size_t i = begin; i < end; ++i) sum += values[i];
        return sum;
      },
      [](double total, double part) { return total + part; });
}

TEST(ParallelReduce, CombinesInChunkOrderForAnyThreadCount) {
  const double one = OrderSensitiveSum(1);
  for (int threads : {2, 3, 8}) EXPECT_EQ(OrderSensitiveSum(threads), one) << threads;
  // The combination order is the chunks' order: a non-commutative combine
  // (string concatenation) spells the chunks in sequence.
  for (int threads : {1, 2, 3}) {
    const std::string order = ParallelReduce(
        10, 3, threads, std::string(),
        [](std::size_t begin, std::size_t) { return std::to_string(begin / 3); },
        [](std::string total, const std::string& part) { return total + part; });
    EXPECT_EQ(order, "0123") << threads;
  }
  EXPECT_EQ(ParallelReduce(
                0, 4, 2, 5, [](std::size_t, std::size_t) { return 1; },
                [](int a, int b) { return a + b; }),
            5);
}

TEST(ParallelFor, RethrowsTheLowestFailingChunksException) {
  for (int threads : {1, 2, 3}) {
    std::atomic<int> started{0};
    try {
      ParallelFor(100, 1, threads, [&](std::size_t begin, std::size_t) {
        ++started;
        if (begin == 40 || begin == 41 || begin == 70) {
          throw std::runtime_error("chunk " + std::to_string(begin));
        }
      });
      ADD_FAILURE() << "no exception, threads " << threads;
    } catch (const std::runtime_error& error) {
      EXPECT_STREQ(error.what(), "chunk 40") << threads;
    }
    // Chunks start in order and none after the failure is seen: chunks 0..40,
    // plus at most two per other thread (one running, one taken meanwhile).
    EXPECT_LE(started.load(), 41 + 2 * (threads - 1)) << threads;
    EXPECT_GE(started.load(), 41) << threads;
  }
}

TEST(RunWorkers, RunsEachWorkerOnceAndRethrows) {
  std::vector<std::atomic<int>> runs(4);
  RunWorkers(4, [&](int w) { ++runs[static_cast<std::size_t>(w)]; });
  for (auto& r : runs) EXPECT_EQ(r.load(), 1);
  EXPECT_THROW(RunWorkers(3,
                          [](int w) {
                            if (w == 2) throw std::logic_error("worker 2");
                          }),
               std::logic_error);
}

TEST(ResolveThreads, ZeroMeansHardwareConcurrency) {
  EXPECT_EQ(ResolveThreads(3), 3);
  EXPECT_GE(ResolveThreads(0), 1);
  EXPECT_EQ(ResolveThreads(-1), ResolveThreads(0));
}

}  // namespace
