// Training windows for the label fit (scenarios/src/training.cpp) and the
// `thermo fit` command (scenarios/cli/fit_command.cpp): matched detections
// become labelled windows (tilted → open) in true-window order, unmatched ones
// are dropped; the report renders every configuration; bad suites and
// overlapping train/test suites are refused with a reason before simulating;
// the saved windows of a suite are reused only by the pipeline that
// extracted them.
#include "thermo/scenarios/training.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "../tiny_rooms.h"
#include "thermo/hw/version.h"
#include "thermo/scenarios/fit_command.h"
#include "thermo/scenarios/scoring.h"
#include "three_window_room.h"

namespace thermo::scenarios {
namespace {

namespace fs = std::filesystem;

GroundTruth Truth() { return fixtures::ThreeWindowTruth("fit_room"); }

// A detection on true window `truth` whose samples carry `tag` as temperature.
core::DetectedWindow Detection(const TruthWindow& truth, float tag) {
  core::DetectedWindow d;
  d.wall = truth.wall;
  d.corners_data = truth.corners_data;
  for (int j = 0; j < 6; ++j) {
    d.sample_points.push_back(truth.corners_data[0].cast<float>() +
                              Eigen::Vector3f(0.0f, 0.0f, 0.1f * j));
    d.sample_temperature_c.push_back(tag + 0.1f * j);
  }
  return d;
}

TEST(MatchedTrainingWindows, KeepsMatchedDetectionsWithTheTrueLabel) {
  const GroundTruth truth = Truth();
  core::PipelineResult result;
  result.ok = true;
  // c, then b, then a detection far from every window (unmatched); a is missed.
  result.windows.push_back(Detection(truth.windows[2], 30.0f));
  result.windows.push_back(Detection(truth.windows[1], 20.0f));
  core::DetectedWindow stray = Detection(truth.windows[0], 40.0f);
  for (auto& c : stray.corners_data) c.z() += 5.0;
  result.windows.push_back(stray);

  std::vector<std::string> ids;
  const std::vector<core::LabelTrainingWindow> windows =
      MatchedTrainingWindows("fit_room", result, truth, &ids);
  ASSERT_EQ(windows.size(), 2u);
  ASSERT_EQ(ids, (std::vector<std::string>{"fit_room/b", "fit_room/c"}));
  EXPECT_EQ(windows[0].label, core::WindowLabel::kOpen);  // tilted counts as open
  EXPECT_EQ(windows[1].label, core::WindowLabel::kDamaged);
  EXPECT_EQ(windows[0].temperature_c.front(), 20.0f);
  EXPECT_EQ(windows[1].temperature_c.front(), 30.0f);
  EXPECT_EQ(windows[1].points, result.windows[0].sample_points);
}

TEST(FitReport, RendersEveryConfiguration) {
  TrainingSet train;
  train.rooms.push_back({"r0", 3, 2, 2, ""});
  train.rooms.push_back({"r1", 1, 0, 0, "walls: too few points"});
  train.windows.resize(2);
  train.windows[1].label = core::WindowLabel::kDamaged;
  TrainingSet test = train;
  core::LabelFitResult fit;
  fit.ok = true;
  fit.fitted.box_width = 12.5;
  fit.initial_log_loss = 0.9;
  fit.final_log_loss = 0.25;
  core::LabelEvaluation evaluation;
  evaluation.windows = 2;
  evaluation.accuracy = 0.5;
  evaluation.log_loss = 0.75;
  evaluation.ece = 0.125;
  evaluation.confusion[2][0] = 1;
  evaluation.confusion[0][0] = 1;
  const nlohmann::json report = FitReportJson(
      train, test, {{"fitted_table2", fit}}, {{"paper", evaluation}, {"robust_table2", evaluation}},
      {{"paper", evaluation}});
  EXPECT_EQ(report["train"]["failed_rooms"], 1);
  EXPECT_EQ(report["train"]["matched_per_label"]["damaged"], 1);
  EXPECT_EQ(report["test_evaluation"]["robust_table2"]["confusion"][2][0], 1);
  EXPECT_EQ(report["fits"]["fitted_table2"]["params"]["box_width_k"], 12.5);
  const std::string md = FitReportMarkdown(report);
  EXPECT_NE(md.find("| robust_table2 | 2 | 0.500 | 0.750 | 0.125 | 1, 0, 0 | 0, 0, 0 | 1, 0, 0 |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("0.900 → 0.250"), std::string::npos) << md;
  EXPECT_NE(md.find("| 12.5 |"), std::string::npos) << md;
}

TEST(FitCommand, RefusesBadAndOverlappingSuites) {
  const fs::path dir = fs::path(THERMO_BINARY_DIR) / "training_test_out";
  fs::remove_all(dir);
  FitCommandOptions options;
  options.verbose = false;
  EXPECT_EQ(FitCommand((dir / "missing.yaml").string(), (dir / "missing.yaml").string(),
                       (dir / "out").string(), options),
            2);
  fs::create_directories(dir);
  {
    std::ofstream suite(dir / "one.yaml");
    suite << "schema: thermo-suite/1\nname: one\nrole: train\ngenerate:\n  count: 2\n  seed: 5\n";
  }
  // A suite of any role but train is refused as the training suite, before
  // anything is simulated.
  for (const char* role : {"dev", "test", "shifted", "other"}) {
    {
      std::ofstream suite(dir / "notrain.yaml");
      suite << "schema: thermo-suite/1\nname: notrain\nrole: " << role
            << "\ngenerate:\n  count: 2\n  seed: 9\n";
    }
    testing::internal::CaptureStderr();
    EXPECT_EQ(FitCommand((dir / "notrain.yaml").string(), (dir / "one.yaml").string(),
                         (dir / "out").string(), options),
              2)
        << role;
    const std::string refusal = testing::internal::GetCapturedStderr();
    EXPECT_NE(refusal.find("has role '" + std::string(role) + "'"), std::string::npos) << refusal;
    EXPECT_NE(refusal.find("role 'train' only"), std::string::npos) << refusal;
  }
  testing::internal::CaptureStderr();
  EXPECT_EQ(FitCommand((dir / "one.yaml").string(), (dir / "one.yaml").string(),
                       (dir / "out").string(), options),
            2);
  const std::string message = testing::internal::GetCapturedStderr();
  EXPECT_NE(message.find("share room"), std::string::npos) << message;
  EXPECT_EQ(FitCommand((dir / "one.yaml").string(), (dir / "one.yaml").string(), "", options), 2);
}

std::string Text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// `thermo fit` reuses OUT/windows_{train,test}.json written by the same
// pipeline (suite text and TrainingPipelineIdentity) and extracts the
// windows again when the identity differs. Both suites hold one room whose
// pipeline fails at once, so either way the fit ends with "nothing to fit".
TEST(FitCommand, ReusesSavedWindowsOnlyForTheSamePipeline) {
  const fs::path dir = fs::path(THERMO_BINARY_DIR) / "training_test_cache";
  fs::remove_all(dir);
  fs::create_directories(dir / "out");
  const std::string room = tiny_rooms::kStarvedRoom;
  const std::string name = "name: starved\nseed: 3\n";
  ASSERT_NE(room.find(name), std::string::npos);
  for (const char* which : {"train", "test"}) {
    std::string text = room;
    text.replace(
        text.find(name), name.size(),
        std::string("name: starved_") + which + "\nseed: " + (which[1] == 'r' ? "3" : "4") + "\n");
    std::ofstream(dir / (std::string(which) + "_room.yaml")) << text;
    std::ofstream(dir / (std::string(which) + ".yaml"))
        << "schema: thermo-suite/1\nname: " << which << "\nrole: " << which << "\nrooms:\n  - "
        << which << "_room.yaml\n";
  }
  TrainingOptions training;
  const std::string identity = TrainingPipelineIdentity(training);
  EXPECT_NE(identity.find(std::string(" build ") + hw::BuildId()), std::string::npos) << identity;
  EXPECT_STRNE(hw::BuildId(), "unknown");
  training.variant = core::Variant::kPaper;
  EXPECT_NE(TrainingPipelineIdentity(training), identity);

  const auto save = [&](const std::string& pipeline) {
    for (const char* which : {"train", "test"}) {
      TrainingSet set;
      set.rooms.push_back({std::string("starved_") + which, 1, 0, 0, "input: too few points"});
      std::ofstream(dir / "out" / (std::string("windows_") + which + ".json"))
          << TrainingSetJson(set, Text(dir / (std::string(which) + ".yaml")), pipeline).dump();
    }
  };
  const auto fit = [&](std::string* log) {
    FitCommandOptions options;
    options.threads = 1;
    ::testing::internal::CaptureStderr();
    const int exit = FitCommand((dir / "train.yaml").string(), (dir / "test.yaml").string(),
                                (dir / "out").string(), options);
    *log = ::testing::internal::GetCapturedStderr();
    return exit;
  };
  std::string log;
  save(identity);
  EXPECT_EQ(fit(&log), 2) << log;
  EXPECT_NE(log.find("reusing the windows of " + (dir / "out" / "windows_train.json").string()),
            std::string::npos)
      << log;
  EXPECT_NE(log.find("reusing the windows of " + (dir / "out" / "windows_test.json").string()),
            std::string::npos)
      << log;
  EXPECT_EQ(log.find("simulating"), std::string::npos) << log;

  // Saved by another build (or options): extracted again, and saved anew
  // under today's identity.
  save(identity + " (another build)");
  EXPECT_EQ(fit(&log), 2) << log;
  EXPECT_EQ(log.find("reusing"), std::string::npos) << log;
  EXPECT_NE(log.find("simulating and detecting " + (dir / "train.yaml").string()),
            std::string::npos)
      << log;
  TrainingSet loaded;
  EXPECT_TRUE(LoadTrainingSet(dir / "out" / "windows_train.json", Text(dir / "train.yaml"),
                              identity, &loaded));
  ASSERT_EQ(loaded.rooms.size(), 1u);
  EXPECT_EQ(loaded.rooms[0].room, "starved_train");
  EXPECT_FALSE(LoadTrainingSet(dir / "out" / "windows_train.json", Text(dir / "train.yaml"),
                               identity + " (another build)", &loaded));
  EXPECT_FALSE(LoadTrainingSet(dir / "out" / "windows_train.json", Text(dir / "test.yaml"),
                               identity, &loaded));
}

}  // namespace
}  // namespace thermo::scenarios
