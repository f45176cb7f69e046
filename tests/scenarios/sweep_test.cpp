// Tests of sweep files (thermo-sweep/1) and the sweep's numbers: validation
// errors name the file, line and key; each cell's suite file loads with the
// parameter fixed; the committed sweeps load with fresh seeds; Wilson and
// percentile-bootstrap intervals and the 0.9 crossing on hand-made numbers;
// the station-to-window-wall distance of the generator.
#include "thermo/scenarios/sweep.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numeric>
#include <set>

#include "thermo/scenarios/generator.h"
#include "thermo/scenarios/scenario.h"

namespace thermo::scenarios {
namespace {

namespace fs = std::filesystem;

const std::string kValid = R"(schema: thermo-sweep/1
name: dt_test
role: test
seed: 8100
rooms_per_cell: 2
variants: [robust]
base:
  ranges: {size_x: [3.5, 4.5]}
  scanner: {step_deg: 0.5}
parameters:
  - key: delta_t_k
    values: [2, 10, 30]
)";

std::string Edit(const std::string& text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at == std::string::npos) return text;
  return text.substr(0, at) + to + text.substr(at + from.size());
}

// Writes text as a sweep file and loads it.
bool Load(const std::string& text, const std::string& name, SweepSpec* sweep, std::string* error,
          fs::path* file_out = nullptr) {
  const fs::path dir = fs::path(THERMO_BINARY_DIR) / "test_out" / "sweep_test";
  fs::create_directories(dir);
  const fs::path file = dir / (name + ".yaml");
  std::ofstream(file) << text;
  if (file_out) *file_out = file;
  return LoadSweep(file, sweep, error);
}

// The error of a broken file starts with FILE:LINE: and mentions `words`.
void ExpectError(const std::string& text, const std::string& name, int line,
                 const std::vector<std::string>& words) {
  SweepSpec sweep;
  std::string error;
  fs::path file;
  ASSERT_FALSE(Load(text, name, &sweep, &error, &file)) << name;
  const std::string prefix = file.string() + ":" + std::to_string(line) + ":";
  EXPECT_EQ(error.rfind(prefix, 0), 0u) << "expected " << prefix << " in: " << error;
  for (const std::string& w : words)
    EXPECT_NE(error.find(w), std::string::npos) << w << ": " << error;
}

TEST(SweepFileTest, ValidFileLoads) {
  SweepSpec sweep;
  std::string error;
  ASSERT_TRUE(Load(kValid, "valid", &sweep, &error)) << error;
  EXPECT_EQ(sweep.name, "dt_test");
  EXPECT_EQ(sweep.role, SuiteRole::kTest);
  ASSERT_EQ(sweep.parameters.size(), 1u);
  EXPECT_EQ(sweep.parameters[0].key, "delta_t_k");
  EXPECT_EQ(sweep.parameters[0].values, (std::vector<double>{2, 10, 30}));
  EXPECT_EQ(sweep.rooms_per_cell, 2);
  EXPECT_EQ(sweep.variants, std::vector<std::string>{"robust"});
}

TEST(SweepFileTest, UnknownKeyNamesLineAndSuggestion) {
  ExpectError(Edit(kValid, "rooms_per_cell: 2", "rooms_per_cel: 2"), "unknown_key", 5,
              {"rooms_per_cel", "rooms_per_cell"});
}

TEST(SweepFileTest, BadParameterKeyNamesAllowedKeys) {
  ExpectError(Edit(kValid, "key: delta_t_k", "key: delta_t"), "bad_param_key", 11,
              {"parameters[0].key", "delta_t_k", "glazing_u", "station_window_wall_distance_m"});
}

TEST(SweepFileTest, ValueOutOfRangeNamesTheValue) {
  ExpectError(Edit(kValid, "values: [2, 10, 30]", "values: [2, 10, 50]"), "out_of_range", 12,
              {"parameters[0].values[2]", "value 50 of delta_t_k", "outside"});
}

TEST(SweepFileTest, UnsortedValuesRefused) {
  ExpectError(Edit(kValid, "values: [2, 10, 30]", "values: [2, 30, 10]"), "unsorted", 12,
              {"parameters[0].values[2]", "increasing"});
  ExpectError(Edit(kValid, "values: [2, 10, 30]", "values: []"), "empty_values", 12, {"non-empty"});
}

