// Tests of the scenario parser and validator (scenarios/src/scenario.cpp):
// one test per validation rule, each checking that a broken file is rejected
// with a message naming the line, column and key; round trips through
// ScenarioToYaml; and that every hand-written room loads.
#include "thermo/scenarios/scenario.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <regex>

namespace thermo::scenarios {
namespace {

const std::string kValid = R"(schema: thermo-scenario/1
name: test_room
seed: 42
room:
  size: [6.0, 4.5, 3.0]
  yaw_deg: 17.0
  wall_thickness: 0.3
climate:
  indoor_c: 21.0
  outdoor_c: 2.0
  wall_u: 0.6
windows:
  - id: w1
    wall: south
    offset: 1.2
    sill: 0.9
    size: [1.4, 1.3]
    state: damaged
    glazing_u: 1.1
    leak:
      severity: 0.6
      edges: [top, left]
  - id: w2
    wall: east
    offset: 1.0
    sill: 0.9
    size: [1.2, 1.3]
    state: open
    opening: 0.5
objects:
  - {kind: box, center: [1.0, 2.0, 0.4], size: [1.2, 0.6, 0.8], yaw_deg: 0, temp_c: 21.5}
  - {kind: heater, wall: south, offset: 1.3, sill: 0.15, size: [1.2, 0.6], temp_c: 55}
outside:
  facade_distance: 12.0
  ground: true
stations:
  - {position: [3.5, 2.0, 1.1], yaw_deg: 0}
scanner: {model: riegl-vz400, step_deg: 0.08}
camera:  {model: optris-pi160, lens: 23x17, images_per_turn: 9}
pose_noise: {translation_m: 0.0, rotation_deg: 0.0}
)";

// Replaces the first occurrence of `from` (which must exist) by `to`.
std::string Edit(const std::string& text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at == std::string::npos) return text;
  return text.substr(0, at) + to + text.substr(at + from.size());
}

// Parses `text`, expects failure with "test.yaml:LINE:" and every fragment.
void ExpectError(const std::string& text, int line, const std::vector<std::string>& fragments) {
  sim::RoomSpec spec;
  std::string error;
  EXPECT_FALSE(ParseScenario(text, "test.yaml", &spec, &error)) << text;
  const std::string where = "test.yaml:" + std::to_string(line) + ":";
  EXPECT_EQ(error.rfind(where, 0), 0u) << "expected " << where << " in: " << error;
  for (const std::string& f : fragments)
    EXPECT_NE(error.find(f), std::string::npos) << f << " not in: " << error;
}

TEST(ScenarioTest, ParsesTheDesignExample) {
  sim::RoomSpec spec;
  std::string error;
  ASSERT_TRUE(ParseScenario(kValid, "test.yaml", &spec, &error)) << error;
  EXPECT_EQ(spec.name, "test_room");
  EXPECT_EQ(spec.seed, 42u);
  EXPECT_DOUBLE_EQ(spec.size.y(), 4.5);
  EXPECT_DOUBLE_EQ(spec.yaw_deg, 17.0);
  ASSERT_EQ(spec.windows.size(), 2u);
  EXPECT_EQ(spec.windows[0].state, sim::WindowState::kDamaged);
  EXPECT_DOUBLE_EQ(spec.windows[0].leak_severity, 0.6);
  ASSERT_EQ(spec.windows[0].leak_edges.size(), 2u);
  EXPECT_EQ(spec.windows[0].leak_edges[1], sim::LeakEdge::kLeft);
  EXPECT_EQ(spec.windows[1].wall, sim::WallSide::kEast);
  EXPECT_DOUBLE_EQ(spec.windows[1].width, 1.2);
  ASSERT_EQ(spec.objects.size(), 2u);
  EXPECT_EQ(spec.objects[1].kind, sim::ObjectKind::kHeater);
  EXPECT_DOUBLE_EQ(spec.objects[1].temp_c, 55.0);
  EXPECT_DOUBLE_EQ(spec.scanner.step_deg, 0.08);
  EXPECT_EQ(spec.camera.images_per_turn, 9);
  EXPECT_TRUE(ValidateRoom(spec, &error)) << error;
}

