// Box estimators of Z (docs/z-math.md): uniform Monte Carlo, randomized Sobol'
// quasi-Monte Carlo and annealed importance sampling on B = [0, Δ]^n, with
// log Z_B = n·log Δ + log E_{U(B)}[exp(−E/T)] (paper Eq. 7 with p = U(B)).
#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "estimator_internal.h"
#include "thermo/base/parallel.h"
#include "thermo/core/estimators.h"

namespace thermo::core {
namespace {

using internal::LogAccumulator;
using internal::MixSeed;

constexpr std::int64_t kChunk = 1024;

ZEstimate FromAccumulator(const LogAccumulator& acc, int n, double box_width) {
  ZEstimate estimate;
  estimate.log_z = n * std::log(box_width) + acc.LogMean();
  estimate.std_error = acc.LogStdError();
  estimate.ess = acc.Ess();
  estimate.n_samples = acc.count;
  return estimate;
}

ZEstimate UniformEstimate(int n, const LogWeightFn& log_weight, double box_width,
                          const BoxEstimatorOptions& options) {
  const std::int64_t chunks = (options.n_samples + kChunk - 1) / kChunk;
  std::vector<LogAccumulator> partial(chunks);
  // One fixed chunk per index (size 1): chunk = begin.
  base::ParallelFor(
      static_cast<std::size_t>(chunks), 1, options.threads, [&](std::size_t begin, std::size_t) {
        const auto chunk = static_cast<std::int64_t>(begin);
        std::mt19937_64 rng(MixSeed(options.seed, static_cast<std::uint64_t>(chunk)));
        std::uniform_real_distribution<double> uniform(0.0, box_width);
        std::vector<double> t(n);
        const std::int64_t count = std::min(kChunk, options.n_samples - chunk * kChunk);
        for (std::int64_t s = 0; s < count; ++s) {
          for (double& value : t) value = uniform(rng);
          partial[chunk].Add(log_weight(t.data()));
        }
      });
  LogAccumulator total;
  for (const LogAccumulator& acc : partial) total.Merge(acc);
  return FromAccumulator(total, n, box_width);
}

ZEstimate SobolEstimate(int n, const LogWeightFn& log_weight, double box_width,
                        const BoxEstimatorOptions& options) {
  const int replicates = options.replicates;
  const std::int64_t per_replicate = options.n_samples / replicates;
  const std::int64_t chunks_per_replicate = (per_replicate + kChunk - 1) / kChunk;
  std::vector<SobolSequence> sequences;
  sequences.reserve(replicates);
  for (int r = 0; r < replicates; ++r) {
    sequences.emplace_back(n, MixSeed(options.seed, 0x50b0100000ull + r));
  }
  std::vector<LogAccumulator> partial(static_cast<std::size_t>(replicates) * chunks_per_replicate);
  // One fixed chunk per index (size 1): chunk = begin.
  base::ParallelFor(partial.size(), 1, options.threads, [&](std::size_t begin, std::size_t) {
    const auto chunk = static_cast<std::int64_t>(begin);
    const int replicate = static_cast<int>(chunk / chunks_per_replicate);
    const std::int64_t first = (chunk % chunks_per_replicate) * kChunk;
    const std::int64_t count = std::min(kChunk, per_replicate - first);
    SobolSequence sequence = sequences[replicate];
    sequence.Seek(static_cast<std::uint64_t>(first));
    std::vector<double> t(n);
    for (std::int64_t s = 0; s < count; ++s) {
      sequence.Next(t.data());
      for (double& value : t) value *= box_width;
      partial[chunk].Add(log_weight(t.data()));
    }
  });
  // Per-replicate means; their spread gives the standard error.
  std::vector<double> log_means(replicates);
  LogAccumulator all_points;
  LogAccumulator across_replicates;
  for (int r = 0; r < replicates; ++r) {
    LogAccumulator replicate;
    for (std::int64_t c = 0; c < chunks_per_replicate; ++c) {
      replicate.Merge(partial[r * chunks_per_replicate + c]);
    }
    all_points.Merge(replicate);
    across_replicates.Add(replicate.LogMean());
  }
  ZEstimate estimate;
  estimate.log_z = n * std::log(box_width) + across_replicates.LogMean();
  estimate.std_error = across_replicates.LogStdError();
  estimate.ess = all_points.Ess();
  estimate.n_samples = all_points.count;
  return estimate;
}

// Reflects x into [0, width] (a symmetric proposal stays symmetric).
double Fold(double x, double width) {
  double y = std::fmod(x, 2.0 * width);
  if (y < 0.0) y += 2.0 * width;
  return y > width ? 2.0 * width - y : y;
}

// Annealed importance sampling (Neal 2001) along π_β ∝ w^β on B, β_k = (k/K)^3,
// with reflected random-walk Metropolis moves of all coordinates whose step
// shrinks from Δ/(2√n) at β = 0 towards the energy's scale as β grows.
ZEstimate AisEstimate(int n, const LogWeightFn& log_weight, double box_width,
                      const BoxEstimatorOptions& options) {
  const int temperatures = options.ais_temperatures;
  const int steps = options.ais_steps;
  const std::int64_t cost_per_chain = 1 + static_cast<std::int64_t>(temperatures - 1) * steps;
  const std::int64_t chains = std::max<std::int64_t>(2, options.n_samples / cost_per_chain);
  std::vector<double> beta(temperatures + 1);
  for (int k = 0; k <= temperatures; ++k) {
    beta[k] = std::pow(static_cast<double>(k) / temperatures, 3.0);
  }
  const double root_n = std::sqrt(static_cast<double>(n));
  const double wide_step = 0.5 * box_width / root_n;
  const double narrow_step = std::min(wide_step, 1.0 / root_n);
  constexpr std::int64_t kChains = 64;
  const std::int64_t chunks = (chains + kChains - 1) / kChains;
  std::vector<LogAccumulator> partial(chunks);
  // One fixed chunk per index (size 1): chunk = begin.
  base::ParallelFor(
      static_cast<std::size_t>(chunks), 1, options.threads, [&](std::size_t begin, std::size_t) {
        const auto chunk = static_cast<std::int64_t>(begin);
        std::vector<double> t(n);
        std::vector<double> proposal(n);
        const std::int64_t first = chunk * kChains;
        const std::int64_t last = std::min(chains, first + kChains);
        for (std::int64_t chain = first; chain < last; ++chain) {
          std::mt19937_64 rng(MixSeed(options.seed, 0xa150000000ull + chain));
          std::uniform_real_distribution<double> uniform(0.0, 1.0);
          std::normal_distribution<double> normal(0.0, 1.0);
          for (double& value : t) value = box_width * uniform(rng);
          double current = log_weight(t.data());
          double log_ais_weight = 0.0;
          for (int k = 1; k <= temperatures; ++k) {
            if (!(current > -std::numeric_limits<double>::infinity())) {
              log_ais_weight = -std::numeric_limits<double>::infinity();
              break;
            }
            log_ais_weight += (beta[k] - beta[k - 1]) * current;
            if (k == temperatures) break;
            const double step = wide_step + (narrow_step - wide_step) * std::sqrt(beta[k]);
            for (int s = 0; s < steps; ++s) {
              for (int j = 0; j < n; ++j) proposal[j] = Fold(t[j] + step * normal(rng), box_width);
              const double candidate = log_weight(proposal.data());
              const double log_accept = beta[k] * (candidate - current);
              if (log_accept >= 0.0 || std::log(uniform(rng)) < log_accept) {
                t.swap(proposal);
                current = candidate;
              }
            }
          }
          partial[chunk].Add(log_ais_weight);
        }
      });
  LogAccumulator total;
  for (const LogAccumulator& acc : partial) total.Merge(acc);
  ZEstimate estimate = FromAccumulator(total, n, box_width);
  estimate.n_samples = chains * cost_per_chain;
  return estimate;
}

}  // namespace

const char* ToString(ZEstimatorKind kind) {
  switch (kind) {
    case ZEstimatorKind::kPaper:
      return "paper";
    case ZEstimatorKind::kUniform:
      return "uniform";
    case ZEstimatorKind::kSobol:
      return "sobol";
    case ZEstimatorKind::kAis:
      return "ais";
  }
  return "?";
}

LogWeightFn LabelLogWeight(WindowLabel label, const EnergyParams& params,
                           const NeighbourGraph& graph) {
  auto shared = std::make_shared<const NeighbourGraph>(graph);
  const double inv_t = 1.0 / params.temperature;
  return [label, params, shared, inv_t](const double* t) {
    return -Energy(label, params, *shared, t) * inv_t;
  };
}

bool BoxEstimatorOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& why) {
    if (error != nullptr) *error = why;
    return false;
  };
  if (kind == ZEstimatorKind::kPaper) {
    return fail("box estimator kind must be uniform, sobol or ais (paper has its own call)");
  }
  if (n_samples < 2) return fail("n_samples must be >= 2");
  if (threads < 1) return fail("threads must be >= 1");
  if (kind == ZEstimatorKind::kSobol && (replicates < 2 || n_samples / replicates < 1)) {
    return fail("sobol needs replicates >= 2 and n_samples >= replicates");
  }
  if (kind == ZEstimatorKind::kAis && (ais_temperatures < 1 || ais_steps < 1)) {
    return fail("ais needs ais_temperatures >= 1 and ais_steps >= 1");
  }
  return true;
}

ZEstimate EstimateBoxLogZ(int n, const LogWeightFn& log_weight, double box_width,
                          const BoxEstimatorOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("box estimator: " + error);
  if (n < 1) throw std::invalid_argument("box estimator: need n >= 1 variables");
  if (!(box_width > 0.0) || !std::isfinite(box_width)) {
    throw std::invalid_argument("box estimator: box width must be finite and > 0");
  }
  switch (options.kind) {
    case ZEstimatorKind::kUniform:
      return UniformEstimate(n, log_weight, box_width, options);
    case ZEstimatorKind::kSobol:
      return SobolEstimate(n, log_weight, box_width, options);
    case ZEstimatorKind::kAis:
      return AisEstimate(n, log_weight, box_width, options);
    case ZEstimatorKind::kPaper:
      break;
  }
  throw std::invalid_argument("box estimator: unknown kind");
}

}  // namespace thermo::core