TEST(SweepFileTest, DevAndTrainRolesRefusedWithReason) {
  ExpectError(Edit(kValid, "role: test", "role: dev"), "dev_role", 3,
              {"role", "test, shifted or other", "only reports", "fresh seed"});
  ExpectError(Edit(kValid, "role: test", "role: train"), "train_role", 3, {"only reports"});
}

TEST(SweepFileTest, OtherMistakesNameTheirLine) {
  ExpectError(Edit(kValid, "variants: [robust]", "variants: [robust, fast]"), "bad_variant", 6,
              {"variants[1]", "paper-literal"});
  ExpectError(Edit(kValid, "  ranges: {size_x: [3.5, 4.5]}", "  ranges: {size_q: [3.5, 4.5]}"),
              "bad_range", 8, {"size_q", "size_x"});
  ExpectError(kValid + "---\nschema: thermo-sweep/1\n", "two_documents", 13, {"document"});
  ExpectError(kValid +
                  "  - key: glazing_u\n    values: [0.5, 1, 2, 3, 4, 5, 6, 6.5, 7]\n"
                  "  - key: opening\n    values: [0.1, 0.2]\n",
              "two_many", 11, {"one or two"});
  ExpectError(Edit(kValid, "values: [2, 10, 30]",
                   "values: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, "
                   "20, 21, 22, 23, 24, 25, 26, 27, 28, 29, 30, 31, 32, 33, 34, 35, 36, 37, 38, "
                   "39, 40]") +
                  "  - key: glazing_u\n    values: [1, 2]\n",
              "too_many_cells", 14, {"at most 64"});
}

TEST(SweepFileTest, OverrideOfTheSweptKeyRefused) {
  ExpectError(Edit(kValid, "key: delta_t_k\n    values: [2, 10, 30]",
                   "key: scanner_step_deg\n    values: [0.2, 0.3]"),
              "step_override", 11, {"base.scanner.step_deg", "remove that override"});
}

TEST(SweepFileTest, CellSuiteFixesTheParameter) {
  SweepSpec sweep;
  std::string error;
  ASSERT_TRUE(Load(kValid, "cells", &sweep, &error)) << error;
  const std::vector<SweepCell> cells = SweepCells(sweep);
  ASSERT_EQ(cells.size(), 3u);
  EXPECT_EQ(cells[1].name, "dt_test_c01");
  EXPECT_EQ(cells[1].values, std::vector<double>{10});
  EXPECT_EQ(cells[1].seed, MixSeed(8100, 1));
  EXPECT_NE(cells[0].seed, cells[1].seed);
  const fs::path file = fs::path(THERMO_BINARY_DIR) / "test_out" / "sweep_test" / "cell.yaml";
  std::ofstream(file) << CellSuiteYaml(sweep, cells[1]);
  SuiteSpec suite;
  ASSERT_TRUE(LoadSuite(file, &suite, &error)) << error << "\n" << CellSuiteYaml(sweep, cells[1]);
  EXPECT_EQ(suite.name, "dt_test_c01");
  EXPECT_EQ(suite.role, SuiteRole::kTest);
  EXPECT_EQ(suite.generate_count, 2);
  EXPECT_EQ(suite.generate_seed, cells[1].seed);
  GeneratorRanges ranges;
  ASSERT_TRUE(ParseGeneratorRanges(suite.generate_ranges_yaml, "cell", &ranges, &error)) << error;
  EXPECT_EQ(ranges.delta_t_k.lo, 10.0);
  EXPECT_EQ(ranges.delta_t_k.hi, 10.0);
  EXPECT_EQ(ranges.size_x.hi, 4.5);
  EXPECT_FALSE(suite.scanner_overrides_yaml.empty());
}

