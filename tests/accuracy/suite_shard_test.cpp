// `thermo suite --shard K/N` and `thermo summarize` on the 4-room resume
// suite: three shards into one folder summarize to the unsharded run's
// summary (timings aside); two shards run at once into one folder both
// succeed and leave no temporary file; the same shard twice at once: the
// second refuses (lock); a missing shard is named, --partial summarizes the
// rest; bad --shard values, folders without records, and records of other
// variants are refused naming the option or the files; start-up clean-up
// removes only temporaries whose writer is gone.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <future>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "test_util.h"

namespace thermo {
namespace {

using namespace thermo::testing;

const fs::path kSuite = fs::path(THERMO_SOURCE_DIR) / "tests/accuracy/suites/resume.yaml";
constexpr int kRooms = 4;

// Without the timings, which differ between runs of the same rooms.
json Stripped(json j) {
  EraseKeysEverywhere(&j, {"runtime_s", "timings", "timings_s"});
  return j;
}

// summary.md without its runtime line.
std::string MarkdownWithoutTimes(const fs::path& file) {
  std::istringstream in(ReadText(file));
  std::string line, text;
  while (std::getline(in, line))
    if (line.find("runtime") == std::string::npos) text += line + "\n";
  return text;
}

std::string ShardCommand(const fs::path& out, const std::string& shard,
                         const std::string& options = "") {
  return SuiteCommand(kSuite, out, " --shard " + shard + options);
}

std::string SummarizeCommand(const std::string& args) {
  return std::string(THERMO_EXE) + " summarize " + args;
}

// Every file under dir whose name marks it as a temporary.
std::vector<std::string> Temporaries(const fs::path& dir) {
  std::vector<std::string> found;
  for (const auto& entry : fs::recursive_directory_iterator(dir))
    if (entry.path().filename().string().find(".tmp") != std::string::npos)
      found.push_back(entry.path().string());
  return found;
}

class SuiteShards : public ::testing::Test {
 protected:
  // The unsharded run every test compares against, and a folder of the three
  // shards 0/3, 1/3, 2/3 run one after another.
  static void SetUpTestSuite() {
    reference_dir_ = new fs::path(FreshDir("suite_shard_reference"));
    const auto run = RunCommand(SuiteCommand(kSuite, *reference_dir_));
    ASSERT_EQ(run.exit_code, 0) << run.output;
    reference_ = new json(ReadJson(*reference_dir_ / "summary.json"));
    ASSERT_EQ((*reference_)["rooms"].get<int>(), kRooms);
    sharded_dir_ = new fs::path(FreshDir("suite_shard_three"));
    for (const char* shard : {"0/3", "1/3", "2/3"}) {
      const auto r = RunCommand(ShardCommand(*sharded_dir_, shard));
      ASSERT_EQ(r.exit_code, 0) << shard << ":\n" << r.output;
      ASSERT_NE(r.output.find(std::string("shard ") + shard + " of suite resume"),
                std::string::npos)
          << r.output;
    }
  }
  static void TearDownTestSuite() {
    delete reference_;
    delete reference_dir_;
    delete sharded_dir_;
  }
  static fs::path* reference_dir_;
  static fs::path* sharded_dir_;
  static json* reference_;
};
fs::path* SuiteShards::reference_dir_ = nullptr;
fs::path* SuiteShards::sharded_dir_ = nullptr;
json* SuiteShards::reference_ = nullptr;

TEST_F(SuiteShards, ThreeShardsSummarizeToTheUnshardedSummary) {
  ASSERT_NE(reference_, nullptr);
  const fs::path& dir = *sharded_dir_;
  EXPECT_FALSE(fs::exists(dir / "summary.json")) << "a shard writes no summary";
  // Every room in exactly one shard, all shards' rooms together the suite.
  std::multiset<std::string> rooms;
  for (const char* stem : {"0-of-3", "1-of-3", "2-of-3"}) {
    const json manifest = ReadJson(dir / "shards" / (std::string(stem) + ".json"));
    EXPECT_EQ(manifest["status"], "complete");
    for (const json& r : manifest["rooms"]) rooms.insert(r.get<std::string>());
  }
  EXPECT_EQ(rooms.size(), static_cast<std::size_t>(kRooms));
  EXPECT_EQ(std::set<std::string>(rooms.begin(), rooms.end()).size(), rooms.size());
  const auto run = RunCommand(SummarizeCommand(dir.string()));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const json summary = ReadJson(dir / "summary.json");
  EXPECT_GT((*reference_)["windows"]["true"].get<int>(), 0);
  EXPECT_EQ(Stripped(summary), Stripped(*reference_))
      << "unsharded:\n"
      << Stripped(*reference_).dump(2) << "\nsummarized:\n"
      << Stripped(summary).dump(2);
  EXPECT_EQ(MarkdownWithoutTimes(dir / "summary.md"),
            MarkdownWithoutTimes(*reference_dir_ / "summary.md"));
  EXPECT_TRUE(fs::exists(dir / "plots" / "reliability.png"));
  // summarize of the unsharded folder itself gives its own summary again.
  const fs::path again = FreshDir("suite_shard_resummarized");
  const auto re =
      RunCommand(SummarizeCommand(reference_dir_->string() + " --out " + again.string()));
  ASSERT_EQ(re.exit_code, 0) << re.output;
  EXPECT_EQ(Stripped(ReadJson(again / "summary.json")), Stripped(*reference_));
}

TEST_F(SuiteShards, ConcurrentShardsIntoOneFolderLeaveNoPartialFile) {
  ASSERT_NE(reference_, nullptr);
  const fs::path dir = FreshDir("suite_shard_concurrent");
  auto a = std::async(std::launch::async, [&] { return RunCommand(ShardCommand(dir, "0/2")); });
  auto b = std::async(std::launch::async, [&] { return RunCommand(ShardCommand(dir, "1/2")); });
  const CommandResult ra = a.get(), rb = b.get();
  ASSERT_EQ(ra.exit_code, 0) << ra.output;
  ASSERT_EQ(rb.exit_code, 0) << rb.output;
  EXPECT_EQ(Temporaries(dir), std::vector<std::string>{});
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (entry.path().extension() == ".json") {
      EXPECT_NO_THROW(ReadJson(entry.path())) << entry.path() << " is not whole";
    }
  }
  const auto run = RunCommand(SummarizeCommand(dir.string()));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_EQ(Stripped(ReadJson(dir / "summary.json")), Stripped(*reference_));
}

TEST_F(SuiteShards, SameShardTwiceAtOnceRefusesTheSecond) {
  const fs::path dir = FreshDir("suite_shard_twice");
  auto first = std::async(std::launch::async, [&] { return RunCommand(ShardCommand(dir, "0/1")); });
  // The second starts once the first holds the lock (its manifest says running).
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(2);
  const fs::path manifest = dir / "shards" / "0-of-1.json";
  bool running = false;
  while (!running && std::chrono::steady_clock::now() < deadline) {
    try {
      running = fs::exists(manifest) && ReadJson(manifest)["status"] == "running";
    } catch (const json::exception&) {
    }
    if (!running) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_TRUE(running) << "the first run never started";
  const auto second = RunCommand(ShardCommand(dir, "0/1"));
  const CommandResult r1 = first.get();
  ASSERT_EQ(r1.exit_code, 0) << r1.output;
  EXPECT_EQ(second.exit_code, 2) << second.output;
  EXPECT_NE(second.output.find("shard 0/1 of suite 'resume' is already running into"),
            std::string::npos)
      << second.output;
  EXPECT_NE(second.output.find("0-of-1.lock"), std::string::npos) << second.output;
  // A lock file left behind by an ended run does not block the next one.
  ASSERT_TRUE(fs::exists(dir / "shards" / "0-of-1.lock"));
  const auto third = RunCommand(ShardCommand(dir, "0/1"));
  EXPECT_EQ(third.exit_code, 0) << third.output;
  EXPECT_NE(third.output.find("kept 4 of 4 rooms"), std::string::npos) << third.output;
}

TEST_F(SuiteShards, MissingShardIsNamedAndPartialSummarizesTheRest) {
  ASSERT_NE(sharded_dir_, nullptr);
  const fs::path dir = FreshDir("suite_shard_missing");
  fs::copy(*sharded_dir_, dir, fs::copy_options::recursive | fs::copy_options::overwrite_existing);
  fs::remove(dir / "summary.json");
  const json shard1 = ReadJson(dir / "shards" / "1-of-3.json");
  ASSERT_FALSE(shard1["rooms"].empty());
  std::vector<std::string> missing;
  for (const json& r : shard1["rooms"]) {
    missing.push_back(r.get<std::string>());
    fs::remove(dir / "rooms" / (missing.back() + ".json"));
  }
  fs::remove(dir / "shards" / "1-of-3.json");
  const auto run = RunCommand(SummarizeCommand(dir.string()));
  EXPECT_EQ(run.exit_code, 1) << run.output;
  for (const std::string& name : missing) {
    EXPECT_NE(run.output.find(name + " (shard 1/3, no shards/1-of-3.json: not run)"),
              std::string::npos)
        << run.output;
  }
  EXPECT_NE(run.output.find("--partial"), std::string::npos) << run.output;
  EXPECT_FALSE(fs::exists(dir / "summary.json"));

  const auto partial = RunCommand(SummarizeCommand(dir.string() + " --partial"));
  ASSERT_EQ(partial.exit_code, 0) << partial.output;
  const json summary = ReadJson(dir / "summary.json");
  EXPECT_EQ(summary["rooms"].get<std::size_t>(), kRooms - missing.size());
  EXPECT_EQ(summary["missing_rooms"].get<std::vector<std::string>>(), missing);
  EXPECT_NE(ReadText(dir / "summary.md").find("Partial summary"), std::string::npos);
}

TEST_F(SuiteShards, BadShardValuesAreRefusedNamingTheOption) {
  const fs::path dir = FreshDir("suite_shard_bad");
  for (const char* bad : {"3/3", "0/0", "a/b", "1", "-1/2", "1/2/3", ""}) {
    const auto run = RunCommand(ShardCommand(dir, std::string("'") + bad + "'"));
    EXPECT_EQ(run.exit_code, 2) << bad << ": " << run.output;
    EXPECT_NE(run.output.find("--shard"), std::string::npos) << bad << ": " << run.output;
    EXPECT_NE(run.output.find("K/N"), std::string::npos) << bad << ": " << run.output;
  }
  EXPECT_TRUE(fs::is_empty(dir)) << "nothing is written for bad input";
}

TEST_F(SuiteShards, FoldersWithoutRecordsOrOfOtherVariantsAreRefused) {
  ASSERT_NE(sharded_dir_, nullptr);
  const fs::path empty = FreshDir("suite_shard_empty");
  const auto none = RunCommand(SummarizeCommand(empty.string()));
  EXPECT_EQ(none.exit_code, 2) << none.output;
  EXPECT_NE(none.output.find(empty.string() + ": no room records"), std::string::npos)
      << none.output;

  // One shard of the paper variant.
  const fs::path paper = FreshDir("suite_shard_paper");
  const auto p = RunCommand(ShardCommand(paper, "3/4", " --variant paper"));
  ASSERT_EQ(p.exit_code, 0) << p.output;
  const fs::path out = FreshDir("suite_shard_mixed_out");
  const auto mixed = RunCommand(
      SummarizeCommand(sharded_dir_->string() + " " + paper.string() + " --out " + out.string()));
  EXPECT_EQ(mixed.exit_code, 2) << mixed.output;
  EXPECT_NE(mixed.output.find((paper / "suite.json").string()), std::string::npos) << mixed.output;
  EXPECT_NE(mixed.output.find("differ in variant"), std::string::npos) << mixed.output;

  // A paper record copied among the robust ones.
  const fs::path copy = FreshDir("suite_shard_mixed_records");
  fs::copy(*sharded_dir_, copy, fs::copy_options::recursive | fs::copy_options::overwrite_existing);
  const json manifest = ReadJson(paper / "shards" / "3-of-4.json");
  ASSERT_EQ(manifest["rooms"].size(), 1u);
  const std::string room = manifest["rooms"][0].get<std::string>();
  fs::copy_file(paper / "rooms" / (room + ".json"), copy / "rooms" / (room + ".json"),
                fs::copy_options::overwrite_existing);
  const auto foreign = RunCommand(SummarizeCommand(copy.string()));
  EXPECT_EQ(foreign.exit_code, 2) << foreign.output;
  EXPECT_NE(foreign.output.find((copy / "rooms" / (room + ".json")).string() +
                                ": record of variant 'paper'"),
            std::string::npos)
      << foreign.output;
}

TEST_F(SuiteShards, StartUpRemovesOnlyTemporariesOfEndedWriters) {
  ASSERT_NE(sharded_dir_, nullptr);
  const fs::path dir = FreshDir("suite_shard_temporaries");
  fs::copy(*sharded_dir_, dir, fs::copy_options::recursive | fs::copy_options::overwrite_existing);
  char host[256] = {};
  ASSERT_EQ(::gethostname(host, sizeof(host) - 1), 0);
  // A pid that is not alive: the child of a finished shell.
  const auto dead = RunCommand("sh -c 'echo $$'");
  const std::string dead_pid = dead.output.substr(0, dead.output.find('\n'));
  const std::string live_pid = std::to_string(::getpid());  // this test
  const fs::path stale =
      dir / "rooms" / ("x.json.tmp." + std::string(host) + "." + dead_pid + ".0");
  const fs::path live = dir / "rooms" / ("y.json.tmp." + std::string(host) + "." + live_pid + ".0");
  const fs::path other = dir / "rooms" / ("z.json.tmp.other-host." + dead_pid + ".0");
  for (const fs::path& f : {stale, live, other}) WriteText(f, "{");
  const auto run = RunCommand(ShardCommand(dir, "0/3"));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_FALSE(fs::exists(stale)) << "a dead writer's temporary is kept";
  EXPECT_TRUE(fs::exists(live)) << "a live writer's temporary was removed";
  EXPECT_TRUE(fs::exists(other)) << "another host's temporary was removed";
}

}  // namespace
}  // namespace thermo