TEST(ScenarioTest, DefaultsForOptionalKeys) {
  const std::string minimal = R"(schema: thermo-scenario/1
name: tiny
room: {size: [4, 3, 2.5]}
climate: {indoor_c: 20, outdoor_c: 0}
stations: [{position: [2, 1.5, 1.2]}]
)";
  sim::RoomSpec spec;
  std::string error;
  ASSERT_TRUE(ParseScenario(minimal, "m.yaml", &spec, &error)) << error;
  const sim::RoomSpec defaults;
  EXPECT_EQ(spec.seed, 0u);
  EXPECT_TRUE(spec.windows.empty());
  EXPECT_DOUBLE_EQ(spec.wall_u, defaults.wall_u);
  EXPECT_DOUBLE_EQ(spec.scanner.step_deg, defaults.scanner.step_deg);
  EXPECT_EQ(spec.camera.lens, defaults.camera.lens);
  EXPECT_DOUBLE_EQ(spec.stations[0].yaw_deg, 0.0);
}

TEST(ScenarioTest, RequiredKeys) {
  ExpectError(Edit(kValid, "schema: thermo-scenario/1\n", ""), 1, {"'schema'", "missing required"});
  ExpectError(Edit(kValid, "name: test_room\n", ""), 1, {"'name'", "missing required"});
  ExpectError(Edit(kValid, "  size: [6.0, 4.5, 3.0]\n", ""), 5,
              {"'room.size'", "missing required"});
  ExpectError(Edit(kValid, "  indoor_c: 21.0\n", ""), 9, {"'climate.indoor_c'"});
  ExpectError(Edit(kValid, "  outdoor_c: 2.0\n", ""), 9, {"'climate.outdoor_c'"});
  ExpectError(Edit(kValid, "  - {position: [3.5, 2.0, 1.1], yaw_deg: 0}\n", ""), 37,
              {"'stations'", "at least one"});
}

TEST(ScenarioTest, UnknownKeySuggestsTheClosest) {
  ExpectError(Edit(kValid, "  yaw_deg: 17.0", "  yaw_dg: 17.0"), 6,
              {"'room.yaw_dg'", "unknown key", "did you mean 'yaw_deg'"});
  ExpectError(Edit(kValid, "    glazing_u: 1.1", "    glazing: 1.1"), 19,
              {"'windows[0].glazing'", "did you mean 'glazing_u'"});
  ExpectError(Edit(kValid, "seed: 42", "sed: 42"), 3, {"'sed'", "did you mean 'seed'"});
}

TEST(ScenarioTest, WrongTypes) {
  ExpectError(Edit(kValid, "[6.0, 4.5, 3.0]", "[6.0, 4.5]"), 5,
              {"'room.size'", "must be 3 positive numbers", "(got [6.0, 4.5])"});
  ExpectError(Edit(kValid, "[6.0, 4.5, 3.0]", "big"), 5, {"'room.size'", "(got big)"});
  ExpectError(Edit(kValid, "indoor_c: 21.0", "indoor_c: warm"), 9,
              {"'climate.indoor_c'", "number"});
  ExpectError(Edit(kValid, "indoor_c: 21.0", "indoor_c: \"21\""), 9, {"quoted string"});
  ExpectError(Edit(kValid, "seed: 42", "seed: -4"), 3, {"'seed'", "whole number"});
  ExpectError(Edit(kValid, "ground: true", "ground: 3"), 35, {"'outside.ground'", "true or false"});
  ExpectError(Edit(kValid, "images_per_turn: 9", "images_per_turn: 9.5"), 39,
              {"'camera.images_per_turn'"});
  ExpectError(
      Edit(kValid, "stations:\n  - {position: [3.5, 2.0, 1.1], yaw_deg: 0}\n", "stations: 5\n"), 36,
      {"'stations'", "must be a list"});
  ExpectError(Edit(kValid, "outside:\n  facade_distance: 12.0\n  ground: true\n", "outside: 12\n"),
              33, {"'outside'", "must be a mapping"});
}

