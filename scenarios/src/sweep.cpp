// Sweep files (thermo-sweep/1): loading with the scenario and suite files'
// strict reader (positions, unknown keys, one document), the cells, and each
// cell's suite file.
#include "thermo/scenarios/sweep.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <set>

#include "scenario_internal.h"
#include "thermo/scenarios/generator.h"
#include "thermo/scenarios/suite_runner.h"

namespace thermo::scenarios {

namespace {

void SetFlow(YAML::Node node) {
  node.SetStyle(YAML::EmitterStyle::Flow);
  if (node.IsMap()) {
    for (auto item : node) SetFlow(item.second);
  } else if (node.IsSequence()) {
    for (auto item : node) SetFlow(item);
  }
}

// The node as one line of flow YAML (nested mappings and lists too).
std::string FlowYaml(const YAML::Node& node) {
  YAML::Node copy = YAML::Clone(node);
  SetFlow(copy);
  YAML::Emitter emitter;
  emitter << YAML::Flow << copy;
  return emitter.c_str();
}

// A valid room on which the base overrides are range-checked.
sim::RoomSpec ProbeRoom() {
  sim::RoomSpec spec;
  spec.name = "probe";
  spec.stations.push_back(sim::StationSpec{Eigen::Vector3d(2.5, 2.0, 1.1), 0.0});
  return spec;
}

// The generator range keys a parameter may sweep: every [lo, hi] key.
const std::vector<std::string>& SweepableKeys() {
  static const std::vector<std::string> keys = {"delta_t_k",
                                                "glazing_u",
                                                "leak_severity",
                                                "opening",
                                                "camera_netd_k",
                                                "scanner_step_deg",
                                                "station_window_wall_distance_m",
                                                "size_x",
                                                "size_y",
                                                "size_z",
                                                "yaw_deg",
                                                "window_width",
                                                "window_height",
                                                "sill",
                                                "clutter_size",
                                                "clutter_height",
                                                "clutter_temp_offset_k",
                                                "heater_temp_c",
                                                "indoor_c",
                                                "pose_noise_translation_m",
                                                "pose_noise_rotation_deg",
                                                "wall_thickness",
                                                "facade_distance",
                                                "french_door_height",
                                                "windows_per_wall",
                                                "windows_total",
                                                "leak_edges",
                                                "clutter",
                                                "heaters",
                                                "stations"};
  return keys;
}

bool IsIntegerKey(const std::string& key) {
  for (const char* k :
       {"windows_per_wall", "windows_total", "leak_edges", "clutter", "heaters", "stations"})
    if (key == k) return true;
  return false;
}

// base: {ranges, scanner, camera}.
bool ReadBase(internal::Reader* r, const YAML::Node& base, SweepSpec* out) {
  if (!base || base.IsNull()) return true;
  if (!r->Keys(base, "base", {"ranges", "scanner", "camera"})) return false;
  if (base["ranges"] && !base["ranges"].IsNull()) {
    GeneratorRanges ranges;
    if (!internal::ReadRanges(r, base["ranges"], "base.ranges", &ranges)) return false;
    out->ranges_yaml = FlowYaml(base["ranges"]);
  }
  for (const char* part : {"scanner", "camera"}) {
    if (!base[part] || base[part].IsNull()) continue;
    sim::RoomSpec probe = ProbeRoom();
    const std::string path = std::string("base.") + part;
    const bool scanner = std::string(part) == "scanner";
    const bool ok = scanner ? internal::ReadScanner(r, base[part], path, &probe.scanner)
                            : internal::ReadCamera(r, base[part], path, &probe.camera);
    if (!ok) return false;
    std::string why;
    if (!internal::ValidateRoomAt(probe, r->marks(), &why)) return r->FailAt(path, why);
    (scanner ? out->scanner_yaml : out->camera_yaml) = FlowYaml(base[part]);
  }
  return true;
}

// The base ranges with `key` fixed to [v, v], as flow YAML.
std::string FixedRanges(const std::string& ranges_yaml,
                        const std::vector<std::pair<std::string, double>>& fixed) {
  YAML::Node ranges =
      ranges_yaml.empty() ? YAML::Node(YAML::NodeType::Map) : YAML::Load(ranges_yaml);
  for (const auto& [key, value] : fixed) {
    YAML::Node pair(YAML::NodeType::Sequence);
    pair.push_back(SweepNumber(value));
    pair.push_back(SweepNumber(value));
    ranges[key] = pair;
  }
  return FlowYaml(ranges);
}

// One `parameters[i]` entry: its key and sorted values, each within the key's limits.
bool ReadParameter(internal::Reader* r, const YAML::Node& node, const std::string& path,
                   const std::string& ranges_yaml, SweepParameter* out) {
  if (!r->Keys(node, path, {"key", "values"}) || !r->Require(node, path, "key") ||
      !r->Require(node, path, "values"))
    return false;
  int key_index = 0;
  if (!r->Choice(node["key"], path + ".key", SweepableKeys(), &key_index)) return false;
  out->key = SweepableKeys()[static_cast<std::size_t>(key_index)];
  const YAML::Node values = node["values"];
  const std::string vpath = path + ".values";
  if (!values.IsSequence() || values.size() == 0) {
    return r->Fail(values, vpath,
                   "must be a non-empty list of numbers in increasing order (got " +
                       internal::Describe(values) + ")");
  }
  for (std::size_t i = 0; i < values.size(); ++i) {
    const std::string key = vpath + "[" + std::to_string(i) + "]";
    double v = 0.0;
    if (!r->Number(values[i], key, &v)) return false;
    if (IsIntegerKey(out->key) && v != static_cast<double>(static_cast<int>(v))) {
      return r->Fail(values[i], key, "must be a whole number for " + out->key);
    }
    if (!out->values.empty() && !(v > out->values.back())) {
      return r->Fail(values[i], key,
                     "values must be in increasing order without repeats (got " + SweepNumber(v) +
                         " after " + SweepNumber(out->values.back()) + ")");
    }
    GeneratorRanges ranges;
    std::string why;
    if (!ParseGeneratorRanges(FixedRanges(ranges_yaml, {{out->key, v}}), "value", &ranges, &why)) {
      const std::size_t at = why.find("': ");
      char value[64];
      std::snprintf(value, sizeof value, "%.10g", v);
      return r->Fail(values[i], key,
                     std::string("value ") + value + " of " + out->key +
                         " is outside the generator's limits: " +
                         (at == std::string::npos ? why : why.substr(at + 3)));
    }
    out->values.push_back(v);
  }
  return true;
}

bool ReadParameters(internal::Reader* r, const YAML::Node& node, SweepSpec* out) {
  if (!node.IsSequence() || node.size() < 1 || node.size() > 2) {
    return r->Fail(node, "parameters",
                   "must be a list of one or two {key, values} entries (got " +
                       internal::Describe(node) + ")");
  }
  std::size_t cells = 1;
  for (std::size_t i = 0; i < node.size(); ++i) {
    const std::string path = "parameters[" + std::to_string(i) + "]";
    SweepParameter p;
    if (!ReadParameter(r, node[i], path, out->ranges_yaml, &p)) return false;
    if (!out->parameters.empty() && out->parameters[0].key == p.key) {
      return r->Fail(node[i]["key"], path + ".key", "sweeps " + p.key + " twice");
    }
    // A base override would replace every room's drawn value.
    const std::pair<const char*, const std::string*> overridden[] = {
        {"scanner_step_deg", &out->scanner_yaml}, {"camera_netd_k", &out->camera_yaml}};
    for (const auto& [key, yaml] : overridden) {
      const char* field = std::string(key) == "scanner_step_deg" ? "step_deg" : "netd_k";
      if (p.key == key && !yaml->empty() && YAML::Load(*yaml)[field]) {
        return r->Fail(node[i]["key"], path + ".key",
                       "sweeps " + p.key + ", but base." +
                           (field[0] == 's' ? "scanner." : "camera.") + field +
                           " fixes it for every room; remove that override");
      }
    }
    cells *= p.values.size();
    if (cells > kMaxSweepCells) {
      return r->Fail(node[i]["values"], path + ".values",
                     "the sweep has " + std::to_string(cells) + " cells or more; at most " +
                         std::to_string(kMaxSweepCells) + " are allowed");
    }
    out->parameters.push_back(std::move(p));
  }
  return true;
}

bool ReadVariants(internal::Reader* r, const YAML::Node& node, SweepSpec* out) {
  const std::vector<std::string> allowed = {"paper", "paper-literal", "robust"};
  if (!node.IsSequence() || node.size() == 0) {
    return r->Fail(node, "variants",
                   "must be a non-empty list of paper, paper-literal, robust (got " +
                       internal::Describe(node) + ")");
  }
  for (std::size_t i = 0; i < node.size(); ++i) {
    int index = 0;
    const std::string key = "variants[" + std::to_string(i) + "]";
    if (!r->Choice(node[i], key, allowed, &index)) return false;
    const std::string& v = allowed[static_cast<std::size_t>(index)];
    for (const std::string& seen : out->variants)
      if (seen == v) return r->Fail(node[i], key, "variant " + v + " is listed twice");
    out->variants.push_back(v);
  }
  return true;
}

bool ReadRole(internal::Reader* r, const YAML::Node& node, SweepSpec* out) {
  std::string role;
  if (!r->String(node, "role", &role)) return false;
  if (role == "dev" || role == "train") {
    return r->Fail(node, "role",
                   "must be test, shifted or other (got '" + role +
                       "'): a sweep only reports, and its rooms must not be drawn from the seeds "
                       "choices are made or models fitted on; use test's role with a fresh seed");
  }
  if (!ParseSuiteRole(role, &out->role)) {
    return r->Fail(node, "role", "must be test, shifted or other (got '" + role + "')");
  }
  return true;
}

bool ReadSweepRoot(internal::Reader* r, const YAML::Node& root, SweepSpec* out) {
  if (!r->Keys(
          root, "",
          {"schema", "name", "role", "base", "parameters", "rooms_per_cell", "seed", "variants"}))
    return false;
  for (const char* key : {"schema", "name", "role", "parameters", "rooms_per_cell", "seed"})
    if (!r->Require(root, "", key)) return false;
  std::string schema;
  if (!r->String(root["schema"], "schema", &schema)) return false;
  if (schema != "thermo-sweep/1")
    return r->Fail(root["schema"], "schema", "must be 'thermo-sweep/1' (got '" + schema + "')");
  if (!r->String(root["name"], "name", &out->name)) return false;
  sim::RoomSpec named = ProbeRoom();
  named.name = out->name;
  std::string why;
  if (!internal::ValidateRoomAt(named, r->marks(), &why)) return r->FailAt("name", why);
  if (out->name.size() > 40) return r->Fail(root["name"], "name", "must be at most 40 chars");
  if (!ReadRole(r, root["role"], out) || !ReadBase(r, root["base"], out)) return false;
  if (!ReadParameters(r, root["parameters"], out)) return false;
  if (!r->Int(root["rooms_per_cell"], "rooms_per_cell", &out->rooms_per_cell)) return false;
  if (out->rooms_per_cell < 1 || out->rooms_per_cell > 1000) {
    return r->Fail(root["rooms_per_cell"], "rooms_per_cell",
                   "must be in [1, 1000] (got " + std::to_string(out->rooms_per_cell) + ")");
  }
  if (!r->Unsigned(root["seed"], "seed", &out->seed)) return false;
  if (root["variants"]) return ReadVariants(r, root["variants"], out);
  out->variants = {"robust"};
  return true;
}

}  // namespace

bool LoadSweep(const std::filesystem::path& file, SweepSpec* sweep, std::string* error) {
  YAML::Node root;
  if (!internal::LoadYamlFile(file, "sweep", "thermo-sweep/1", &root, error)) return false;
  const std::string filename = file.string();
  internal::MarkTable marks;
  marks.filename = filename;
  internal::Reader r(&marks);
  SweepSpec out;
  out.file = file;
  try {
    if (!ReadSweepRoot(&r, root, &out)) {
      *error = r.error();
      return false;
    }
  } catch (const std::exception& e) {
    *error = filename + ": cannot read the sweep: " + e.what();
    return false;
  }
  *sweep = std::move(out);
  return true;
}

std::vector<SweepCell> SweepCells(const SweepSpec& sweep) {
  std::vector<SweepCell> cells;
  const std::size_t second = sweep.parameters.size() > 1 ? sweep.parameters[1].values.size() : 1;
  const std::size_t count = sweep.parameters.empty() ? 0 : sweep.parameters[0].values.size();
  for (std::size_t i = 0; i < count * second; ++i) {
    SweepCell cell;
    cell.index = static_cast<int>(i);
    char name[96];
    std::snprintf(name, sizeof name, "%s_c%02zu", sweep.name.c_str(), i);
    cell.name = name;
    cell.values.push_back(sweep.parameters[0].values[i / second]);
    if (sweep.parameters.size() > 1) cell.values.push_back(sweep.parameters[1].values[i % second]);
    cell.seed = MixSeed(sweep.seed, i);
    cells.push_back(std::move(cell));
  }
  return cells;
}

std::string CellSuiteYaml(const SweepSpec& sweep, const SweepCell& cell) {
  std::vector<std::pair<std::string, double>> fixed;
  std::string what;
  for (std::size_t k = 0; k < sweep.parameters.size(); ++k) {
    fixed.emplace_back(sweep.parameters[k].key, cell.values[k]);
    what += (k ? ", " : "") + sweep.parameters[k].key + " = " + SweepNumber(cell.values[k]);
  }
  std::string text = "# Cell " + std::to_string(cell.index) + " of sweep " + sweep.name + " (" +
                     sweep.file.filename().string() + "): " + what +
                     ". Written by `thermo sweep`; `thermo suite` runs it alone.\n";
  text += "schema: thermo-suite/1\nname: " + cell.name + "\nrole: " + ToString(sweep.role) + "\n";
  text += "generate:\n  count: " + std::to_string(sweep.rooms_per_cell) +
          "\n  seed: " + std::to_string(cell.seed) +
          "\n  ranges: " + FixedRanges(sweep.ranges_yaml, fixed) + "\n";
  if (!sweep.scanner_yaml.empty()) text += "scanner: " + sweep.scanner_yaml + "\n";
  if (!sweep.camera_yaml.empty()) text += "camera: " + sweep.camera_yaml + "\n";
  return text;
}

std::string SweepNumber(double value) {
  // Exponents only outside [1e-4, 1e15), where %g needs them.
  const double magnitude = std::fabs(value);
  const bool plain = value == 0.0 || (magnitude >= 1e-4 && magnitude < 1e15);
  char text[40];
  for (int digits = 1; digits <= 17; ++digits) {
    std::snprintf(text, sizeof text, "%.*g", digits, value);
    const bool exponent = std::string(text).find('e') != std::string::npos;
    if (std::strtod(text, nullptr) == value && !(plain && exponent)) break;
  }
  return text;
}

std::string ParameterUnit(const std::string& key) {
  if (key == "glazing_u") return "W/(m^2 K)";
  if (key == "leak_severity" || key == "opening") return "0..1";
  const auto ends = [&](const char* suffix) {
    const std::string s = suffix;
    return key.size() > s.size() && key.compare(key.size() - s.size(), s.size(), s) == 0;
  };
  if (ends("_k")) return "K";
  if (ends("_m")) return "m";
  if (ends("_deg")) return "deg";
  if (ends("_c")) return "C";
  if (key.rfind("size_", 0) == 0 || key == "window_width" || key == "window_height" ||
      key == "sill" || key == "clutter_size" || key == "clutter_height" ||
      key == "wall_thickness" || key == "facade_distance" || key == "french_door_height")
    return "m";
  return "";
}

}  // namespace thermo::scenarios
