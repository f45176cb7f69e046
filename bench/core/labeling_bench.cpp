// Throughput of the labeling module for windows of n = 64, 256, 1024 points:
// energy evaluations per second (Eq. 5a–5c), the kNN graph by nanoflann vs the
// O(n²) brute force on the same input, Z samples per second for each
// estimator, and whole LabelWindow calls with and without a Z cache hit.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "thermo/core/energy.h"
#include "thermo/core/estimators.h"
#include "thermo/core/label_model.h"
#include "thermo/core/labeling.h"
#include "thermo/scenarios/label_model_file.h"

namespace {

using namespace thermo::core;

struct Window {
  std::vector<Eigen::Vector3f> points;
  std::vector<float> temperature_c;
  std::vector<double> t;
};

Window MakeWindow(int n) {
  std::mt19937_64 rng(static_cast<std::uint64_t>(n));
  std::uniform_real_distribution<float> uniform(0.0f, 1.0f);
  std::normal_distribution<double> noise(0.0, 0.3);
  Window window;
  for (int j = 0; j < n; ++j) {
    window.points.emplace_back(1.4f * uniform(rng), 0.01f * uniform(rng), 1.3f * uniform(rng));
    const double value = 18.0 + 0.5 * window.points.back().z() + noise(rng);
    window.temperature_c.push_back(static_cast<float>(value));
    window.t.push_back(value);
  }
  return window;
}

void BM_Energy(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const Window window = MakeWindow(n);
  const NeighbourGraph graph = BuildNeighbourGraph(window.points, 4);
  const EnergyParams params = PaperEnergyParams(WindowLabel::kClosed);
  for (auto _ : state) {
    benchmark::DoNotOptimize(Energy(WindowLabel::kClosed, params, graph, window.t.data()));
  }
  state.counters["energies_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Energy)->Arg(64)->Arg(256)->Arg(1024);

// The robust default's energy (label_model.h): the same two sums, then the
// Student-t form of the normalised statistics.
void BM_LogStatEnergy(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const Window window = MakeWindow(n);
  const NeighbourGraph graph = BuildNeighbourGraph(window.points, 4);
  const LogStatModel model = thermo::scenarios::DefaultLabelModel();
  for (auto _ : state) {
    const LogStatFeatures features =
        ComputeLogStatFeatures(ComputeEnergyTerms(graph, window.t.data()), n, model);
    benchmark::DoNotOptimize(LogStatEnergy(model.labels[0], features, model.tail_dof));
  }
  state.counters["energies_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_LogStatEnergy)->Arg(64)->Arg(256)->Arg(1024);

void BM_GraphKdTree(benchmark::State& state) {
  const Window window = MakeWindow(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(BuildNeighbourGraph(window.points, 4));
}
BENCHMARK(BM_GraphKdTree)->Arg(64)->Arg(256)->Arg(1024);

void BM_GraphBruteForce(benchmark::State& state) {
  const Window window = MakeWindow(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(BuildNeighbourGraphBruteForce(window.points, 4));
}
BENCHMARK(BM_GraphBruteForce)->Arg(64)->Arg(256)->Arg(1024);

// Z samples per second; range(1) selects the estimator.
void BM_ZSamples(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const ZEstimatorKind kind = static_cast<ZEstimatorKind>(state.range(1));
  const Window window = MakeWindow(n);
  const NeighbourGraph graph = BuildNeighbourGraph(window.points, 4);
  const LogWeightFn log_weight =
      LabelLogWeight(WindowLabel::kOpen, PaperEnergyParams(WindowLabel::kOpen), graph);
  const std::int64_t samples = 4096;
  std::int64_t done = 0;
  std::uint64_t seed = 0;
  for (auto _ : state) {
    ZEstimate estimate;
    if (kind == ZEstimatorKind::kPaper) {
      estimate = EstimatePaperLogZ(
          n, log_weight, PaperProposalFor(WindowLabel::kOpen, PaperClusters(window.points, 8)),
          samples, ++seed);
    } else {
      BoxEstimatorOptions options;
      options.kind = kind;
      options.n_samples = samples;
      options.seed = ++seed;
      estimate = EstimateBoxLogZ(n, log_weight, 4.0, options);
    }
    done += estimate.n_samples;
    benchmark::DoNotOptimize(estimate.log_z);
  }
  state.SetLabel(ToString(kind));
  state.counters["samples_per_s"] =
      benchmark::Counter(static_cast<double>(done), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ZSamples)
    ->ArgsProduct(
        {{64, 256, 1024},
         {static_cast<int>(ZEstimatorKind::kPaper), static_cast<int>(ZEstimatorKind::kUniform),
          static_cast<int>(ZEstimatorKind::kSobol), static_cast<int>(ZEstimatorKind::kAis)}})
    ->Unit(benchmark::kMillisecond);

// A whole LabelWindow call (robust variant, default normalised-statistics
// model): computing three Z, or hitting the cache.
void BM_LabelWindow(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const bool cached = state.range(1) != 0;
  const Window window = MakeWindow(n);
  ZCache cache;
  LabelingOptions options;
  options.model = thermo::scenarios::DefaultLabelModel();
  options.z_cache = &cache;
  if (cached) LabelWindow(window.points, window.temperature_c, options);
  for (auto _ : state) {
    if (!cached) cache.Clear();
    benchmark::DoNotOptimize(LabelWindow(window.points, window.temperature_c, options).p_error);
  }
  state.SetLabel(cached ? "cache hit" : "three Z computed");
}
BENCHMARK(BM_LabelWindow)->ArgsProduct({{64, 256, 1024}, {0, 1}})->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
