// Scenario files (thermo-scenario/1, docs/scenario-schema.md): the parser into
// sim::RoomSpec, the range and geometry validation shared with rooms built in
// code, and the writer whose output reads back to the same spec. Defaults and
// ranges are listed in scenarios/README.md; keep the two in step.
#include "thermo/scenarios/scenario.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

#include "scenario_internal.h"
#include "thermo/sim/thermal_camera.h"

namespace thermo::scenarios {

using internal::FormatDouble;
using internal::MarkTable;
using internal::Reader;

namespace {

const std::vector<std::string> kWallNames = {"south", "east", "north", "west"};
const std::vector<std::string> kStateNames = {"closed", "open", "tilted", "damaged"};
const std::vector<std::string> kEdgeNames = {"top", "bottom", "left", "right"};
// Index = sim::ThermalFamily.
const std::vector<std::string> kFamilyNames = {"fingers", "flow"};

// Range limits of the schema (README.md's reference table).
constexpr double kMinRoomXY = 1.5, kMaxRoomXY = 100.0;
constexpr double kMinRoomZ = 1.8, kMaxRoomZ = 20.0;
constexpr double kMinWindowSide = 0.2;
constexpr double kStationWallClearance = 0.3;
constexpr double kStationFloorClearance = 0.3;
constexpr double kStationCeilingClearance = 0.2;
constexpr double kStationObjectClearance = 0.05;
constexpr double kGeometryTolerance = 1e-9;
constexpr int kMaxWindows = 64, kMaxObjects = 256, kMaxStations = 16;
constexpr double kPi = 3.14159265358979323846;

// ---------------------------------------------------------------- parsing

bool ReadLeak(Reader* r, const YAML::Node& node, const std::string& path, sim::WindowSpec* w) {
  if (!r->Keys(node, path, {"severity", "edges"})) return false;
  if (node["severity"] && !r->Number(node["severity"], path + ".severity", &w->leak_severity))
    return false;
  if (node["edges"]) {
    const YAML::Node edges = node["edges"];
    const std::string key = path + ".edges";
    r->Record(edges, key);
    if (!edges.IsSequence() || edges.size() == 0) {
      return r->Fail(edges, key,
                     "must be a list of one or more of top, bottom, left, right (got " +
                         internal::Describe(edges) + ")");
    }
    w->leak_edges.clear();
    for (std::size_t i = 0; i < edges.size(); ++i) {
      int index = 0;
      if (!r->Choice(edges[i], key + "[" + std::to_string(i) + "]", kEdgeNames, &index))
        return false;
      w->leak_edges.push_back(static_cast<sim::LeakEdge>(index));
    }
  }
  return true;
}

bool ReadWindow(Reader* r, const YAML::Node& node, const std::string& path, int index,
                sim::WindowSpec* w) {
  if (!r->Keys(node, path,
               {"id", "wall", "offset", "sill", "size", "state", "glazing_u", "opening", "leak"}))
    return false;
  w->id = "w" + std::to_string(index + 1);
  if (node["id"] && !r->String(node["id"], path + ".id", &w->id)) return false;
  if (!r->Require(node, path, "wall") || !r->Require(node, path, "size")) return false;
  int choice = 0;
  if (!r->Choice(node["wall"], path + ".wall", kWallNames, &choice)) return false;
  w->wall = static_cast<sim::WallSide>(choice);
  if (node["offset"] && !r->Number(node["offset"], path + ".offset", &w->offset)) return false;
  if (node["sill"] && !r->Number(node["sill"], path + ".sill", &w->sill)) return false;
  double size[2];
  if (!r->Numbers(node["size"], path + ".size", 2, "2 positive numbers [width, height] in m", size))
    return false;
  w->width = size[0];
  w->height = size[1];
  if (node["state"]) {
    if (!r->Choice(node["state"], path + ".state", kStateNames, &choice)) return false;
    w->state = static_cast<sim::WindowState>(choice);
  }
  if (node["glazing_u"] && !r->Number(node["glazing_u"], path + ".glazing_u", &w->glazing_u))
    return false;
  const bool swings = w->state == sim::WindowState::kOpen || w->state == sim::WindowState::kTilted;
  if (node["opening"]) {
    if (!swings) {
      return r->Fail(node["opening"], path + ".opening",
                     std::string("only open or tilted windows have an opening (state is ") +
                         sim::ToString(w->state) + ")");
    }
    if (!r->Number(node["opening"], path + ".opening", &w->opening)) return false;
  }
  if (w->state == sim::WindowState::kDamaged) {
    // Default leak of a damaged window without a `leak` mapping.
    w->leak_severity = 0.5;
    w->leak_edges = {sim::LeakEdge::kTop, sim::LeakEdge::kBottom, sim::LeakEdge::kLeft,
                     sim::LeakEdge::kRight};
  }
  if (node["leak"]) {
    if (w->state != sim::WindowState::kDamaged) {
      return r->Fail(node["leak"], path + ".leak",
                     std::string("only damaged windows have a leak (state is ") +
                         sim::ToString(w->state) + ")");
    }
    if (!ReadLeak(r, node["leak"], path + ".leak", w)) return false;
  }
  return true;
}

bool ReadObject(Reader* r, const YAML::Node& node, const std::string& path, double indoor_c,
                sim::ObjectSpec* o) {
  r->Record(node, path);
  if (!node.IsMap()) {
    return r->Fail(
        node, path,
        "must be a mapping with kind: box or kind: heater (got " + internal::Describe(node) + ")");
  }
  // Typos first (against every object key), then the kind-specific key sets.
  if (!r->Keys(node, path,
               {"kind", "center", "size", "yaw_deg", "temp_c", "wall", "offset", "sill"}) ||
      !r->Require(node, path, "kind"))
    return false;
  int kind = 0;
  if (!r->Choice(node["kind"], path + ".kind", {"box", "heater"}, &kind)) return false;
  o->kind = kind == 0 ? sim::ObjectKind::kBox : sim::ObjectKind::kHeater;
  if (o->kind == sim::ObjectKind::kBox) {
    if (!r->Keys(node, path, {"kind", "center", "size", "yaw_deg", "temp_c"})) return false;
    if (!r->Require(node, path, "center") || !r->Require(node, path, "size")) return false;
    double v[3];
    if (!r->Numbers(node["center"], path + ".center", 3, "3 numbers [x, y, z] in m (room frame)",
                    v))
      return false;
    o->center = Eigen::Vector3d(v[0], v[1], v[2]);
    if (!r->Numbers(node["size"], path + ".size", 3, "3 positive numbers [x, y, z] in m", v))
      return false;
    o->size = Eigen::Vector3d(v[0], v[1], v[2]);
    if (node["yaw_deg"] && !r->Number(node["yaw_deg"], path + ".yaw_deg", &o->yaw_deg))
      return false;
    o->temp_c = indoor_c;
  } else {
    if (!r->Keys(node, path, {"kind", "wall", "offset", "sill", "size", "temp_c"})) return false;
    if (!r->Require(node, path, "wall") || !r->Require(node, path, "size")) return false;
    int wall = 0;
    if (!r->Choice(node["wall"], path + ".wall", kWallNames, &wall)) return false;
    o->wall = static_cast<sim::WallSide>(wall);
    if (node["offset"] && !r->Number(node["offset"], path + ".offset", &o->offset)) return false;
    if (node["sill"] && !r->Number(node["sill"], path + ".sill", &o->sill)) return false;
    double v[2];
    if (!r->Numbers(node["size"], path + ".size", 2, "2 positive numbers [width, height] in m", v))
      return false;
    o->width = v[0];
    o->height = v[1];
    o->temp_c = 50.0;
  }
  if (node["temp_c"] && !r->Number(node["temp_c"], path + ".temp_c", &o->temp_c)) return false;
  return true;
}

bool ReadStation(Reader* r, const YAML::Node& node, const std::string& path, sim::StationSpec* s) {
  if (!r->Keys(node, path, {"position", "yaw_deg"})) return false;
  if (!r->Require(node, path, "position")) return false;
  double v[3];
  if (!r->Numbers(node["position"], path + ".position", 3, "3 numbers [x, y, z] in m (room frame)",
                  v))
    return false;
  s->position = Eigen::Vector3d(v[0], v[1], v[2]);
  if (node["yaw_deg"] && !r->Number(node["yaw_deg"], path + ".yaw_deg", &s->yaw_deg)) return false;
  return true;
}

// A list under `key`; an empty value reads as an empty list.
bool ListNode(Reader* r, const YAML::Node& node, const std::string& key, const std::string& what,
              bool* empty) {
  r->Record(node, key);
  *empty = node.IsNull();
  if (*empty) return true;
  if (!node.IsSequence()) {
    return r->Fail(node, key,
                   "must be a list of " + what + " (got " + internal::Describe(node) + ")");
  }
  return true;
}

const std::vector<std::string> kUnitNames = {"m", "cm", "mm"};
constexpr double kUnitMetres[] = {1.0, 0.01, 0.001};

// A list of {station, image} frames under faults.<key>.
bool ReadFrames(Reader* r, const YAML::Node& node, const std::string& key,
                std::vector<sim::FrameRef>* frames) {
  r->Record(node, key);
  if (!node.IsSequence()) {
    return r->Fail(
        node, key,
        "must be a list of {station: s, image: k} (got " + internal::Describe(node) + ")");
  }
  frames->clear();
  for (std::size_t i = 0; i < node.size(); ++i) {
    const std::string path = key + "[" + std::to_string(i) + "]";
    const YAML::Node frame = node[i];
    if (!r->Keys(frame, path, {"station", "image"})) return false;
    if (!r->Require(frame, path, "station") || !r->Require(frame, path, "image")) return false;
    sim::FrameRef ref;
    if (!r->Int(frame["station"], path + ".station", &ref.station) ||
        !r->Int(frame["image"], path + ".image", &ref.image))
      return false;
    frames->push_back(ref);
  }
  return true;
}

bool ReadFaults(Reader* r, const YAML::Node& node, sim::FaultSpec* faults) {
  if (!r->Keys(node, "faults",
               {"dead_frames", "constant_frames", "saturated_frames", "outlier_burst",
                "head_angle_time_shift_s", "units"}))
    return false;
  if (node["dead_frames"] &&
      !ReadFrames(r, node["dead_frames"], "faults.dead_frames", &faults->dead_frames))
    return false;
  if (node["constant_frames"] &&
      !ReadFrames(r, node["constant_frames"], "faults.constant_frames", &faults->constant_frames))
    return false;
  if (node["saturated_frames"] && !ReadFrames(r, node["saturated_frames"],
                                              "faults.saturated_frames", &faults->saturated_frames))
    return false;
  if (node["outlier_burst"]) {
    const YAML::Node burst = node["outlier_burst"];
    if (!r->Keys(burst, "faults.outlier_burst", {"fraction", "scale"})) return false;
    if (!r->Require(burst, "faults.outlier_burst", "fraction") ||
        !r->Require(burst, "faults.outlier_burst", "scale"))
      return false;
    if (!r->Number(burst["fraction"], "faults.outlier_burst.fraction", &faults->outlier_fraction) ||
        !r->Number(burst["scale"], "faults.outlier_burst.scale", &faults->outlier_scale))
      return false;
  }
  if (node["head_angle_time_shift_s"] &&
      !r->Number(node["head_angle_time_shift_s"], "faults.head_angle_time_shift_s",
                 &faults->head_angle_time_shift_s))
    return false;
  if (node["units"]) {
    int unit = 0;
    if (!r->Choice(node["units"], "faults.units", kUnitNames, &unit)) return false;
    faults->length_unit_m = kUnitMetres[unit];
  }
  return true;
}

// The top-level keys (required ones present), schema, name and seed.
bool ParseHeader(Reader* r, const YAML::Node& root, sim::RoomSpec* spec) {
  if (!r->Keys(root, "",
               {"schema", "name", "seed", "room", "climate", "thermal", "windows", "objects",
                "outside", "stations", "scanner", "camera", "pose_noise", "faults"}))
    return false;
  for (const char* key : {"schema", "name", "room", "climate", "stations"}) {
    if (!r->Require(root, "", key)) return false;
  }
  std::string schema;
  if (!r->String(root["schema"], "schema", &schema)) return false;
  if (schema != "thermo-scenario/1") {
    return r->Fail(root["schema"], "schema", "must be 'thermo-scenario/1' (got '" + schema + "')");
  }
  if (!r->String(root["name"], "name", &spec->name)) return false;
  if (root["seed"] && !r->Unsigned(root["seed"], "seed", &spec->seed)) return false;
  return true;
}

// `room:` (size, yaw, wall thickness) and `climate:` with the optional
// `thermal:` model family.
bool ParseRoomAndClimate(Reader* r, const YAML::Node& root, sim::RoomSpec* spec) {
  const YAML::Node room = root["room"];
  if (!r->Keys(room, "room", {"size", "yaw_deg", "wall_thickness"})) return false;
  if (!r->Require(room, "room", "size")) return false;
  double v[3];
  if (!r->Numbers(room["size"], "room.size", 3, "3 positive numbers [x, y, z] in m", v))
    return false;
  spec->size = Eigen::Vector3d(v[0], v[1], v[2]);
  if (room["yaw_deg"] && !r->Number(room["yaw_deg"], "room.yaw_deg", &spec->yaw_deg)) return false;
  if (room["wall_thickness"] &&
      !r->Number(room["wall_thickness"], "room.wall_thickness", &spec->wall_thickness))
    return false;

  const YAML::Node climate = root["climate"];
  if (!r->Keys(climate, "climate", {"indoor_c", "outdoor_c", "wall_u"})) return false;
  if (!r->Require(climate, "climate", "indoor_c") || !r->Require(climate, "climate", "outdoor_c"))
    return false;
  if (!r->Number(climate["indoor_c"], "climate.indoor_c", &spec->indoor_c)) return false;
  if (!r->Number(climate["outdoor_c"], "climate.outdoor_c", &spec->outdoor_c)) return false;
  if (climate["wall_u"] && !r->Number(climate["wall_u"], "climate.wall_u", &spec->wall_u))
    return false;
  if (root["thermal"]) {
    const YAML::Node thermal = root["thermal"];
    if (!r->Keys(thermal, "thermal", {"model_family"})) return false;
    int family = 0;
    if (thermal["model_family"] &&
        !r->Choice(thermal["model_family"], "thermal.model_family", kFamilyNames, &family))
      return false;
    spec->thermal_family = static_cast<sim::ThermalFamily>(family);
  }
  return true;
}

// `windows:` and `objects:` (each optional, at most kMaxWindows and
// kMaxObjects); the spec's lists are replaced.
bool ParseWindowsAndObjects(Reader* r, const YAML::Node& root, sim::RoomSpec* spec) {
  bool empty = false;
  spec->windows.clear();
  if (root["windows"]) {
    const YAML::Node windows = root["windows"];
    if (!ListNode(r, windows, "windows", "window mappings", &empty)) return false;
    if (!empty && windows.size() > static_cast<std::size_t>(kMaxWindows)) {
      return r->Fail(windows, "windows", "at most " + std::to_string(kMaxWindows) + " windows");
    }
    for (std::size_t i = 0; !empty && i < windows.size(); ++i) {
      sim::WindowSpec window;
      if (!ReadWindow(r, windows[i], "windows[" + std::to_string(i) + "]", static_cast<int>(i),
                      &window))
        return false;
      spec->windows.push_back(window);
    }
  }
  spec->objects.clear();
  if (root["objects"]) {
    const YAML::Node objects = root["objects"];
    if (!ListNode(r, objects, "objects", "object mappings", &empty)) return false;
    if (!empty && objects.size() > static_cast<std::size_t>(kMaxObjects)) {
      return r->Fail(objects, "objects", "at most " + std::to_string(kMaxObjects) + " objects");
    }
    for (std::size_t i = 0; !empty && i < objects.size(); ++i) {
      sim::ObjectSpec object;
      if (!ReadObject(r, objects[i], "objects[" + std::to_string(i) + "]", spec->indoor_c, &object))
        return false;
      spec->objects.push_back(object);
    }
  }
  return true;
}

// `outside:` (optional) and `stations:` (1 to kMaxStations; replaces the
// spec's list).
bool ParseOutsideAndStations(Reader* r, const YAML::Node& root, sim::RoomSpec* spec) {
  if (root["outside"]) {
    const YAML::Node outside = root["outside"];
    if (!r->Keys(outside, "outside", {"facade_distance", "ground"})) return false;
    if (outside["facade_distance"] &&
        !r->Number(outside["facade_distance"], "outside.facade_distance", &spec->facade_distance))
      return false;
    if (outside["ground"] && !r->Bool(outside["ground"], "outside.ground", &spec->ground))
      return false;
  }
  const YAML::Node stations = root["stations"];
  r->Record(stations, "stations");
  if (!stations.IsSequence() || stations.size() == 0) {
    return r->Fail(stations, "stations",
                   "must be a list of at least one {position: [x, y, z], yaw_deg: a} (got " +
                       internal::Describe(stations) + ")");
  }
  if (stations.size() > static_cast<std::size_t>(kMaxStations)) {
    return r->Fail(stations, "stations", "at most " + std::to_string(kMaxStations) + " stations");
  }
  spec->stations.clear();
  for (std::size_t i = 0; i < stations.size(); ++i) {
    sim::StationSpec station;
    if (!ReadStation(r, stations[i], "stations[" + std::to_string(i) + "]", &station)) return false;
    spec->stations.push_back(station);
  }
  return true;
}

// The optional `scanner:`, `camera:`, `pose_noise:` and `faults:` (the spec's
// faults are reset first).
bool ParseSensorsAndFaults(Reader* r, const YAML::Node& root, sim::RoomSpec* spec) {
  if (root["scanner"] && !internal::ReadScanner(r, root["scanner"], "scanner", &spec->scanner))
    return false;
  if (root["camera"] && !internal::ReadCamera(r, root["camera"], "camera", &spec->camera))
    return false;
  if (root["pose_noise"]) {
    const YAML::Node noise = root["pose_noise"];
    if (!r->Keys(noise, "pose_noise", {"translation_m", "rotation_deg"})) return false;
    if (noise["translation_m"] && !r->Number(noise["translation_m"], "pose_noise.translation_m",
                                             &spec->pose_noise_translation_m))
      return false;
    if (noise["rotation_deg"] && !r->Number(noise["rotation_deg"], "pose_noise.rotation_deg",
                                            &spec->pose_noise_rotation_deg))
      return false;
  }
  spec->faults = sim::FaultSpec();
  if (root["faults"] && !ReadFaults(r, root["faults"], &spec->faults)) return false;
  return true;
}

bool ParseRoot(Reader* r, const YAML::Node& root, sim::RoomSpec* spec) {
  return ParseHeader(r, root, spec) && ParseRoomAndClimate(r, root, spec) &&
         ParseWindowsAndObjects(r, root, spec) && ParseOutsideAndStations(r, root, spec) &&
         ParseSensorsAndFaults(r, root, spec);
}

// ---------------------------------------------------------------- validation

// Words that YAML reads as null, so a name or id spelled so would not read back.
bool IsYamlNull(const std::string& word) {
  return word == "null" || word == "Null" || word == "NULL";
}

class Checker {
 public:
  Checker(const sim::RoomSpec& spec, const MarkTable* marks, std::string* error)
      : spec_(spec), marks_(marks), error_(error) {}

