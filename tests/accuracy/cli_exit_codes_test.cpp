// The `thermo` exit codes of docs/cli.md on tiny rooms, and --threads on
// `simulate` and `run`: the same dataset files and the same result for 1 and 2
// threads.
//  - suite: 0 when every room has a record and some room's pipeline succeeded
//    (smoke_suite_test), 1 when no room's pipeline succeeded or a file cannot
//    be written, 2 for a suite file that does not load;
//  - run: 1 when the pipeline fails (result.json still written).
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "test_util.h"

namespace thermo {
namespace {

using namespace thermo::testing;

TEST(CliExitCodes, SuiteWhoseEveryPipelineFailsExitsOne) {
  const fs::path dir = FreshDir("cli_exit_all_failed");
  const fs::path suite = OneRoomSuite(dir, kStarvedRoom);
  const auto result = RunCommand(SuiteCommand(suite, dir / "out"));
  EXPECT_EQ(result.exit_code, 1) << result.output;
  EXPECT_NE(result.output.find("the pipeline failed in every room (1)"), std::string::npos)
      << result.output;
  // The run is still recorded and summarised: the failure is a measured result.
  ASSERT_TRUE(fs::exists(dir / "out" / "summary.json")) << result.output;
  EXPECT_TRUE(fs::exists(dir / "out" / "rooms" / "starved.json"));
  const json summary = ReadJson(dir / "out" / "summary.json");
  ASSERT_EQ(summary["failures"].size(), 1u) << summary.dump(2);
  EXPECT_EQ(summary["failures"][0]["stage"], "input") << summary.dump(2);
  // Resumed from its record, the same verdict.
  const auto again = RunCommand(SuiteCommand(suite, dir / "out"));
  EXPECT_EQ(again.exit_code, 1) << again.output;
  EXPECT_NE(again.output.find("kept 1 of 1 rooms"), std::string::npos) << again.output;
}

TEST(CliExitCodes, SuiteThatCannotWriteExitsOne) {
  const fs::path dir = FreshDir("cli_exit_write");
  const fs::path suite = OneRoomSuite(dir, kStarvedRoom);
  fs::create_directories(dir / "out");
  WriteText(dir / "out" / "scenarios", "a file where the suite writes a folder\n");
  const auto result = RunCommand(SuiteCommand(suite, dir / "out"));
  EXPECT_EQ(result.exit_code, 1) << result.output;
  EXPECT_NE(result.output.find("thermo: error: "), std::string::npos) << result.output;
  EXPECT_NE(result.output.find("scenarios"), std::string::npos) << result.output;
}

TEST(CliExitCodes, SuiteFileThatDoesNotLoadExitsTwo) {
  const fs::path dir = FreshDir("cli_exit_bad_suite");
  WriteText(dir / "suite.yaml", "schema: thermo-suite/1\nname: bad\nroms:\n  - room.yaml\n");
  const auto result =
      RunCommand(std::string(THERMO_EXE) + " suite " + (dir / "suite.yaml").string() + " --out " +
                 (dir / "out").string() + " --no-progress");
  EXPECT_EQ(result.exit_code, 2) << result.output;
  EXPECT_NE(result.output.find("suite.yaml"), std::string::npos) << result.output;
  EXPECT_NE(result.output.find("roms"), std::string::npos) << result.output;
}

TEST(CliExitCodes, RunWhosePipelineFailsExitsOneAndWritesTheResult) {
  const fs::path dir = FreshDir("cli_exit_run");
  WriteText(dir / "room.yaml", kStarvedRoom);
  const std::string exe = THERMO_EXE;
  const auto sim = RunCommand(exe + " simulate " + (dir / "room.yaml").string() + " --out " +
                              (dir / "data").string() + " --threads 2");
  ASSERT_EQ(sim.exit_code, 0) << sim.output;
  const auto run = RunCommand(exe + " run " + (dir / "data").string() + " --out " +
                              (dir / "run").string() + " --threads 2");
  EXPECT_EQ(run.exit_code, 1) << run.output;
  EXPECT_NE(run.output.find("pipeline failed at stage 'input'"), std::string::npos) << run.output;
  EXPECT_TRUE(fs::exists(dir / "run" / "result.json"));
}

// Every file of a folder, relative path → contents.
std::vector<std::pair<std::string, std::string>> FolderContents(const fs::path& dir) {
  std::vector<std::pair<std::string, std::string>> files;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (!entry.is_regular_file()) continue;
    files.emplace_back(fs::relative(entry.path(), dir).string(), ReadText(entry.path()));
  }
  std::sort(files.begin(), files.end());
  return files;
}

TEST(CliThreads, SimulateAndRunDoNotDependOnTheThreadCount) {
  // The smoke room at a coarser scanner step: two windows to detect and label.
  const fs::path dir = FreshDir("cli_threads");
  std::string room = ReadText(SmokeRoomFile());
  const std::string step = "step_deg: 0.25";
  ASSERT_NE(room.find(step), std::string::npos);
  room.replace(room.find(step), step.size(), "step_deg: 0.5");
  WriteText(dir / "room.yaml", room);
  const std::string exe = THERMO_EXE;
  std::vector<std::vector<std::pair<std::string, std::string>>> datasets;
  std::vector<json> results;
  for (const int threads : {1, 2}) {
    const fs::path data = dir / ("data" + std::to_string(threads));
    const fs::path run = dir / ("run" + std::to_string(threads));
    const auto sim = RunCommand(exe + " simulate " + (dir / "room.yaml").string() + " --out " +
                                data.string() + " --threads " + std::to_string(threads));
    ASSERT_EQ(sim.exit_code, 0) << sim.output;
    datasets.push_back(FolderContents(data));
    // Both runs on the first dataset, so only the pipeline's threads differ.
    const auto ran = RunCommand(exe + " run " + (dir / "data1").string() + " --out " +
                                run.string() + " --threads " + std::to_string(threads));
    ASSERT_EQ(ran.exit_code, 0) << ran.output;
    json result = ReadJson(run / "result.json");
    ASSERT_TRUE(result.contains("timings"));
    result.erase("timings");  // wall-clock seconds
    results.push_back(result);
  }
  ASSERT_EQ(datasets[0].size(), datasets[1].size());
  EXPECT_GT(datasets[0].size(), 5u);
  for (std::size_t i = 0; i < datasets[0].size(); ++i) {
    EXPECT_EQ(datasets[0][i].first, datasets[1][i].first);
    EXPECT_TRUE(datasets[0][i].second == datasets[1][i].second)
        << datasets[0][i].first << " differs between --threads 1 and 2";
  }
  ASSERT_GE(results[0]["windows"].size(), 1u) << results[0].dump(2);
  EXPECT_EQ(results[0].dump(), results[1].dump());
  // A negative thread count is bad input.
  const auto bad = RunCommand(exe + " run " + (dir / "data1").string() + " --out " +
                              (dir / "run_bad").string() + " --threads -1");
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_NE(bad.output.find("--threads"), std::string::npos) << bad.output;
}

}  // namespace
}  // namespace thermo
