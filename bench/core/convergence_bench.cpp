// Convergence of every estimator of Z (docs/z-math.md) against the exact
// reference, per label, for N = 10 … 1e6 samples and R replicates: RMSE of
// log Z, mean standard error, ESS, 95 % coverage. Writes
// <out>/convergence.json, <out>/convergence.csv, <out>/table1.md (the
// paper's Table I analog), the log-log plots <out>/rmse_<label>.png (RMSE of
// log Z against N with the N^−1/2 reference) and the paper's Fig. 6 analog
// <out>/running_mean.{csv,png} (the mean sequence M_h of Section V). Run from
// the repository root:
//   build/bench/core/convergence_bench [--out=results/convergence]
//       [--replicates=50] [--max_n=1000000] [--threads=1] [benchmark flags]
// The paper estimator is scored on its gap part against the exact value of
// what it targets (PaperGapTargetLog); its full estimate has infinite
// expectation (see core/README.md), so only its drift is reported.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <mutex>
#include <string>
#include <vector>

#include "thermo/base/parallel.h"
#include "thermo/core/energy.h"
#include "thermo/core/estimators.h"
#include "thermo/core/exact_z.h"
#include "thermo/scenarios/plots.h"

namespace {

using namespace thermo::core;

constexpr int kN = 5;  // points: the largest n with a fast exact reference
constexpr double kBoxWidth = 3.0;
constexpr WindowLabel kLabels[] = {WindowLabel::kClosed, WindowLabel::kOpen, WindowLabel::kDamaged};
constexpr ZEstimatorKind kKinds[] = {ZEstimatorKind::kPaper, ZEstimatorKind::kUniform,
                                     ZEstimatorKind::kSobol, ZEstimatorKind::kAis};

struct Config {
  std::string out_dir = "results/convergence";
  int replicates = 50;
  std::int64_t max_n = 1000000;
  int threads = 1;
} config;

struct Row {
  std::string label;
  std::string estimator;
  std::int64_t n_requested = 0;
  double mean_n_samples = 0.0;
  double exact = 0.0;  // NaN when the target is infinite
  double mean_estimate = 0.0;
  double rmse = 0.0;
  double mean_std_error = 0.0;
  double mean_ess = 0.0;
  double coverage = 0.0;
  double median_full_log_z = 0.0;  // paper only: the published (divergent) estimate
  int replicates = 0;
};
std::vector<Row> rows;
std::mutex rows_mutex;

// 0.975 quantiles of Student t, d.o.f. 1..15 (the Sobol' intervals).
double TQuantile975(int dof) {
  static const double table[] = {12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306,
                                 2.262,  2.228, 2.201, 2.179, 2.160, 2.145, 2.131};
  if (dof < 1) return std::numeric_limits<double>::infinity();
  return dof <= 15 ? table[dof - 1] : 1.96;
}

int SobolScrambles(std::int64_t n) {
  return static_cast<int>(std::clamp<std::int64_t>(n / 8, 2, 16));
}

NeighbourGraph ChainGraph() {
  std::vector<Eigen::Vector3f> points;
  for (int j = 0; j < kN; ++j) {
    points.emplace_back(static_cast<float>(j) + 0.01f * j * j, 0.3f * static_cast<float>(j % 2),
                        0.0f);
  }
  return BuildNeighbourGraph(points, 2);
}

struct LabelSetup {
  LogWeightFn log_weight;
  double exact_box = 0.0;
  PaperProposal proposal;
  double exact_gap = std::numeric_limits<double>::quiet_NaN();
};

const LabelSetup& Setup(WindowLabel label) {
  static std::vector<LabelSetup> setups;
  static std::once_flag once;
  std::call_once(once, [] {
    const NeighbourGraph graph = ChainGraph();
    for (WindowLabel l : kLabels) {
      LabelSetup setup;
      setup.log_weight = LabelLogWeight(l, PaperEnergyParams(l), graph);
      setup.exact_box = ExactBoxLogZ(kN, setup.log_weight, kBoxWidth, 12, config.threads);
      setup.proposal = PaperProposalFor(l, {0, 1, 2, 3, 4});  // one point per cluster
      if (!setup.proposal.per_point) {
        setup.exact_gap =
            PaperGapTargetLog(kN, setup.log_weight, setup.proposal, 400.0, 12, config.threads);
      }
      setups.push_back(setup);
    }
  });
  return setups[static_cast<int>(label)];
}

void RunCase(benchmark::State& state, WindowLabel label, ZEstimatorKind kind, std::int64_t n) {
  const LabelSetup& setup = Setup(label);
  const int replicates = config.replicates;
  std::vector<ZEstimate> estimates(replicates);
  for (auto _ : state) {
    thermo::base::ParallelFor(
        static_cast<std::size_t>(replicates), 1, config.threads,
        [&](std::size_t first, std::size_t last) {
          for (int r = static_cast<int>(first); r < static_cast<int>(last); ++r) {
            const std::uint64_t seed = 7919ull * static_cast<std::uint64_t>(n) + r;
            if (kind == ZEstimatorKind::kPaper) {
              estimates[r] = EstimatePaperLogZ(kN, setup.log_weight, setup.proposal, n, seed);
            } else {
              BoxEstimatorOptions options;
              options.kind = kind;
              options.n_samples = n;
              options.seed = seed;
              options.replicates = SobolScrambles(n);
              estimates[r] = EstimateBoxLogZ(kN, setup.log_weight, kBoxWidth, options);
            }
          }
        });
  }
  const bool paper = kind == ZEstimatorKind::kPaper;
  const double exact = paper ? setup.exact_gap : setup.exact_box;
  const double critical =
      kind == ZEstimatorKind::kSobol ? TQuantile975(SobolScrambles(n) - 1) : 1.96;
  Row row;
  row.label = ToString(label);
  row.estimator = ToString(kind);
  row.n_requested = n;
  row.exact = exact;
  row.replicates = replicates;
  double squared = 0.0;
  int covered = 0;
  std::vector<double> full;
  for (const ZEstimate& e : estimates) {
    const double value = paper ? e.log_gap : e.log_z;
    const double se = paper ? e.gap_std_error : e.std_error;
    row.mean_n_samples += static_cast<double>(e.n_samples) / replicates;
    row.mean_estimate += value / replicates;
    row.mean_std_error += (std::isfinite(se) ? se : 0.0) / replicates;
    row.mean_ess += e.ess / replicates;
    squared += (value - exact) * (value - exact);
    if (std::abs(value - exact) <= critical * se) ++covered;
    full.push_back(e.log_z);
  }
  row.rmse = std::sqrt(squared / replicates);
  row.coverage = static_cast<double>(covered) / replicates;
  std::sort(full.begin(), full.end());
  row.median_full_log_z = paper ? full[full.size() / 2] : std::numeric_limits<double>::quiet_NaN();
  state.counters["rmse"] = row.rmse;
  state.counters["mean_se"] = row.mean_std_error;
  state.counters["ess"] = row.mean_ess;
  state.counters["coverage"] = row.coverage;
  state.counters["samples"] = row.mean_n_samples;
  std::lock_guard<std::mutex> lock(rows_mutex);
  rows.push_back(row);
}

std::string Number(double value) {
  if (!std::isfinite(value)) return "null";
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.10g", value);
  return buffer;
}

void WriteResults() {
  const std::string json_path = config.out_dir + "/convergence.json";
  const std::string csv_path = config.out_dir + "/convergence.csv";
  std::ofstream json(json_path);
  std::ofstream csv(csv_path);
  if (!json || !csv) {
    std::fprintf(stderr, "convergence_bench: cannot write to '%s' (create it or pass --out=DIR)\n",
                 config.out_dir.c_str());
    return;
  }
  json << "{\n  \"n_points\": " << kN << ",\n  \"box_width\": " << kBoxWidth
       << ",\n  \"k_neighbours\": 2,\n  \"note\": \"log Z RMSE vs exact; paper rows score the gap "
          "part against its exact target (full estimate diverges); slope -1/2 for reference\",\n"
       << "  \"rows\": [\n";
  csv << "label,estimator,n_requested,mean_n_samples,exact_log_z,mean_log_z,rmse,mean_std_error,"
         "mean_ess,coverage95,median_full_log_z,replicates\n";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Row& r = rows[i];
    json << "    {\"label\": \"" << r.label << "\", \"estimator\": \"" << r.estimator
         << "\", \"n_requested\": " << r.n_requested
         << ", \"mean_n_samples\": " << Number(r.mean_n_samples)
         << ", \"exact_log_z\": " << Number(r.exact)
         << ", \"mean_log_z\": " << Number(r.mean_estimate) << ", \"rmse\": " << Number(r.rmse)
         << ", \"mean_std_error\": " << Number(r.mean_std_error)
         << ", \"mean_ess\": " << Number(r.mean_ess) << ", \"coverage95\": " << Number(r.coverage)
         << ", \"median_full_log_z\": " << Number(r.median_full_log_z)
         << ", \"replicates\": " << r.replicates << "}" << (i + 1 < rows.size() ? "," : "") << "\n";
    csv << r.label << ',' << r.estimator << ',' << r.n_requested << ',' << Number(r.mean_n_samples)
        << ',' << Number(r.exact) << ',' << Number(r.mean_estimate) << ',' << Number(r.rmse) << ','
        << Number(r.mean_std_error) << ',' << Number(r.mean_ess) << ',' << Number(r.coverage) << ','
        << Number(r.median_full_log_z) << ',' << r.replicates << "\n";
  }
  json << "  ]\n}\n";
  std::printf("wrote %s and %s\n", json_path.c_str(), csv_path.c_str());
}