TEST(ScenarioTest, EnumValues) {
  ExpectError(Edit(kValid, "wall: south", "wall: sout"), 14,
              {"'windows[0].wall'", "south, east, north, west", "did you mean 'south'"});
  ExpectError(Edit(kValid, "state: damaged", "state: broken"), 18, {"'windows[0].state'"});
  ExpectError(Edit(kValid, "edges: [top, left]", "edges: [top, middle]"), 22,
              {"'windows[0].leak.edges[1]'"});
  ExpectError(Edit(kValid, "kind: box", "kind: crate"), 31, {"'objects[0].kind'", "box, heater"});
  ExpectError(Edit(kValid, "kind: box", "knd: box"), 31,
              {"'objects[0].knd'", "did you mean 'kind'"});
  ExpectError(Edit(kValid, "center: [1.0, 2.0, 0.4]", "wall: south"), 31,
              {"'objects[0].wall'", "unknown key", "allowed: kind, center, size, yaw_deg, temp_c"});
}

TEST(ScenarioTest, NanInfAndHugeNumbersRejected) {
  ExpectError(Edit(kValid, "yaw_deg: 17.0", "yaw_deg: .nan"), 6, {"'room.yaw_deg'", "finite"});
  ExpectError(Edit(kValid, "yaw_deg: 17.0", "yaw_deg: .inf"), 6, {"finite"});
  ExpectError(Edit(kValid, "yaw_deg: 17.0", "yaw_deg: 1e400"), 6, {"finite"});
  ExpectError(Edit(kValid, "[6.0, 4.5, 3.0]", "[6.0, nan, 3.0]"), 5, {"'room.size'", "element 2"});
  ExpectError(Edit(kValid, "seed: 42", "seed: 99999999999999999999999"), 3, {"'seed'"});
}

TEST(ScenarioTest, OutOfRangeValues) {
  ExpectError(Edit(kValid, "[6.0, 4.5, 3.0]", "[6.0, -4.5, 3.0]"), 5,
              {"'room.size'", "must be 3 positive numbers", "(got [6, -4.5, 3])"});
  ExpectError(Edit(kValid, "wall_thickness: 0.3", "wall_thickness: 3"), 7,
              {"'room.wall_thickness'", "[0.05, 1]"});
  ExpectError(Edit(kValid, "wall_u: 0.6", "wall_u: 0"), 11, {"'climate.wall_u'"});
  ExpectError(Edit(kValid, "severity: 0.6", "severity: 1.5"), 21, {"'windows[0].leak.severity'"});
  ExpectError(Edit(kValid, "opening: 0.5", "opening: 0"), 29, {"'windows[1].opening'"});
  ExpectError(Edit(kValid, "step_deg: 0.08", "step_deg: 0"), 38, {"'scanner.step_deg'"});
  ExpectError(Edit(kValid, "lens: 23x17", "lens: wide"), 39, {"'camera.lens'", "23x17, 6x5"});
  ExpectError(Edit(kValid, "lens: 23x17", "lens: 23x18"), 39, {"did you mean '23x17'"});
  ExpectError(Edit(kValid, "translation_m: 0.0", "translation_m: -1"), 40,
              {"'pose_noise.translation_m'"});
  ExpectError(Edit(kValid, "model: riegl-vz400", "model: faro"), 38, {"'scanner.model'"});
  ExpectError(Edit(kValid, "name: test_room", "name: Test Room"), 2, {"'name'", "a-z"});
}

TEST(ScenarioTest, WindowsMustFitTheirWall) {
  // South wall is 6 m long; 5.0 + 1.4 > 6.
  ExpectError(Edit(kValid, "offset: 1.2", "offset: 5.0"), 15,
              {"'windows[0].offset'", "exceeds the south wall"});
  ExpectError(Edit(kValid, "offset: 1.2", "offset: -0.1"), 15,
              {"'windows[0].offset'", "at least 0"});
  ExpectError(Edit(kValid, "sill: 0.9\n    size: [1.4", "sill: 2.0\n    size: [1.4"), 16,
              {"'windows[0].sill'", "exceeds the room height"});
  // East wall is 4.5 m: 3.5 + 1.2 > 4.5.
  ExpectError(Edit(kValid, "offset: 1.0", "offset: 3.5"), 25, {"'windows[1].offset'", "east wall"});
}

