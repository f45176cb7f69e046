// Detection throughput on ray-cast synthetic rooms of 1 M, 4 M and 16 M points
// (the reference room of tests/core: 5 × 4 × 2.8 m, yaw 20°, one window),
// with per-stage seconds as counters. The raw nanoflann kd-tree build plus
// k-NN queries on the same points run in the same process as a baseline, so
// the ratio DetectWindows / raw kd-tree survives a noisy, shared machine.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <thread>

#include "../../tests/core/synthetic_room.h"
#include "thermo/base/parallel.h"
#include "thermo/core/detection.h"
#include "thermo/core/kdtree.h"

namespace {

using thermo::core::ThermalCloud;

// One cached cloud per requested size (the generator's angular step is chosen
// so the panorama holds about that many points).
const ThermalCloud& CloudOfSize(long points) {
  static std::map<long, std::unique_ptr<ThermalCloud>> cache;
  auto& slot = cache[points];
  if (!slot) {
    thermo::core::testing::SynthRoom room = thermo::core::testing::ReferenceRoom();
    room.step_deg = std::sqrt(360.0 * 100.0 / static_cast<double>(points));
    slot = std::make_unique<ThermalCloud>(thermo::core::testing::MakeRoomCloud(room));
  }
  return *slot;
}

void BM_DetectWindows(benchmark::State& state, thermo::core::Variant variant) {
  const ThermalCloud& cloud = CloudOfSize(state.range(0));
  thermo::core::DetectionOptions options;
  options.variant = variant;
  std::map<std::string, double> stage_seconds;
  std::size_t windows = 0;
  for (auto _ : state) {
    const thermo::core::DetectionResult result = thermo::core::DetectWindows(cloud, options);
    if (!result.ok) {
      state.SkipWithError(result.failure.c_str());
      return;
    }
    windows = result.windows.size();
    for (const auto& timing : result.timings) stage_seconds[timing.stage] += timing.seconds;
  }
  for (const auto& [stage, seconds] : stage_seconds)
    state.counters["s_" + stage] = seconds / static_cast<double>(state.iterations());
  state.counters["points"] = static_cast<double>(cloud.size());
  state.counters["windows"] = static_cast<double>(windows);
  state.counters["points_per_s"] = benchmark::Counter(
      static_cast<double>(cloud.size()), benchmark::Counter::kIsIterationInvariantRate);
}

// Baseline: the raw library's cost for the dominant step (kd-tree over every
// point plus one 12-NN query per point), single pass, all threads.
void BM_RawKdTreeKnn(benchmark::State& state) {
  const ThermalCloud& cloud = CloudOfSize(state.range(0));
  for (auto _ : state) {
    const thermo::core::KdTree3f tree(cloud.points_data);
    const std::size_t n = cloud.size();
    constexpr std::size_t kChunk = 4096;
    std::vector<double> sums((n + kChunk - 1) / kChunk, 0.0);
    thermo::base::ParallelFor(n, kChunk, 0, [&](std::size_t begin, std::size_t end) {
      thermo::core::KdTree3f::Index indices[12];
      float distances[12];
      for (std::size_t i = begin; i < end; ++i) {
        tree.Knn(cloud.points_data[i], 12, indices, distances);
        sums[begin / kChunk] += distances[11];
      }
    });
    benchmark::DoNotOptimize(sums.data());
  }
  state.counters["points_per_s"] = benchmark::Counter(
      static_cast<double>(cloud.size()), benchmark::Counter::kIsIterationInvariantRate);
}

// Clustering of one dense window (a 1.2 m square sheet with range(0) points)
// at ε = 8 cm: the grid components, the kd-tree breadth-first search and
// Algorithm 2 (scan-line order, only at the smallest size).
void BM_ClusterWindow(benchmark::State& state, int method) {
  const long n = state.range(0);
  const int side = static_cast<int>(std::sqrt(static_cast<double>(n)));
  std::vector<Eigen::Vector3f> points;
  std::vector<std::uint32_t> indices;
  for (int i = 0; i < side; ++i)
    for (int j = 0; j < side; ++j) {
      points.emplace_back(1.2f * i / side, 1.2f * j / side, 0.0f);
      indices.push_back(static_cast<std::uint32_t>(points.size() - 1));
    }
  thermo::core::ClusteringOptions options;
  options.paper_max_points = 1u << 30;
  std::size_t clusters = 0;
  for (auto _ : state) {
    const auto result = method == 0 ? thermo::core::ClusterEuclidean(points, indices, options)
                        : method == 1
                            ? thermo::core::ClusterEuclideanKdTree(points, indices, options)
                            : thermo::core::ClusterAlgorithm2(points, indices, options);
    clusters = result.clusters.size();
  }
  state.counters["clusters"] = static_cast<double>(clusters);
  state.counters["points"] = static_cast<double>(points.size());
}

void PrintMachine() {
  std::ifstream cpuinfo("/proc/cpuinfo");
  std::string line, model = "unknown";
  while (std::getline(cpuinfo, line))
    if (line.rfind("model name", 0) == 0) {
      model = line.substr(line.find(':') + 2);
      break;
    }
  std::printf("machine: %s, %u hardware threads\n", model.c_str(),
              std::thread::hardware_concurrency());
}

}  // namespace

// 22 500 000 points: the full 0.04° panorama (360° × 100° / 0.04²), cloud to
// windows; run it under /usr/bin/time -v for the peak resident set size.
BENCHMARK_CAPTURE(BM_DetectWindows, robust, thermo::core::Variant::kRobust)
    ->Arg(1 << 20)
    ->Arg(1 << 22)
    ->Arg(1 << 24)
    ->Arg(22500000)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_DetectWindows, paper, thermo::core::Variant::kPaper)
    ->Arg(1 << 20)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_ClusterWindow, grid, 0)
    ->Arg(10000)
    ->Arg(40000)
    ->Arg(160000)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_ClusterWindow, kdtree, 1)
    ->Arg(10000)
    ->Arg(40000)
    ->Arg(160000)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_ClusterWindow, algorithm2, 2)
    ->Arg(10000)
    ->Arg(40000)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_RawKdTreeKnn)
    ->Arg(1 << 20)
    ->Arg(1 << 22)
    ->Arg(1 << 24)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->UseRealTime();

int main(int argc, char** argv) {
  PrintMachine();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