// The window of the Table I and Fig. 6 analogs: 64 octree samples on an 8×8
// grid (0.17 m × 0.16 m), K = 4, 8 chain clusters.
struct TableOneWindow {
  std::vector<Eigen::Vector3f> points;
  NeighbourGraph graph;
  std::vector<int> clusters;
  TableOneWindow() {
    for (int i = 0; i < 8; ++i) {
      for (int j = 0; j < 8; ++j) points.emplace_back(0.17f * i, 0.0f, 0.16f * j);
    }
    graph = BuildNeighbourGraph(points, 4);
    clusters = PaperClusters(points, 8);
  }
};

// The paper's Table I analog: its estimator with 1000 samples per label on a
// typical window (8×8 octree samples, K = 4, 8 chain clusters), beside the
// paper's published numbers, plus the robust box Z (Sobol', Δ = 4 K).
void WriteTableOne() {
  const TableOneWindow window;
  const NeighbourGraph& graph = window.graph;
  const std::vector<int>& clusters = window.clusters;
  const double paper_z[] = {5.79517, 5.26492, 4.64347};
  const double paper_error[] = {0.0333378, 0.0231288, 0.0379469};
  const std::string path = config.out_dir + "/table1.md";
  std::ofstream out(path);
  if (!out) return;
  out << "# Table I analog: normalization constants with 1000 samples\n\n"
      << "Window: 64 points on an 8×8 grid (0.17 m × 0.16 m), K = 4, Table II energies, "
         "paper proposal (Eq. 8–11) with 8 serpentine clusters, seed 0. `log Z ± s.e.` is "
         "the estimate and its delta-method standard error; `median log Z (50 seeds)` shows "
         "the drift of the published estimator, whose expectation is infinite (core/README.md). "
         "The box columns are the robust variant's Z on [0, 4 K]^64 by Sobol' with the same "
         "budget.\n\n"
      << "| Label | Samples | Paper Z | Paper error | ours: log Z ± s.e. | ours: Z | ESS | "
         "median log Z, 50 seeds, N=1e3 | N=1e5 | box log Z ± s.e. (Sobol', Δ=4) |\n"
      << "|---|---|---|---|---|---|---|---|---|---|\n";
  for (WindowLabel label : kLabels) {
    const int l = static_cast<int>(label);
    const LogWeightFn log_weight = LabelLogWeight(label, PaperEnergyParams(label), graph);
    const PaperProposal proposal = PaperProposalFor(label, clusters);
    const ZEstimate estimate = EstimatePaperLogZ(64, log_weight, proposal, 1000, 0);
    auto median_at = [&](std::int64_t n) {
      std::vector<double> values;
      for (int seed = 0; seed < 50; ++seed) {
        values.push_back(EstimatePaperLogZ(64, log_weight, proposal, n, 1000 + seed).log_z);
      }
      std::sort(values.begin(), values.end());
      return values[values.size() / 2];
    };
    BoxEstimatorOptions box;
    box.kind = ZEstimatorKind::kSobol;
    box.n_samples = 1024;
    box.replicates = 16;
    const ZEstimate box_estimate = EstimateBoxLogZ(64, log_weight, 4.0, box);
    char line[512];
    std::snprintf(line, sizeof(line),
                  "| %s | 1000 | %.5f | %.7f | %.4f ± %.4f | %.4g | %.1f | %.3f | %.3f | %.4f ± "
                  "%.4f |\n",
                  ToString(label), paper_z[l], paper_error[l], estimate.log_z, estimate.std_error,
                  std::exp(estimate.log_z), estimate.ess, median_at(1000), median_at(100000),
                  box_estimate.log_z, box_estimate.std_error);
    out << line;
  }
  std::printf("wrote %s\n", path.c_str());
}

