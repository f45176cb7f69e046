// Per-state window statistics of the thermal field as the labeler sees it
// (scenarios/src/window_stats.cpp on the full simulate → map chain): the
// separation the paper's energies rely on (§III-C, Eq. 5a–5c; docs/z-math.md).
// Closed windows have a small variance, open and tilted ones a large one while
// staying smooth, damaged ones are rough. Also oracle tests of the statistic's
// point set and formulas on hand-made clouds, including the roughness forms
// (full density, quadratic detrend, true field, error, occlusion fix) against
// brute force, and the per-state medians.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "thermo/core/octree.h"
#include "thermo/scenarios/ground_truth.h"
#include "thermo/scenarios/scenario.h"
#include "thermo/scenarios/suite_runner.h"
#include "thermo/scenarios/window_stats.h"

namespace thermo::scenarios {
namespace {

sim::WindowSpec Window(const char* id, sim::WallSide wall, double offset, sim::WindowState state) {
  sim::WindowSpec w;
  w.id = id;
  w.wall = wall;
  w.offset = offset;
  w.sill = 0.9;
  w.width = 1.3;
  w.height = 1.3;
  w.state = state;
  w.glazing_u = 1.1;
  w.opening = 0.7;
  if (state == sim::WindowState::kDamaged) {
    w.leak_severity = 0.6;
    w.leak_edges = {sim::LeakEdge::kTop, sim::LeakEdge::kLeft};
  }
  return w;
}

// A 6 × 5 × 2.8 m room with one window of each state on its own wall.
sim::RoomSpec FourStateRoom(std::uint64_t seed) {
  sim::RoomSpec spec;
  spec.name = "four_states";
  spec.seed = seed;
  spec.size = {6.0, 5.0, 2.8};
  spec.indoor_c = 21.0;
  spec.outdoor_c = 2.0;
  spec.windows = {Window("c", sim::WallSide::kSouth, 2.3, sim::WindowState::kClosed),
                  Window("o", sim::WallSide::kEast, 1.8, sim::WindowState::kOpen),
                  Window("t", sim::WallSide::kNorth, 2.3, sim::WindowState::kTilted),
                  Window("d", sim::WallSide::kWest, 1.8, sim::WindowState::kDamaged)};
  sim::StationSpec station;
  station.position = {3.0, 2.5, 1.2};
  spec.stations = {station};
  spec.scanner.step_deg = 0.3;
  return spec;
}

TEST(ThermalWindowStatsTest, StatesSeparateAsThePaperEnergiesNeed) {
  for (std::uint64_t seed : {5u, 6u}) {
    const sim::RoomSpec spec = FourStateRoom(seed);
    std::string error;
    ASSERT_TRUE(ValidateRoom(spec, &error)) << error;
    const SimulatedRoom room = SimulateRoom(spec);
    const std::vector<WindowStats> stats = ComputeWindowStats(room.mapping.cloud, room.truth);
    ASSERT_EQ(stats.size(), 4u);
    std::map<std::string, WindowStats> by;
    for (const WindowStats& s : stats) {
      EXPECT_EQ(s.points, 64) << s.id << ": the labeler's octree subsample size";
      by[s.state] = s;
    }
    const WindowStats &closed = by["closed"], &open = by["open"], &tilted = by["tilted"],
                      &damaged = by["damaged"];
    SCOPED_TRACE("seed " + std::to_string(seed));
    for (const WindowStats& s : stats) {
      std::printf("seed %d %-8s variance %6.2f K²  roughness %.3f K\n", static_cast<int>(seed),
                  s.state.c_str(), s.variance_k2, s.roughness_k);
    }
    // Closed: small variance and roughness (thermal bridges only).
    EXPECT_LT(closed.variance_k2, 1.0);
    EXPECT_LT(closed.roughness_k, 0.8);
    // Open and tilted: a large spread …
    EXPECT_GT(open.variance_k2, 8.0 * closed.variance_k2);
    // (A tilted sash leans into the room: only its lower part is in the wall band.)
    EXPECT_GT(tilted.variance_k2, 1.5 * closed.variance_k2);
    // … that stays smooth: neighbour differences small relative to the spread
    // (a rough field has d ≈ 1.13·σ for independent neighbours, a smooth one far less).
    EXPECT_LT(open.roughness_k, 0.4 * std::sqrt(open.variance_k2));
    EXPECT_LT(open.roughness_k, damaged.roughness_k);
    // Damaged: the roughest.
    EXPECT_GT(damaged.roughness_k, 1.5 * closed.roughness_k);
    EXPECT_GT(damaged.roughness_k, 0.55 * std::sqrt(damaged.variance_k2));
  }
}

// Oracle: on a hand-made cloud the statistic keeps exactly the labeler's band —
// glass recessed 0.15 m into the wall stays, points 0.5 m beyond the wall plane
// (outdoors) and 0.2 m into the room (clutter) go — and its variance and
// roughness equal a brute-force evaluation of Σ(t − μ)²/n and Σ d(x_j, 4)/n.
TEST(ThermalWindowStatsTest, UsesTheWallFilterBandAndPaperFormulas) {
  sim::RoomSpec spec = FourStateRoom(1);
  spec.windows.resize(1);  // the closed window on the south wall, x 2.3…3.6, z 0.9…2.2
  const GroundTruth truth = ComputeGroundTruth(spec);
  const Eigen::Vector3d station = spec.stations[0].position;  // D = R − station (yaw 0)
  core::ThermalCloud cloud;
  auto add = [&](double x, double y, double z, float t) {
    cloud.points_data.push_back((Eigen::Vector3d(x, y, z) - station).cast<float>());
    cloud.temperature_c.push_back(t);
  };
  // Many wall points away from the window (they set the robust band's spread).
  for (double x = 0.3; x < 5.7; x += 0.05)
    for (double z = 0.2; z < 2.6; z += 0.1)
      if (x < 2.2 || x > 3.7) add(x, 0.0, z, 20.0f);
  // Glass: a jittered 7 × 7 grid (no ties among neighbour distances) on the plane
  // 0.15 m beyond the wall, t = a smooth ramp plus a checkerboard.
  std::vector<Eigen::Vector3f> glass;
  std::vector<double> t_glass;
  for (int i = 0; i < 7; ++i) {
    for (int j = 0; j < 7; ++j) {
      const double x = 2.4 + 0.18 * i + 0.011 * ((3 * i + 5 * j) % 7);
      const double z = 1.0 + 0.18 * j + 0.013 * ((5 * i + 2 * j) % 7);
      const double t = 15.0 + 0.5 * j + ((i + j) % 2 ? 0.3 : -0.3);
      add(x, -0.15, z, static_cast<float>(t));
      glass.push_back(cloud.points_data.back());
      t_glass.push_back(static_cast<float>(t));
    }
  }
  // Outdoors seen through the window and clutter in front of it: excluded.
  for (double x = 2.4; x < 3.5; x += 0.1) {
    add(x, -0.5, 1.5, -10.0f);
    add(x, 0.2, 1.5, 40.0f);
  }
  const std::vector<WindowStats> stats = ComputeWindowStats(cloud, truth);
  ASSERT_EQ(stats.size(), 1u);
  ASSERT_EQ(stats[0].points, 49);
  const double n = 49;
  double mean = 0, variance = 0, roughness = 0;
  for (double t : t_glass) mean += t / n;
  for (double t : t_glass) variance += (t - mean) * (t - mean) / n;
  for (std::size_t a = 0; a < glass.size(); ++a) {
    std::vector<std::pair<double, std::size_t>> d;
    for (std::size_t b = 0; b < glass.size(); ++b)
      if (b != a) d.push_back({(glass[a] - glass[b]).squaredNorm(), b});
    std::sort(d.begin(), d.end());
    double s = 0;
    for (int k = 0; k < 4; ++k) s += std::abs(t_glass[a] - t_glass[d[k].second]);
    roughness += s / 4.0 / n;
  }
  EXPECT_NEAR(stats[0].mean_c, mean, 1e-4);
  EXPECT_NEAR(stats[0].variance_k2, variance, 1e-4);
  EXPECT_NEAR(stats[0].roughness_k, roughness, 1e-3);
}

// Brute-force mean d(x_j, K) over all points (the O(n²) oracle of the statistic).
double BruteRoughness(const std::vector<Eigen::Vector3f>& points, const std::vector<double>& t,
                      int k) {
  double sum = 0.0;
  for (std::size_t a = 0; a < points.size(); ++a) {
    std::vector<std::pair<double, std::size_t>> d;
    for (std::size_t b = 0; b < points.size(); ++b)
      if (b != a) d.push_back({(points[a] - points[b]).squaredNorm(), b});
    std::sort(d.begin(), d.end());
    double s = 0.0;
    for (int j = 0; j < k; ++j) s += std::abs(t[a] - t[d[j].second]);
    sum += s / k;
  }
  return sum / static_cast<double>(points.size());
}

// The roughness forms on a dense hand-made glass: a jittered 20 × 20 grid
// (400 points, so the 64-point sample is a strict subset) with t = a quadratic
// in the wall plane + a ±0.2 K checkerboard "mapping error" on top of the true
// field t_true = the quadratic. Full-density roughness equals the brute force
// over all 400 points (mapped and true); the quadratic detrend leaves only the
// checkerboard (its d64 is the d64 of the checkerboard, not of the ramp); the
// field and error forms equal d64 of t_true and of t − t_true; occluded points
// set to truth + the clean points' bias remove their share.
TEST(ThermalWindowStatsTest, FullDensityDetrendedAndFieldForms) {
  sim::RoomSpec spec = FourStateRoom(1);
  spec.windows.resize(1);  // closed window on the south wall, x 2.3…3.6, z 0.9…2.2
  const GroundTruth truth = ComputeGroundTruth(spec);
  const Eigen::Vector3d station = spec.stations[0].position;
  core::ThermalCloud cloud;
  std::vector<float> true_c;
  std::vector<std::uint8_t> occluded;
  auto add = [&](double x, double y, double z, double t, double t_true, bool blind) {
    cloud.points_data.push_back((Eigen::Vector3d(x, y, z) - station).cast<float>());
    cloud.temperature_c.push_back(static_cast<float>(t));
    true_c.push_back(static_cast<float>(t_true));
    occluded.push_back(blind ? 1 : 0);
  };
  for (double x = 0.3; x < 5.7; x += 0.05)
    for (double z = 0.2; z < 2.6; z += 0.1)
      if (x < 2.2 || x > 3.7) add(x, 0.0, z, 20.0, 20.0, false);
  std::vector<Eigen::Vector3f> glass;
  std::vector<double> t_glass, t_true_glass;
  for (int i = 0; i < 20; ++i) {
    for (int j = 0; j < 20; ++j) {
      const double x = 2.35 + 0.062 * i + 0.0037 * ((3 * i + 5 * j) % 7);
      const double z = 0.95 + 0.062 * j + 0.0041 * ((5 * i + 2 * j) % 7);
      const double a = x - 2.3, b = z - 0.9;
      const double quadratic = 12.0 + 3.0 * b + 1.5 * b * b - 0.8 * a * b + 0.5 * a;
      const double error = (i + j) % 2 ? 0.2 : -0.2;
      add(x, -0.15, z, quadratic + error, quadratic, (i * 7 + j * 3) % 11 == 0);
      glass.push_back(cloud.points_data.back());
      t_glass.push_back(cloud.temperature_c.back());
      t_true_glass.push_back(true_c.back());
    }
  }
  MappingTruth mapping_truth;
  mapping_truth.mapped_c = cloud.temperature_c;
  mapping_truth.true_c = true_c;
  mapping_truth.occluded = occluded;
  const std::vector<WindowStats> stats =
      ComputeWindowStats(cloud, truth, WindowStatsOptions(), mapping_truth);
  ASSERT_EQ(stats.size(), 1u);
  const WindowStats& w = stats[0];
  ASSERT_EQ(w.points, 64);
  ASSERT_TRUE(w.has_field);
  EXPECT_EQ(w.full_points, 400);
  EXPECT_NEAR(w.roughness_full_k, BruteRoughness(glass, t_glass, 4), 1e-4);
  EXPECT_NEAR(w.roughness_full_field_k, BruteRoughness(glass, t_true_glass, 4), 1e-4);
  // Without the mapping truth the mapped forms are the same, the field ones unset.
  const std::vector<WindowStats> plain = ComputeWindowStats(cloud, truth);
  EXPECT_FALSE(plain[0].has_field);
  EXPECT_EQ(plain[0].points, 64);
  EXPECT_NEAR(plain[0].roughness_k, w.roughness_k, 1e-9);
  EXPECT_NEAR(plain[0].roughness_full_k, w.roughness_full_k, 1e-9);
  // Recover the 64-point sample (the points whose mapped value the sample would
  // carry cannot be told apart, so rebuild it: same octree options as the statistic).
  std::vector<std::uint32_t> pool;
  for (std::size_t i = cloud.size() - glass.size(); i < cloud.size(); ++i)
    pool.push_back(static_cast<std::uint32_t>(i));
  core::OctreeSubsampleOptions octree;
  octree.target_points = 64;
  octree.seed = 0;
  const core::OctreeSubsampleResult sub = core::OctreeSubsample(cloud.points_data, pool, octree);
  ASSERT_EQ(sub.indices.size(), 64u);
  std::vector<Eigen::Vector3f> p64;
  std::vector<double> t64, true64, error64, fixed64;
  double bias = 0.0;
  int clean = 0, blind = 0;
  for (const std::uint32_t i : sub.indices) {
    p64.push_back(cloud.points_data[i]);
    t64.push_back(cloud.temperature_c[i]);
    true64.push_back(true_c[i]);
    error64.push_back(t64.back() - true64.back());
    if (!occluded[i]) {
      bias += error64.back();
      ++clean;
    }
  }
  bias /= clean;
  for (std::size_t j = 0; j < sub.indices.size(); ++j) {
    const bool is_blind = occluded[sub.indices[j]] != 0;
    blind += is_blind;
    fixed64.push_back(is_blind ? true64[j] + bias : t64[j]);
  }
  EXPECT_NEAR(w.roughness_k, BruteRoughness(p64, t64, 4), 1e-4);
  EXPECT_NEAR(w.roughness_field_k, BruteRoughness(p64, true64, 4), 1e-4);
  EXPECT_NEAR(w.roughness_error_k, BruteRoughness(p64, error64, 4), 1e-4);
  EXPECT_EQ(w.occluded_points, blind);
  EXPECT_GT(blind, 0);
  EXPECT_NEAR(w.roughness_occlusion_fixed_k, BruteRoughness(p64, fixed64, 4), 1e-4);
  // The quadratic is removed exactly: what is left is the ±0.2 K checkerboard's
  // roughness on the sample (less than the ramp's), residual variance ≈ 0.2².
  std::vector<double> centred(error64);
  double mean_error = 0.0;
  for (double e : error64) mean_error += e / 64.0;
  for (double& e : centred) e -= mean_error;
  EXPECT_LT(w.roughness_detrended_k, w.roughness_k);
  EXPECT_NEAR(w.roughness_detrended_k, BruteRoughness(p64, centred, 4), 0.03);
  EXPECT_NEAR(w.variance_detrended_k2, 0.04, 0.01);
  EXPECT_GT(w.roughness_field_k, 0.05);  // the ramp itself at the sample's spacing
  // A truth that does not match the cloud is refused with a message naming it.
  mapping_truth.true_c.pop_back();
  try {
    ComputeWindowStats(cloud, truth, WindowStatsOptions(), mapping_truth);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("mapping_truth"), std::string::npos) << e.what();
  }
}

// Per-state medians: the median of each form over the seen windows of a state.
TEST(ThermalWindowStatsTest, PerStateMedians) {
  std::vector<std::vector<WindowStats>> rooms(2);
  auto make = [](const char* state, int points, double variance, double roughness) {
    WindowStats w;
    w.state = state;
    w.points = points;
    w.variance_k2 = variance;
    w.roughness_k = roughness;
    w.roughness_full_k = roughness / 4;
    return w;
  };
  rooms[0] = {make("open", 64, 9.0, 0.5), make("closed", 64, 0.2, 0.3), make("open", 0, 99, 9)};
  rooms[1] = {make("open", 64, 5.0, 0.7), make("open", 64, 20.0, 0.2)};
  const nlohmann::json by = WindowStatisticsByState(rooms);
  EXPECT_EQ(by["open"]["windows"], 3);  // the unseen one (points 0) is not counted
  EXPECT_DOUBLE_EQ(by["open"]["median_variance_k2"].get<double>(), 9.0);
  EXPECT_DOUBLE_EQ(by["open"]["median_roughness_k"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(by["open"]["median_roughness_full_k"].get<double>(), 0.125);
  EXPECT_DOUBLE_EQ(by["closed"]["median_roughness_k"].get<double>(), 0.3);
  EXPECT_EQ(by["damaged"]["windows"], 0);
  EXPECT_FALSE(by["open"].contains("median_roughness_field_k"));  // no mapping truth given
}

TEST(ThermalWindowStatsTest, RejectsBadOptions) {
  const GroundTruth truth = ComputeGroundTruth(FourStateRoom(1));
  WindowStatsOptions options;
  options.k_neighbours = 0;
  try {
    ComputeWindowStats(core::ThermalCloud(), truth, options);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("k_neighbours"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace thermo::scenarios
