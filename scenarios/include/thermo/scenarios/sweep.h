// `thermo sweep`: the operating envelope. A sweep file (thermo-sweep/1) fixes
// one or two generator range keys to each of a list of values; every value
// (or pair of values) is a cell, a generated suite run through RunSuite for
// every variant, and the cells' metrics with their 95 % intervals go into one
// tidy table (sweep.csv, sweep.json), the parameter values where each metric
// crosses 0.9 (crossings.md) and one curve plot per metric (plots/).
// Keys, outputs and columns: scenarios/README.md, "Sweep files".
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "thermo/scenarios/scenario.h"
#include "thermo/scenarios/scoring.h"
#include "thermo/scenarios/suite_shards.h"

namespace thermo::scenarios {

// The most cells a sweep may have (product of the parameters' value counts).
inline constexpr std::size_t kMaxSweepCells = 64;
// Resamples of the percentile bootstrap over rooms, and its fixed seed.
inline constexpr int kBootstrapResamples = 2000;
inline constexpr std::uint64_t kBootstrapSeed = 0x626f6f747374ULL;  // "bootst"
// The level whose crossing crossings.md reports.
inline constexpr double kCrossingLevel = 0.9;

struct SweepParameter {
  std::string key;             // a generator range key (generate.ranges)
  std::vector<double> values;  // strictly increasing, each within the key's limits
};

struct SweepSpec {
  std::filesystem::path file;
  std::string name;
  SuiteRole role = SuiteRole::kTest;  // test, shifted or other
  // base.ranges, base.scanner, base.camera as flow YAML (empty = none).
  std::string ranges_yaml, scanner_yaml, camera_yaml;
  std::vector<SweepParameter> parameters;  // one or two
  int rooms_per_cell = 0;
  std::uint64_t seed = 0;
  std::vector<std::string> variants;  // paper, paper-literal, robust
};

// One cell: the index in row-major order over the parameters (the last
// parameter varies fastest), its suite name "<sweep>_c<NN>", one value per
// parameter and its generator seed MixSeed(sweep seed, index).
struct SweepCell {
  int index = 0;
  std::string name;
  std::vector<double> values;
  std::uint64_t seed = 0;
};

// Reads and validates a sweep file; errors name FILE:LINE:COLUMN, the key and
// the allowed values.
bool LoadSweep(const std::filesystem::path& file, SweepSpec* sweep, std::string* error);
std::vector<SweepCell> SweepCells(const SweepSpec& sweep);
// The cell's thermo-suite/1 file: base ranges with each parameter fixed to
// [v, v], rooms_per_cell rooms of the cell's seed, the base overrides.
std::string CellSuiteYaml(const SweepSpec& sweep, const SweepCell& cell);
// The shortest "%.Ng" text that reads back to exactly `value` ("20", "0.05"),
// without an exponent for magnitudes in [1e-4, 1e15).
std::string SweepNumber(double value);
// The unit of a generator range key for axis labels ("K", "m", ...; "" = none).
std::string ParameterUnit(const std::string& key);

// 100·q-th percentile of `values` (linear interpolation between order
// statistics, h = (n − 1)·q); NaN when empty.
double Percentile(std::vector<double> values, double q);
// Percentile bootstrap: `resamples` samples of n indices in [0, n) drawn with
// replacement from PortableRng(seed); statistic(sample) gives k numbers; the
// result is their k 95 % intervals (2.5th and 97.5th percentiles). The same
// arguments give the same intervals on every run and thread count.
std::vector<Interval> PercentileBootstrap(
    std::size_t n, int resamples, std::uint64_t seed,
    const std::function<std::vector<double>(const std::vector<std::size_t>&)>& statistic);

// Where a curve y(x) (x increasing) crosses `level`: the first pair of
// neighbouring points on either side of it (at or above vs below), linearly
// interpolated; kNever when no point is at or above the level, kAlwaysAbove
// when every point is. `falling`: from at-or-above to below as x grows.
// `crossings` counts the sign changes. Points with a NaN y are left out.
struct Crossing {
  enum Kind { kCrosses, kNever, kAlwaysAbove } kind = kNever;
  double x = 0.0;
  bool falling = false;
  int crossings = 0;
};
Crossing FindCrossing(const std::vector<double>& x, const std::vector<double>& y, double level);
// "8.43 (falls below)", "never reaches 0.9", "always above 0.9".
std::string CrossingText(const Crossing& crossing, double level);
// The interval of a crossing from the crossings of the curve's pointwise
// lower and upper 95 % bounds, over a sweep whose parameter spans
// [x_min, x_max]: "[3.7, 11.6]", or with an open end where a bound does not
// cross inside the range ("[3.7, > 30]", "[< 2, 11.6]", "> 30", "< 2"); "—"
// when neither the curve nor a bound crosses. The direction is the point
// estimate's, else a crossing bound's. Falling: the lower bound crosses first
// and the upper bound last; rising: the upper bound first, the lower last. A
// bound that never reaches the level puts its end before the range when
// falling (after it when rising); one always at or above it, after the range
// when falling (before it when rising).
std::string CrossingIntervalText(const Crossing& point, const Crossing& lower,
                                 const Crossing& upper, double x_min, double x_max);

// One row of sweep.csv: a metric of one cell and variant with its interval
// ("wilson" over n counted items, or "bootstrap" over n rooms).
struct SweepRow {
  int cell = 0;
  std::string variant, metric, interval;
  double value = 0.0, lo = 0.0, hi = 0.0;
  long n = 0;
};
// The rows of one cell and variant from its summary and the rooms' scores
// (suite order): proportions with Wilson95 (left out when n is 0), F1, mean
// IoU, log loss and ECE with the percentile bootstrap over rooms (Summarize
// of each resample).
std::vector<SweepRow> CellRows(int cell, const std::string& variant, const nlohmann::json& summary,
                               const std::vector<RoomScore>& rooms);
// sweep.csv text (header and rows, numbers in their shortest exact form).
std::string SweepCsv(const SweepSpec& sweep, const std::vector<SweepCell>& cells,
                     const std::vector<SweepRow>& rows);

struct SweepOptions {
  std::vector<std::string> variants;  // empty = the sweep file's
  unsigned threads = 0;               // rooms in parallel (0 = all cores)
  std::filesystem::path sim_cache;    // empty = OUT/sim-cache
  bool progress = true;
  // Runs only this shard of every cell's rooms (each cell's suite sharded as
  // by `thermo suite --shard`, balanced by the rooms' estimated ray counts)
  // and writes no table: shards of one sweep may run at once into one OUT,
  // and a run without a shard into that OUT afterwards keeps every room they
  // scored and writes the tables (the same bytes as an unsharded sweep's).
  std::optional<ShardSpec> shard;
};

// Runs every cell and variant (RunSuite into OUT/cells/<cell>/<variant>/,
// resuming rooms already scored) and writes OUT/sweep.csv, OUT/sweep.json,
// OUT/crossings.md and OUT/plots/<metric>.png (with options.shard: only the
// shard's rooms, no outputs). *bad_input as for RunSuite. *unrecorded lists
// rooms whose simulation failed (no record).
bool RunSweep(const std::filesystem::path& sweep_file, const std::filesystem::path& out,
              const SweepOptions& options, std::vector<std::string>* unrecorded, std::string* error,
              bool* bad_input);

}  // namespace thermo::scenarios