// Per label, RMSE of log Z against the mean number of samples, one series per
// estimator, and the N^−1/2 line through the lowest RMSE at each estimator's
// smallest N (the rate every unbiased Monte Carlo estimator attains).
void WritePlots() {
  struct Colour {
    unsigned char r, g, b;
  };
  const Colour colours[] = {{200, 60, 40}, {40, 110, 200}, {30, 150, 60}, {150, 60, 170}};
  for (WindowLabel label : kLabels) {
    std::vector<thermo::scenarios::ScatterSeries> series;
    double best_rmse = std::numeric_limits<double>::infinity(), best_n = 0.0;
    double n_max = 0.0;
    int k = 0;
    for (ZEstimatorKind kind : kKinds) {
      thermo::scenarios::ScatterSeries s;
      s.name = std::string(ToString(kind)) + (kind == ZEstimatorKind::kPaper ? " gap" : "");
      s.r = colours[k].r, s.g = colours[k].g, s.b = colours[k].b;
      ++k;
      for (const Row& row : rows) {
        if (row.label != ToString(label) || row.estimator != ToString(kind)) continue;
        s.x.push_back(row.mean_n_samples);
        s.y.push_back(row.rmse);
        n_max = std::max(n_max, row.mean_n_samples);
      }
      if (!s.x.empty() && s.y.front() < best_rmse) best_rmse = s.y.front(), best_n = s.x.front();
      if (!s.x.empty()) series.push_back(std::move(s));
    }
    if (series.empty() || !(best_n > 0.0)) continue;
    thermo::scenarios::ScatterSeries reference;
    reference.name = "N^-1/2";
    reference.r = reference.g = reference.b = 120;
    for (double n = best_n; n <= n_max * 1.0001; n *= 1.25) {
      reference.x.push_back(n);
      reference.y.push_back(best_rmse * std::sqrt(best_n / n));
    }
    // Drawn first, so that the estimators' points lie on top of it.
    series.insert(series.begin(), std::move(reference));
    const std::string path = config.out_dir + "/rmse_" + ToString(label) + ".png";
    std::string error;
    if (!thermo::scenarios::WriteLogLogScatter(
            series, std::string("log Z error, ") + ToString(label) + ", n = 5, box width 3 K",
            "samples N", "RMSE of log Z", path, &error)) {
      std::fprintf(stderr, "convergence_bench: %s\n", error.c_str());
      continue;
    }
    std::printf("wrote %s\n", path.c_str());
  }
}