// Every committed sweep loads, reports only, and uses a seed no suite uses.
TEST(SweepFileTest, CommittedSweepsLoadWithFreshSeeds) {
  const fs::path dir = fs::path(THERMO_SOURCE_DIR) / "scenarios" / "sweeps";
  std::set<std::uint64_t> suite_seeds;
  for (const auto& entry :
       fs::directory_iterator(fs::path(THERMO_SOURCE_DIR) / "scenarios" / "suites")) {
    SuiteSpec suite;
    std::string error;
    ASSERT_TRUE(LoadSuite(entry.path(), &suite, &error)) << error;
    if (suite.generate_count > 0) suite_seeds.insert(suite.generate_seed);
  }
  int count = 0;
  std::set<std::uint64_t> seeds;
  for (const auto& entry : fs::directory_iterator(dir)) {
    SweepSpec sweep;
    std::string error;
    ASSERT_TRUE(LoadSweep(entry.path(), &sweep, &error)) << error;
    EXPECT_EQ(suite_seeds.count(sweep.seed), 0u) << entry.path() << " reuses a suite's seed";
    EXPECT_TRUE(seeds.insert(sweep.seed).second) << entry.path() << " shares its seed";
    EXPECT_NE(sweep.role, SuiteRole::kOther) << entry.path();
    // Every room of every cell can be drawn.
    for (const SweepCell& cell : SweepCells(sweep)) {
      SuiteSpec suite;
      const fs::path file = fs::path(THERMO_BINARY_DIR) / "test_out" / "sweep_test" / "cell.yaml";
      std::ofstream(file) << CellSuiteYaml(sweep, cell);
      ASSERT_TRUE(LoadSuite(file, &suite, &error)) << error;
      GeneratorRanges ranges;
      ASSERT_TRUE(ParseGeneratorRanges(suite.generate_ranges_yaml, cell.name, &ranges, &error));
      for (int i = 0; i < suite.generate_count; ++i) {
        sim::RoomSpec spec;
        EXPECT_TRUE(GenerateRoom(ranges, suite.generate_seed, i, "r", &spec, &error)) << error;
      }
    }
    ++count;
  }
  EXPECT_GE(count, 7);
}

TEST(SweepStatsTest, WilsonIntervalsOnHandNumbers) {
  const Interval a = Wilson95(8, 10);
  EXPECT_NEAR(a.lo, 0.4901625, 1e-6);
  EXPECT_NEAR(a.hi, 0.9433178, 1e-6);
  const Interval b = Wilson95(0, 5);
  EXPECT_NEAR(b.lo, 0.0, 1e-12);
  EXPECT_NEAR(b.hi, 0.4344825, 1e-6);
  // The sweep's proportion rows carry the same interval and its count.
  nlohmann::json summary = {{"rooms", 10},
                            {"walls", {{"success_rate", 0.8}}},
                            {"windows", {{"matched", 45}, {"detected", 50}, {"true", 60}}},
                            {"labels", {{"matched", 0}, {"accuracy", 0.0}}}};
  std::vector<SweepRow> rows;
  const Interval c = Wilson95(45, 50);
  for (const SweepRow& r : CellRows(0, "robust", summary, {})) {
    if (r.metric == "walls_success_rate") {
      EXPECT_EQ(r.n, 10);
      EXPECT_NEAR(r.lo, a.lo, 1e-12);
      EXPECT_NEAR(r.hi, a.hi, 1e-12);
    }
    if (r.metric == "windows_precision") {
      EXPECT_EQ(r.n, 50);
      EXPECT_NEAR(r.value, 0.9, 1e-12);
      EXPECT_NEAR(r.lo, c.lo, 1e-12);
      EXPECT_NEAR(r.hi, c.hi, 1e-12);
    }
    EXPECT_NE(r.metric, "label_accuracy") << "a proportion over 0 items is not defined";
    rows.push_back(r);
  }
  EXPECT_EQ(rows.size(), 3u);
}

TEST(SweepStatsTest, PercentileInterpolatesOrderStatistics) {
  EXPECT_DOUBLE_EQ(Percentile({5, 1, 4, 2, 3}, 0.25), 2.0);
  EXPECT_DOUBLE_EQ(Percentile({0, 10}, 0.975), 9.75);
  EXPECT_DOUBLE_EQ(Percentile({7}, 0.025), 7.0);
  EXPECT_TRUE(std::isnan(Percentile({}, 0.5)));
}

