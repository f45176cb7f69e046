// `thermo suite` reproducibility and resume: the same summary for
// --threads 1 and --threads 2 apart from timings; a run killed with SIGKILL
// after its first room record appears, then rerun, computes only the remaining
// rooms, leaves the kept records untouched and gives the same summary as an
// uninterrupted run; a damaged record is recomputed, not trusted; rooms read
// from a --sim-cache folder score as simulated ones.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cctype>
#include <chrono>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "test_util.h"

namespace thermo {
namespace {

using namespace thermo::testing;

const std::string kSuite = std::string(THERMO_SOURCE_DIR) + "/tests/accuracy/suites/resume.yaml";
constexpr int kRooms = 4;

// Removes what may differ between two runs of the same rooms: timings, and
// paths that name the output folder.
json Stripped(json j) {
  EraseKeysEverywhere(&j, {"runtime_s", "timings", "timings_s", "scenario", "rerun"});
  return j;
}

std::vector<fs::path> RoomRecords(const fs::path& out) {
  std::vector<fs::path> files;
  std::error_code ec;
  if (!fs::is_directory(out / "rooms", ec)) return files;
  for (const auto& entry : fs::directory_iterator(out / "rooms")) {
    if (entry.path().extension() == ".json") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

// The resume suite into out on `threads` threads.
std::string ResumeCommand(const fs::path& out, int threads) {
  return std::string(THERMO_EXE) + " suite " + kSuite + " --out " + out.string() + " --threads " +
         std::to_string(threads) + " --no-progress";
}

// The uninterrupted single-thread run every test compares against.
class SuiteResume : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    reference_dir_ = new fs::path(FreshDir("suite_resume_reference"));
    const auto run = RunCommand(ResumeCommand(*reference_dir_, 1));
    ASSERT_EQ(run.exit_code, 0) << run.output;
    reference_ = new json(ReadJson(*reference_dir_ / "summary.json"));
    ASSERT_EQ((*reference_)["rooms"].get<int>(), kRooms);
  }
  static void TearDownTestSuite() {
    delete reference_;
    delete reference_dir_;
  }
  static fs::path* reference_dir_;
  static json* reference_;
};
fs::path* SuiteResume::reference_dir_ = nullptr;
json* SuiteResume::reference_ = nullptr;

// The room names of the progress lines "[i/n] room..." in `output`, in order
// (parsed by hand: std::regex trips GCC 12's -Wmaybe-uninitialized under ASan).
std::vector<std::string> ProgressRooms(const std::string& output) {
  std::vector<std::string> rooms;
  std::istringstream lines(output);
  std::string l;
  const auto digits = [&](std::size_t* i) {
    const std::size_t start = *i;
    while (*i < l.size() && std::isdigit(static_cast<unsigned char>(l[*i]))) ++*i;
    return *i > start;
  };
  while (std::getline(lines, l)) {
    for (std::size_t at = l.find('['); at != std::string::npos; at = l.find('[', at + 1)) {
      std::size_t i = at + 1;
      if (!digits(&i) || i >= l.size() || l[i] != '/') continue;
      ++i;
      if (!digits(&i) || l.compare(i, 2, "] ") != 0) continue;
      i += 2;
      std::size_t end = i;
      while (end < l.size() && !std::isspace(static_cast<unsigned char>(l[end]))) ++end;
      if (end > i) rooms.push_back(l.substr(i, end - i));
    }
  }
  return rooms;
}

TEST_F(SuiteResume, ThreadCountDoesNotChangeResults) {
  ASSERT_NE(reference_, nullptr);
  const fs::path out = FreshDir("suite_resume_threads2");
  const auto run = RunCommand(ResumeCommand(out, 2));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const json summary = ReadJson(out / "summary.json");
  // The reference must hold measured numbers, or equality would prove nothing.
  EXPECT_GT((*reference_)["windows"]["true"].get<int>(), 0);
  EXPECT_GT((*reference_)["mapping"]["median_abs_error_k"].get<double>(), 0.0);
  EXPECT_EQ(Stripped(summary), Stripped(*reference_))
      << "threads 1:\n"
      << Stripped(*reference_).dump(2) << "\nthreads 2:\n"
      << Stripped(summary).dump(2);
  const auto records = RoomRecords(out), reference_records = RoomRecords(*reference_dir_);
  ASSERT_EQ(records.size(), reference_records.size());
  for (std::size_t i = 0; i < records.size(); ++i) {
    EXPECT_EQ(Stripped(ReadJson(records[i])), Stripped(ReadJson(reference_records[i])))
        << records[i];
  }
}

TEST_F(SuiteResume, KilledRunResumesRemainingRoomsOnly) {
  ASSERT_NE(reference_, nullptr);
  const fs::path out = FreshDir("suite_resume_killed");
  const std::string log = (out.parent_path() / "suite_resume_killed.log").string();
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    const std::string command = "exec " + ResumeCommand(out, 1) + " >" + log + " 2>&1";
    ::execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  // SIGKILL as soon as the first room record is in place.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(5);
  int status = 0;
  bool exited = false;
  while (RoomRecords(out).empty() && std::chrono::steady_clock::now() < deadline) {
    if (::waitpid(child, &status, WNOHANG) == child) {
      exited = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  if (!exited) {
    ::kill(child, SIGKILL);
    ::waitpid(child, &status, 0);
  }
  ASSERT_FALSE(exited) << "the suite ended before it could be killed:\n" << ReadText(log);
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL);
  const auto kept = RoomRecords(out);
  ASSERT_GE(kept.size(), 1u);
  ASSERT_LT(kept.size(), static_cast<std::size_t>(kRooms)) << "nothing left to resume";
  EXPECT_FALSE(fs::exists(out / "summary.json"));
  // Every record the killed run left is complete (atomic writes).
  std::map<fs::path, std::pair<std::string, fs::file_time_type>> before;
  for (const fs::path& f : kept) {
    EXPECT_NO_THROW(ReadJson(f)) << f << " is half-written";
    before[f] = {ReadText(f), fs::last_write_time(f)};
  }

  const auto rerun = RunCommand(ResumeCommand(out, 2));
  ASSERT_EQ(rerun.exit_code, 0) << rerun.output;
  EXPECT_NE(rerun.output.find("kept " + std::to_string(kept.size()) + " of " +
                              std::to_string(kRooms) + " rooms"),
            std::string::npos)
      << rerun.output;
  for (const fs::path& f : kept) {
    EXPECT_NE(rerun.output.find(f.stem().string()), std::string::npos) << rerun.output;
  }
  // One progress line per computed room, none for the kept ones.
  const std::vector<std::string> computed = ProgressRooms(rerun.output);
  EXPECT_EQ(computed.size(), kRooms - kept.size()) << rerun.output;
  for (const std::string& name : computed) {
    for (const fs::path& f : kept) EXPECT_NE(name, f.stem().string()) << "recomputed a kept room";
  }
  for (const auto& [f, text_time] : before) {
    EXPECT_EQ(ReadText(f), text_time.first) << f << " changed";
    EXPECT_EQ(fs::last_write_time(f), text_time.second) << f << " was rewritten";
  }
  ASSERT_EQ(RoomRecords(out).size(), static_cast<std::size_t>(kRooms));
  const json summary = ReadJson(out / "summary.json");
  EXPECT_EQ(Stripped(summary), Stripped(*reference_))
      << "resumed:\n"
      << Stripped(summary).dump(2) << "\nuninterrupted:\n"
      << Stripped(*reference_).dump(2);
  for (const fs::path& f : fs::directory_iterator(out / "rooms")) {
    EXPECT_EQ(f.extension(), ".json") << f << ": a temporary file was left behind";
  }
}

TEST_F(SuiteResume, DamagedOrForeignRecordIsRecomputed) {
  ASSERT_NE(reference_, nullptr);
  const fs::path out = FreshDir("suite_resume_damaged");
  fs::copy(*reference_dir_, out, fs::copy_options::recursive);
  const auto records = RoomRecords(out);
  ASSERT_EQ(records.size(), static_cast<std::size_t>(kRooms));
  // One record cut in half (as a non-atomic writer would leave it), one whose
  // input hash belongs to other inputs; the other two stay.
  const std::string text = ReadText(records[0]);
  testing::WriteText(records[0], text.substr(0, text.size() / 2));
  json foreign = ReadJson(records[1]);
  foreign["input_hash"] = "0000000000000000";
  testing::WriteText(records[1], foreign.dump(2));
  const auto rerun = RunCommand(ResumeCommand(out, 2));
  ASSERT_EQ(rerun.exit_code, 0) << rerun.output;
  EXPECT_NE(rerun.output.find("recomputing " + records[0].stem().string() +
                              ": its record is not valid JSON"),
            std::string::npos)
      << rerun.output;
  EXPECT_NE(rerun.output.find("recomputing " + records[1].stem().string() +
                              ": its scenario or options changed"),
            std::string::npos)
      << rerun.output;
  EXPECT_NE(rerun.output.find("kept 2 of 4 rooms"), std::string::npos) << rerun.output;
  EXPECT_EQ(Stripped(ReadJson(out / "summary.json")), Stripped(*reference_));
  EXPECT_EQ(Stripped(ReadJson(records[0])),
            Stripped(ReadJson(*reference_dir_ / "rooms" / records[0].filename())));

  // --force recomputes every room.
  const auto forced = RunCommand(ResumeCommand(out, 2) + " --force");
  ASSERT_EQ(forced.exit_code, 0) << forced.output;
  EXPECT_EQ(forced.output.find("kept "), std::string::npos) << forced.output;
  EXPECT_NE(forced.output.find("[4/4]"), std::string::npos) << forced.output;
}

// The cache entries (folders) of a --sim-cache folder, by name.
std::vector<std::string> CacheEntries(const fs::path& cache) {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(cache, ec)) {
    names.push_back(entry.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

// --sim-cache: the first run simulates and stores every room with the same
// results as without a cache; a run of another variant reads them all and
// gives what that variant gives without a cache; a damaged entry is
// simulated again and replaced; another seed is another key.
TEST_F(SuiteResume, SimCacheIsReusedAcrossVariantsWithUnchangedResults) {
  ASSERT_NE(reference_, nullptr);
  const fs::path base = FreshDir("suite_resume_sim_cache");
  const fs::path cache = base / "cache";
  const std::string with_cache = " --sim-cache " + cache.string();

  const auto fill = RunCommand(ResumeCommand(base / "robust", 2) + with_cache);
  ASSERT_EQ(fill.exit_code, 0) << fill.output;
  EXPECT_NE(fill.output.find("0 of 4 computed rooms read"), std::string::npos) << fill.output;
  EXPECT_EQ(Stripped(ReadJson(base / "robust" / "summary.json")), Stripped(*reference_));
  const std::vector<std::string> entries = CacheEntries(cache);
  ASSERT_EQ(entries.size(), static_cast<std::size_t>(kRooms));
  for (const std::string& name : entries) {
    EXPECT_TRUE(fs::exists(cache / name / "key")) << name << " has no key";
  }

  const auto paper_cached =
      RunCommand(ResumeCommand(base / "paper_cached", 2) + " --variant paper" + with_cache);
  ASSERT_EQ(paper_cached.exit_code, 0) << paper_cached.output;
  EXPECT_NE(paper_cached.output.find("4 of 4 computed rooms read"), std::string::npos)
      << paper_cached.output;
  const auto paper = RunCommand(ResumeCommand(base / "paper", 2) + " --variant paper");
  ASSERT_EQ(paper.exit_code, 0) << paper.output;
  const json paper_summary = ReadJson(base / "paper" / "summary.json");
  EXPECT_GT(paper_summary["windows"]["true"].get<int>(), 0);
  EXPECT_EQ(Stripped(ReadJson(base / "paper_cached" / "summary.json")), Stripped(paper_summary));
  const auto records = RoomRecords(base / "paper"),
             cached_records = RoomRecords(base / "paper_cached");
  ASSERT_EQ(records.size(), cached_records.size());
  for (std::size_t i = 0; i < records.size(); ++i) {
    EXPECT_EQ(Stripped(ReadJson(cached_records[i])), Stripped(ReadJson(records[i])))
        << cached_records[i];
  }

  // A truncated entry is not trusted: simulated again, replaced, same results.
  const fs::path damaged = cache / entries[0] / "mapping_truth.bin";
  const std::string bytes = ReadText(damaged);
  ASSERT_GT(bytes.size(), 100u);
  testing::WriteText(damaged, bytes.substr(0, bytes.size() / 2));
  const auto repaired = RunCommand(ResumeCommand(base / "robust", 2) + " --force" + with_cache);
  ASSERT_EQ(repaired.exit_code, 0) << repaired.output;
  EXPECT_NE(repaired.output.find("3 of 4 computed rooms read"), std::string::npos)
      << repaired.output;
  EXPECT_NE(repaired.output.find("simulating "), std::string::npos) << repaired.output;
  EXPECT_TRUE(ReadText(damaged) == bytes) << "the damaged entry was not replaced";
  EXPECT_EQ(Stripped(ReadJson(base / "robust" / "summary.json")), Stripped(*reference_));
  EXPECT_EQ(CacheEntries(cache), entries);
}

}  // namespace
}  // namespace thermo
