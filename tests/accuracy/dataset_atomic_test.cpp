// Atomic dataset folders: `thermo simulate` renames a complete staging folder
// into place (or swaps it in with --force) and writes manifest.json last;
// `thermo run` and `thermo score` refuse a folder without it or whose parts
// disagree with it. THERMO_TEST_KILL_AT kills simulate at a chosen point.
#include <gtest/gtest.h>
#include <signal.h>

#include <string>
#include <vector>

#include "test_util.h"

namespace thermo {
namespace {

using namespace thermo::testing;

const std::string kExe = THERMO_EXE;

CommandResult Simulate(const fs::path& dir, const fs::path& out, const std::string& extra = "") {
  return RunCommand(kExe + " simulate " + (dir / "room.yaml").string() + " --out " + out.string() +
                    " --threads 2" + extra);
}

CommandResult RunRoom(const fs::path& data, const fs::path& run) {
  return RunCommand(kExe + " run " + data.string() + " --out " + run.string() +
                    " --threads 2 --force");
}

CommandResult ScoreRoom(const fs::path& data, const fs::path& run) {
  return RunCommand(kExe + " score " + data.string() + " " + run.string());
}

// The seed line of a dataset's dataset.yaml ("" when it has none).
std::string SeedOf(const fs::path& data) {
  const std::string yaml = ReadText(data / "dataset.yaml");
  const auto at = yaml.find("\nseed:");
  return at == std::string::npos ? "" : yaml.substr(at + 1, yaml.find('\n', at + 1) - at - 1);
}

// Siblings of data whose names start with ".<data>.thermo-".
std::vector<std::string> StagingSiblings(const fs::path& data) {
  std::vector<std::string> found;
  const std::string prefix = "." + data.filename().string() + ".thermo-";
  for (const auto& entry : fs::directory_iterator(data.parent_path())) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(prefix, 0) == 0) found.push_back(name);
  }
  return found;
}

void ExpectRefused(const CommandResult& result, const fs::path& data, const std::string& what) {
  EXPECT_EQ(result.exit_code, 2) << result.output;
  EXPECT_NE(result.output.find(data.string()), std::string::npos) << result.output;
  EXPECT_NE(result.output.find(what), std::string::npos) << result.output;
  EXPECT_NE(result.output.find("--force"), std::string::npos) << result.output;
}

// New dataset.yaml, old mapped/ and truth/ (what a simulate --force killed
// half-way through writing in place leaves): run and score refuse it.
TEST(DatasetAtomic, MixedFolderIsRefusedByRunAndScore) {
  const fs::path dir = FreshDir("dataset_atomic_mixed");
  WriteText(dir / "room.yaml", kClosedSingleCoarseRoom);
  const fs::path data = dir / "data", other = dir / "other";
  ASSERT_EQ(Simulate(dir, data).exit_code, 0);
  ASSERT_EQ(Simulate(dir, other, " --seed 5").exit_code, 0);
  const auto ran = RunRoom(data, dir / "run");
  ASSERT_EQ(ran.exit_code, 0) << ran.output;
  ASSERT_EQ(ScoreRoom(data, dir / "run").exit_code, 0);

  // The newer dataset.yaml alone, no completion marker.
  fs::copy_file(other / "dataset.yaml", data / "dataset.yaml",
                fs::copy_options::overwrite_existing);
  fs::remove(data / "manifest.json");
  ExpectRefused(RunRoom(data, dir / "run"), data, "manifest.json");
  ExpectRefused(ScoreRoom(data, dir / "run"), data, "manifest.json");

  // The newer dataset.yaml and manifest.json over the older mapped cloud and truth.
  fs::copy_file(other / "manifest.json", data / "manifest.json");
  ExpectRefused(RunRoom(data, dir / "run"), data, "differs from manifest.json");
  ExpectRefused(ScoreRoom(data, dir / "run"), data, "differs from manifest.json");

  // A dataset.yaml of another seed under a consistent manifest (rewritten to
  // match its bytes): the seeds disagree.
  std::string manifest = ReadText(other / "manifest.json");
  const std::string seed_line = "\"seed\": \"5\"";
  ASSERT_NE(manifest.find(seed_line), std::string::npos) << manifest;
  manifest.replace(manifest.find(seed_line), seed_line.size(), "\"seed\": \"2\"");
  fs::remove(data / "manifest.json");
  fs::remove_all(data);
  fs::copy(other, data, fs::copy_options::recursive);
  WriteText(data / "manifest.json", manifest);
  ExpectRefused(RunRoom(data, dir / "run"), data, "seed");
}