TEST(ScenarioTest, OverlappingWindowsAndHeaters) {
  // Second window moved onto the south wall on top of the first.
  ExpectError(Edit(kValid, "wall: east", "wall: south"), 25,
              {"'windows[1].offset'", "overlaps window 'w1'"});
  // The heater reaching up into the window.
  ExpectError(Edit(kValid, "size: [1.2, 0.6]", "size: [1.2, 0.9]"), 32,
              {"heater objects[1]", "overlaps"});
}

TEST(ScenarioTest, StationsInsideTheRoomAndOutsideObjects) {
  ExpectError(Edit(kValid, "position: [3.5, 2.0, 1.1]", "position: [0.2, 2.0, 1.1]"), 37,
              {"'stations[0].position'", "0.3 m from every wall"});
  ExpectError(Edit(kValid, "position: [3.5, 2.0, 1.1]", "position: [3.5, 2.0, 2.9]"), 37,
              {"z in [0.3, 2.8]"});
  ExpectError(Edit(kValid, "position: [3.5, 2.0, 1.1]", "position: [1.0, 2.0, 0.5]"), 37,
              {"inside (or within 5 cm of) box objects[0]"});
}

TEST(ScenarioTest, OpeningOnlyWithOpenOrTiltedLeakOnlyWithDamaged) {
  ExpectError(Edit(kValid, "state: damaged\n    glazing_u: 1.1\n",
                   "state: damaged\n    glazing_u: 1.1\n    opening: 0.3\n"),
              20, {"'windows[0].opening'", "only open or tilted"});
  ExpectError(Edit(kValid, "state: damaged", "state: closed"), 21,
              {"'windows[0].leak'", "only damaged"});
}

TEST(ScenarioTest, NullLikeNamesAndIdsAreRefused) {
  // A code-built spec with id "null" would not read back from its own file.
  sim::RoomSpec spec;
  std::string error;
  ASSERT_TRUE(ParseScenario(kValid, "test.yaml", &spec, &error)) << error;
  spec.windows[0].id = "null";
  EXPECT_FALSE(ValidateRoom(spec, &error));
  EXPECT_NE(error.find("'windows[0].id'"), std::string::npos) << error;
  spec.windows[0].id = "w1";
  spec.name = "null";
  EXPECT_FALSE(ValidateRoom(spec, &error));
  EXPECT_NE(error.find("'name'"), std::string::npos) << error;
  ExpectError(Edit(kValid, "id: w2", "id: null"), 23, {"'windows[1].id'"});
}

TEST(ScenarioTest, UniqueIds) {
  ExpectError(Edit(kValid, "id: w2", "id: w1"), 23, {"'windows[1].id'", "used twice"});
}

TEST(ScenarioTest, DuplicateKeys) {
  ExpectError(Edit(kValid, "seed: 42\n", "seed: 42\nseed: 43\n"), 4, {"'seed'", "twice"});
}

TEST(ScenarioTest, BoxesInsideTheRoom) {
  ExpectError(Edit(kValid, "center: [1.0, 2.0, 0.4]", "center: [0.3, 2.0, 0.4]"), 31,
              {"'objects[0].center'", "inside the room"});
}