  bool Fail(const std::string& key, const std::string& message) {
    const std::string prefix = marks_ ? marks_->Prefix(key) : "room '" + spec_.name + "': ";
    *error_ = prefix + "key '" + key + "': " + message;
    return false;
  }
  // value in [lo, hi] (or (lo, hi] when lo_open).
  bool Range(const std::string& key, double value, double lo, double hi, bool lo_open = false) {
    const bool ok = std::isfinite(value) && (lo_open ? value > lo : value >= lo) && value <= hi;
    if (ok) return true;
    return Fail(key, "must be a number in " + std::string(lo_open ? "(" : "[") + FormatDouble(lo) +
                         ", " + FormatDouble(hi) + "] (got " + FormatDouble(value) + ")");
  }

  bool Run() {
    const sim::RoomSpec& s = spec_;
    if (s.name.empty() || s.name.size() > 64 ||
        !std::all_of(s.name.begin(), s.name.end(),
                     [](char c) {
                       return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' ||
                              c == '-';
                     }) ||
        IsYamlNull(s.name)) {
      return Fail("name", "must be 1 to 64 characters of a-z, 0-9, _ and - (got '" + s.name + "')");
    }
    for (int k = 0; k < 3; ++k) {
      const double lo = k < 2 ? kMinRoomXY : kMinRoomZ, hi = k < 2 ? kMaxRoomXY : kMaxRoomZ;
      if (!std::isfinite(s.size[k]) || s.size[k] < lo || s.size[k] > hi) {
        return Fail("room.size",
                    "must be 3 positive numbers [x, y, z] with x, y in [1.5, 100] m and z in "
                    "[1.8, 20] m (got [" +
                        FormatDouble(s.size.x()) + ", " + FormatDouble(s.size.y()) + ", " +
                        FormatDouble(s.size.z()) + "])");
      }
    }
    if (!Range("room.yaw_deg", s.yaw_deg, -360, 360)) return false;
    if (!Range("room.wall_thickness", s.wall_thickness, 0.05, 1.0)) return false;
    if (!Range("climate.indoor_c", s.indoor_c, -30, 50)) return false;
    if (!Range("climate.outdoor_c", s.outdoor_c, -40, 50)) return false;
    if (!Range("climate.wall_u", s.wall_u, 0, 6, true)) return false;
    if (s.windows.size() > static_cast<std::size_t>(kMaxWindows))
      return Fail("windows", "at most " + std::to_string(kMaxWindows) + " windows");
    if (s.objects.size() > static_cast<std::size_t>(kMaxObjects))
      return Fail("objects", "at most " + std::to_string(kMaxObjects) + " objects");
    std::set<std::string> ids;
    for (std::size_t i = 0; i < s.windows.size(); ++i) {
      if (!Window(i, &ids)) return false;
    }
    for (std::size_t i = 0; i < s.objects.size(); ++i) {
      if (!Object(i)) return false;
    }
    if (!Overlaps()) return false;
    if (s.facade_distance != 0.0 && !Range("outside.facade_distance", s.facade_distance, 1, 1000))
      return false;
    if (s.stations.empty()) return Fail("stations", "needs at least one station");
    if (s.stations.size() > static_cast<std::size_t>(kMaxStations))
      return Fail("stations", "at most " + std::to_string(kMaxStations) + " stations");
    for (std::size_t i = 0; i < s.stations.size(); ++i) {
      if (!Station(i)) return false;
    }
    return Scanner() && Camera() &&
           Range("pose_noise.translation_m", s.pose_noise_translation_m, 0, 1) &&
           Range("pose_noise.rotation_deg", s.pose_noise_rotation_deg, 0, 30) && Faults();
  }