// A simulate --force killed at each point of its write leaves the old complete
// dataset or the new complete one, and run and score accept what it leaves.
TEST(DatasetAtomic, KilledForceLeavesACompleteDataset) {
  const fs::path dir = FreshDir("dataset_atomic_kill");
  WriteText(dir / "room.yaml", kClosedSingleCoarseRoom);
  const fs::path data = dir / "data";
  ASSERT_EQ(Simulate(dir, data).exit_code, 0);
  const std::string old_seed = SeedOf(data);
  ASSERT_FALSE(old_seed.empty());
  for (const std::string point : {"parts", "manifest", "swap"}) {
    SCOPED_TRACE(point);
    const std::string before = SeedOf(data);
    const auto killed = RunCommand("THERMO_TEST_KILL_AT=" + point + " " + kExe + " simulate " +
                                   (dir / "room.yaml").string() + " --out " + data.string() +
                                   " --threads 2 --force --seed 7");
    EXPECT_NE(killed.exit_code, 0) << killed.output;  // killed by SIGKILL
    const std::string after = SeedOf(data);
    if (point == "swap") {
      EXPECT_EQ(after, "seed: \"7\"");
    } else {
      EXPECT_EQ(after, before);
    }
    const auto ran = RunRoom(data, dir / "run");
    EXPECT_EQ(ran.exit_code, 0) << ran.output;
    const auto scored = ScoreRoom(data, dir / "run");
    EXPECT_EQ(scored.exit_code, 0) << scored.output;
  }
  EXPECT_EQ(old_seed, "seed: \"2\"");
  // Killed writers leave their staging folders; the next simulate removes them.
  EXPECT_FALSE(StagingSiblings(data).empty());
  ASSERT_EQ(Simulate(dir, data, " --force").exit_code, 0);
  EXPECT_TRUE(StagingSiblings(data).empty());
  EXPECT_EQ(SeedOf(data), "seed: \"2\"");
}

// --force replaces the whole folder in one swap: no file of the old dataset
// survives, and the stale siblings cleaned are only thermo's own.
TEST(DatasetAtomic, ForceReplacesTheWholeFolderAndKeepsUserData) {
  const fs::path dir = FreshDir("dataset_atomic_force");
  WriteText(dir / "room.yaml", kClosedSingleCoarseRoom);
  const fs::path data = dir / "data";
  ASSERT_EQ(Simulate(dir, data).exit_code, 0);
  WriteText(data / "scans" / "scan099.3d", "left over\n");
  // A dead writer's staging folder, and a folder with the same name pattern
  // that holds none of thermo's files: only the first is removed.
  pid_t dead = 4000000;
  while (::kill(dead, 0) == 0 || errno != ESRCH) ++dead;
  const fs::path stale = dir / (".data.thermo-tmp-" + std::to_string(dead));
  const fs::path foreign = dir / (".data.thermo-tmp-" + std::to_string(dead) + "1");
  fs::create_directories(stale / "scans");
  WriteText(stale / ".thermo-staging", "");
  fs::create_directories(foreign);
  WriteText(foreign / "notes.txt", "mine\n");
  const auto forced = Simulate(dir, data, " --force --seed 9");
  ASSERT_EQ(forced.exit_code, 0) << forced.output;
  EXPECT_EQ(SeedOf(data), "seed: \"9\"");
  EXPECT_FALSE(fs::exists(data / "scans" / "scan099.3d"));
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_TRUE(fs::exists(foreign / "notes.txt"));
  EXPECT_EQ(RunRoom(data, dir / "run").exit_code, 0);
  EXPECT_EQ(ScoreRoom(data, dir / "run").exit_code, 0);

  // --force on a folder that holds no dataset is refused and leaves it alone.
  const fs::path mine = dir / "mine";
  fs::create_directories(mine);
  WriteText(mine / "thesis.tex", "keep\n");
  const auto refused = Simulate(dir, mine, " --force");
  EXPECT_EQ(refused.exit_code, 2) << refused.output;
  EXPECT_NE(refused.output.find("dataset.yaml"), std::string::npos) << refused.output;
  EXPECT_TRUE(fs::exists(mine / "thesis.tex"));
}

}  // namespace
}  // namespace thermo
