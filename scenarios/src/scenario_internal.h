// Internals shared by the scenario parser, the suite loader and the room
// generator: number formatting that round-trips, a table of source positions
// for error messages, the strict YAML value readers and the single validation
// routine behind both LoadScenario and ValidateRoom.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "thermo/scenarios/generator.h"
#include "thermo/sim/room_spec.h"

namespace thermo::scenarios::internal {

// Shortest decimal text that reads back (strtod) to exactly `value`.
std::string FormatDouble(double value);

// Closest allowed word to `word` by edit distance, or empty when none is close.
std::string ClosestWord(const std::string& word, const std::vector<std::string>& allowed);

// Where each key path ("windows[0].offset") was found in a file; 1-based.
struct SourcePosition {
  int line = 0;
  int column = 0;
};
struct MarkTable {
  std::string filename;
  std::map<std::string, SourcePosition> positions;
  // "FILE:LINE:COLUMN: " for `path` or its nearest recorded ancestor, or
  // "FILE: " when nothing on the path was recorded.
  std::string Prefix(const std::string& path) const;
};

// Strict readers of YAML values. Each records the node's position under `key`
// in the mark table and, on a wrong type, sets the error and returns false.
class Reader {
 public:
  explicit Reader(MarkTable* marks) : marks_(marks) {}

  // Sets the error "FILE:LINE:COLUMN: key 'KEY': MESSAGE" at the node; returns false.
  bool Fail(const YAML::Node& node, const std::string& key, const std::string& message);
  // The same at the position already recorded for `key` (or its ancestors).
  bool FailAt(const std::string& key, const std::string& message);
  void Record(const YAML::Node& node, const std::string& key);

  // `node` must be a mapping whose keys are all in `allowed` (no duplicates);
  // an unknown key gets a did-you-mean suggestion.
  bool Keys(const YAML::Node& node, const std::string& path,
            const std::vector<std::string>& allowed);
  // Fails with "missing required key" at the parent mapping when absent.
  bool Require(const YAML::Node& map, const std::string& path, const std::string& name);

  bool Number(const YAML::Node& node, const std::string& key, double* out);
  bool Unsigned(const YAML::Node& node, const std::string& key, std::uint64_t* out);
  bool Int(const YAML::Node& node, const std::string& key, int* out);
  bool Bool(const YAML::Node& node, const std::string& key, bool* out);
  bool String(const YAML::Node& node, const std::string& key, std::string* out);
  // A sequence of exactly n numbers, described as `what` in messages.
  bool Numbers(const YAML::Node& node, const std::string& key, int n, const std::string& what,
               double* out);
  // A string that is one of `allowed`; returns its index in *index.
  bool Choice(const YAML::Node& node, const std::string& key,
              const std::vector<std::string>& allowed, int* index);

  const std::string& error() const { return error_; }
  MarkTable* marks() { return marks_; }

 private:
  MarkTable* marks_;
  std::string error_;
};

// Compact one-line text of a node for "(got ...)" in messages, at most ~60 chars.
std::string Describe(const YAML::Node& node);

// Reads scanner/camera override mappings onto the given specs (types and
// allowed keys only; ranges are ValidateRoom's).
bool ReadScanner(Reader* reader, const YAML::Node& node, const std::string& path,
                 sim::ScannerSpec* scanner);
bool ReadCamera(Reader* reader, const YAML::Node& node, const std::string& path,
                sim::CameraSpec* camera);

// Reads a generator `ranges:` mapping (types, keys; then ValidateRanges).
bool ReadRanges(Reader* reader, const YAML::Node& node, const std::string& path,
                GeneratorRanges* ranges);

// The largest YAML file read (scenario and suite files are a few kilobytes).
constexpr std::size_t kMaxYamlBytes = 4u << 20;

// Reads a whole text file of the given kind ("scenario", "suite") into *text.
// Reading stops after kMaxYamlBytes, so a device or a pipe without end
// (/dev/zero) is refused at the limit instead of filling the memory; a
// directory is refused as such.
bool ReadYamlFile(const std::filesystem::path& file, const std::string& kind, std::string* text,
                  std::string* error);

// Parses YAML text, turning yaml-cpp exceptions into "FILE:LINE:COLUMN: ..."
// messages. Rejects NUL bytes and non-text input before yaml-cpp sees it, and
// a second document (after a '---' line), naming its line: the files hold one
// document.
bool LoadYaml(const std::string& text, const std::string& filename, YAML::Node* root,
              std::string* error);

// ReadYamlFile and LoadYaml of `file`, refusing an empty document with
// "FILE:1:1: empty file; a KIND starts with 'schema: SCHEMA'".
bool LoadYamlFile(const std::filesystem::path& file, const std::string& kind,
                  const std::string& schema, YAML::Node* root, std::string* error);

// Every range and geometry rule of the schema. Messages are prefixed with the
// file position of the offending key when `marks` is given.
bool ValidateRoomAt(const sim::RoomSpec& spec, const MarkTable* marks, std::string* error);

// Length of the given wall in the room frame (south/north: size.x, east/west: size.y).
double WallLength(const sim::RoomSpec& spec, sim::WallSide side);

}  // namespace thermo::scenarios::internal