 private:
  bool Frames(const std::string& key, const std::vector<sim::FrameRef>& frames) {
    for (std::size_t i = 0; i < frames.size(); ++i) {
      const std::string path = key + "[" + std::to_string(i) + "]";
      const int stations = static_cast<int>(spec_.stations.size());
      if (frames[i].station < 0 || frames[i].station >= stations) {
        return Fail(path + ".station", "must be a station index in [0, " +
                                           std::to_string(stations - 1) + "] (got " +
                                           std::to_string(frames[i].station) + ")");
      }
      const int images = spec_.camera.images_per_turn;
      if (frames[i].image < 0 || frames[i].image >= images) {
        return Fail(path + ".image", "must be an image index in [0, " + std::to_string(images - 1) +
                                         "] (camera.images_per_turn is " + std::to_string(images) +
                                         "; got " + std::to_string(frames[i].image) + ")");
      }
    }
    return true;
  }

  bool Faults() {
    const sim::FaultSpec& f = spec_.faults;
    if (!Frames("faults.dead_frames", f.dead_frames) ||
        !Frames("faults.constant_frames", f.constant_frames) ||
        !Frames("faults.saturated_frames", f.saturated_frames))
      return false;
    if (!Range("faults.outlier_burst.fraction", f.outlier_fraction, 0, 0.5) ||
        !Range("faults.outlier_burst.scale", f.outlier_scale, 1, 1000) ||
        !Range("faults.head_angle_time_shift_s", f.head_angle_time_shift_s, -10, 10))
      return false;
    if (f.length_unit_m != 1.0 && f.length_unit_m != 0.01 && f.length_unit_m != 0.001)
      return Fail("faults.units", "must be m, cm or mm");
    return true;
  }

