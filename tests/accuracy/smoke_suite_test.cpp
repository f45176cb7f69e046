// The honest end-to-end run: the smoke suite through simulator,
// mapping, pipeline and scoring; and the same room through the file-based verbs
// simulate → run → score.
#include <gtest/gtest.h>

#include "test_util.h"

namespace thermo {
namespace {

using namespace thermo::testing;

TEST(SmokeSuite, WritesSummaryWithMeasuredMetrics) {
  const fs::path out = FreshDir("smoke_suite");
  const std::string suite = std::string(THERMO_SOURCE_DIR) + "/scenarios/suites/smoke.yaml";
  const auto result = RunCommand(std::string(THERMO_EXE) + " suite " + suite + " --out " +
                                 out.string() + " --no-progress");
  ASSERT_EQ(result.exit_code, 0) << result.output;
  ASSERT_TRUE(fs::exists(out / "summary.json")) << result.output;
  const json summary = ReadJson(out / "summary.json");
  for (const auto& [group, metric] :
       std::vector<std::pair<std::string, std::string>>{{"walls", "success_rate"},
                                                        {"walls", "mean_offset_error_m"},
                                                        {"walls", "mean_angle_error_deg"},
                                                        {"windows", "precision"},
                                                        {"windows", "recall"},
                                                        {"windows", "f1"},
                                                        {"windows", "mean_iou"},
                                                        {"labels", "accuracy"},
                                                        {"mapping", "median_abs_error_k"},
                                                        {"runtime_s", "total"}}) {
    ASSERT_TRUE(summary.contains(group) && summary[group].contains(metric))
        << group << "." << metric << " missing in " << summary.dump(2);
    EXPECT_TRUE(summary[group][metric].is_number()) << group << "." << metric;
  }
  EXPECT_EQ(summary["suite"], "smoke");
  EXPECT_GE(summary["rooms"].get<int>(), 1);
  EXPECT_EQ(summary["variant"], "robust");
  // The room's simulated thermal field must reach the points: mapping error is
  // measured, small, and the walls of a plain box room are found.
  EXPECT_LT(summary["mapping"]["median_abs_error_k"].get<double>(), 1.0);
  EXPECT_EQ(summary["walls"]["success_rate"].get<double>(), 1.0) << summary.dump(2);
  EXPECT_TRUE(summary["failures"].empty()) << summary.dump(2);
  EXPECT_TRUE(summary["labels"].contains("confusion"));
  EXPECT_TRUE(fs::exists(out / "summary.md"));
}

TEST(SmokeSuite, FileVerbsSimulateRunScore) {
  const fs::path dir = FreshDir("smoke_verbs");
  const std::string room = SmokeRoomFile().string();
  const std::string exe = THERMO_EXE;
  auto sim = RunCommand(exe + " simulate " + room + " --out " + (dir / "data").string());
  ASSERT_EQ(sim.exit_code, 0) << sim.output;
  for (const char* f : {"dataset.yaml", "scans/scan000.3d", "scans/scan000.pose",
                        "scans/scan000.ply", "thermal/scan000_img00.png", "calibration/camera.yaml",
                        "mapped/cloud.ply", "truth/ground_truth.json", "truth/labels.bin"}) {
    EXPECT_TRUE(fs::exists(dir / "data" / f)) << f;
  }
  // A second simulate into the same folder must refuse rather than overwrite.
  auto again = RunCommand(exe + " simulate " + room + " --out " + (dir / "data").string());
  EXPECT_NE(again.exit_code, 0) << again.output;
  EXPECT_NE(again.output.find("--force"), std::string::npos) << again.output;

  auto run =
      RunCommand(exe + " run " + (dir / "data").string() + " --out " + (dir / "run").string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  ASSERT_TRUE(fs::exists(dir / "run" / "result.json")) << run.output;
  auto score = RunCommand(exe + " score " + (dir / "data").string() + " " + (dir / "run").string());
  ASSERT_EQ(score.exit_code, 0) << score.output;
  const json j = ReadJson(dir / "run" / "score.json");
  EXPECT_FALSE(j.empty());
}

}  // namespace
}  // namespace thermo
