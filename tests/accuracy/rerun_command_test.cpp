// A room record's rerun command reproduces the room alone: `thermo suite`
// writes DIR/rooms/<room>.json with "rerun", a shell command line
// (thermo simulate … && thermo run … && thermo score …). Run through the shell
// with `thermo` resolved to the built executable, it must score the room as
// the suite recorded it: the same walls, windows (with every window's
// outcome, posterior and observability) and labels. The suite runs with a
// scanner override, a variant other than the default and --seed, so the
// command has to carry the effective scenario, the variant and the pipeline's
// seed.
#include <gtest/gtest.h>

#include <string>

#include "test_util.h"

namespace thermo {
namespace {

using namespace thermo::testing;

TEST(RerunCommand, ReproducesTheRoomRecord) {
  const fs::path dir = FreshDir("rerun_command");
  // The smoke room at a coarser scanner step (a suite override): seconds.
  WriteText(dir / "suite.yaml", "schema: thermo-suite/1\nname: rerun\nrole: other\nrooms:\n  - " +
                                    SmokeRoomFile().string() + "\nscanner: {step_deg: 0.5}\n");
  const fs::path out = dir / "out";
  const auto suite = RunCommand(SuiteCommand(dir / "suite.yaml", out, " --variant paper --seed 5"));
  ASSERT_EQ(suite.exit_code, 0) << suite.output;
  const json record = ReadJson(out / "rooms" / "smoke_two_windows.json");
  ASSERT_TRUE(record.contains("rerun")) << record.dump(2);
  const std::string rerun = record["rerun"].get<std::string>();
  ASSERT_EQ(rerun.rfind("thermo simulate ", 0), 0u) << rerun;

  // `thermo` on PATH is the executable under test.
  const std::string bin = fs::path(THERMO_EXE).parent_path().string();
  const auto result = RunCommand("export PATH='" + bin + "':\"$PATH\" && (" + rerun + ")");
  ASSERT_EQ(result.exit_code, 0) << rerun << "\n" << result.output;
  const fs::path score_file = out / "runs" / "smoke_two_windows" / "score.json";
  ASSERT_TRUE(fs::exists(score_file)) << rerun << "\n" << result.output;
  const json score = ReadJson(score_file);

  // The suite's record is non-trivial: walls found, windows detected and labelled.
  ASSERT_TRUE(record["walls"]["success"].get<bool>()) << record["walls"].dump(2);
  ASSERT_GE(record["windows"]["matched"].get<int>(), 1) << record["windows"].dump(2);
  for (const char* part : {"walls", "windows", "labels"}) {
    EXPECT_EQ(score[part], record[part])
        << part << " of the rerun differ from the suite's record\nrerun: " << rerun
        << "\nrecord: " << record[part].dump(2) << "\nrerun score: " << score[part].dump(2);
  }
}

}  // namespace
}  // namespace thermo