  bool Window(std::size_t i, std::set<std::string>* ids) {
    const sim::WindowSpec& w = spec_.windows[i];
    const std::string path = "windows[" + std::to_string(i) + "]";
    if (w.id.empty() || w.id.size() > 32 || !std::all_of(w.id.begin(), w.id.end(), [](char c) {
          return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
        })) {
      return Fail(path + ".id",
                  "must be 1 to 32 characters of letters, digits, _ and - (got '" + w.id + "')");
    }
    if (IsYamlNull(w.id)) {
      return Fail(path + ".id",
                  "'" + w.id + "' reads as an empty value in YAML; choose another id");
    }
    if (!ids->insert(w.id).second) {
      return Fail(path + ".id", "window id '" + w.id + "' is used twice; ids must be unique");
    }
    const int wall = static_cast<int>(w.wall);
    if (wall < 0 || wall > 3) return Fail(path + ".wall", "must be south, east, north or west");
    const int state = static_cast<int>(w.state);
    if (state < 0 || state > 3)
      return Fail(path + ".state", "must be closed, open, tilted or damaged");
    if (!std::isfinite(w.width) || !std::isfinite(w.height) || w.width < kMinWindowSide ||
        w.height < kMinWindowSide) {
      return Fail(path + ".size", "must be 2 numbers [width, height], each at least 0.2 m (got [" +
                                      FormatDouble(w.width) + ", " + FormatDouble(w.height) + "])");
    }
    if (!Range(path + ".glazing_u", w.glazing_u, 0, 7, true)) return false;
    if (!Range(path + ".opening", w.opening, 0, 1)) return false;
    const bool swings = w.state == sim::WindowState::kOpen || w.state == sim::WindowState::kTilted;
    if (swings && !(w.opening > 0)) {
      return Fail(path + ".opening", "an open or tilted window needs an opening in (0, 1] (got " +
                                         FormatDouble(w.opening) + ")");
    }
    if (w.state == sim::WindowState::kDamaged) {
      if (!Range(path + ".leak.severity", w.leak_severity, 0, 1, true)) return false;
      if (w.leak_edges.empty())
        return Fail(path + ".leak.edges", "a damaged window needs at least one leaking edge");
      std::set<int> edges;
      for (sim::LeakEdge edge : w.leak_edges) {
        const int e = static_cast<int>(edge);
        if (e < 0 || e > 3) return Fail(path + ".leak.edges", "must be top, bottom, left or right");
        if (!edges.insert(e).second) {
          return Fail(path + ".leak.edges",
                      std::string("edge '") + sim::ToString(edge) + "' is listed twice");
        }
      }
    } else if (w.leak_severity != 0.0 || !w.leak_edges.empty()) {
      return Fail(path + ".leak", std::string("only damaged windows have a leak (state is ") +
                                      sim::ToString(w.state) + ")");
    }
    return Fits(path, w.wall, w.offset, w.sill, w.width, w.height);
  }