// The paper's Fig. 6 analog: the mean sequence M_h = Σ_{i<=h} f_i / h of its
// estimator on the Table I window (64 points, K = 4, 8 clusters, seed 0), per
// label, h = 2 … 1000. Sample i of EstimatePaperLogZ depends only on (seed, i)
// (fixed 1024-draw chunks with per-chunk seeds), so the estimate with h
// samples is M_h of one and the same sequence. Also the gap part, whose
// target is finite for closed and open (core/README.md).
void WriteRunningMean() {
  const TableOneWindow window;
  const NeighbourGraph& graph = window.graph;
  const std::vector<int>& clusters = window.clusters;
  const std::string csv_path = config.out_dir + "/running_mean.csv";
  std::ofstream csv(csv_path);
  if (!csv) return;
  csv << "label,h,log_m_h,log_gap_m_h\n";
  std::vector<thermo::scenarios::ScatterSeries> series;
  const unsigned char colours[3][3] = {{40, 110, 200}, {200, 60, 40}, {30, 150, 60}};
  for (WindowLabel label : kLabels) {
    const int l = static_cast<int>(label);
    const LogWeightFn log_weight = LabelLogWeight(label, PaperEnergyParams(label), graph);
    const PaperProposal proposal = PaperProposalFor(label, clusters);
    thermo::scenarios::ScatterSeries s;
    s.name = ToString(label);
    s.r = colours[l][0], s.g = colours[l][1], s.b = colours[l][2];
    for (std::int64_t h = 2; h <= 1000; ++h) {
      const ZEstimate e = EstimatePaperLogZ(64, log_weight, proposal, h, 0);
      csv << ToString(label) << ',' << h << ',' << Number(e.log_z) << ',' << Number(e.log_gap)
          << "\n";
      s.x.push_back(static_cast<double>(h));
      s.y.push_back(std::exp(e.log_z));
    }
    series.push_back(std::move(s));
  }
  std::printf("wrote %s\n", csv_path.c_str());
  const std::string path = config.out_dir + "/running_mean.png";
  std::string error;
  if (!thermo::scenarios::WriteLogLogScatter(
          series, "Fig. 6 analog: mean sequence M_h of the paper's estimator (64 points)",
          "samples h", "M_h (estimate of Z)", path, &error)) {
    std::fprintf(stderr, "convergence_bench: %s\n", error.c_str());
    return;
  }
  std::printf("wrote %s\n", path.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<char*> passthrough = {argv[0]};
  for (int i = 1; i < argc; ++i) {
    if (std::strncmp(argv[i], "--out=", 6) == 0) {
      config.out_dir = argv[i] + 6;
    } else if (std::strncmp(argv[i], "--replicates=", 13) == 0) {
      config.replicates = std::max(2, std::atoi(argv[i] + 13));
    } else if (std::strncmp(argv[i], "--max_n=", 8) == 0) {
      config.max_n = std::max<std::int64_t>(10, std::atoll(argv[i] + 8));
    } else if (std::strncmp(argv[i], "--threads=", 10) == 0) {
      config.threads = std::max(1, std::atoi(argv[i] + 10));
    } else {
      passthrough.push_back(argv[i]);
    }
  }
  for (WindowLabel label : kLabels) {
    for (ZEstimatorKind kind : kKinds) {
      for (std::int64_t n = 10; n <= config.max_n; n *= 10) {
        const std::string name =
            std::string("Z/") + ToString(label) + "/" + ToString(kind) + "/N:" + std::to_string(n);
        benchmark::RegisterBenchmark(name.c_str(), RunCase, label, kind, n)
            ->Iterations(1)
            ->UseRealTime()
            ->Unit(benchmark::kMillisecond);
      }
    }
  }
  int count = static_cast<int>(passthrough.size());
  benchmark::Initialize(&count, passthrough.data());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  std::sort(rows.begin(), rows.end(), [](const Row& a, const Row& b) {
    return std::tie(a.label, a.estimator, a.n_requested) <
           std::tie(b.label, b.estimator, b.n_requested);
  });
  WriteResults();
  WriteTableOne();
  WritePlots();
  WriteRunningMean();
  return 0;
}
