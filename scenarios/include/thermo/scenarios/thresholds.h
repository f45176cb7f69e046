// Accuracy thresholds for ctest regressions: one committed file
// (tests/accuracy/thresholds.yaml, schema thermo-thresholds/1) holds, per
// pipeline variant, a bound per docs/metrics.md metric ("min" for rates that must
// not fall, "max" for errors that must not grow), written from a measured
// summary minus a stated margin. Checking a suite output folder against it
// names every metric that fell, by how much, the rooms that pull it down and
// the command that reruns one of them.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace thermo::scenarios {

enum class Bound { kMin, kMax };

struct Threshold {
  std::string variant;  // "robust" | "paper"
  // Role of the suite the bound was measured on (summary.json "role"; empty
  // when the summary has none). Written beside each variant in the file.
  std::string role;
  std::string metric;  // "<group>.<name>" of docs/metrics.md, e.g. "windows.recall"
  Bound bound = Bound::kMin;
  double value = 0.0;     // the bound itself
  double measured = 0.0;  // the reference value it was derived from (for messages)
  // A min bound whose margin reaches 0 (measured <= margin): every value of
  // the metric (>= 0) would pass, so there is no bound. ThresholdsToYaml
  // writes it as a comment, CheckThresholds skips it, and a file with a min
  // bound <= 0 does not load.
  bool unbounded = false;
};

struct ThresholdMargins {
  // min bounds: measured − max(rate, items / n) for a rate over n counted items
  // (rooms, windows, matched windows), so that a few flips in a small count
  // (the paper variant matches few windows) do not fail the test.
  double rate = 0.03;
  double items = 1.0;
  double error = 0.25;  // max bounds: measured · (1 + error) + error_floor
  double error_floor = 0.005;
};

// The metrics the file bounds, with their direction.
struct BoundedMetric {
  const char* metric;
  Bound bound;
};
const std::vector<BoundedMetric>& BoundedMetrics();

// Thresholds from measured summaries (one per variant) minus the margins.
// Returns false with *error when a summary lacks a bounded metric.
bool ThresholdsFromSummaries(const std::vector<nlohmann::json>& summaries,
                             const ThresholdMargins& margins, std::vector<Threshold>* thresholds,
                             std::string* error);

// The thresholds file text (a header comment stating the margins and how to
// regenerate, then one entry per variant and metric).
std::string ThresholdsToYaml(const std::string& suite, const std::vector<Threshold>& thresholds,
                             const ThresholdMargins& margins);

// Loads a thresholds file; errors name the file, entry and what is allowed.
bool LoadThresholds(const std::filesystem::path& file, std::string* suite,
                    std::vector<Threshold>* thresholds, std::string* error);

struct ThresholdCheck {
  bool passed = false;
  int checked = 0, failed = 0;
  std::string report;  // one line per metric; failures with rooms and a rerun command
};

// Compares suite output folders (each with summary.json and rooms/*.json; one
// per variant in the thresholds) against the thresholds measured on `suite`.
// Returns false with *error when a folder or metric is missing or a folder is
// a run of another suite; a regression is check->passed == false with the
// details in check->report.
bool CheckThresholds(const std::vector<Threshold>& thresholds, const std::string& suite,
                     const std::vector<std::filesystem::path>& suite_dirs, ThresholdCheck* check,
                     std::string* error);

}  // namespace thermo::scenarios
