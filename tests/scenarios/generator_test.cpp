// Tests of the room generator and suites (scenarios/src/generator.cpp,
// suite.cpp): 1000 generated rooms validate and their ground-truth window
// corners lie on the wall planes within 1 mm; expanding the regression suite
// twice gives byte-identical files; the portable RNG mapping; suite errors;
// the survey-planning rule that every wall is in view from some station.
#include "thermo/scenarios/generator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "thermo/scenarios/ground_truth.h"
#include "thermo/scenarios/room_record.h"
#include "thermo/scenarios/scenario.h"

namespace thermo::scenarios {
namespace {

const std::filesystem::path kSource(THERMO_SOURCE_DIR);
// HashHex of the concatenated generated scenario files of each suite:
// regression's and stress's as the generator drew them before the
// geometry-and-sensor ranges existed; train's (domain-randomized, none of
// those keys) as the generator with them draws it.
constexpr const char* kRegressionDigest = "30455e24b0f60345";
constexpr const char* kTrainDigest = "04dd2dca4f78b4e7";
constexpr const char* kStressDigest = "0cf0e737cb1d4406";
const std::filesystem::path kTmp =
    std::filesystem::path(THERMO_BINARY_DIR) / "tests_tmp/generator_test";

std::string Slurp(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Every window corner on its true wall plane (n·p = offset) within 1 mm, and
// inside the wall's extent and the floor-to-ceiling height.
void ExpectCornersOnWalls(const sim::RoomSpec& spec) {
  const GroundTruth truth = ComputeGroundTruth(spec);
  ASSERT_EQ(truth.windows.size(), spec.windows.size());
  for (const TruthWindow& w : truth.windows) {
    const TruthWall& wall = truth.walls[w.wall];
    for (const Eigen::Vector3d& c : w.corners_data) {
      EXPECT_NEAR(wall.normal_data.dot(c.head<2>()), wall.offset, 1e-3) << spec.name << " " << w.id;
      const double u = (c.head<2>() - wall.start_data).dot(wall.direction_data);
      EXPECT_GE(u, -1e-3) << spec.name;
      EXPECT_LE(u, wall.length + 1e-3) << spec.name;
      EXPECT_GE(c.z(), truth.floor_z_data - 1e-3) << spec.name;
      EXPECT_LE(c.z(), truth.ceiling_z_data + 1e-3) << spec.name;
    }
  }
}

TEST(GeneratorTest, PortableRngMapping) {
  // std::mt19937_64's 10000th output is fixed by the C++ standard.
  std::mt19937_64 reference(5489u);
  reference.discard(9999);
  PortableRng rng(5489u);
  for (int i = 0; i < 9999; ++i) rng.Next();
  EXPECT_EQ(rng.Next(), 9981545732273789042ULL);
  EXPECT_EQ(reference(), 9981545732273789042ULL);
  PortableRng a(7), b(7);
  std::map<int, int> histogram;
  for (int i = 0; i < 60000; ++i) {
    const double u = a.Uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    ++histogram[b.Int(-1, 4)];
    (void)b.Next();
  }
  EXPECT_EQ(histogram.size(), 6u);
  for (const auto& [value, count] : histogram) {
    EXPECT_GE(value, -1);
    EXPECT_LE(value, 4);
    EXPECT_NEAR(count, 10000, 500) << value;
  }
  EXPECT_NE(MixSeed(1, 2), MixSeed(2, 1));
}

TEST(GeneratorTest, ThousandRoomsValidateWithCornersOnTheirWalls) {
  GeneratorRanges ranges;
  ranges.windows_per_wall = {0, 3};
  ranges.windows_total = {1, 8};
  ranges.clutter = {0, 8};
  ranges.heaters = {0, 3};
  ranges.stations = {1, 3};
  ranges.cooling_fraction = 0.2;
  int states[4] = {0, 0, 0, 0};
  int multi_station = 0, heaters = 0;
  for (int i = 0; i < 1000; ++i) {
    sim::RoomSpec spec;
    std::string error;
    ASSERT_TRUE(GenerateRoom(ranges, 99, i, "gen_" + std::to_string(i), &spec, &error)) << error;
    ASSERT_TRUE(ValidateRoom(spec, &error)) << error;
    ASSERT_GE(spec.windows.size(), 1u);
    ASSERT_LE(spec.windows.size(), 8u);
    for (const sim::WindowSpec& w : spec.windows) ++states[static_cast<int>(w.state)];
    for (const sim::ObjectSpec& o : spec.objects) heaters += o.kind == sim::ObjectKind::kHeater;
    multi_station += spec.stations.size() > 1;
    ExpectCornersOnWalls(spec);
    // A written room reads back to the same file.
    sim::RoomSpec back;
    ASSERT_TRUE(ParseScenario(ScenarioToYaml(spec), spec.name + ".yaml", &back, &error)) << error;
    ASSERT_EQ(ScenarioToYaml(back), ScenarioToYaml(spec));
    if (::testing::Test::HasFailure()) return;
  }
  for (int s = 0; s < 4; ++s) EXPECT_GT(states[s], 100) << s;  // the state mix is honoured
  EXPECT_GT(multi_station, 300);
  EXPECT_GT(heaters, 300);
}

TEST(GeneratorTest, SameSeedSameRoomDifferentSeedDifferentRoom) {
  const GeneratorRanges ranges;
  sim::RoomSpec a, b, c;
  ASSERT_TRUE(GenerateRoom(ranges, 5, 3, "r", &a, nullptr));
  ASSERT_TRUE(GenerateRoom(ranges, 5, 3, "r", &b, nullptr));
  ASSERT_TRUE(GenerateRoom(ranges, 5, 4, "r", &c, nullptr));
  EXPECT_EQ(ScenarioToYaml(a), ScenarioToYaml(b));
  EXPECT_NE(ScenarioToYaml(a), ScenarioToYaml(c));
}

TEST(GeneratorTest, ImpossibleRangesFailWithAReason) {
  GeneratorRanges ranges;
  ranges.size_x = {2.0, 2.0};
  ranges.size_y = {2.0, 2.0};
  ranges.window_width = {1.5, 1.8};
  ranges.windows_per_wall = {0, 1};
  ranges.windows_total = {4, 4};
  ranges.max_attempts = 5;
  sim::RoomSpec spec;
  std::string error;
  EXPECT_FALSE(GenerateRoom(ranges, 1, 0, "r", &spec, &error));
  EXPECT_NE(error.find("no valid room in 5 draws"), std::string::npos) << error;
  ranges = GeneratorRanges();
  ranges.size_x = {5.0, 4.0};
  EXPECT_FALSE(ValidateRanges(ranges, &error));
  EXPECT_NE(error.find("'ranges.size_x'"), std::string::npos) << error;
}

TEST(GeneratorTest, RangesFromYaml) {
  GeneratorRanges ranges;
  std::string error;
  ASSERT_TRUE(ParseGeneratorRanges("{size_x: [4, 5], stations: [2, 2], state_mix: {open: 1}}",
                                   "s.yaml", &ranges, &error))
      << error;
  EXPECT_DOUBLE_EQ(ranges.size_x.hi, 5.0);
  EXPECT_EQ(ranges.stations.lo, 2);
  EXPECT_EQ(ranges.weight_closed, 0.0);
  EXPECT_EQ(ranges.weight_open, 1.0);
  EXPECT_FALSE(ParseGeneratorRanges("{size_xx: [4, 5]}", "s.yaml", &ranges, &error));
  EXPECT_NE(error.find("did you mean 'size_x'"), std::string::npos) << error;
  EXPECT_FALSE(ParseGeneratorRanges("{stations: [0, 2]}", "s.yaml", &ranges, &error));
  EXPECT_NE(error.find("'ranges.stations'"), std::string::npos) << error;
}

// model_family_mix draws each room's thermal family from a stream of its own: the
// default (all fingers) and any mix give the same rooms apart from the family, the
// mix is honoured, and bad mixes are refused naming the key.
TEST(GeneratorTest, ModelFamilyMixDrawsFamiliesWithoutChangingRooms) {
  const GeneratorRanges fingers;
  GeneratorRanges mixed, flow;
  std::string error;
  ASSERT_TRUE(
      ParseGeneratorRanges("{model_family_mix: {fingers: 1, flow: 1}}", "s.yaml", &mixed, &error))
      << error;
  ASSERT_TRUE(ParseGeneratorRanges("{model_family_mix: {flow: 2}}", "s.yaml", &flow, &error))
      << error;
  EXPECT_EQ(flow.weight_fingers, 0.0);
  EXPECT_EQ(flow.weight_flow, 2.0);
  int flows = 0;
  for (int i = 0; i < 40; ++i) {
    sim::RoomSpec a, b, b_again, c;
    ASSERT_TRUE(GenerateRoom(fingers, 11, i, "r", &a, &error)) << error;
    ASSERT_TRUE(GenerateRoom(mixed, 11, i, "r", &b, &error)) << error;
    ASSERT_TRUE(GenerateRoom(mixed, 11, i, "r", &b_again, &error)) << error;
    ASSERT_TRUE(GenerateRoom(flow, 11, i, "r", &c, &error)) << error;
    EXPECT_EQ(a.thermal_family, sim::ThermalFamily::kFingers);
    EXPECT_EQ(c.thermal_family, sim::ThermalFamily::kFlow);
    EXPECT_EQ(b.thermal_family, b_again.thermal_family);
    flows += b.thermal_family == sim::ThermalFamily::kFlow;
    b.thermal_family = c.thermal_family = sim::ThermalFamily::kFingers;
    EXPECT_EQ(ScenarioToYaml(b), ScenarioToYaml(a)) << i;
    EXPECT_EQ(ScenarioToYaml(c), ScenarioToYaml(a)) << i;
  }
  EXPECT_GT(flows, 8);
  EXPECT_LT(flows, 32);
  EXPECT_FALSE(ParseGeneratorRanges("{model_family_mix: {flow: -1}}", "s.yaml", &flow, &error));
  EXPECT_NE(error.find("'ranges.model_family_mix"), std::string::npos) << error;
  EXPECT_FALSE(ParseGeneratorRanges("{model_family_mix: {fingers: 0}}", "s.yaml", &flow, &error));
  EXPECT_NE(error.find("'ranges.model_family_mix'"), std::string::npos) << error;
  EXPECT_FALSE(ParseGeneratorRanges("{model_family_mix: {flows: 1}}", "s.yaml", &flow, &error));
  EXPECT_NE(error.find("did you mean 'flow'"), std::string::npos) << error;
}

TEST(GeneratorTest, GeometryRangesValidate) {
  std::string error;
  auto expect_bad = [&](const std::string& yaml, const std::string& fragment) {
    GeneratorRanges ranges;
    EXPECT_FALSE(ParseGeneratorRanges(yaml, "g.yaml", &ranges, &error)) << yaml;
    EXPECT_NE(error.find(fragment), std::string::npos) << error;
  };
  expect_bad("{wall_thickness: [0.02, 0.3]}", "key 'ranges.wall_thickness': must be [lo, hi]");
  expect_bad("{wall_thickness: [0.5, 0.3]}", "'ranges.wall_thickness'");
  expect_bad("{facade_distance: [0.5, 20]}", "'ranges.facade_distance'");
  expect_bad("{facade_distance: [0.5, 20]}", "[0, 0] for no facade");
  expect_bad("{station_wall_clearance_m: 0.2}",
             "'ranges.station_wall_clearance_m': must be in [0.3, 5]");
  expect_bad("{window_gap_m: -0.1}", "'ranges.window_gap_m': must be in [0, 5]");
  expect_bad("{french_door_fraction: 1.5}", "'ranges.french_door_fraction': must be in [0, 1]");
  expect_bad("{french_door_height: [0.1, 2]}", "'ranges.french_door_height'");
  expect_bad("{camera_netd_k: [0.05, 6]}", "'ranges.camera_netd_k'");
  expect_bad("{window_gap: 0.3}", "did you mean 'window_gap_m'");
  GeneratorRanges ranges;
  ASSERT_TRUE(ParseGeneratorRanges(
      "{wall_thickness: [0.12, 0.6], facade_distance: [0, 0], station_wall_clearance_m: 0.35, "
      "window_gap_m: 0.35, french_door_fraction: 0.5, french_door_height: [2.1, 2.3], "
      "camera_netd_k: [0.05, 0.2]}",
      "g.yaml", &ranges, &error))
      << error;
  EXPECT_DOUBLE_EQ(ranges.wall_thickness.hi, 0.6);
  EXPECT_DOUBLE_EQ(ranges.facade_distance.hi, 0.0);
  EXPECT_DOUBLE_EQ(ranges.station_wall_clearance_m, 0.35);
  EXPECT_DOUBLE_EQ(ranges.window_gap_m, 0.35);
  EXPECT_DOUBLE_EQ(ranges.french_door_fraction, 0.5);
  EXPECT_DOUBLE_EQ(ranges.french_door_height.lo, 2.1);
  EXPECT_DOUBLE_EQ(ranges.camera_netd_k.hi, 0.2);
}

TEST(GeneratorTest, GeometryRangesTakeEffect) {
  GeneratorRanges ranges;
  ranges.size_z = {2.6, 3.0};
  ranges.windows_per_wall = {1, 2};
  ranges.wall_thickness = {0.12, 0.6};
  ranges.facade_distance = {3.0, 30.0};
  ranges.camera_netd_k = {0.05, 0.2};
  ranges.french_door_fraction = 0.5;
  ranges.french_door_height = {2.1, 2.3};
  ranges.window_gap_m = 0.6;
  ranges.station_wall_clearance_m = 0.35;
  double min_wall = 1e9, max_wall = 0, min_facade = 1e9, max_facade = 0, min_netd = 1e9,
         max_netd = 0, min_station_wall = 1e9, min_gap = 1e9;
  int doors = 0, windows = 0;
  for (int i = 0; i < 200; ++i) {
    sim::RoomSpec spec;
    std::string error;
    ASSERT_TRUE(GenerateRoom(ranges, 99, i, "g", &spec, &error)) << error;
    min_wall = std::min(min_wall, spec.wall_thickness);
    max_wall = std::max(max_wall, spec.wall_thickness);
    min_facade = std::min(min_facade, spec.facade_distance);
    max_facade = std::max(max_facade, spec.facade_distance);
    min_netd = std::min(min_netd, spec.camera.netd_k);
    max_netd = std::max(max_netd, spec.camera.netd_k);
    for (const sim::StationSpec& st : spec.stations) {
      min_station_wall =
          std::min({min_station_wall, st.position.x(), st.position.y(),
                    spec.size.x() - st.position.x(), spec.size.y() - st.position.y()});
    }
    for (std::size_t a = 0; a < spec.windows.size(); ++a) {
      const sim::WindowSpec& w = spec.windows[a];
      ++windows;
      if (w.sill == 0.0) {
        ++doors;
        EXPECT_GE(w.height, std::min(2.1, spec.size.z() - 0.1) - 1e-9) << spec.name;
        EXPECT_LE(w.height, 2.3 + 1e-9);
      }
      for (std::size_t b = a + 1; b < spec.windows.size(); ++b) {
        const sim::WindowSpec& v = spec.windows[b];
        if (v.wall != w.wall) continue;
        const double gap_u =
            std::max(v.offset - (w.offset + w.width), w.offset - (v.offset + v.width));
        const double gap_z = std::max(v.sill - (w.sill + w.height), w.sill - (v.sill + v.height));
        min_gap = std::min(min_gap, std::max(gap_u, gap_z));
      }
    }
  }
  EXPECT_GE(min_wall, 0.12);
  EXPECT_LE(max_wall, 0.6);
  EXPECT_GT(max_wall - min_wall, 0.3);  // drawn, not fixed
  EXPECT_GE(min_facade, 3.0);
  EXPECT_GT(max_facade, 20.0);
  EXPECT_GE(min_netd, 0.05);
  EXPECT_GT(max_netd, 0.15);
  EXPECT_GT(doors, windows / 4);  // french_door_fraction 0.5 (some dropped by overlaps)
  EXPECT_LT(doors, windows);
  EXPECT_GE(min_gap, 0.6 - 1e-9);    // window_gap_m
  EXPECT_LT(min_station_wall, 0.6);  // stations may stand 0.35 m from a wall
  EXPECT_GE(min_station_wall, 0.35 - 1e-9);
  // No facade at all: [0, 0].
  ranges.facade_distance = {0.0, 0.0};
  sim::RoomSpec spec;
  ASSERT_TRUE(GenerateRoom(ranges, 99, 0, "g", &spec, nullptr));
  EXPECT_DOUBLE_EQ(spec.facade_distance, 0.0);
}

// The geometry-and-sensor keys at their defaults leave every generated room of
// the committed suites byte-identical to the generator without them: the
// digests of all generated files of regression.yaml and stress.yaml as drawn
// before those keys existed; train.yaml's pins its rooms as drawn today.
TEST(GeneratorTest, GeometryDefaultsLeaveCommittedSuitesUnchanged) {
  const std::pair<const char*, const char*> expected[] = {
      {"regression", kRegressionDigest}, {"train", kTrainDigest}, {"stress", kStressDigest}};
  for (const auto& [name, digest] : expected) {
    SuiteSpec suite;
    std::string error;
    ASSERT_TRUE(
        LoadSuite(kSource / "scenarios/suites" / (std::string(name) + ".yaml"), &suite, &error))
        << error;
    GeneratorRanges ranges;
    ASSERT_TRUE(ParseGeneratorRanges(suite.generate_ranges_yaml, name, &ranges, &error)) << error;
    std::string all;
    for (int i = 0; i < suite.generate_count; ++i) {
      char room[64];
      std::snprintf(room, sizeof room, "%s_gen_%04d", name, i);
      sim::RoomSpec spec;
      ASSERT_TRUE(GenerateRoom(ranges, suite.generate_seed, i, room, &spec, &error)) << error;
      all += ScenarioToYaml(spec);
    }
    EXPECT_EQ(HashHex(all), digest) << name;
  }
}

// Every committed suite loads and expands to valid rooms; the roles are the
// documented ones (scenarios/README.md, "Suite roles"); no two generating
// suites share a seed, so test and shifted draws are fresh.
TEST(GeneratorTest, CommittedSuitesHaveTheirRolesAndDistinctSeeds) {
  const std::map<std::string, SuiteRole> roles = {{"train", SuiteRole::kTrain},
                                                  {"regression", SuiteRole::kDev},
                                                  {"test", SuiteRole::kTest},
                                                  {"shifted_wide", SuiteRole::kShifted},
                                                  {"shifted_geometry", SuiteRole::kShifted},
                                                  {"shifted_flow", SuiteRole::kShifted},
                                                  {"train_flow", SuiteRole::kTrain},
                                                  {"smoke", SuiteRole::kOther},
                                                  {"stress", SuiteRole::kOther}};
  std::map<std::uint64_t, std::string> seeds;
  for (const auto& [name, role] : roles) {
    SuiteSpec suite;
    std::string error;
    ASSERT_TRUE(LoadSuite(kSource / "scenarios/suites" / (name + ".yaml"), &suite, &error))
        << error;
    EXPECT_EQ(suite.role, role) << name;
    std::vector<SuiteRoom> rooms;
    ASSERT_TRUE(ExpandSuite(suite, kTmp / "committed" / name, &rooms, &error)) << error;
    if (suite.generate_count == 0) continue;
    EXPECT_TRUE(seeds.emplace(suite.generate_seed, name).second)
        << name << " reuses the seed of " << seeds[suite.generate_seed];
  }
  SuiteSpec test, wide, geometry;
  std::string error;
  ASSERT_TRUE(LoadSuite(kSource / "scenarios/suites/test.yaml", &test, &error)) << error;
  EXPECT_EQ(test.generate_count, 80);
  ASSERT_TRUE(LoadSuite(kSource / "scenarios/suites/shifted_wide.yaml", &wide, &error)) << error;
  ASSERT_TRUE(LoadSuite(kSource / "scenarios/suites/shifted_geometry.yaml", &geometry, &error))
      << error;
  EXPECT_EQ(wide.generate_count, 60);
  EXPECT_EQ(geometry.generate_count, 60);
  // The geometry the default generator never draws is there.
  std::vector<SuiteRoom> rooms;
  ASSERT_TRUE(ExpandSuite(geometry, kTmp / "committed" / "geometry", &rooms, &error)) << error;
  int doors = 0, panorama = 0, thick = 0, thin = 0, halls = 0;
  for (const SuiteRoom& room : rooms) {
    thick += room.spec.wall_thickness > 0.45;
    thin += room.spec.wall_thickness < 0.2;
    halls += room.spec.size.x() > 12.0;
    for (const sim::WindowSpec& w : room.spec.windows) {
      doors += w.sill == 0.0;
      panorama += w.width > 2.4;
    }
  }
  EXPECT_GT(doors, 10);
  EXPECT_GT(panorama, 5);
  EXPECT_GT(thick, 5);
  EXPECT_GT(thin, 3);
  EXPECT_GT(halls, 5);
  // The cross-family suites draw every room from the flow family; the others
  // keep the fingers family.
  for (const auto& [name, flow] : {std::pair<std::string, bool>{"shifted_flow", true},
                                   {"train_flow", true},
                                   {"test", false},
                                   {"train", false}}) {
    SuiteSpec suite;
    ASSERT_TRUE(LoadSuite(kSource / "scenarios/suites" / (name + ".yaml"), &suite, &error))
        << error;
    std::vector<SuiteRoom> expanded;
    ASSERT_TRUE(ExpandSuite(suite, kTmp / "committed" / (name + "_family"), &expanded, &error))
        << error;
    for (const SuiteRoom& room : expanded) {
      EXPECT_EQ(room.spec.thermal_family == sim::ThermalFamily::kFlow, flow) << name;
    }
  }
}

TEST(GeneratorTest, RegressionSuiteExpandsToIdenticalFilesTwice) {
  SuiteSpec suite;
  std::string error;
  ASSERT_TRUE(LoadSuite(kSource / "scenarios/suites/regression.yaml", &suite, &error)) << error;
  EXPECT_EQ(suite.name, "regression");
  EXPECT_GE(suite.rooms.size(), 14u);
  EXPECT_EQ(suite.generate_count, 60);
  std::filesystem::remove_all(kTmp);
  std::vector<SuiteRoom> first, second;
  ASSERT_TRUE(ExpandSuite(suite, kTmp / "a", &first, &error)) << error;
  ASSERT_TRUE(ExpandSuite(suite, kTmp / "b", &second, &error)) << error;
  ASSERT_EQ(first.size(), suite.rooms.size() + 60);
  ASSERT_EQ(first.size(), second.size());
  int generated = 0;
  for (std::size_t i = 0; i < first.size(); ++i) {
    EXPECT_EQ(first[i].spec.name, second[i].spec.name);
    const std::string text = Slurp(first[i].scenario_file);
    ASSERT_FALSE(text.empty()) << first[i].scenario_file;
    EXPECT_EQ(text, Slurp(second[i].scenario_file)) << first[i].scenario_file;
    // The written file reproduces the room alone.
    sim::RoomSpec alone;
    ASSERT_TRUE(LoadScenario(first[i].scenario_file, &alone, &error)) << error;
    EXPECT_EQ(ScenarioToYaml(alone), ScenarioToYaml(first[i].spec));
    generated += first[i].scenario_file.parent_path() == kTmp / "a";
    ExpectCornersOnWalls(first[i].spec);
  }
  EXPECT_EQ(generated, 60);
}

TEST(GeneratorTest, SmokeAndStressSuitesLoad) {
  SuiteSpec suite;
  std::string error;
  ASSERT_TRUE(LoadSuite(kSource / "scenarios/suites/smoke.yaml", &suite, &error)) << error;
  std::vector<SuiteRoom> rooms;
  ASSERT_TRUE(ExpandSuite(suite, kTmp / "smoke", &rooms, &error)) << error;
  ASSERT_EQ(rooms.size(), 1u);
  EXPECT_DOUBLE_EQ(rooms[0].spec.scanner.step_deg, 0.25);
  EXPECT_EQ(rooms[0].spec.windows.size(), 2u);
  ASSERT_TRUE(LoadSuite(kSource / "scenarios/suites/stress.yaml", &suite, &error)) << error;
  EXPECT_GE(suite.generate_count, 300);
  ASSERT_TRUE(ExpandSuite(suite, kTmp / "stress", &rooms, &error)) << error;
  EXPECT_EQ(rooms.size(), static_cast<std::size_t>(suite.generate_count));
  int cooling = 0, three_stations = 0;
  for (const SuiteRoom& room : rooms) {
    cooling += room.spec.outdoor_c > room.spec.indoor_c;
    three_stations += room.spec.stations.size() == 3;
  }
  EXPECT_GT(cooling, 15);  // cooling_fraction 0.15 of 300
  EXPECT_GT(three_stations, 50);
}

TEST(GeneratorTest, SuiteOverridesAndErrors) {
  std::filesystem::create_directories(kTmp);
  const std::filesystem::path file = kTmp / "overrides.yaml";
  const std::string rooms = (kSource / "scenarios/rooms/closed_single.yaml").string();
  {
    std::ofstream(file)
        << "schema: thermo-suite/1\nname: ov\nrole: other\nrooms: [" << rooms
        << "]\nscanner: {step_deg: 0.5, noise: false}\ncamera: {images_per_turn: 12}\n";
  }
  SuiteSpec suite;
  std::string error;
  ASSERT_TRUE(LoadSuite(file, &suite, &error)) << error;
  std::vector<SuiteRoom> out;
  ASSERT_TRUE(ExpandSuite(suite, kTmp / "ov", &out, &error)) << error;
  ASSERT_EQ(out.size(), 1u);
  EXPECT_DOUBLE_EQ(out[0].spec.scanner.step_deg, 0.5);
  EXPECT_FALSE(out[0].spec.scanner.noise);
  EXPECT_EQ(out[0].spec.camera.images_per_turn, 12);
  sim::RoomSpec alone;
  ASSERT_TRUE(LoadScenario(out[0].scenario_file, &alone, &error)) << error;
  EXPECT_DOUBLE_EQ(alone.scanner.step_deg, 0.5);  // the written file carries the override

  auto expect_error = [&](const std::string& text, const std::string& fragment) {
    { std::ofstream(file) << text; }
    EXPECT_FALSE(LoadSuite(file, &suite, &error)) << text;
    EXPECT_NE(error.find(fragment), std::string::npos) << error;
  };
  expect_error("schema: thermo-suite/1\nname: x\nrole: other\nrooms: [nope.yaml]\n",
               ":4:9: key 'rooms[0]': no such scenario file");
  expect_error(
      "schema: thermo-suite/1\nname: x\nrole: other\ngenerate: {count: 5, seed: 1, ranges: {sizex: "
      "[1, 2]}}\n",
      "did you mean 'size_x'");
  expect_error("schema: thermo-suite/1\nname: x\nrole: other\ngenerate: {count: -5}\n",
               "'generate.count'");
  expect_error("schema: thermo-suite/1\nname: x\nrole: other\nrooms: [" + rooms +
                   "]\nscanner: {step_deg: 0}\n",
               ":5:21: key 'scanner.step_deg'");
  expect_error("schema: thermo-suite/1\nname: x\nrole: other\n", "needs 'rooms:' or 'generate:'");
  expect_error("schema: thermo-scenario/1\nname: x\n", "thermo-suite/1");
  expect_error("", "empty file");
  // The role: required, one of the allowed values, named with its position.
  expect_error("schema: thermo-suite/1\nname: x\nrooms: [" + rooms + "]\n",
               ":1:1: key 'role': missing required key");
  expect_error("schema: thermo-suite/1\nname: x\nrole: holdout\nrooms: [" + rooms + "]\n",
               ":3:7: key 'role': must be one of train, dev, test, shifted, other (got 'holdout')");
  expect_error("schema: thermo-suite/1\nname: x\nrole: [test]\nrooms: [" + rooms + "]\n",
               ":3:7: key 'role'");
  for (const auto& [text, role] :
       std::vector<std::pair<std::string, SuiteRole>>{{"train", SuiteRole::kTrain},
                                                      {"dev", SuiteRole::kDev},
                                                      {"test", SuiteRole::kTest},
                                                      {"shifted", SuiteRole::kShifted},
                                                      {"other", SuiteRole::kOther}}) {
    {
      std::ofstream(file) << "schema: thermo-suite/1\nname: x\nrole: " << text << "\nrooms: ["
                          << rooms << "]\n";
    }
    ASSERT_TRUE(LoadSuite(file, &suite, &error)) << error;
    EXPECT_EQ(suite.role, role) << text;
    EXPECT_EQ(std::string(ToString(role)), text);
  }
  // Two rooms with the same name.
  {
    std::ofstream(file) << "schema: thermo-suite/1\nname: dup\nrole: other\nrooms: [" << rooms
                        << ", " << rooms << "]\n";
  }
  ASSERT_TRUE(LoadSuite(file, &suite, &error)) << error;
  EXPECT_FALSE(ExpandSuite(suite, kTmp / "dup", &out, &error));
  EXPECT_NE(error.find("unique"), std::string::npos) << error;
}

// A room whose only station stands 0.55 m behind a 2 m tall cabinet, which
// hides the whole west wall and the ceiling in front of it.
sim::RoomSpec CabinetRoom() {
  sim::RoomSpec spec;
  spec.name = "cabinet";
  spec.size = Eigen::Vector3d(8.68, 3.27, 2.75);
  sim::StationSpec station;
  station.position = Eigen::Vector3d(7.75, 1.75, 1.4);
  spec.stations = {station};
  sim::ObjectSpec cabinet;
  cabinet.center = Eigen::Vector3d(6.99, 1.68, 1.0);
  cabinet.size = Eigen::Vector3d(0.42, 0.75, 2.0);
  spec.objects = {cabinet};
  return spec;
}

TEST(GeneratorTest, WallViewFractionsFollowTheLineOfSight) {
  sim::RoomSpec spec = CabinetRoom();
  std::array<double, 4> view = WallViewFractions(spec);
  EXPECT_EQ(view[static_cast<int>(sim::WallSide::kWest)], 0.0);  // hidden over its whole length
  EXPECT_EQ(view[static_cast<int>(sim::WallSide::kEast)], 1.0);  // behind the station, free
  // South and north: the cabinet's shadow covers their western parts only.
  for (sim::WallSide side : {sim::WallSide::kSouth, sim::WallSide::kNorth}) {
    EXPECT_GT(view[static_cast<int>(side)], 0.3) << sim::ToString(side);
    EXPECT_LT(view[static_cast<int>(side)], 0.9) << sim::ToString(side);
  }
  // A cabinet below the scanner's eye hides only the lower wall: from 6.6 m
  // away a 1.3 m box 0.55 m off the 1.4 m eye leaves the upper wall in view.
  spec.objects[0].size.z() = 1.3;
  spec.objects[0].center.z() = 0.65;
  view = WallViewFractions(spec);
  EXPECT_EQ(view[static_cast<int>(sim::WallSide::kWest)], 1.0);
  // …unless the strip asked for is taller than what is left above its
  // grazing ray: ray at −0.1/0.76 of slope, at 7.75 m it is 0.42 m above the floor.
  EXPECT_EQ(WallViewFractions(spec, 2.75 - 0.3)[static_cast<int>(sim::WallSide::kWest)], 0.0);
  // A second station on the other side sees the west wall again.
  spec.objects[0] = CabinetRoom().objects[0];
  sim::StationSpec second;
  second.position = Eigen::Vector3d(3.0, 1.6, 1.2);
  spec.stations.push_back(second);
  EXPECT_EQ(WallViewFractions(spec)[static_cast<int>(sim::WallSide::kWest)], 1.0);
  // A rotated box: a 3 m × 0.1 m panel across the room hides the west wall;
  // turned 90° it runs along x just beside the station (y 1.63…1.73 against
  // the station's 1.75), so only rays to y ≤ 1.75 − 0.02·7.75/2.26 = 1.681 m
  // cross it: 1 − 1.681/3.27 = 0.486 of the wall stays in view.
  spec = CabinetRoom();
  spec.objects[0].size = Eigen::Vector3d(0.1, 3.0, 2.0);
  EXPECT_EQ(WallViewFractions(spec)[static_cast<int>(sim::WallSide::kWest)], 0.0);
  spec.objects[0].yaw_deg = 90.0;
  EXPECT_NEAR(WallViewFractions(spec)[static_cast<int>(sim::WallSide::kWest)], 0.486, 0.03);
}

TEST(GeneratorTest, RoomsWithAWallOutOfEveryStationsViewAreRedrawn) {
  GeneratorRanges ranges;
  // Heavy tall clutter makes hidden walls common; the rule removes them all.
  ranges.clutter = {6, 10};
  ranges.clutter_height = {1.8, 2.0};
  ranges.stations = {1, 1};
  int redrawn_would_fail = 0;
  for (int index = 0; index < 40; ++index) {
    sim::RoomSpec spec;
    std::string error;
    ASSERT_TRUE(GenerateRoom(ranges, 77, index, "r", &spec, &error)) << error;
    const std::array<double, 4> view = WallViewFractions(spec);
    for (double f : view) EXPECT_GE(f, ranges.min_wall_view_fraction) << index;
    GeneratorRanges off = ranges;
    off.min_wall_view_fraction = 0.0;
    sim::RoomSpec unchecked;
    ASSERT_TRUE(GenerateRoom(off, 77, index, "r", &unchecked, &error)) << error;
    const std::array<double, 4> raw = WallViewFractions(unchecked);
    if (*std::min_element(raw.begin(), raw.end()) < ranges.min_wall_view_fraction)
      ++redrawn_would_fail;
  }
  // The test is only meaningful if the unchecked draws did hide walls.
  EXPECT_GT(redrawn_would_fail, 0);
  std::string error;
  ASSERT_TRUE(ParseGeneratorRanges("min_wall_view_fraction: 0.5", "t", &ranges, &error)) << error;
  EXPECT_DOUBLE_EQ(ranges.min_wall_view_fraction, 0.5);
  EXPECT_FALSE(ParseGeneratorRanges("min_wall_view_fraction: 1.5", "t", &ranges, &error));
  EXPECT_NE(error.find("min_wall_view_fraction"), std::string::npos) << error;
}

}  // namespace
}  // namespace thermo::scenarios
