// `thermo sweep` on a two-cell, one-room-per-cell sweep (seconds): the same
// sweep.csv and sweep.json bytes for --threads 1 and --threads 2 and after a
// run killed with SIGKILL and resumed; each cell's suite file is a real suite;
// a sweep file of role dev is bad input (exit 2); `thermo report` on the
// folder shows the crossings, the worst cells and their commands; two shards
// and one unsharded run into one folder give the reference table.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <string>
#include <thread>

#include "test_util.h"
#include "thermo/scenarios/scenario.h"

namespace thermo {
namespace {

using namespace thermo::testing;

const std::string kSweep =
    std::string(THERMO_SOURCE_DIR) + "/tests/accuracy/suites/sweep_tiny.yaml";

std::string SweepCommand(const fs::path& out, int threads) {
  return std::string(THERMO_EXE) + " sweep " + kSweep + " --out " + out.string() + " --threads " +
         std::to_string(threads) + " --no-progress";
}

bool AnyRecord(const fs::path& out) {
  std::error_code ec;
  const fs::path rooms = out / "cells" / "tiny_c00" / "robust" / "rooms";
  if (!fs::is_directory(rooms, ec)) return false;
  for (const auto& entry : fs::directory_iterator(rooms, ec))
    if (entry.path().extension() == ".json") return true;
  return false;
}

class SweepCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    reference_ = new fs::path(FreshDir("sweep_cli_reference"));
    const auto run = RunCommand(SweepCommand(*reference_, 1));
    ASSERT_EQ(run.exit_code, 0) << run.output;
  }
  static void TearDownTestSuite() { delete reference_; }
  static fs::path* reference_;
};
fs::path* SweepCli::reference_ = nullptr;

TEST_F(SweepCli, OutputsAndCellSuites) {
  ASSERT_NE(reference_, nullptr);
  const std::string csv = ReadText(*reference_ / "sweep.csv");
  EXPECT_EQ(csv.rfind("sweep,cell,param1,value1,param2,value2,variant,metric,value,n,lo,hi", 0), 0u)
      << csv;
  for (const char* needle :
       {"tiny,tiny_c00,delta_t_k,8,", "tiny,tiny_c01,delta_t_k,20,", ",robust,windows_f1,",
        ",robust,label_accuracy,", ",wilson\n", ",bootstrap\n"})
    EXPECT_NE(csv.find(needle), std::string::npos) << needle << "\n" << csv;
  EXPECT_NO_THROW(ReadJson(*reference_ / "sweep.json"));
  EXPECT_NE(ReadText(*reference_ / "crossings.md").find("| windows_f1 | robust |"),
            std::string::npos);
  EXPECT_TRUE(fs::exists(*reference_ / "plots" / "windows_recall.png"));
  for (const char* cell : {"tiny_c00", "tiny_c01"}) {
    scenarios::SuiteSpec suite;
    std::string error;
    EXPECT_TRUE(scenarios::LoadSuite(*reference_ / "cells" / cell / "suite.yaml", &suite, &error))
        << error;
    EXPECT_EQ(suite.name, cell);
    EXPECT_TRUE(fs::exists(*reference_ / "cells" / cell / "robust" / "summary.json"));
  }
}

TEST_F(SweepCli, ThreadCountDoesNotChangeTheTable) {
  ASSERT_NE(reference_, nullptr);
  const fs::path out = FreshDir("sweep_cli_threads2");
  const auto run = RunCommand(SweepCommand(out, 2));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  ASSERT_FALSE(ReadText(*reference_ / "sweep.csv").empty());
  EXPECT_EQ(ReadText(out / "sweep.csv"), ReadText(*reference_ / "sweep.csv"));
  EXPECT_EQ(ReadText(out / "sweep.json"), ReadText(*reference_ / "sweep.json"));
  EXPECT_EQ(ReadText(out / "crossings.md"), ReadText(*reference_ / "crossings.md"));
}

TEST_F(SweepCli, KilledSweepResumesToTheSameTable) {
  ASSERT_NE(reference_, nullptr);
  const fs::path out = FreshDir("sweep_cli_killed");
  const std::string log = (out.parent_path() / "sweep_cli_killed.log").string();
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    const std::string command = "exec " + SweepCommand(out, 1) + " >" + log + " 2>&1";
    ::execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  // SIGKILL as soon as the first cell's room record is in place.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(5);
  int status = 0;
  bool exited = false;
  while (!AnyRecord(out) && std::chrono::steady_clock::now() < deadline) {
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
  ASSERT_FALSE(exited) << "the sweep ended before it could be killed:\n" << ReadText(log);
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL);
  EXPECT_FALSE(fs::exists(out / "sweep.csv"));
  const auto rerun = RunCommand(SweepCommand(out, 2));
  ASSERT_EQ(rerun.exit_code, 0) << rerun.output;
  EXPECT_NE(rerun.output.find("kept 1 of 1 rooms"), std::string::npos) << rerun.output;
  EXPECT_EQ(ReadText(out / "sweep.csv"), ReadText(*reference_ / "sweep.csv"));
  EXPECT_EQ(ReadText(out / "sweep.json"), ReadText(*reference_ / "sweep.json"));
}

