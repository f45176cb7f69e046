// Accuracy thresholds (scenarios/src/thresholds.cpp): bounds derived from a
// summary with the stated margins, the file round trip, clear errors on bad
// files, and a check that passes on the reference numbers and fails — naming
// metric, bound, measured value, shortfall, rooms and rerun command — when a
// metric falls. Also the room records read back for resuming (room_record.cpp).
#include "thermo/scenarios/thresholds.h"

#include <gtest/gtest.h>

#include <fstream>

#include "thermo/scenarios/room_record.h"
#include "thermo/scenarios/scoring.h"

namespace thermo::scenarios {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

json Summary(const std::string& variant, double recall, double offset_error) {
  return {{"suite", "regression"},
          {"variant", variant},
          {"rooms", 2},
          {"walls",
           {{"success_rate", 0.9},
            {"mean_offset_error_m", offset_error},
            {"mean_angle_error_deg", 0.4}}},
          {"windows", {{"precision", 0.8}, {"recall", recall}, {"f1", 0.7}, {"mean_iou", 0.9}}},
          {"labels", {{"accuracy", 0.6}, {"log_loss", 1.5}}},
          {"mapping", {{"median_abs_error_k", 0.5}}}};
}

json Room(const std::string& name, int true_windows, int matched) {
  return {{"room", name},
          {"failed_stage", ""},
          {"walls", {{"success", true}, {"detected", true}, {"offset_error_m", 0.01}}},
          {"windows", {{"true", true_windows}, {"detected", matched}, {"matched", matched}}},
          {"labels", {{"accuracy", 1.0}, {"log_loss", 0.1}}},
          {"mapping", {{"median_abs_error_k", 0.5}}},
          {"rerun", "thermo simulate " + name + ".yaml --out x"}};
}

fs::path SuiteDir(const std::string& name, const json& summary, const std::vector<json>& rooms) {
  const fs::path dir = fs::path(THERMO_BINARY_DIR) / "test_out" / "thresholds_test" / name;
  fs::remove_all(dir);
  fs::create_directories(dir / "rooms");
  std::ofstream(dir / "summary.json") << summary.dump();
  for (const json& r : rooms) {
    std::ofstream(dir / "rooms" / (r["room"].get<std::string>() + ".json")) << r.dump();
  }
  return dir;
}

const Threshold& Find(const std::vector<Threshold>& all, const std::string& variant,
                      const std::string& metric) {
  for (const Threshold& t : all) {
    if (t.variant == variant && t.metric == metric) return t;
  }
  static Threshold none;
  ADD_FAILURE() << "no threshold " << variant << " " << metric;
  return none;
}

TEST(Thresholds, MarginsAndRoundTrip) {
  ThresholdMargins margins;
  margins.rate = 0.05;
  margins.error = 0.5;
  margins.error_floor = 0.001;
  std::vector<Threshold> thresholds;
  std::string error;
  json robust_summary = Summary("robust", 0.8, 0.02), paper_summary = Summary("paper", 0.1, 0.2);
  robust_summary["role"] = "dev";
  ASSERT_TRUE(
      ThresholdsFromSummaries({robust_summary, paper_summary}, margins, &thresholds, &error))
      << error;
  // Each variant is labelled with the role of the suite it was measured on.
  EXPECT_EQ(Find(thresholds, "robust", "windows.recall").role, "dev");
  EXPECT_EQ(Find(thresholds, "paper", "windows.recall").role, "");
  const std::string yaml = ThresholdsToYaml("regression", thresholds, margins);
  EXPECT_NE(yaml.find("  robust:  # measured on suite regression, role dev\n"), std::string::npos)
      << yaml;
  EXPECT_NE(yaml.find("  paper:  # measured on suite regression, role unknown\n"),
            std::string::npos)
      << yaml;
  EXPECT_EQ(thresholds.size(), 2 * BoundedMetrics().size());
  EXPECT_NEAR(Find(thresholds, "robust", "windows.recall").value, 0.75, 1e-9);
  EXPECT_EQ(Find(thresholds, "robust", "windows.recall").bound, Bound::kMin);
  EXPECT_NEAR(Find(thresholds, "robust", "walls.mean_offset_error_m").value, 0.031, 1e-9);
  EXPECT_NEAR(Find(thresholds, "paper", "windows.recall").value, 0.05, 1e-9);
  // A rate over few items gets a margin of one item: recall over 10 true windows.
  json few = Summary("robust", 0.8, 0.02);
  few["windows"]["true"] = 10;
  few["windows"]["detected"] = 100;
  few["labels"]["matched"] = 4;
  std::vector<Threshold> few_thresholds;
  ASSERT_TRUE(ThresholdsFromSummaries({few}, ThresholdMargins{}, &few_thresholds, &error));
  EXPECT_NEAR(Find(few_thresholds, "robust", "windows.recall").value, 0.7, 1e-9);
  EXPECT_NEAR(Find(few_thresholds, "robust", "windows.precision").value, 0.77, 1e-9);
  EXPECT_NEAR(Find(few_thresholds, "robust", "labels.accuracy").value, 0.35, 1e-9);
  // A rate never gets a negative bound, and a small one keeps half its
  // measured value (a bound of 0 could never fail).
  EXPECT_GE(Find(thresholds, "paper", "windows.recall").value, 0.0);
  json small = Summary("paper", 0.02, 0.2);
  std::vector<Threshold> small_thresholds;
  ASSERT_TRUE(ThresholdsFromSummaries({small}, ThresholdMargins{}, &small_thresholds, &error));
  EXPECT_NEAR(Find(small_thresholds, "paper", "windows.recall").value, 0.01, 1e-9);
  // A rate measured 0 gets no bound: the file says so in a comment, the check
  // skips it, and a min bound <= 0 does not load.
  json near_zero = Summary("paper", 0.1, 0.2);
  near_zero["windows"]["precision"] = 0.0;
  std::vector<Threshold> near_zero_thresholds;
  ASSERT_TRUE(
      ThresholdsFromSummaries({near_zero}, ThresholdMargins{}, &near_zero_thresholds, &error));
  EXPECT_TRUE(Find(near_zero_thresholds, "paper", "windows.precision").unbounded);
  EXPECT_FALSE(Find(near_zero_thresholds, "paper", "windows.recall").unbounded);
  const std::string near_zero_yaml =
      ThresholdsToYaml("regression", near_zero_thresholds, ThresholdMargins{});
  EXPECT_NE(near_zero_yaml.find("    # windows.precision: no bound (measured 0.0000"),
            std::string::npos)
      << near_zero_yaml;
  EXPECT_EQ(near_zero_yaml.find("windows.precision: {"), std::string::npos) << near_zero_yaml;
  {
    const fs::path f = fs::path(THERMO_BINARY_DIR) / "test_out" / "thresholds_near_zero.yaml";
    fs::create_directories(f.parent_path());
    std::ofstream(f) << near_zero_yaml;
    std::string suite;
    std::vector<Threshold> loaded;
    ASSERT_TRUE(LoadThresholds(f, &suite, &loaded, &error)) << error;
    EXPECT_EQ(loaded.size(), near_zero_thresholds.size() - 1);
  }

  const fs::path file = fs::path(THERMO_BINARY_DIR) / "test_out" / "thresholds_test.yaml";
  fs::create_directories(file.parent_path());
  std::ofstream(file) << ThresholdsToYaml("regression", thresholds, margins);
  std::string suite;
  std::vector<Threshold> loaded;
  ASSERT_TRUE(LoadThresholds(file, &suite, &loaded, &error)) << error;
  EXPECT_EQ(suite, "regression");
  ASSERT_EQ(loaded.size(), thresholds.size());
  for (std::size_t i = 0; i < loaded.size(); ++i) {
    EXPECT_EQ(loaded[i].metric, thresholds[i].metric);
    EXPECT_EQ(loaded[i].bound, thresholds[i].bound);
    EXPECT_NEAR(loaded[i].value, thresholds[i].value, 1e-12);
    EXPECT_NEAR(loaded[i].measured, thresholds[i].measured, 1e-12);
  }
}

TEST(Thresholds, BadFilesNameWhatToFix) {
  const fs::path file = fs::path(THERMO_BINARY_DIR) / "test_out" / "thresholds_bad.yaml";
  fs::create_directories(file.parent_path());
  auto load_error = [&](const std::string& text) {
    std::ofstream(file) << text;
    std::string suite, error;
    std::vector<Threshold> t;
    EXPECT_FALSE(LoadThresholds(file, &suite, &t, &error)) << text;
    return error;
  };
  const std::string head = "schema: thermo-thresholds/1\nsuite: r\nvariants:\n  robust:\n";
  EXPECT_NE(load_error("suite: r\n").find("schema: thermo-thresholds/1"), std::string::npos);
  EXPECT_NE(load_error(head + "    windows.recal: {min: 0.5}\n").find("unknown metric"),
            std::string::npos);
  EXPECT_NE(load_error(head + "    windows.recall: {max: 0.5}\n").find("{min: value}"),
            std::string::npos);
  EXPECT_NE(load_error(head + "    windows.recall: {min: 0.0, measured: 0.01}\n")
                .find("windows.recall: min 0.0000 can never fail"),
            std::string::npos);
  EXPECT_NE(load_error("schema: thermo-thresholds/1\nsuite: r\nvariants:\n  fast:\n    "
                       "windows.recall: {min: 0.5}\n")
                .find("unknown variant"),
            std::string::npos);
}

TEST(Thresholds, CheckPassesOnReferenceAndNamesARegression) {
  std::vector<Threshold> thresholds;
  std::string error;
  ASSERT_TRUE(ThresholdsFromSummaries({Summary("robust", 0.8, 0.02)}, ThresholdMargins{},
                                      &thresholds, &error));
  const std::vector<json> rooms = {Room("room_a", 2, 2), Room("room_b", 2, 1)};
  ThresholdCheck check;
  ASSERT_TRUE(CheckThresholds(thresholds, "regression",
                              {SuiteDir("good", Summary("robust", 0.8, 0.02), rooms)}, &check,
                              &error))
      << error;
  EXPECT_TRUE(check.passed) << check.report;
  EXPECT_EQ(check.failed, 0);

  // Recall falls from 0.8 to 0.6 (bound 0.77) and the offset error triples.
  const std::vector<json> worse = {Room("room_a", 2, 2), Room("room_b", 3, 0),
                                   Room("room_c", 2, 1)};
  ASSERT_TRUE(CheckThresholds(thresholds, "regression",
                              {SuiteDir("bad", Summary("robust", 0.6, 0.06), worse)}, &check,
                              &error))
      << error;
  EXPECT_FALSE(check.passed);
  EXPECT_EQ(check.failed, 2) << check.report;  // recall and the wall offset error
  const std::string& r = check.report;
  EXPECT_NE(r.find("FAIL  robust windows.recall = 0.6000, threshold min 0.7700: fell 0.1700 below"),
            std::string::npos)
      << r;
  EXPECT_NE(r.find("FAIL  robust walls.mean_offset_error_m = 0.0600, threshold max"),
            std::string::npos)
      << r;
  // Worst room first, then the next; the room that lost nothing is not named.
  const std::size_t b = r.find("room_b: missed 3 of 3 windows"),
                    c = r.find("room_c: missed 1 of 2 windows");
  EXPECT_NE(b, std::string::npos) << r;
  EXPECT_NE(c, std::string::npos) << r;
  EXPECT_LT(b, c) << r;
  EXPECT_EQ(r.find("room_a: missed"), std::string::npos) << r;
  EXPECT_NE(r.find("rerun the worst one alone:\n        thermo simulate room_b.yaml"),
            std::string::npos)
      << r;

  // A variant without a folder is an input error, not a pass.
  ASSERT_TRUE(ThresholdsFromSummaries({Summary("paper", 0.8, 0.02)}, ThresholdMargins{},
                                      &thresholds, &error));
  EXPECT_FALSE(CheckThresholds(thresholds, "regression",
                               {SuiteDir("good", Summary("robust", 0.8, 0.02), rooms)}, &check,
                               &error));
  EXPECT_NE(error.find("variant 'paper'"), std::string::npos) << error;
}

// A room record read back gives the same summary contribution as the score it
// was written from (the resume path of `thermo suite`).
TEST(RoomRecord, RoundTripGivesTheSameSummary) {
  std::vector<RoomScore> scores(2);
  for (int k = 0; k < 2; ++k) {
    RoomScore& s = scores[k];
    s.room = "room" + std::to_string(k);
    s.features = {"clutter", k ? "rotated" : "low_dt"};
    s.walls_detected = true;
    s.walls_success = k == 0;
    s.wall_offset_error_m = 0.1 / 3 + k;
    s.wall_angle_error_deg = 1.0 / 7;
    s.wall_confidence = 0.75;
    s.true_windows = 3;
    s.detected_windows = 2;
    s.matched_windows = 2;
    s.sum_iou = 0.1 + 0.2 + 0.3 * k;  // not representable exactly from mean × count
    s.sum_log_loss = 1.0 / 3 + 2.0 / 3;
    s.confusion[0][0] = 1;
    s.confusion[1][2] = 1;
    s.mapping_median_abs_error_k = 0.123456789;
    s.mapping_points = 1000 + k;
    s.mapping_edge_points = 17;
    s.mapping_occlusion_scored = k == 1;
    s.mapping_coloured_points = 900;
    s.mapping_occluded_points = 9 * k;
    s.mapping_occlusion_error_rate = 0.01 * k;
    s.mapping_window_median_abs_error_k = 0.25 + 1.0 / 3 * k;
    s.mapping_window_points = 40 * k;  // room 0 has none: left out of the summary's median
    s.window_outcomes = {
        {"w1", sim::WindowState::kClosed, 0, 0.7, core::WindowLabel::kClosed, 0.2},
        {"w2", sim::WindowState::kTilted, 1, 0.6, core::WindowLabel::kDamaged, 3},
        {"w3", sim::WindowState::kDamaged, -1, 0.0, core::WindowLabel::kClosed, 0}};
    s.window_outcomes[1].labelled = k == 0;  // room 1: a matched window without evidence
    s.unlabelled[1] = k == 0 ? 0 : 1;
  }
  std::vector<RoomScore> loaded;
  for (const RoomScore& s : scores) {
    json record = json::parse(RoomScoreToJson(s).dump());  // through text, as on disk
    record["sums"] = json::parse(RoomScoreSums(s).dump());
    RoomScore back;
    std::string error;
    ASSERT_TRUE(RoomScoreFromRecord(record, &back, &error)) << error;
    loaded.push_back(back);
    record["windows"].erase("outcomes");
    EXPECT_FALSE(RoomScoreFromRecord(record, &back, &error));
    EXPECT_NE(error.find("outcomes"), std::string::npos) << error;
  }
  EXPECT_EQ(Summarize("s", "robust", loaded, 1.0).dump(),
            Summarize("s", "robust", scores, 1.0).dump());
  EXPECT_EQ(Summarize("s", "robust", loaded, 1.0)["labels"]["unlabelled"], 1);
}

TEST(RoomRecord, HashIsStableAndSensitive) {
  EXPECT_EQ(HashHex(""), "cbf29ce484222325");   // FNV-1a 64 offset basis
  EXPECT_EQ(HashHex("a"), "af63dc4c8601ec8c");  // published FNV-1a test vector
  EXPECT_NE(HashHex("room: 1"), HashHex("room: 2"));
}

}  // namespace
}  // namespace thermo::scenarios