TEST(ScenarioTest, EmptyGarbageAndSyntaxErrors) {
  sim::RoomSpec spec;
  std::string error;
  EXPECT_FALSE(ParseScenario("", "e.yaml", &spec, &error));
  EXPECT_NE(error.find("e.yaml:1:1: empty file"), std::string::npos) << error;
  EXPECT_FALSE(ParseScenario(std::string("\x7f"
                                         "ELF\x02\x01\x00\x00",
                                         8),
                             "b.yaml", &spec, &error));
  EXPECT_NE(error.find("b.yaml:1:1: not a YAML text file"), std::string::npos) << error;
  EXPECT_FALSE(ParseScenario("schema: [unclosed\nname: x\n", "s.yaml", &spec, &error));
  EXPECT_NE(error.find("s.yaml:"), std::string::npos) << error;
  EXPECT_NE(error.find("YAML syntax error"), std::string::npos) << error;
  EXPECT_FALSE(ParseScenario("- 1\n- 2\n", "l.yaml", &spec, &error));
  EXPECT_NE(error.find("must be a mapping"), std::string::npos) << error;
  EXPECT_FALSE(LoadScenario("/nonexistent/room.yaml", &spec, &error));
  EXPECT_NE(error.find("cannot open"), std::string::npos) << error;
}

TEST(ScenarioTest, ValidateRoomOnCodeBuiltSpecs) {
  sim::RoomSpec spec;
  std::string error;
  spec.name = "code_room";
  EXPECT_FALSE(ValidateRoom(spec, &error));  // no stations
  EXPECT_NE(error.find("'stations'"), std::string::npos) << error;
  spec.stations.push_back({Eigen::Vector3d(2.5, 2.0, 1.1), 0.0});
  EXPECT_TRUE(ValidateRoom(spec, &error)) << error;
  spec.size.x() = std::nan("");
  EXPECT_FALSE(ValidateRoom(spec, &error));
  EXPECT_NE(error.find("room 'code_room': key 'room.size'"), std::string::npos) << error;
}

TEST(ScenarioTest, YamlRoundTripIsExact) {
  sim::RoomSpec spec;
  std::string error;
  ASSERT_TRUE(ParseScenario(kValid, "test.yaml", &spec, &error)) << error;
  spec.yaw_deg = 0.1 + 0.2;  // a number with a long decimal expansion
  const std::string text = ScenarioToYaml(spec);
  sim::RoomSpec back;
  ASSERT_TRUE(ParseScenario(text, "rt.yaml", &back, &error)) << error << "\n" << text;
  EXPECT_EQ(back.yaw_deg, spec.yaw_deg);
  EXPECT_EQ(ScenarioToYaml(back), text);
  EXPECT_EQ(back.windows[0].leak_edges, spec.windows[0].leak_edges);
  EXPECT_EQ(back.objects[0].center, spec.objects[0].center);
  EXPECT_EQ(back.scanner.step_deg, spec.scanner.step_deg);
}

// thermal.model_family selects the room's thermal-physics family: fingers by
// default (and then not written back), flow when given; bad values name the key,
// its position and the allowed words.
TEST(ScenarioTest, ThermalModelFamily) {
  sim::RoomSpec spec;
  std::string error;
  ASSERT_TRUE(ParseScenario(kValid, "test.yaml", &spec, &error)) << error;
  EXPECT_EQ(spec.thermal_family, sim::ThermalFamily::kFingers);
  EXPECT_EQ(ScenarioToYaml(spec).find("thermal"), std::string::npos);
  const std::string flow = Edit(kValid, "windows:\n", "thermal: {model_family: flow}\nwindows:\n");
  ASSERT_TRUE(ParseScenario(flow, "test.yaml", &spec, &error)) << error;
  EXPECT_EQ(spec.thermal_family, sim::ThermalFamily::kFlow);
  const std::string text = ScenarioToYaml(spec);
  EXPECT_NE(text.find("thermal: {model_family: flow}\n"), std::string::npos) << text;
  sim::RoomSpec back;
  ASSERT_TRUE(ParseScenario(text, "rt.yaml", &back, &error)) << error;
  EXPECT_EQ(back.thermal_family, sim::ThermalFamily::kFlow);
  EXPECT_EQ(ScenarioToYaml(back), text);
  ASSERT_TRUE(
      ParseScenario(Edit(kValid, "windows:\n", "thermal: {model_family: fingers}\nwindows:\n"),
                    "test.yaml", &spec, &error))
      << error;
  EXPECT_EQ(spec.thermal_family, sim::ThermalFamily::kFingers);
  ExpectError(Edit(kValid, "windows:\n", "thermal: {model_family: flw}\nwindows:\n"), 12,
              {"'thermal.model_family'", "must be one of fingers, flow", "did you mean 'flow'"});
  ExpectError(Edit(kValid, "windows:\n", "thermal: {model_family: 3}\nwindows:\n"), 12,
              {"'thermal.model_family'", "fingers, flow"});
  ExpectError(Edit(kValid, "windows:\n", "thermal: {family: flow}\nwindows:\n"), 12,
              {"'thermal.family'", "unknown key", "model_family"});
  ExpectError(Edit(kValid, "windows:\n", "thermal: flow\nwindows:\n"), 12,
              {"'thermal'", "must be a mapping of model_family"});
}