TEST(SweepStatsTest, BootstrapOfTheMeanOnHandNumbers) {
  std::vector<double> values(20);
  std::iota(values.begin(), values.end(), 1.0);  // mean 10.5, sd of the mean ≈ 1.29
  const auto mean = [&](const std::vector<std::size_t>& sample) {
    double sum = 0;
    for (const std::size_t i : sample) sum += values[i];
    return std::vector<double>{sum / static_cast<double>(sample.size()), 3.0};
  };
  const std::vector<Interval> a = PercentileBootstrap(values.size(), 2000, 42, mean);
  ASSERT_EQ(a.size(), 2u);
  // The normal approximation gives [7.97, 13.03].
  EXPECT_GT(a[0].lo, 7.5);
  EXPECT_LT(a[0].lo, 8.6);
  EXPECT_GT(a[0].hi, 12.4);
  EXPECT_LT(a[0].hi, 13.5);
  EXPECT_DOUBLE_EQ(a[1].lo, 3.0);
  EXPECT_DOUBLE_EQ(a[1].hi, 3.0);
  const std::vector<Interval> b = PercentileBootstrap(values.size(), 2000, 42, mean);
  EXPECT_EQ(a[0].lo, b[0].lo);
  EXPECT_EQ(a[0].hi, b[0].hi);
  // Two values 0 and 1: resampled means 0, 0.5, 1 → the interval spans [0, 1].
  const std::vector<Interval> c =
      PercentileBootstrap(2, 2000, 7, [](const std::vector<std::size_t>& s) {
        return std::vector<double>{0.5 * static_cast<double>(s[0] + s[1])};
      });
  EXPECT_DOUBLE_EQ(c[0].lo, 0.0);
  EXPECT_DOUBLE_EQ(c[0].hi, 1.0);
}

TEST(SweepStatsTest, CrossingInterpolatesBetweenNeighbours) {
  Crossing rising = FindCrossing({2, 5, 10, 20}, {0.5, 0.8, 0.95, 0.99}, 0.9);
  EXPECT_EQ(rising.kind, Crossing::kCrosses);
  EXPECT_FALSE(rising.falling);
  EXPECT_NEAR(rising.x, 5.0 + 0.1 * 5.0 / 0.15, 1e-12);  // 8.333…
  Crossing falling = FindCrossing({1, 2, 3}, {1.0, 0.95, 0.7}, 0.9);
  EXPECT_EQ(falling.kind, Crossing::kCrosses);
  EXPECT_TRUE(falling.falling);
  EXPECT_NEAR(falling.x, 2.2, 1e-12);
  EXPECT_EQ(falling.crossings, 1);
  // A point exactly at the level counts as at-or-above.
  EXPECT_NEAR(FindCrossing({1, 2, 3}, {0.95, 0.9, 0.8}, 0.9).x, 2.0, 1e-12);
  // NaN points are skipped: the neighbours around the gap are used.
  const double nan = std::nan("");
  EXPECT_NEAR(FindCrossing({1, 2, 3}, {0.5, nan, 0.95}, 0.9).x, 1.0 + 0.4 * 2.0 / 0.45, 1e-12);
  EXPECT_EQ(FindCrossing({1, 2}, {0.2, 0.8}, 0.9).kind, Crossing::kNever);
  EXPECT_EQ(FindCrossing({1, 2}, {0.92, 1.0}, 0.9).kind, Crossing::kAlwaysAbove);
  const Crossing twice = FindCrossing({1, 2, 3, 4}, {0.95, 0.85, 0.95, 0.5}, 0.9);
  EXPECT_EQ(twice.crossings, 3);
  EXPECT_NEAR(twice.x, 1.5, 1e-12);
  EXPECT_EQ(CrossingText(falling, 0.9), "2.2 (falls below 0.9)");
  EXPECT_EQ(CrossingText(FindCrossing({1, 2}, {0.2, 0.8}, 0.9), 0.9), "never reaches 0.9");
}

