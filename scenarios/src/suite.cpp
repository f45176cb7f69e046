// Suite files (thermo-suite/1, docs/scenario-schema.md): loading with the same strict
// validation as scenarios, and expansion into rooms — listed scenario files
// plus the seeded generator's rooms, each written out as a scenario file so
// any room can be rerun alone, with the suite's sensor overrides applied.
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>

#include "scenario_internal.h"
#include "thermo/scenarios/generator.h"
#include "thermo/scenarios/scenario.h"
#include "thermo/scenarios/suite_runner.h"

namespace thermo::scenarios {

namespace {

// A small valid room on which suite overrides are range-checked at load time.
sim::RoomSpec ProbeRoom() {
  sim::RoomSpec spec;
  spec.name = "probe";
  spec.stations.push_back(sim::StationSpec{Eigen::Vector3d(2.5, 2.0, 1.1), 0.0});
  return spec;
}

std::string DumpNode(const YAML::Node& node) {
  YAML::Emitter emitter;
  emitter << YAML::Flow << node;
  return emitter.c_str();
}

// Applies `scanner:` / `camera:` overrides held as YAML text (validated when the
// suite was loaded) to a spec.
bool ApplyOverrides(const SuiteSpec& suite, sim::RoomSpec* spec, std::string* error) {
  internal::MarkTable marks;
  marks.filename = suite.file.string();
  internal::Reader reader(&marks);
  const std::pair<const std::string*, bool> parts[] = {{&suite.scanner_overrides_yaml, true},
                                                       {&suite.camera_overrides_yaml, false}};
  for (const auto& [text, is_scanner] : parts) {
    if (text->empty()) continue;
    YAML::Node node;
    if (!internal::LoadYaml(*text, suite.file.string(), &node, error)) return false;
    if (node.IsNull()) continue;
    const bool ok = is_scanner ? internal::ReadScanner(&reader, node, "scanner", &spec->scanner)
                               : internal::ReadCamera(&reader, node, "camera", &spec->camera);
    if (!ok) {
      *error = reader.error();
      return false;
    }
  }
  return true;
}

// Writes a generated scenario file atomically (a killed run leaves the old
// file or the new one, never half of it); an unchanged file is not rewritten.
bool WriteText(const std::filesystem::path& file, const std::string& text, std::string* error) {
  {
    std::ifstream in(file, std::ios::binary);
    if (in) {
      std::ostringstream current;
      current << in.rdbuf();
      if (current.str() == text) return true;
    }
  }
  std::string why;
  if (!WriteFileAtomic(file, text, &why)) {
    *error = why + " (the scenario file)";
    return false;
  }
  return true;
}

}  // namespace

const char* ToString(SuiteRole role) {
  switch (role) {
    case SuiteRole::kTrain:
      return "train";
    case SuiteRole::kDev:
      return "dev";
    case SuiteRole::kTest:
      return "test";
    case SuiteRole::kShifted:
      return "shifted";
    case SuiteRole::kOther:
      return "other";
  }
  return "other";
}

bool ParseSuiteRole(const std::string& text, SuiteRole* role) {
  for (SuiteRole r : {SuiteRole::kTrain, SuiteRole::kDev, SuiteRole::kTest, SuiteRole::kShifted,
                      SuiteRole::kOther}) {
    if (text == ToString(r)) {
      *role = r;
      return true;
    }
  }
  return false;
}

std::string AllowedSuiteRoles() { return "train, dev, test, shifted, other"; }

namespace {

// The suite's keys, schema, name and role into *out (the name validated as
// a room name would be); false with *error.
bool ReadSuiteHeader(internal::Reader& r, YAML::Node& root, internal::MarkTable* marks,
                     SuiteSpec* out, std::string* error) {
  if (!r.Keys(root, "", {"schema", "name", "role", "rooms", "generate", "scanner", "camera"}) ||
      !r.Require(root, "", "schema") || !r.Require(root, "", "name")) {
    *error = r.error();
    return false;
  }
  std::string schema;
  if (!r.String(root["schema"], "schema", &schema)) {
    *error = r.error();
    return false;
  }
  if (schema != "thermo-suite/1") {
    r.Fail(root["schema"], "schema", "must be 'thermo-suite/1' (got '" + schema + "')");
    *error = r.error();
    return false;
  }
  if (!r.String(root["name"], "name", &out->name)) {
    *error = r.error();
    return false;
  }
  std::string role;
  if (!r.Require(root, "", "role") || !r.String(root["role"], "role", &role)) {
    *error = r.error();
    return false;
  }
  if (!ParseSuiteRole(role, &out->role)) {
    r.Fail(root["role"], "role",
           "must be one of " + AllowedSuiteRoles() + " (got '" + role +
               "'); train fits, dev selects, test and shifted only report");
    *error = r.error();
    return false;
  }
  sim::RoomSpec named = ProbeRoom();
  named.name = out->name;
  return internal::ValidateRoomAt(named, marks, error);
}

// `rooms:`, scenario file paths relative to the suite's folder `base`, into
// out->rooms (resolved); false with *error when one is not a file.
bool ReadSuiteRoomList(internal::Reader& r, const YAML::Node& rooms,
                       const std::filesystem::path& base, SuiteSpec* out, std::string* error) {
  r.Record(rooms, "rooms");
  if (!rooms.IsSequence()) {
    r.Fail(rooms, "rooms",
           "must be a list of scenario file paths relative to the suite (got " +
               internal::Describe(rooms) + ")");
    *error = r.error();
    return false;
  }
  for (std::size_t i = 0; i < rooms.size(); ++i) {
    std::string path;
    const std::string key = "rooms[" + std::to_string(i) + "]";
    if (!r.String(rooms[i], key, &path)) {
      *error = r.error();
      return false;
    }
    const std::filesystem::path resolved = (base / path).lexically_normal();
    if (!std::filesystem::is_regular_file(resolved)) {
      r.Fail(rooms[i], key, "no such scenario file: " + resolved.string());
      *error = r.error();
      return false;
    }
    out->rooms.push_back(resolved);
  }
  return true;
}

// `generate:` (count, seed, ranges checked by ReadRanges and kept as YAML
// text) into *out; false with *error.
bool ReadSuiteGenerate(internal::Reader& r, const YAML::Node& gen, SuiteSpec* out,
                       std::string* error) {
  if (!r.Keys(gen, "generate", {"count", "seed", "ranges"}) ||
      !r.Require(gen, "generate", "count")) {
    *error = r.error();
    return false;
  }
  if (!r.Int(gen["count"], "generate.count", &out->generate_count)) {
    *error = r.error();
    return false;
  }
  if (out->generate_count < 0 || out->generate_count > 100000) {
    r.Fail(gen["count"], "generate.count",
           "must be in [0, 100000] (got " + std::to_string(out->generate_count) + ")");
    *error = r.error();
    return false;
  }
  if (gen["seed"] && !r.Unsigned(gen["seed"], "generate.seed", &out->generate_seed)) {
    *error = r.error();
    return false;
  }
  if (gen["ranges"]) {
    GeneratorRanges ranges;
    if (!internal::ReadRanges(&r, gen["ranges"], "generate.ranges", &ranges)) {
      *error = r.error();
      return false;
    }
    if (!gen["ranges"].IsNull()) out->generate_ranges_yaml = DumpNode(gen["ranges"]);
  }
  return true;
}

// The `scanner:` and `camera:` overrides, checked on a probe room and kept
// as YAML text in *out; false with *error.
bool ReadSuiteOverrides(internal::Reader& r, YAML::Node& root, internal::MarkTable* marks,
                        SuiteSpec* out, std::string* error) {
  for (const char* part : {"scanner", "camera"}) {
    if (!root[part] || root[part].IsNull()) continue;
    sim::RoomSpec probe = ProbeRoom();
    const bool ok = std::string(part) == "scanner"
                        ? internal::ReadScanner(&r, root[part], part, &probe.scanner)
                        : internal::ReadCamera(&r, root[part], part, &probe.camera);
    if (!ok) {
      *error = r.error();
      return false;
    }
    if (!internal::ValidateRoomAt(probe, marks, error)) return false;
    (std::string(part) == "scanner" ? out->scanner_overrides_yaml : out->camera_overrides_yaml) =
        DumpNode(root[part]);
  }
  return true;
}

}  // namespace

bool LoadSuite(const std::filesystem::path& file, SuiteSpec* suite, std::string* error) {
  std::string local;
  if (error == nullptr) error = &local;
  YAML::Node root;
  if (!internal::LoadYamlFile(file, "suite", "thermo-suite/1", &root, error)) return false;
  const std::string filename = file.string();
  internal::MarkTable marks;
  marks.filename = filename;
  internal::Reader r(&marks);
  SuiteSpec out;
  out.file = file;
  try {
    if (!ReadSuiteHeader(r, root, &marks, &out, error)) return false;
    if (!root["rooms"] && !root["generate"]) {
      r.Fail(root, "rooms", "a suite needs 'rooms:' or 'generate:' (or both)");
      *error = r.error();
      return false;
    }
    if (root["rooms"] && !ReadSuiteRoomList(r, root["rooms"], file.parent_path(), &out, error)) {
      return false;
    }
    if (root["generate"] && !ReadSuiteGenerate(r, root["generate"], &out, error)) return false;
    if (!ReadSuiteOverrides(r, root, &marks, &out, error)) return false;
  } catch (const std::exception& e) {
    *error = filename + ": cannot read the suite: " + e.what();
    return false;
  }
  *suite = std::move(out);
  return true;
}

bool ExpandSuite(const SuiteSpec& suite, const std::filesystem::path& generated_dir,
                 std::vector<SuiteRoom>* rooms, std::string* error) {
  std::string local;
  if (error == nullptr) error = &local;
  const bool overrides =
      !suite.scanner_overrides_yaml.empty() || !suite.camera_overrides_yaml.empty();
  if ((suite.generate_count > 0 || (overrides && !suite.rooms.empty())) && generated_dir.empty()) {
    *error = "suite '" + suite.name + "': a folder for the generated scenario files is needed";
    return false;
  }
  std::error_code ec;
  if (!generated_dir.empty()) {
    std::filesystem::create_directories(generated_dir, ec);
    if (ec) {
      *error = generated_dir.string() + ": cannot create the folder: " + ec.message();
      return false;
    }
  }
  std::vector<SuiteRoom> out;
  std::set<std::string> names;
  auto add = [&](sim::RoomSpec spec, const std::filesystem::path& source, bool write) {
    if (!ApplyOverrides(suite, &spec, error)) return false;
    if (!ValidateRoom(spec, error)) {
      *error = "suite '" + suite.name + "', room from " + source.string() + ": " + *error;
      return false;
    }
    if (!names.insert(spec.name).second) {
      *error = "suite '" + suite.name + "': two rooms are named '" + spec.name + "' (" +
               source.string() + "); room names must be unique within a suite";
      return false;
    }
    SuiteRoom room;
    room.scenario_file = source;
    if (write) {
      room.scenario_file = generated_dir / (spec.name + ".yaml");
      if (!WriteText(room.scenario_file, ScenarioToYaml(spec), error)) return false;
    }
    room.spec = std::move(spec);
    out.push_back(std::move(room));
    return true;
  };
  for (const std::filesystem::path& file : suite.rooms) {
    sim::RoomSpec spec;
    if (!LoadScenario(file, &spec, error)) return false;
    if (!add(std::move(spec), file, overrides)) return false;
  }
  if (suite.generate_count > 0) {
    GeneratorRanges ranges;
    if (!ParseGeneratorRanges(suite.generate_ranges_yaml, suite.file.string(), &ranges, error))
      return false;
    for (int i = 0; i < suite.generate_count; ++i) {
      char name[128];
      std::snprintf(name, sizeof(name), "%s_gen_%04d", suite.name.c_str(), i);
      sim::RoomSpec spec;
      if (!GenerateRoom(ranges, suite.generate_seed, i, name, &spec, error)) {
        *error = "suite '" + suite.name + "': " + *error;
        return false;
      }
      if (!add(std::move(spec), generated_dir / (std::string(name) + ".yaml"), true)) return false;
    }
  }
  *rooms = std::move(out);
  return true;
}

}  // namespace thermo::scenarios
