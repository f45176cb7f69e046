// Scenario files (thermo-scenario/1, docs/scenario-schema.md) and suite files
// (thermo-suite/1): loading with full validation, writing, and expanding a
// suite's generator into scenario files. Errors name file, line, column, key
// and what is allowed; nothing here throws across the API.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "thermo/sim/room_spec.h"

namespace thermo::scenarios {

// Parses and validates a scenario. `filename` is used in messages only.
bool ParseScenario(const std::string& text, const std::string& filename, sim::RoomSpec* spec,
                   std::string* error);
bool LoadScenario(const std::filesystem::path& file, sim::RoomSpec* spec, std::string* error);
// Validates a spec built in code (the generator's draws): the same rules as the file loader.
bool ValidateRoom(const sim::RoomSpec& spec, std::string* error);
// Writes a spec as a scenario file that LoadScenario reads back to the same spec.
std::string ScenarioToYaml(const sim::RoomSpec& spec);

// What a suite's numbers may be used for (scenarios/README.md, "Suite roles"):
// train fits, dev selects, test and shifted only report, other (smoke, stress)
// checks that things run and is used for no choice.
enum class SuiteRole { kTrain, kDev, kTest, kShifted, kOther };
const char* ToString(SuiteRole role);
// "train" → kTrain …; false for any other text.
bool ParseSuiteRole(const std::string& text, SuiteRole* role);
// "train, dev, test, shifted, other" (for messages).
std::string AllowedSuiteRoles();

struct SuiteSpec {
  std::string name;
  SuiteRole role = SuiteRole::kOther;        // `role:` (required)
  std::filesystem::path file;                // the suite file itself
  std::vector<std::filesystem::path> rooms;  // resolved paths of listed scenario files
  int generate_count = 0;
  std::uint64_t generate_seed = 0;
  std::string generate_ranges_yaml;    // the `ranges` node as YAML text (documented keys)
  std::string scanner_overrides_yaml;  // `scanner:` node applied to every room, or empty
  std::string camera_overrides_yaml;   // `camera:` node applied to every room, or empty
};

bool LoadSuite(const std::filesystem::path& file, SuiteSpec* suite, std::string* error);

// One room of an expanded suite: its spec (overrides applied) and the scenario
// file that reproduces it alone.
struct SuiteRoom {
  sim::RoomSpec spec;
  std::filesystem::path scenario_file;
};

// Loads listed rooms, draws generated ones (writing each to
// generated_dir/<name>.yaml), applies the suite overrides. Byte-identical files
// for the same suite file on every run.
bool ExpandSuite(const SuiteSpec& suite, const std::filesystem::path& generated_dir,
                 std::vector<SuiteRoom>* rooms, std::string* error);

}  // namespace thermo::scenarios
