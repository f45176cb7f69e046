// `thermo` on bad input it must refuse with exit 2 (docs/cli.md) and a
// message naming the option, file, line or field, before it writes anything
// or allocates for the input: an empty --out, a directory or an endless device
// as the scenario, a second YAML document, a scan too fine for the memory
// budget, a mapped cloud with a NaN coordinate.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "../tiny_rooms.h"
#include "test_util.h"
#include "thermo/scenarios/room_record.h"

namespace thermo {
namespace {

namespace fs = std::filesystem;
using testing::FreshDir;
using testing::RunCommand;
using testing::WriteText;

// A room simulated in seconds (its pipeline would fail at stage "input", after
// every check below).
const char* const kRoom = tiny_rooms::kStarvedRoom;

// A command prefix that caps the address space, so that a reader without its
// size checks fails on an allocation instead of filling the machine. Sanitizer
// builds reserve terabytes of address space and run without the cap.
std::string Capped() {
#if defined(__SANITIZE_ADDRESS__)
  return "";
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
  return "";
#else
  return "ulimit -v 4000000; ";
#endif
#else
  return "ulimit -v 4000000; ";
#endif
}

std::vector<std::string> Listing(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& entry : fs::recursive_directory_iterator(dir))
    names.push_back(fs::relative(entry.path(), dir).string());
  std::sort(names.begin(), names.end());
  return names;
}

// An empty --out is refused before anything is written (it would write into
// the current folder, past the check for a non-empty output).
TEST(CliBadInput, EmptyOutIsRefused) {
  const fs::path dir = FreshDir("cli_bad_empty_out");
  WriteText(dir / "room.yaml", kRoom);
  WriteText(dir / "suite.yaml",
            "schema: thermo-suite/1\nname: one_room\nrole: other\nrooms:\n  - room.yaml\n");
  const std::vector<std::string> before = Listing(dir);
  for (const std::string verb : {"simulate room.yaml", "suite suite.yaml --no-progress"}) {
    const auto result = RunCommand("cd " + dir.string() + " && " + std::string(THERMO_EXE) + " " +
                                   verb + " --out ''");
    EXPECT_EQ(result.exit_code, 2) << verb << ": " << result.output;
    EXPECT_NE(result.output.find("--out: must not be empty"), std::string::npos)
        << verb << ": " << result.output;
    EXPECT_EQ(Listing(dir), before) << verb << ": nothing may be written";
  }
}

TEST(CliBadInput, DirectoryAsScenarioIsNamedAsADirectory) {
  const fs::path dir = FreshDir("cli_bad_directory");
  fs::create_directories(dir / "scenario.yaml");
  const auto result =
      RunCommand(std::string(THERMO_EXE) + " simulate " + (dir / "scenario.yaml").string() +
                 " --out " + (dir / "out").string());
  EXPECT_EQ(result.exit_code, 2) << result.output;
  EXPECT_NE(result.output.find("scenario.yaml: is a directory; give the scenario file"),
            std::string::npos)
      << result.output;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

// /dev/zero never ends: reading stops at the size limit.
TEST(CliBadInput, EndlessDeviceAsScenarioStopsAtTheLimit) {
  const fs::path dir = FreshDir("cli_bad_dev_zero");
  const auto result = RunCommand(Capped() + std::string(THERMO_EXE) + " simulate /dev/zero --out " +
                                 (dir / "out").string());
  EXPECT_EQ(result.exit_code, 2) << result.output;
  EXPECT_NE(result.output.find("/dev/zero: more than 4 MiB (reading stops there)"),
            std::string::npos)
      << result.output;
  const auto suite = RunCommand(Capped() + std::string(THERMO_EXE) + " suite /dev/zero --out " +
                                (dir / "suite_out").string());
  EXPECT_EQ(suite.exit_code, 2) << suite.output;
  EXPECT_NE(suite.output.find("/dev/zero: more than 4 MiB"), std::string::npos) << suite.output;
}

TEST(CliBadInput, SecondYamlDocumentIsRefusedWithItsLine) {
  const fs::path dir = FreshDir("cli_bad_documents");
  // Line 12 is the '---'; a leading '---' (line 1) is one document's start.
  WriteText(dir / "two.yaml", std::string("---\n") + kRoom + "---\nname: other\n");
  const auto result = RunCommand(std::string(THERMO_EXE) + " simulate " +
                                 (dir / "two.yaml").string() + " --out " + (dir / "out").string());
  EXPECT_EQ(result.exit_code, 2) << result.output;
  EXPECT_NE(result.output.find("two.yaml:12:1: a second YAML document starts here"),
            std::string::npos)
      << result.output;
  EXPECT_FALSE(fs::exists(dir / "out"));
  WriteText(dir / "one.yaml", std::string("---\n") + kRoom + "...\n");
  const auto one = RunCommand(std::string(THERMO_EXE) + " simulate " + (dir / "one.yaml").string() +
                              " --out " + (dir / "out").string());
  EXPECT_EQ(one.output.find("YAML document"), std::string::npos) << one.output;
  // Text yaml-cpp reads as one empty document after another, with no '---':
  // a syntax error at the point where the next document starts, no '---' named.
  WriteText(dir / "endless.yaml", "# (scile\n\"css) 2.\", 3.0");
  const auto endless =
      RunCommand(std::string(THERMO_EXE) + " simulate " + (dir / "endless.yaml").string() +
                 " --out " + (dir / "out").string());
  EXPECT_EQ(endless.exit_code, 2) << endless.output;
  EXPECT_NE(endless.output.find("endless.yaml:2:10: YAML syntax error: the text does not read as "
                                "one mapping"),
            std::string::npos)
      << endless.output;
  EXPECT_EQ(endless.output.find("starts here ('---')"), std::string::npos) << endless.output;
}

// scanner.step_deg 0.01 (inside its range) needs tens of GiB per station: the
// estimate is refused before anything is allocated, naming the field, the
// estimate and the budget; in a suite, before any room runs.
TEST(CliBadInput, ScanTooFineForTheMemoryBudgetIsRefused) {
  const fs::path dir = FreshDir("cli_bad_memory");
  std::string fine = kRoom;
  const std::string coarse = "step_deg: 5.0, elevation_min_deg: -5.0, elevation_max_deg: 5.0";
  fine.replace(fine.find(coarse), coarse.size(), "step_deg: 0.01");
  fine.replace(fine.find("name: starved"), 13, "name: fine_room");
  WriteText(dir / "fine.yaml", fine);
  const auto result =
      RunCommand(Capped() + std::string(THERMO_EXE) + " simulate " + (dir / "fine.yaml").string() +
                 " --out " + (dir / "out").string() + " --max-memory 32G");
  EXPECT_EQ(result.exit_code, 2) << result.output;
  for (const std::string needle :
       {"fine.yaml: key 'scanner.step_deg': 0.01 degrees gives 360036000 rays per station x 1 "
        "station(s), an estimated ",
        "GiB of memory, over the budget of 32.0 GiB (--max-memory); step_deg "}) {
    EXPECT_NE(result.output.find(needle), std::string::npos) << result.output;
  }
  EXPECT_FALSE(fs::exists(dir / "out"));
  // The default budget (half of the physical memory) is named too.
  const auto by_default =
      RunCommand(Capped() + std::string(THERMO_EXE) + " simulate " + (dir / "fine.yaml").string() +
                 " --out " + (dir / "out").string());
  EXPECT_EQ(by_default.exit_code, 2) << by_default.output;
  EXPECT_NE(by_default.output.find("(half of the physical memory; --max-memory sets it)"),
            std::string::npos)
      << by_default.output;
  // A coarse room under a tiny budget is refused the same way.
  WriteText(dir / "coarse.yaml", kRoom);
  const auto tiny =
      RunCommand(std::string(THERMO_EXE) + " simulate " + (dir / "coarse.yaml").string() +
                 " --out " + (dir / "out").string() + " --max-memory 2M");
  EXPECT_EQ(tiny.exit_code, 2) << tiny.output;
  EXPECT_NE(tiny.output.find("over the budget of 2.0 MiB (--max-memory)"), std::string::npos)
      << tiny.output;
  const auto bad =
      RunCommand(std::string(THERMO_EXE) + " simulate " + (dir / "coarse.yaml").string() +
                 " --out " + (dir / "out").string() + " --max-memory lots");
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_NE(bad.output.find("--max-memory: 'lots' is not a memory size (allowed: "),
            std::string::npos)
      << bad.output;
  // In a suite: refused before any room runs, naming the room and its file.
  WriteText(dir / "suite.yaml",
            "schema: thermo-suite/1\nname: fine_suite\nrole: other\nrooms:\n"
            "  - coarse.yaml\n  - fine.yaml\n");
  const auto suite =
      RunCommand(Capped() + std::string(THERMO_EXE) + " suite " + (dir / "suite.yaml").string() +
                 " --out " + (dir / "suite_out").string() + " --no-progress --threads 1");
  EXPECT_EQ(suite.exit_code, 2) << suite.output;
  EXPECT_NE(suite.output.find("suite 'fine_suite', room 'fine_room' ("), std::string::npos)
      << suite.output;
  EXPECT_NE(suite.output.find("fine.yaml): key 'scanner.step_deg': 0.01 degrees"),
            std::string::npos)
      << suite.output;
  EXPECT_FALSE(fs::exists(dir / "suite_out" / "summary.json"));
  // A room kept from an earlier run needs no memory: a resumed suite is not
  // refused for it (its one room's pipeline fails on the coarse scan: exit 1).
  WriteText(dir / "coarse_suite.yaml",
            "schema: thermo-suite/1\nname: coarse_suite\nrole: other\nrooms:\n  - coarse.yaml\n");
  const std::string coarse_suite = std::string(THERMO_EXE) + " suite " +
                                   (dir / "coarse_suite.yaml").string() + " --out " +
                                   (dir / "coarse_out").string() + " --no-progress --threads 1";
  const auto first = RunCommand(coarse_suite);
  EXPECT_EQ(first.exit_code, 1) << first.output;
  const auto resumed = RunCommand(coarse_suite + " --max-memory 2M");
  EXPECT_EQ(resumed.exit_code, 1) << resumed.output;
  EXPECT_NE(resumed.output.find("kept 1 of 1 rooms"), std::string::npos) << resumed.output;
  const auto forced = RunCommand(coarse_suite + " --max-memory 2M --force");
  EXPECT_EQ(forced.exit_code, 2) << forced.output;
  EXPECT_NE(forced.output.find("over the budget of 2.0 MiB (--max-memory)"), std::string::npos)
      << forced.output;
}

// A NaN coordinate in mapped/cloud.ply is bad input (exit 2) naming the file
// and the vertex, not a failed run.
TEST(CliBadInput, NanCoordinateInTheMappedCloudIsBadInput) {
  const fs::path dir = FreshDir("cli_bad_nan_cloud");
  fs::create_directories(dir / "dataset" / "mapped");
  std::string ply =
      "ply\nformat binary_little_endian 1.0\nelement vertex 2000\n"
      "property float x\nproperty float y\nproperty float z\nproperty float temperature\n"
      "property float reflectance\nproperty uchar seen\nend_header\n";
  for (int i = 0; i < 2000; ++i) {
    float values[5] = {0.01f * static_cast<float>(i % 100), 2.0f,
                       0.02f * static_cast<float>(i / 100), 20.0f, 0.5f};
    if (i == 1234) values[0] = std::nanf("");
    char record[21];
    std::memcpy(record, values, sizeof(values));
    record[20] = 1;
    ply.append(record, sizeof(record));
  }
  WriteText(dir / "dataset" / "mapped" / "cloud.ply", ply);
  // The completion marker `thermo run` requires, listing the cloud as written.
  const nlohmann::json manifest = {
      {"format", "thermo-dataset-manifest/1"},
      {"name", "nan_cloud"},
      {"seed", "1"},
      {"stations", 1},
      {"scan_points", 2000},
      {"thermal_images", 0},
      {"mapped_points", 2000},
      {"truth_points", 2000},
      {"files",
       {{"mapped/cloud.ply", {{"bytes", ply.size()}, {"fnv1a64", scenarios::HashHex(ply)}}}}}};
  WriteText(dir / "dataset" / "manifest.json", manifest.dump(2));
  const auto result = RunCommand(std::string(THERMO_EXE) + " run " + (dir / "dataset").string() +
                                 " --out " + (dir / "run").string() + " --threads 1");
  EXPECT_EQ(result.exit_code, 2) << result.output;
  EXPECT_NE(result.output.find("cloud.ply: vertex 1234: x, y, z and reflectance must be finite"),
            std::string::npos)
      << result.output;
}

}  // namespace
}  // namespace thermo