  // A rectangle on a wall lies inside it.
  bool Fits(const std::string& path, sim::WallSide side, double offset, double sill, double width,
            double height) {
    const double length = internal::WallLength(spec_, side);
    if (!std::isfinite(offset) || offset < 0) {
      return Fail(path + ".offset", "must be at least 0 m (got " + FormatDouble(offset) + ")");
    }
    if (offset + width > length + kGeometryTolerance) {
      return Fail(path + ".offset", "offset + width = " + FormatDouble(offset + width) +
                                        " m exceeds the " + sim::ToString(side) +
                                        " wall's length " + FormatDouble(length) + " m");
    }
    if (!std::isfinite(sill) || sill < 0) {
      return Fail(path + ".sill", "must be at least 0 m (got " + FormatDouble(sill) + ")");
    }
    if (sill + height > spec_.size.z() + kGeometryTolerance) {
      return Fail(path + ".sill", "sill + height = " + FormatDouble(sill + height) +
                                      " m exceeds the room height " + FormatDouble(spec_.size.z()) +
                                      " m");
    }
    return true;
  }

  bool Object(std::size_t i) {
    const sim::ObjectSpec& o = spec_.objects[i];
    const std::string path = "objects[" + std::to_string(i) + "]";
    if (!Range(path + ".temp_c", o.temp_c, -30, 150)) return false;
    if (o.kind == sim::ObjectKind::kHeater) {
      const int wall = static_cast<int>(o.wall);
      if (wall < 0 || wall > 3) return Fail(path + ".wall", "must be south, east, north or west");
      if (!std::isfinite(o.width) || !std::isfinite(o.height) || o.width < 0.1 || o.height < 0.1) {
        return Fail(path + ".size",
                    "must be 2 numbers [width, height], each at least 0.1 m (got [" +
                        FormatDouble(o.width) + ", " + FormatDouble(o.height) + "])");
      }
      return Fits(path, o.wall, o.offset, o.sill, o.width, o.height);
    }
    if (o.kind != sim::ObjectKind::kBox) return Fail(path + ".kind", "must be box or heater");
    for (int k = 0; k < 3; ++k) {
      if (!std::isfinite(o.size[k]) || o.size[k] < 0.01 || o.size[k] > kMaxRoomXY) {
        return Fail(path + ".size", "must be 3 numbers [x, y, z], each in [0.01, 100] m (got [" +
                                        FormatDouble(o.size.x()) + ", " + FormatDouble(o.size.y()) +
                                        ", " + FormatDouble(o.size.z()) + "])");
      }
      if (!std::isfinite(o.center[k])) return Fail(path + ".center", "must be finite numbers");
    }
    if (!Range(path + ".yaw_deg", o.yaw_deg, -360, 360)) return false;
    const double yaw = o.yaw_deg * kPi / 180.0;
    const double c = std::abs(std::cos(yaw)), s = std::abs(std::sin(yaw));
    const double half_x = 0.5 * (c * o.size.x() + s * o.size.y());
    const double half_y = 0.5 * (s * o.size.x() + c * o.size.y());
    const double tol = 1e-6;
    if (o.center.x() - half_x < -tol || o.center.x() + half_x > spec_.size.x() + tol ||
        o.center.y() - half_y < -tol || o.center.y() + half_y > spec_.size.y() + tol ||
        o.center.z() - 0.5 * o.size.z() < -tol ||
        o.center.z() + 0.5 * o.size.z() > spec_.size.z() + tol) {
      return Fail(path + ".center",
                  "the box (center [" + FormatDouble(o.center.x()) + ", " +
                      FormatDouble(o.center.y()) + ", " + FormatDouble(o.center.z()) + "], size [" +
                      FormatDouble(o.size.x()) + ", " + FormatDouble(o.size.y()) + ", " +
                      FormatDouble(o.size.z()) + "]) must lie inside the room [0, " +
                      FormatDouble(spec_.size.x()) + "] x [0, " + FormatDouble(spec_.size.y()) +
                      "] x [0, " + FormatDouble(spec_.size.z()) + "]");
    }
    return true;
  }

