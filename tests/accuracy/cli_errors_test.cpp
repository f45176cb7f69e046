// `thermo simulate` on broken scenario files must exit non-zero, name the file,
// the line and the field, and write nothing.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <string>

#include "test_util.h"

namespace thermo {
namespace {

namespace fs = std::filesystem;
using testing::FreshDir;
using testing::RunCommand;
using testing::WriteText;

const char* kValid = R"(schema: thermo-scenario/1
name: cli_test
room:
  size: [5.0, 4.0, 2.7]
climate:
  indoor_c: 21.0
  outdoor_c: 2.0
stations:
  - {position: [2.5, 2.0, 1.1], yaw_deg: 0}
)";

struct BrokenCase {
  std::string name;
  std::string from, to;  // text replacement applied to kValid
  std::string line;      // expected ":LINE" in the message
  std::string field;     // expected field name in the message
};

void PrintTo(const BrokenCase& c, std::ostream* os) { *os << c.name; }

class CliErrors : public ::testing::TestWithParam<BrokenCase> {};

TEST_P(CliErrors, ExitNonZeroNameFileLineFieldAndWriteNothing) {
  const BrokenCase& c = GetParam();
  const fs::path dir = FreshDir("cli_errors_" + c.name);
  std::string text = kValid;
  const std::size_t at = text.find(c.from);
  ASSERT_NE(at, std::string::npos);
  text.replace(at, c.from.size(), c.to);
  const fs::path scenario = dir / "broken.yaml";
  WriteText(scenario, text);
  const fs::path out = dir / "dataset";
  const auto result = RunCommand(std::string(THERMO_EXE) + " simulate " + scenario.string() +
                                 " --out " + out.string());
  EXPECT_NE(result.exit_code, 0) << result.output;
  EXPECT_NE(result.output.find("broken.yaml"), std::string::npos) << result.output;
  EXPECT_NE(result.output.find(":" + c.line), std::string::npos) << result.output;
  EXPECT_NE(result.output.find(c.field), std::string::npos) << result.output;
  EXPECT_FALSE(fs::exists(out)) << "nothing may be written for a broken scenario";
}

INSTANTIATE_TEST_SUITE_P(
    Scenario, CliErrors,
    ::testing::Values(BrokenCase{"typo", "  indoor_c: 21.0", "  indor_c: 21.0", "6", "indor_c"},
                      BrokenCase{"missing_required", "  outdoor_c: 2.0\n", "", "6", "outdoor_c"},
                      BrokenCase{"negative_size", "[5.0, 4.0, 2.7]", "[5.0, -4.0, 2.7]", "4",
                                 "size"}),
    [](const auto& info) { return info.param.name; });

TEST(Cli, UnknownVariantIsRejected) {
  const auto result = RunCommand(std::string(THERMO_EXE) + " run nowhere --out x --variant fancy");
  EXPECT_EQ(result.exit_code, 2) << result.output;
  EXPECT_NE(result.output.find("paper, paper-literal, robust"), std::string::npos) << result.output;
}

// --stage names the bad item and the allowed stages or values, before reading
// any dataset.
TEST(Cli, BadStageVariantsAreRejected) {
  const std::string run = std::string(THERMO_EXE) + " run nowhere --out x --stage ";
  const struct {
    std::string spec, expected;
  } cases[] = {
      {"wals=paper", "'wals=paper': expected STAGE=VARIANT with STAGE one of walls"},
      {"walls", "'walls': expected STAGE=VARIANT"},
      {"walls=fancy", "walls must be paper, paper-literal or robust"},
      {"labeling=paper-literal", "labeling must be paper, paper-fitted or robust"},
      {"walls=paper,walls=robust", "stage walls is given twice"},
  };
  for (const auto& c : cases) {
    const auto result = RunCommand(run + c.spec);
    EXPECT_EQ(result.exit_code, 2) << c.spec << ": " << result.output;
    EXPECT_NE(result.output.find("--stage: "), std::string::npos) << result.output;
    EXPECT_NE(result.output.find(c.expected), std::string::npos) << c.spec << ": " << result.output;
  }
  // A valid list gets past the option checks (and fails on the missing dataset).
  const auto valid = RunCommand(run + "walls=paper,labeling=paper-fitted");
  EXPECT_EQ(valid.output.find("--stage"), std::string::npos) << valid.output;
  EXPECT_EQ(valid.exit_code, 2) << valid.output;
  EXPECT_NE(valid.output.find("nowhere"), std::string::npos) << valid.output;
}

TEST(Cli, ThresholdsDoNotOverwriteAnExistingFileUnlessForced) {
  const fs::path dir = FreshDir("cli_thresholds_force");
  const fs::path out = dir / "thresholds.yaml";
  WriteText(out, "# my notes\n");
  const std::string missing = (dir / "no_summary.json").string();
  const auto refused =
      RunCommand(std::string(THERMO_EXE) + " thresholds " + missing + " --out " + out.string());
  EXPECT_EQ(refused.exit_code, 2) << refused.output;
  EXPECT_NE(refused.output.find("pass --force"), std::string::npos) << refused.output;
  // With --force it goes on, and fails on the missing summary before writing.
  const auto forced = RunCommand(std::string(THERMO_EXE) + " thresholds " + missing + " --out " +
                                 out.string() + " --force");
  EXPECT_EQ(forced.exit_code, 2) << forced.output;
  EXPECT_NE(forced.output.find("no_summary.json"), std::string::npos) << forced.output;
  std::ifstream in(out);
  const std::string kept((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(kept, "# my notes\n");
}

// A run of one suite is never checked against bounds measured on another.
TEST(Cli, CheckRefusesARunOfAnotherSuite) {
  const fs::path dir = FreshDir("cli_check_suite");
  WriteText(dir / "thresholds.yaml",
            "schema: thermo-thresholds/1\nsuite: regression\nvariants:\n  robust:\n"
            "    labels.accuracy: {min: 0.5, measured: 0.9}\n");
  fs::create_directories(dir / "run" / "rooms");
  WriteText(
      dir / "run" / "summary.json",
      R"({"suite": "test", "variant": "robust", "role": "test", "labels": {"accuracy": 0.9}})");
  const auto result = RunCommand(std::string(THERMO_EXE) + " check " + (dir / "run").string() +
                                 " --thresholds " + (dir / "thresholds.yaml").string());
  EXPECT_EQ(result.exit_code, 2) << result.output;
  EXPECT_NE(result.output.find("a run of suite 'test'"), std::string::npos) << result.output;
  EXPECT_NE(result.output.find("bounds of suite 'regression'"), std::string::npos) << result.output;
}

// --model: a missing or broken model file is bad input (exit 2) named with the
// field to fix, before any dataset or suite is read.
TEST(Cli, MissingOrBrokenModelFileIsRejected) {
  const fs::path dir = FreshDir("cli_model_file");
  const std::string missing = (dir / "no_model.json").string();
  for (const std::string verb : {" run nowhere --out x", " suite nowhere.yaml --out x"}) {
    const auto result = RunCommand(std::string(THERMO_EXE) + verb + " --model " + missing);
    EXPECT_EQ(result.exit_code, 2) << verb << ": " << result.output;
    EXPECT_NE(result.output.find("--model: " + missing + ": cannot open"), std::string::npos)
        << verb << ": " << result.output;
  }
  const fs::path broken = dir / "broken_model.json";
  WriteText(broken, R"({"schema": "thermo-label-model/0"})");
  const auto result =
      RunCommand(std::string(THERMO_EXE) + " run nowhere --out x --model " + broken.string());
  EXPECT_EQ(result.exit_code, 2) << result.output;
  EXPECT_NE(result.output.find(broken.string() + ": /schema: must be \"thermo-label-model/1\""),
            std::string::npos)
      << result.output;
}

TEST(Cli, EveryVerbHasHelp) {
  for (const char* verb : {"simulate", "run", "score", "suite", "report", "fit", "thresholds"}) {
    const auto result = RunCommand(std::string(THERMO_EXE) + " " + verb + " --help");
    EXPECT_EQ(result.exit_code, 0) << verb << ": " << result.output;
    EXPECT_NE(result.output.find("Usage"), std::string::npos) << verb << ": " << result.output;
  }
}

}  // namespace
}  // namespace thermo