TEST(SweepStatsTest, CrossingIntervalHasOpenEndsWhereABoundDoesNotCross) {
  const std::vector<double> x = {2, 4, 8, 16, 30};
  const auto at = [&](std::vector<double> y) { return FindCrossing(x, y, 0.9); };
  // Falling: the lower bound falls first (5), the upper bound last (12).
  const Crossing point = at({0.99, 0.95, 0.85, 0.7, 0.6});
  const Crossing lower = at({0.95, 0.85, 0.7, 0.6, 0.5});
  const Crossing upper = at({1.0, 1.0, 0.95, 0.85, 0.8});
  EXPECT_EQ(CrossingIntervalText(point, lower, upper, 2, 30), "[3, 12]");
  // An upper bound that stays above: the crossing may lie beyond the range.
  const Crossing upper_above = at({1, 1, 1, 1, 0.95});
  EXPECT_EQ(CrossingIntervalText(point, lower, upper_above, 2, 30), "[3, > 30]");
  // A lower bound that never reaches the level: the crossing may lie before it.
  const Crossing lower_never = at({0.8, 0.8, 0.7, 0.6, 0.5});
  EXPECT_EQ(CrossingIntervalText(point, lower_never, upper, 2, 30), "[< 2, 12]");
  EXPECT_EQ(CrossingIntervalText(point, lower_never, upper_above, 2, 30), "[< 2, > 30]");
  // Rising: the upper bound rises first, the lower bound last; a lower bound
  // that never reaches the level leaves the end open after the range.
  const Crossing rising = at({0.5, 0.8, 0.95, 0.99, 1.0});
  const Crossing rising_upper = at({0.7, 0.95, 1, 1, 1});
  EXPECT_EQ(CrossingIntervalText(rising, lower_never, rising_upper, 2, 30), "[3.6, > 30]");
  // A curve always above whose lower bound falls: from there to beyond the range.
  const Crossing always = at({1, 1, 0.95, 0.95, 0.92});
  EXPECT_EQ(CrossingIntervalText(always, lower, upper_above, 2, 30), "[3, > 30]");
  // Nothing crosses: no interval.
  EXPECT_EQ(CrossingIntervalText(always, upper_above, upper_above, 2, 30), "—");
  // A curve below everywhere whose upper bound falls: from before the range to there.
  const Crossing never = at({0.5, 0.5, 0.5, 0.5, 0.5});
  EXPECT_EQ(CrossingIntervalText(never, never, at({0.95, 0.5, 0.5, 0.5, 0.5}), 2, 30),
            "[< 2, 2.222]");
}

TEST(SweepStatsTest, NumbersAreShortAndExact) {
  EXPECT_EQ(SweepNumber(20), "20");
  EXPECT_EQ(SweepNumber(0.05), "0.05");
  EXPECT_EQ(SweepNumber(0.1 + 0.2), "0.30000000000000004");
  EXPECT_EQ(SweepNumber(1e-7), "1e-07");
  EXPECT_EQ(SweepNumber(0), "0");
}

TEST(SweepGeneratorTest, StationWindowWallDistanceIsDrawn) {
  GeneratorRanges ranges;
  ranges.station_window_wall_distance_m = {0.6, 0.6};
  for (int i = 0; i < 10; ++i) {
    sim::RoomSpec spec;
    std::string error;
    ASSERT_TRUE(GenerateRoom(ranges, 9300, i, "d", &spec, &error)) << error;
    const Eigen::Vector3d p = spec.stations[0].position;
    double nearest = 1e9;
    for (const sim::WindowSpec& w : spec.windows) {
      const double d = w.wall == sim::WallSide::kSouth   ? p.y()
                       : w.wall == sim::WallSide::kNorth ? spec.size.y() - p.y()
                       : w.wall == sim::WallSide::kWest  ? p.x()
                                                         : spec.size.x() - p.x();
      nearest = std::min(nearest, d);
    }
    EXPECT_NEAR(nearest, 0.6, 1e-9) << i;
  }
  ranges.station_window_wall_distance_m = {0.1, 0.6};
  std::string error;
  EXPECT_FALSE(ValidateRanges(ranges, &error));
  EXPECT_NE(error.find("station_window_wall_distance_m"), std::string::npos) << error;
}

}  // namespace
}  // namespace thermo::scenarios
