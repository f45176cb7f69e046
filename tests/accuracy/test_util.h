// Helpers for tests that run the `thermo` executable: shell commands, scratch
// folders, files, one-room suites, and the tiny rooms of tiny_rooms.h.
// A test file takes them with `using namespace thermo::testing;` (which also
// brings `fs` for std::filesystem and `json` for nlohmann::json).
#pragma once

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "../tiny_rooms.h"

namespace thermo::testing {

namespace fs = std::filesystem;
using nlohmann::json;
using tiny_rooms::kClosedSingleCoarseRoom;
using tiny_rooms::kStarvedRoom;

struct CommandResult {
  int exit_code = -1;
  std::string output;  // stdout and stderr together
};

// Runs a shell command line, capturing its output and exit code.
inline CommandResult RunCommand(const std::string& command) {
  CommandResult result;
  FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
  if (!pipe) return result;
  std::array<char, 4096> buffer{};
  while (std::fgets(buffer.data(), buffer.size(), pipe)) result.output += buffer.data();
  const int status = ::pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

// A fresh, empty folder under the build tree for one test.
inline fs::path FreshDir(const std::string& name) {
  const fs::path dir = fs::path(THERMO_BINARY_DIR) / "test_out" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// Erases every member named in `keys` at any depth of j (what differs
// between two runs of the same rooms: timings, output paths).
inline void EraseKeysEverywhere(json* j, std::initializer_list<const char*> keys) {
  if (j->is_object()) {
    for (const char* key : keys) j->erase(key);
    for (auto& [key, value] : j->items()) EraseKeysEverywhere(&value, keys);
  } else if (j->is_array()) {
    for (json& value : *j) EraseKeysEverywhere(&value, keys);
  }
}

inline void WriteText(const fs::path& file, const std::string& text) {
  std::ofstream(file) << text;
}

// The whole file as bytes; empty when it cannot be read.
inline std::string ReadText(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The file parsed as JSON; throws nlohmann::json::exception when it is not.
inline json ReadJson(const fs::path& file) {
  std::ifstream in(file);
  return json::parse(in);
}

// Writes dir/room.yaml (room_text) and dir/suite.yaml, a suite of role other
// over that one room with `extra` appended (e.g. sensor overrides); returns
// the suite file.
inline fs::path OneRoomSuite(const fs::path& dir, const std::string& room_text,
                             const std::string& extra = "") {
  WriteText(dir / "room.yaml", room_text);
  WriteText(dir / "suite.yaml",
            "schema: thermo-suite/1\nname: one_room\nrole: other\nrooms:\n  - room.yaml\n" + extra);
  return dir / "suite.yaml";
}

// `thermo suite SUITE --out OUT --threads 1 --no-progress` with the built
// executable, followed by `options` (e.g. " --variant paper").
inline std::string SuiteCommand(const fs::path& suite, const fs::path& out,
                                const std::string& options = "") {
  return std::string(THERMO_EXE) + " suite " + suite.string() + " --out " + out.string() +
         " --threads 1 --no-progress" + options;
}

// The smoke suite's room (one closed and one open window; scanner step 0.25°).
inline fs::path SmokeRoomFile() {
  return fs::path(THERMO_SOURCE_DIR) / "scenarios/rooms/smoke_two_windows.yaml";
}

}  // namespace thermo::testing