TEST(ScenarioTest, EveryHandWrittenRoomLoadsAndValidates) {
  const std::filesystem::path dir = std::filesystem::path(THERMO_SOURCE_DIR) / "scenarios/rooms";
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".yaml") continue;
    sim::RoomSpec spec;
    std::string error;
    EXPECT_TRUE(LoadScenario(entry.path(), &spec, &error)) << error;
    EXPECT_EQ(spec.name, entry.path().stem().string());
    EXPECT_TRUE(ValidateRoom(spec, &error)) << error;
    sim::RoomSpec back;
    EXPECT_TRUE(ParseScenario(ScenarioToYaml(spec), "rt.yaml", &back, &error)) << error;
    EXPECT_EQ(ScenarioToYaml(back), ScenarioToYaml(spec));
    ++count;
  }
  EXPECT_GE(count, 14);
}

TEST(ScenarioTest, FaultsParseValidateWithLinesAndRoundTrip) {
  const std::string faults =
      "faults:\n"
      "  dead_frames: [{station: 0, image: 1}]\n"
      "  constant_frames: [{station: 0, image: 2}]\n"
      "  saturated_frames: [{station: 0, image: 3}]\n"
      "  outlier_burst: {fraction: 0.02, scale: 100}\n"
      "  head_angle_time_shift_s: 0.5\n"
      "  units: mm\n";
  sim::RoomSpec spec;
  std::string error;
  ASSERT_TRUE(ParseScenario(kValid + faults, "test.yaml", &spec, &error)) << error;
  const sim::FaultSpec& f = spec.faults;
  ASSERT_EQ(f.dead_frames.size(), 1u);
  EXPECT_EQ(f.dead_frames[0].image, 1);
  EXPECT_EQ(f.constant_frames[0].image, 2);
  EXPECT_EQ(f.saturated_frames[0].image, 3);
  EXPECT_EQ(f.outlier_fraction, 0.02);
  EXPECT_EQ(f.outlier_scale, 100.0);
  EXPECT_EQ(f.head_angle_time_shift_s, 0.5);
  EXPECT_EQ(f.length_unit_m, 0.001);
  sim::RoomSpec again;
  ASSERT_TRUE(ParseScenario(ScenarioToYaml(spec), "again.yaml", &again, &error)) << error;
  EXPECT_EQ(ScenarioToYaml(again), ScenarioToYaml(spec));
  EXPECT_EQ(again.faults.dead_frames.size(), 1u);
  EXPECT_EQ(again.faults.length_unit_m, 0.001);
  // Errors name the line of the faulty key.
  const int line = static_cast<int>(std::count(kValid.begin(), kValid.end(), '\n')) + 2;
  ExpectError(kValid + "faults:\n  dead_frames: [{station: 5, image: 0}]\n", line,
              {"faults.dead_frames[0].station", "station index"});
  ExpectError(kValid + "faults:\n  units: km\n", line, {"faults.units", "m, cm, mm"});
  ExpectError(kValid + "faults:\n  outlier_burst: {fraction: 0.9, scale: 100}\n", line,
              {"faults.outlier_burst.fraction", "[0, 0.5]"});
  ExpectError(kValid + "faults:\n  dead_frame: []\n", line, {"faults.dead_frame", "dead_frames"});
}

}  // namespace
}  // namespace thermo::scenarios