  // Windows and heaters on the same wall must not overlap.
  bool Overlaps() {
    struct Rect {
      std::string path, what;
      int wall;
      double u0, u1, z0, z1;
    };
    std::vector<Rect> rects;
    for (std::size_t i = 0; i < spec_.windows.size(); ++i) {
      const sim::WindowSpec& w = spec_.windows[i];
      rects.push_back({"windows[" + std::to_string(i) + "]", "window '" + w.id + "'",
                       static_cast<int>(w.wall), w.offset, w.offset + w.width, w.sill,
                       w.sill + w.height});
    }
    for (std::size_t i = 0; i < spec_.objects.size(); ++i) {
      const sim::ObjectSpec& o = spec_.objects[i];
      if (o.kind != sim::ObjectKind::kHeater) continue;
      rects.push_back({"objects[" + std::to_string(i) + "]",
                       "heater objects[" + std::to_string(i) + "]", static_cast<int>(o.wall),
                       o.offset, o.offset + o.width, o.sill, o.sill + o.height});
    }
    for (std::size_t a = 0; a < rects.size(); ++a) {
      for (std::size_t b = 0; b < a; ++b) {
        const Rect& p = rects[a];
        const Rect& q = rects[b];
        if (p.wall != q.wall) continue;
        const double du = std::min(p.u1, q.u1) - std::max(p.u0, q.u0);
        const double dz = std::min(p.z1, q.z1) - std::max(p.z0, q.z0);
        if (du > kGeometryTolerance && dz > kGeometryTolerance) {
          return Fail(p.path + ".offset", p.what + " overlaps " + q.what + " on the " +
                                              sim::ToString(static_cast<sim::WallSide>(p.wall)) +
                                              " wall; move it along the wall or change its sill");
        }
      }
    }
    return true;
  }

  bool Station(std::size_t i) {
    const sim::StationSpec& st = spec_.stations[i];
    const std::string path = "stations[" + std::to_string(i) + "]";
    const Eigen::Vector3d& p = st.position;
    if (!p.allFinite()) return Fail(path + ".position", "must be finite numbers");
    const double c = kStationWallClearance;
    if (p.x() < c || p.x() > spec_.size.x() - c || p.y() < c || p.y() > spec_.size.y() - c ||
        p.z() < kStationFloorClearance || p.z() > spec_.size.z() - kStationCeilingClearance) {
      return Fail(path + ".position",
                  "[" + FormatDouble(p.x()) + ", " + FormatDouble(p.y()) + ", " +
                      FormatDouble(p.z()) +
                      "] must be inside the room, at least 0.3 m from every wall (x in [0.3, " +
                      FormatDouble(spec_.size.x() - c) + "], y in [0.3, " +
                      FormatDouble(spec_.size.y() - c) + "]) with z in [0.3, " +
                      FormatDouble(spec_.size.z() - kStationCeilingClearance) + "]");
    }
    for (std::size_t k = 0; k < spec_.objects.size(); ++k) {
      const sim::ObjectSpec& o = spec_.objects[k];
      if (o.kind != sim::ObjectKind::kBox) continue;
      const double yaw = o.yaw_deg * kPi / 180.0;
      const Eigen::Vector3d d = p - o.center;
      const double lx = std::cos(yaw) * d.x() + std::sin(yaw) * d.y();
      const double ly = -std::sin(yaw) * d.x() + std::cos(yaw) * d.y();
      const double m = kStationObjectClearance;
      if (std::abs(lx) < 0.5 * o.size.x() + m && std::abs(ly) < 0.5 * o.size.y() + m &&
          std::abs(d.z()) < 0.5 * o.size.z() + m) {
        return Fail(path + ".position", "is inside (or within 5 cm of) box objects[" +
                                            std::to_string(k) + "]; move the station or the box");
      }
    }
    return Range(path + ".yaw_deg", st.yaw_deg, -360, 360);
  }

  bool Scanner() {
    const sim::ScannerSpec& sc = spec_.scanner;
    if (sc.model != "riegl-vz400") {
      return Fail("scanner.model", "must be riegl-vz400 (got '" + sc.model + "')");
    }
    return Range("scanner.step_deg", sc.step_deg, 0.01, 5) &&
           Range("scanner.elevation_min_deg", sc.elevation_min_deg, -90, 0) &&
           Range("scanner.elevation_max_deg", sc.elevation_max_deg, 0, 90, true) &&
           Range("scanner.range_noise_m", sc.range_noise_m, 0, 0.5) &&
           Range("scanner.range_bias_max_m", sc.range_bias_max_m, 0, 0.5) &&
           Range("scanner.min_range_m", sc.min_range_m, 0, 10) &&
           Range("scanner.max_range_m", sc.max_range_m, std::max(1.0, sc.min_range_m), 10000,
                 true) &&
           Range("scanner.beam_divergence_mrad", sc.beam_divergence_mrad, 0, 20);
  }

  bool Camera() {
    const sim::CameraSpec& cam = spec_.camera;
    if (cam.model != "optris-pi160") {
      return Fail("camera.model", "must be optris-pi160 (got '" + cam.model + "')");
    }
    const std::vector<std::string> lenses = sim::LensPresets();
    if (std::find(lenses.begin(), lenses.end(), cam.lens) == lenses.end()) {
      std::string names;
      for (const std::string& name : lenses) names += (names.empty() ? "" : ", ") + name;
      const std::string closest = internal::ClosestWord(cam.lens, lenses);
      return Fail("camera.lens", "must be one of the lenses " + names +
                                     " (horizontal x vertical field of view, degrees; got '" +
                                     cam.lens + "')" +
                                     (closest.empty() ? "" : "; did you mean '" + closest + "'?"));
    }
    if (cam.images_per_turn < 1 || cam.images_per_turn > 360) {
      return Fail("camera.images_per_turn", "must be a whole number in [1, 360] (got " +
                                                std::to_string(cam.images_per_turn) + ")");
    }
    return Range("camera.netd_k", cam.netd_k, 0, 5);
  }