TEST_F(SweepCli, ReportShowsCrossingsWorstCellsAndCommands) {
  ASSERT_NE(reference_, nullptr);
  const fs::path out = FreshDir("sweep_cli_report");
  ASSERT_EQ(RunCommand("cp -r " + reference_->string() + "/. " + out.string()).exit_code, 0);
  const auto run = RunCommand(std::string(THERMO_EXE) + " report " + out.string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const std::string page = ReadText(out / "index.html");
  const json sweep = ReadJson(out / "sweep.json");
  EXPECT_EQ(sweep.value("file", ""), kSweep);
  EXPECT_EQ(sweep.value("seed", 0ULL), 9901u);
  // Every curve the sweep drew is on the page, and every image it names exists.
  for (const json& row : sweep["rows"]) {
    const std::string metric = row["metric"];
    EXPECT_NE(page.find("src=\"plots/" + metric + ".png\""), std::string::npos) << metric;
  }
  for (std::size_t at = page.find("src=\""); at != std::string::npos;
       at = page.find("src=\"", at + 1)) {
    const std::size_t end = page.find('"', at + 5);
    EXPECT_TRUE(fs::exists(out / page.substr(at + 5, end - at - 5))) << page.substr(at, end - at);
  }
  // The crossing table carries each crossing's text and interval from sweep.json.
  for (const json& c : sweep["crossings"]) {
    const std::string row = "<td>" + c["metric"].get<std::string>() + "</td><td>" +
                            c["curve"].get<std::string>() + "</td><td>" +
                            c["crossing"].get<std::string>() + "</td><td>" +
                            c["interval_text"].get<std::string>() + "</td>";
    EXPECT_NE(page.find(row), std::string::npos) << row;
  }
  // The worst cells name their worst room with its rerun command, and the
  // commands that rerun and render the cell.
  EXPECT_NE(page.find("<h2>Worst cells</h2>"), std::string::npos);
  for (const char* cell : {"tiny_c00", "tiny_c01"}) {
    const fs::path dir = out / "cells" / cell;
    EXPECT_NE(page.find("thermo suite " + (dir / "suite.yaml").string() + " --out " +
                        (dir / "robust").string() + " --variant robust --force"),
              std::string::npos)
        << cell;
    EXPECT_NE(page.find("thermo report " + (dir / "robust").string()), std::string::npos);
    const json record = ReadJson(dir / "robust" / "rooms" / (std::string(cell) + "_gen_0000.json"));
    std::string rerun = record["rerun"];  // "thermo simulate … && thermo run … && …"
    for (std::size_t at = rerun.find('&'); at != std::string::npos; at = rerun.find('&', at + 5))
      rerun.replace(at, 1, "&amp;");
    EXPECT_NE(page.find("<code>" + rerun + "</code>"), std::string::npos) << rerun;
  }
  // A malformed sweep.json is refused with the file named.
  WriteText(out / "sweep.json", "{\"schema\": \"thermo-sweep-result/1\", \"sweep\": 3}");
  const auto bad = RunCommand(std::string(THERMO_EXE) + " report " + out.string());
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_NE(bad.output.find((out / "sweep.json").string() + ": malformed"), std::string::npos)
      << bad.output;
}

TEST_F(SweepCli, ShardsThenOneUnshardedRunGiveTheSameTable) {
  ASSERT_NE(reference_, nullptr);
  const fs::path out = FreshDir("sweep_cli_shards");
  for (const char* shard : {"0/2", "1/2"}) {
    const auto run = RunCommand(SweepCommand(out, 1) + " --shard " + shard);
    ASSERT_EQ(run.exit_code, 0) << run.output;
    EXPECT_NE(run.output.find(std::string("shard ") + shard + " of sweep"), std::string::npos)
        << run.output;
    EXPECT_FALSE(fs::exists(out / "sweep.csv")) << "a shard wrote the table";
  }
  // Each cell's one room went to one of the two shards.
  for (const char* cell : {"tiny_c00", "tiny_c01"}) {
    const fs::path shards = out / "cells" / cell / "robust" / "shards";
    std::size_t rooms = 0;
    for (const char* stem : {"0-of-2.json", "1-of-2.json"})
      rooms += ReadJson(shards / stem)["rooms"].size();
    EXPECT_EQ(rooms, 1u) << cell;
  }
  const auto merge = RunCommand(SweepCommand(out, 2));
  ASSERT_EQ(merge.exit_code, 0) << merge.output;
  EXPECT_NE(merge.output.find("kept 1 of 1 rooms"), std::string::npos) << merge.output;
  EXPECT_EQ(ReadText(out / "sweep.csv"), ReadText(*reference_ / "sweep.csv"));
  EXPECT_EQ(ReadText(out / "crossings.md"), ReadText(*reference_ / "crossings.md"));
  const auto bad = RunCommand(SweepCommand(out, 1) + " --shard 2/2");
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_NE(bad.output.find("--shard"), std::string::npos) << bad.output;
}

TEST(SweepCliInput, DevRoleIsBadInput) {
  const fs::path dir = FreshDir("sweep_cli_bad");
  std::string text = ReadText(kSweep);
  text.replace(text.find("role: other"), 11, "role: dev");
  WriteText(dir / "dev.yaml", text);
  const auto run = RunCommand(std::string(THERMO_EXE) + " sweep " + (dir / "dev.yaml").string() +
                              " --out " + (dir / "out").string());
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find("dev.yaml:6:"), std::string::npos) << run.output;
  EXPECT_FALSE(fs::exists(dir / "out" / "cells"));
  const auto variant = RunCommand(std::string(THERMO_EXE) + " sweep " + kSweep + " --out " +
                                  (dir / "out2").string() + " --variant robust,fast");
  EXPECT_EQ(variant.exit_code, 2) << variant.output;
  EXPECT_NE(variant.output.find("fast"), std::string::npos) << variant.output;
}

}  // namespace
}  // namespace thermo