  const sim::RoomSpec& spec_;
  const MarkTable* marks_;
  std::string* error_;
};

// ---------------------------------------------------------------- writing

std::string Vec(const double* v, int n) {
  std::string out = "[";
  for (int i = 0; i < n; ++i) out += (i ? ", " : "") + FormatDouble(v[i]);
  return out + "]";
}

}  // namespace

namespace internal {

double WallLength(const sim::RoomSpec& spec, sim::WallSide side) {
  return (side == sim::WallSide::kSouth || side == sim::WallSide::kNorth) ? spec.size.x()
                                                                          : spec.size.y();
}

bool ReadScanner(Reader* r, const YAML::Node& node, const std::string& path, sim::ScannerSpec* sc) {
  if (!r->Keys(node, path,
               {"model", "step_deg", "elevation_min_deg", "elevation_max_deg", "range_noise_m",
                "range_bias_max_m", "min_range_m", "max_range_m", "beam_divergence_mrad", "noise"}))
    return false;
  if (node["model"] && !r->String(node["model"], path + ".model", &sc->model)) return false;
  const std::pair<const char*, double*> numbers[] = {
      {"step_deg", &sc->step_deg},
      {"elevation_min_deg", &sc->elevation_min_deg},
      {"elevation_max_deg", &sc->elevation_max_deg},
      {"range_noise_m", &sc->range_noise_m},
      {"range_bias_max_m", &sc->range_bias_max_m},
      {"min_range_m", &sc->min_range_m},
      {"max_range_m", &sc->max_range_m},
      {"beam_divergence_mrad", &sc->beam_divergence_mrad}};
  for (const auto& [key, out] : numbers) {
    if (node[key] && !r->Number(node[key], path + "." + key, out)) return false;
  }
  if (node["noise"] && !r->Bool(node["noise"], path + ".noise", &sc->noise)) return false;
  return true;
}

bool ReadCamera(Reader* r, const YAML::Node& node, const std::string& path, sim::CameraSpec* cam) {
  if (!r->Keys(node, path, {"model", "lens", "images_per_turn", "netd_k", "noise"})) return false;
  if (node["model"] && !r->String(node["model"], path + ".model", &cam->model)) return false;
  if (node["lens"] && !r->String(node["lens"], path + ".lens", &cam->lens)) return false;
  if (node["images_per_turn"] &&
      !r->Int(node["images_per_turn"], path + ".images_per_turn", &cam->images_per_turn))
    return false;
  if (node["netd_k"] && !r->Number(node["netd_k"], path + ".netd_k", &cam->netd_k)) return false;
  if (node["noise"] && !r->Bool(node["noise"], path + ".noise", &cam->noise)) return false;
  return true;
}

bool ValidateRoomAt(const sim::RoomSpec& spec, const MarkTable* marks, std::string* error) {
  std::string local;
  Checker checker(spec, marks, error ? error : &local);
  return checker.Run();
}

}  // namespace internal

bool ParseScenario(const std::string& text, const std::string& filename, sim::RoomSpec* spec,
                   std::string* error) {
  std::string local_error;
  if (error == nullptr) error = &local_error;
  YAML::Node root;
  if (!internal::LoadYaml(text, filename, &root, error)) return false;
  if (!root.IsDefined() || root.IsNull()) {
    *error = filename + ":1:1: empty file; a scenario starts with 'schema: thermo-scenario/1'";
    return false;
  }
  MarkTable marks;
  marks.filename = filename;
  Reader reader(&marks);
  sim::RoomSpec parsed;
  try {
    if (!ParseRoot(&reader, root, &parsed)) {
      *error = reader.error();
      return false;
    }
  } catch (const std::exception& e) {
    *error = filename + ": cannot read the scenario: " + e.what();
    return false;
  }
  if (!internal::ValidateRoomAt(parsed, &marks, error)) return false;
  *spec = std::move(parsed);
  return true;
}

bool LoadScenario(const std::filesystem::path& file, sim::RoomSpec* spec, std::string* error) {
  std::string local_error, text;
  if (error == nullptr) error = &local_error;
  if (!internal::ReadYamlFile(file, "scenario", &text, error)) return false;
  return ParseScenario(text, file.string(), spec, error);
}

bool ValidateRoom(const sim::RoomSpec& spec, std::string* error) {
  return internal::ValidateRoomAt(spec, nullptr, error);
}

namespace {

// The `windows:` list (nothing without windows).
void WindowsYaml(std::ostringstream& out, const std::vector<sim::WindowSpec>& windows) {
  if (!windows.empty()) out << "windows:\n";
  for (const sim::WindowSpec& w : windows) {
    out << "  - id: " << w.id << "\n";
    out << "    wall: " << sim::ToString(w.wall) << "\n";
    out << "    offset: " << FormatDouble(w.offset) << "\n";
    out << "    sill: " << FormatDouble(w.sill) << "\n";
    const double size[2] = {w.width, w.height};
    out << "    size: " << Vec(size, 2) << "\n";
    out << "    state: " << sim::ToString(w.state) << "\n";
    out << "    glazing_u: " << FormatDouble(w.glazing_u) << "\n";
    if (w.state == sim::WindowState::kOpen || w.state == sim::WindowState::kTilted) {
      out << "    opening: " << FormatDouble(w.opening) << "\n";
    }
    if (w.state == sim::WindowState::kDamaged) {
      out << "    leak: {severity: " << FormatDouble(w.leak_severity) << ", edges: [";
      for (std::size_t e = 0; e < w.leak_edges.size(); ++e) {
        out << (e ? ", " : "") << sim::ToString(w.leak_edges[e]);
      }
      out << "]}\n";
    }
  }
}

// The `objects:` list, one flow map per box or heater (nothing without
// objects).
void ObjectsYaml(std::ostringstream& out, const std::vector<sim::ObjectSpec>& objects) {
  if (!objects.empty()) out << "objects:\n";
  for (const sim::ObjectSpec& o : objects) {
    if (o.kind == sim::ObjectKind::kBox) {
      out << "  - {kind: box, center: " << Vec(o.center.data(), 3)
          << ", size: " << Vec(o.size.data(), 3) << ", yaw_deg: " << FormatDouble(o.yaw_deg)
          << ", temp_c: " << FormatDouble(o.temp_c) << "}\n";
    } else {
      const double size[2] = {o.width, o.height};
      out << "  - {kind: heater, wall: " << sim::ToString(o.wall)
          << ", offset: " << FormatDouble(o.offset) << ", sill: " << FormatDouble(o.sill)
          << ", size: " << Vec(size, 2) << ", temp_c: " << FormatDouble(o.temp_c) << "}\n";
    }
  }
}

// The scanner's fields that differ from the model's defaults, "key: value".
std::vector<std::string> ScannerFields(const sim::ScannerSpec& sc) {
  const sim::ScannerSpec sd;
  std::vector<std::string> fields;
  if (sc.model != sd.model) fields.push_back("model: " + sc.model);
  const std::tuple<const char*, double, double> numbers[] = {
      {"step_deg", sc.step_deg, sd.step_deg},
      {"elevation_min_deg", sc.elevation_min_deg, sd.elevation_min_deg},
      {"elevation_max_deg", sc.elevation_max_deg, sd.elevation_max_deg},
      {"range_noise_m", sc.range_noise_m, sd.range_noise_m},
      {"range_bias_max_m", sc.range_bias_max_m, sd.range_bias_max_m},
      {"min_range_m", sc.min_range_m, sd.min_range_m},
      {"max_range_m", sc.max_range_m, sd.max_range_m},
      {"beam_divergence_mrad", sc.beam_divergence_mrad, sd.beam_divergence_mrad}};
  for (const auto& [key, value, fallback] : numbers) {
    if (value != fallback) fields.push_back(std::string(key) + ": " + FormatDouble(value));
  }
  if (sc.noise != sd.noise)
    fields.push_back(std::string("noise: ") + (sc.noise ? "true" : "false"));
  return fields;
}

// The camera's fields that differ from the model's defaults, "key: value".
std::vector<std::string> CameraFields(const sim::CameraSpec& cam) {
  const sim::CameraSpec cd;
  std::vector<std::string> fields;
  if (cam.model != cd.model) fields.push_back("model: " + cam.model);
  if (cam.lens != cd.lens) fields.push_back("lens: " + cam.lens);
  if (cam.images_per_turn != cd.images_per_turn)
    fields.push_back("images_per_turn: " + std::to_string(cam.images_per_turn));
  if (cam.netd_k != cd.netd_k) fields.push_back("netd_k: " + FormatDouble(cam.netd_k));
  if (cam.noise != cd.noise)
    fields.push_back(std::string("noise: ") + (cam.noise ? "true" : "false"));
  return fields;
}

// "NAME: {item, item}" on one line; nothing for no items.
void FlowMapYaml(std::ostringstream& out, const char* name, const std::vector<std::string>& items) {
  if (items.empty()) return;
  out << name << ": {";
  for (std::size_t i = 0; i < items.size(); ++i) out << (i ? ", " : "") << items[i];
  out << "}\n";
}

// The `faults:` block (nothing when the spec injects none).
void FaultsYaml(std::ostringstream& out, const sim::FaultSpec& f) {
  if (!f.Any()) return;
  out << "faults:\n";
  const auto frames = [&out](const char* key, const std::vector<sim::FrameRef>& list) {
    if (list.empty()) return;
    out << "  " << key << ":\n";
    for (const sim::FrameRef& ref : list)
      out << "    - {station: " << ref.station << ", image: " << ref.image << "}\n";
  };
  frames("dead_frames", f.dead_frames);
  frames("constant_frames", f.constant_frames);
  frames("saturated_frames", f.saturated_frames);
  if (f.outlier_fraction > 0) {
    out << "  outlier_burst: {fraction: " << FormatDouble(f.outlier_fraction)
        << ", scale: " << FormatDouble(f.outlier_scale) << "}\n";
  }
  if (f.head_angle_time_shift_s != 0) {
    out << "  head_angle_time_shift_s: " << FormatDouble(f.head_angle_time_shift_s) << "\n";
  }
  if (f.length_unit_m != 1.0) {
    out << "  units: " << (f.length_unit_m == 0.01 ? "cm" : "mm") << "\n";
  }
}

}  // namespace

std::string ScenarioToYaml(const sim::RoomSpec& spec) {
  std::ostringstream out;
  out << "schema: thermo-scenario/1\n";
  out << "name: " << spec.name << "\n";
  out << "seed: " << spec.seed << "\n";
  out << "room:\n";
  out << "  size: " << Vec(spec.size.data(), 3) << "\n";
  out << "  yaw_deg: " << FormatDouble(spec.yaw_deg) << "\n";
  out << "  wall_thickness: " << FormatDouble(spec.wall_thickness) << "\n";
  out << "climate:\n";
  out << "  indoor_c: " << FormatDouble(spec.indoor_c) << "\n";
  out << "  outdoor_c: " << FormatDouble(spec.outdoor_c) << "\n";
  out << "  wall_u: " << FormatDouble(spec.wall_u) << "\n";
  if (spec.thermal_family != sim::ThermalFamily::kFingers) {
    out << "thermal: {model_family: " << sim::ToString(spec.thermal_family) << "}\n";
  }
  WindowsYaml(out, spec.windows);
  ObjectsYaml(out, spec.objects);
  out << "outside:\n";
  out << "  facade_distance: " << FormatDouble(spec.facade_distance) << "\n";
  out << "  ground: " << (spec.ground ? "true" : "false") << "\n";
  out << "stations:\n";
  for (const sim::StationSpec& s : spec.stations) {
    out << "  - {position: " << Vec(s.position.data(), 3)
        << ", yaw_deg: " << FormatDouble(s.yaw_deg) << "}\n";
  }
  // Sensor overrides: only the fields that differ from the model's defaults.
  FlowMapYaml(out, "scanner", ScannerFields(spec.scanner));
  FlowMapYaml(out, "camera", CameraFields(spec.camera));
  out << "pose_noise: {translation_m: " << FormatDouble(spec.pose_noise_translation_m)
      << ", rotation_deg: " << FormatDouble(spec.pose_noise_rotation_deg) << "}\n";
  FaultsYaml(out, spec.faults);
  return out.str();
}

}  // namespace thermo::scenarios
