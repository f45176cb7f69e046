// Tests of the simulated back-end (hw/sim): SimulateRecording over a real
// sim::World, its truth and odometry, labels.bin, and the replay of a written
// dataset reproducing the thermal cloud bit for bit.
#include "thermo/hw/sim/sim_backend.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "sim_test_util.h"
#include "test_util.h"
#include "thermo/hw/acquisition.h"
#include "thermo/hw/mapping.h"
#include "thermo/hw/replay.h"

namespace thermo::hw::simbackend {
namespace {

namespace fs = std::filesystem;

class SimBackend : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    world_ = new sim::World(testing::SmallRoomSpec());
    recording_ = new SimulatedRecording(SimulateRecording(*world_, 77));
  }
  static void TearDownTestSuite() {
    delete recording_;
    delete world_;
  }
  static sim::World* world_;
  static SimulatedRecording* recording_;
};
sim::World* SimBackend::world_ = nullptr;
SimulatedRecording* SimBackend::recording_ = nullptr;

TEST_F(SimBackend, RecordingHasEveryStationWithAlignedTruth) {
  const Dataset& dataset = recording_->dataset;
  ASSERT_EQ(dataset.stations.size(), 2u);
  ASSERT_EQ(recording_->truth.size(), 2u);
  std::string error;
  EXPECT_TRUE(ValidateDataset(dataset, &error)) << error;
  EXPECT_EQ(dataset.name, "hw_test_room");
  EXPECT_EQ(dataset.seed, 77u);
  for (std::size_t s = 0; s < 2; ++s) {
    const StationData& station = dataset.stations[s];
    ASSERT_EQ(recording_->truth[s].size(), station.scan.points_scanner.size());
    EXPECT_GT(station.scan.points_scanner.size(), 10000u);
    EXPECT_EQ(station.images.size(), 9u);
    std::size_t glass = 0;
    for (std::size_t i = 0; i < recording_->truth[s].size(); ++i) {
      const PointTruth& t = recording_->truth[s][i];
      const sim::Surface& surface = world_->surfaces().at(t.surface);
      ASSERT_EQ(t.label, static_cast<std::uint8_t>(surface.label));
      ASSERT_EQ(t.window, surface.window);
      ASSERT_TRUE(std::isfinite(t.temperature_c));
      glass += t.label == static_cast<std::uint8_t>(sim::SurfaceLabel::kGlass);
    }
    EXPECT_GT(glass, 0u) << "station " << s << " should see window glass";
  }
  EXPECT_TRUE(dataset.stations[0].T_data_scanner.isApprox(Eigen::Isometry3d::Identity(), 0.0));
  // Truth poses: station 0 is the identity, station 1 is the room geometry.
  EXPECT_TRUE(recording_->T_data_station_true[0].isApprox(Eigen::Isometry3d::Identity(), 1e-12));
  const Eigen::Isometry3d T_true_1 =
      world_->T_world_station(0).inverse() * world_->T_world_station(1);
  EXPECT_TRUE(recording_->T_data_station_true[1].isApprox(T_true_1, 1e-12));
}

TEST_F(SimBackend, DatasetCalibrationIsEstimatedFromTheBoardSession) {
  ASSERT_TRUE(recording_->calibration_result.ok) << recording_->calibration_result.failure;
  EXPECT_EQ(recording_->dataset.board_views.size(),
            static_cast<std::size_t>(BoardSessionOptions().views));
  const CameraCalibration truth = ToCalibration(recording_->camera_true);
  EXPECT_NE(recording_->dataset.calibration.K, truth.K);  // estimated, not copied
  const CalibrationErrors errors = CompareCalibrations(recording_->dataset.calibration, truth);
  std::cout << "recording calibration: max pixel shift " << errors.max_pixel_shift_px
            << " px, focal " << errors.focal_px << " px, rotation " << errors.rotation_deg
            << " deg, translation " << errors.translation_m << " m\n";
  EXPECT_LT(errors.max_pixel_shift_px, 0.5);  // 24 poses over the whole field
  EXPECT_LT(errors.rotation_deg, 0.2);
  EXPECT_LT(errors.translation_m, 0.01);
  // The camera offset is estimated (not copied) and close to the truth.
  EXPECT_NE(recording_->dataset.calibration.temperature_offset_k, truth.temperature_offset_k);
  EXPECT_LT(errors.offset_k, 0.05);
}

TEST_F(SimBackend, OdometryNoiseHasTheSpecifiedSize) {
  const Eigen::Isometry3d& odometry = recording_->dataset.stations[1].T_data_scanner;
  const Eigen::Isometry3d& truth = recording_->T_data_station_true[1];
  const Eigen::Isometry3d error = truth.inverse() * odometry;
  const double dt = error.translation().norm();
  const double dr = Eigen::AngleAxisd(error.linear()).angle() * 180.0 / 3.14159265358979;
  EXPECT_GT(dt, 1e-4);
  EXPECT_LT(dt, 0.02 * 5);
  EXPECT_GT(dr, 1e-3);
  EXPECT_LT(dr, 0.5 * 5);
  // Statistics over many draws: per-axis σ as specified.
  double sum_sq = 0;
  const int draws = 2000;
  for (int i = 1; i <= draws; ++i) {
    const Eigen::Isometry3d T = NoisyOdometry(Eigen::Isometry3d::Identity(), i, 0.02, 0.5, 9);
    sum_sq += T.translation().squaredNorm();
  }
  EXPECT_NEAR(std::sqrt(sum_sq / (3 * draws)), 0.02, 0.002);
  EXPECT_TRUE(NoisyOdometry(truth, 0, 0.02, 0.5, 9).isApprox(Eigen::Isometry3d::Identity(), 0));
}

TEST_F(SimBackend, DeterministicFromSeed) {
  // Re-acquiring station 1 with the same seed reproduces the recording exactly.
  SimDevices devices(*world_, 1, recording_->camera_true, 77);
  AcquisitionOptions options;
  options.scanner.step_deg = world_->spec().scanner.step_deg;
  options.head_angles_rad = devices.HeadAngles();
  const AcquisitionResult again = AcquireStation(1, options, &devices.scanner(), &devices.head(),
                                                 &devices.camera(), &devices.poses());
  ASSERT_TRUE(again.ok) << again.failure;
  const StationData& recorded = recording_->dataset.stations[1];
  EXPECT_EQ(again.station.scan.points_scanner, recorded.scan.points_scanner);
  EXPECT_EQ(again.station.images[3].raw, recorded.images[3].raw);
  EXPECT_EQ(again.station.T_data_scanner.matrix(), recorded.T_data_scanner.matrix());
  // Another seed gives other noise.
  SimDevices other(*world_, 1, recording_->camera_true, 78);
  std::string error;
  ASSERT_TRUE(other.head().TurnTo(options.head_angles_rad[3], &error)) << error;
  ThermalImage image;
  ASSERT_TRUE(other.camera().Grab(&image, &error)) << error;
  EXPECT_NE(image.raw, recorded.images[3].raw);
}

TEST_F(SimBackend, MappedTemperaturesAreCloseToTheTruth) {
  Dataset truth_posed = recording_->dataset;  // true poses: isolates mapping from odometry
  for (std::size_t s = 0; s < 2; ++s)
    truth_posed.stations[s].T_data_scanner = recording_->T_data_station_true[s];
  const MappingResult result = MapThermal(truth_posed, MappingOptions());
  ASSERT_TRUE(result.ok) << result.failure;
  std::vector<float> reference;
  for (const auto& station : recording_->truth)
    for (const PointTruth& t : station) {
      // Only opaque indoor surfaces: glass and the outdoors show reflections and
      // radiometry, which is the scorer's business, not a mapping error.
      const bool opaque = t.label == static_cast<std::uint8_t>(sim::SurfaceLabel::kWall) ||
                          t.label == static_cast<std::uint8_t>(sim::SurfaceLabel::kFloor) ||
                          t.label == static_cast<std::uint8_t>(sim::SurfaceLabel::kCeiling);
      reference.push_back(opaque ? t.temperature_c : std::nanf(""));
    }
  const MappingErrorStats stats = ComputeMappingErrorStats(result, reference);
  std::cout << "sim mapping (true poses, estimated calibration): seen " << stats.seen_fraction
            << ", median |err| " << stats.median_abs_error_k << " K, p90 " << stats.p90_abs_error_k
            << " K, bias " << stats.bias_k << " K\n";
  EXPECT_GT(stats.seen_fraction, 0.1);
  EXPECT_LT(stats.median_abs_error_k, 1.5);
}

TEST_F(SimBackend, ReplayOfTheWrittenDatasetReproducesTheCloudBitForBit) {
  testing::TempDir dir("replay_bits");
  std::string error;
  ASSERT_TRUE(WriteDataset(recording_->dataset, dir.path(), false, &error)) << error;
  Dataset read, replayed;
  ASSERT_TRUE(ReadDataset(dir.path(), &read, &error)) << error;
  // The calibration session (calibration/board/) round-trips too.
  ASSERT_EQ(read.board_views.size(), recording_->dataset.board_views.size());
  ASSERT_FALSE(read.board_views.empty());
  for (std::size_t b = 0; b < read.board_views.size(); ++b) {
    EXPECT_EQ(read.board_views[b].scan.points_scanner,
              recording_->dataset.board_views[b].scan.points_scanner);
    EXPECT_EQ(read.board_views[b].image.raw, recording_->dataset.board_views[b].image.raw);
    EXPECT_EQ(read.board_views[b].image.head_angle_rad,
              recording_->dataset.board_views[b].image.head_angle_rad);
    ASSERT_TRUE(std::isfinite(read.board_views[b].reference_c));
    EXPECT_EQ(read.board_views[b].reference_c, recording_->dataset.board_views[b].reference_c);
  }
  EXPECT_EQ(read.calibration.K, recording_->dataset.calibration.K);
  EXPECT_NE(read.calibration.temperature_offset_k, 0.0);
  EXPECT_EQ(read.calibration.temperature_offset_k,
            recording_->dataset.calibration.temperature_offset_k);
  ASSERT_TRUE(ReplayDataset(read, &replayed, &error)) << error;
  const MappingResult live = MapThermal(recording_->dataset, MappingOptions());
  MappingOptions other_threads;
  other_threads.threads = 3;
  const MappingResult again = MapThermal(replayed, other_threads);
  ASSERT_TRUE(live.ok && again.ok);
  ASSERT_EQ(live.cloud.size(), again.cloud.size());
  EXPECT_EQ(live.seen, again.seen);
  EXPECT_EQ(0, std::memcmp(live.cloud.points_data.data(), again.cloud.points_data.data(),
                           live.cloud.size() * sizeof(Eigen::Vector3f)));
  EXPECT_EQ(0, std::memcmp(live.cloud.temperature_c.data(), again.cloud.temperature_c.data(),
                           live.cloud.size() * sizeof(float)));
  EXPECT_EQ(live.cloud.reflectance, again.cloud.reflectance);
}

TEST_F(SimBackend, PointTruthRoundTripsAndRejectsDamage) {
  testing::TempDir dir("labels");
  const fs::path file = dir.path() / "truth" / "labels.bin";
  std::string error;
  ASSERT_TRUE(WritePointTruth(recording_->truth, file, &error)) << error;
  std::size_t points = 0;
  for (const auto& s : recording_->truth) points += s.size();
  EXPECT_EQ(fs::file_size(file), 16 + 2 * 8 + 11 * points);
  std::vector<std::vector<PointTruth>> back;
  ASSERT_TRUE(ReadPointTruth(file, &back, &error)) << error;
  ASSERT_EQ(back.size(), recording_->truth.size());
  for (std::size_t s = 0; s < back.size(); ++s)
    for (std::size_t i = 0; i < back[s].size(); ++i) {
      ASSERT_EQ(back[s][i].label, recording_->truth[s][i].label);
      ASSERT_EQ(back[s][i].window, recording_->truth[s][i].window);
      ASSERT_EQ(back[s][i].surface, recording_->truth[s][i].surface);
      ASSERT_EQ(back[s][i].temperature_c, recording_->truth[s][i].temperature_c);
    }
  fs::resize_file(file, fs::file_size(file) - 5);
  EXPECT_FALSE(ReadPointTruth(file, &back, &error));
  EXPECT_NE(error.find("labels.bin: truncated"), std::string::npos) << error;
  std::ofstream(file, std::ios::binary | std::ios::trunc) << "NOTLABELS-------";
  EXPECT_FALSE(ReadPointTruth(file, &back, &error));
  EXPECT_NE(error.find("labels.bin: not a thermo labels file"), std::string::npos) << error;
  EXPECT_FALSE(ReadPointTruth(dir.path() / "none.bin", &back, &error));
  EXPECT_NE(error.find("none.bin: missing file"), std::string::npos) << error;
}

// The small room with a box between station 0 and the north wall: a known
// occluder for the occlusion metric.
class OccluderRoom : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    sim::RoomSpec spec = testing::SmallRoomSpec();
    sim::ObjectSpec box;
    box.kind = sim::ObjectKind::kBox;
    box.center = Eigen::Vector3d(kBoxCentre[0], kBoxCentre[1], kBoxCentre[2]);
    box.size = Eigen::Vector3d(kBoxSize[0], kBoxSize[1], kBoxSize[2]);
    box.temp_c = 30.0;
    spec.objects.push_back(box);
    world_ = new sim::World(spec);
    recording_ = new SimulatedRecording(SimulateRecording(*world_, 11));
    Dataset truth_posed = recording_->dataset;
    for (std::size_t s = 0; s < truth_posed.stations.size(); ++s)
      truth_posed.stations[s].T_data_scanner = recording_->T_data_station_true[s];
    dataset_ = new Dataset(std::move(truth_posed));
  }
  static void TearDownTestSuite() {
    delete dataset_;
    delete recording_;
    delete world_;
  }
  // Whether the segment a → b (room frame) crosses the box grown by `margin`.
  static bool CrossesBox(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double margin) {
    double t0 = 0.0, t1 = 1.0;
    for (int k = 0; k < 3; ++k) {
      const double lo = kBoxCentre[k] - 0.5 * kBoxSize[k] - margin;
      const double hi = kBoxCentre[k] + 0.5 * kBoxSize[k] + margin;
      const double d = b[k] - a[k];
      if (std::abs(d) < 1e-12) {
        if (a[k] < lo || a[k] > hi) return false;
        continue;
      }
      double ta = (lo - a[k]) / d, tb = (hi - a[k]) / d;
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
    }
    return t0 <= t1;
  }
  static constexpr double kBoxCentre[3] = {2.9, 3.1, 0.8};
  static constexpr double kBoxSize[3] = {0.8, 0.4, 1.6};
  static sim::World* world_;
  static SimulatedRecording* recording_;
  static Dataset* dataset_;  // the recording with the true poses
};
sim::World* OccluderRoom::world_ = nullptr;
SimulatedRecording* OccluderRoom::recording_ = nullptr;
Dataset* OccluderRoom::dataset_ = nullptr;

TEST_F(OccluderRoom, OcclusionErrorsMatchTheBoxShadowComputedAnalytically) {
  // Every point is declared coloured by every image of station 0: the metric
  // must flag exactly the wall points whose line of sight to a station-0
  // camera crosses the box (slab test in the room frame, independent of Embree).
  MappingResult mapping = MapThermal(*dataset_, MappingOptions());
  ASSERT_TRUE(mapping.ok) << mapping.failure;
  const std::size_t n = mapping.cloud.size();
  std::fill(mapping.seen.begin(), mapping.seen.end(), 1);
  std::fill(mapping.sources.begin(), mapping.sources.end(), 0);
  const std::size_t images = dataset_->stations[0].images.size();
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t v = 0; v < images; ++v)
      mapping.sources[i * mapping.source_words + v / 64] |= std::uint64_t{1} << (v % 64);
  const std::vector<std::uint8_t> occluded =
      OcclusionErrors(*world_, *recording_, mapping, 0.03, 2);
  ASSERT_EQ(occluded.size(), n);
  EXPECT_EQ(occluded, OcclusionErrors(*world_, *recording_, mapping, 0.03, 1));
  const Eigen::Isometry3d T_room_world = world_->T_world_room().inverse();
  std::vector<Eigen::Vector3d> centres_room;
  for (std::size_t k = 0; k < images; ++k)
    centres_room.push_back(T_room_world * world_->T_world_station(0) *
                           Eigen::AngleAxisd(dataset_->stations[0].images[k].head_angle_rad,
                                             Eigen::Vector3d::UnitZ()) *
                           recording_->camera_true.T_head_camera.translation());
  std::size_t shadow = 0, shadow_flagged = 0, clear = 0, clear_flagged = 0;
  std::size_t offset = 0;
  for (std::size_t s = 0; s < dataset_->stations.size(); ++s) {
    const ScanFrame& scan = dataset_->stations[s].scan;
    for (std::size_t i = 0; i < scan.points_scanner.size(); ++i) {
      if (recording_->truth[s][i].label != static_cast<std::uint8_t>(sim::SurfaceLabel::kWall))
        continue;
      const Eigen::Vector3d p_room = T_room_world * world_->T_world_station(static_cast<int>(s)) *
                                     scan.points_scanner[i].cast<double>();
      bool inside = false, outside = true;
      for (const Eigen::Vector3d& c : centres_room) {
        inside |= CrossesBox(c, p_room, -0.03);
        outside &= !CrossesBox(c, p_room, 0.03);
      }
      if (inside) {
        ++shadow;
        shadow_flagged += occluded[offset + i];
      } else if (outside) {
        ++clear;
        clear_flagged += occluded[offset + i];
      }
    }
    offset += scan.points_scanner.size();
  }
  std::cout << "box shadow: " << shadow_flagged << " of " << shadow
            << " flagged; clear: " << clear_flagged << " of " << clear << " flagged\n";
  EXPECT_GT(shadow, 100u);
  EXPECT_EQ(shadow_flagged, shadow);
  // The heater and the window reveals hide a few wall points too.
  EXPECT_LT(static_cast<double>(clear_flagged), 0.01 * static_cast<double>(clear));
}

TEST_F(OccluderRoom, MappingWithTheOcclusionTestColoursAlmostNothingItCannotSee) {
  auto rate = [&](bool occlusion_test) {
    MappingOptions options;
    options.occlusion_test = occlusion_test;
    // The test room's 1° scan needs discs of 4 pixels (1.2°) to close the depth buffer.
    options.splat_radius_px = 4;
    const MappingResult mapping = MapThermal(*dataset_, options);
    const std::vector<std::uint8_t> occluded = OcclusionErrors(*world_, *recording_, mapping);
    std::size_t coloured = 0, bad = 0;
    for (std::size_t i = 0; i < occluded.size(); ++i) {
      coloured += mapping.seen[i];
      bad += occluded[i];
      if (occluded[i]) {
        EXPECT_TRUE(mapping.seen[i]);
      }
    }
    return static_cast<double>(bad) / static_cast<double>(std::max<std::size_t>(coloured, 1));
  };
  const double with_test = rate(true), without_test = rate(false);
  std::cout << "occlusion error rate: " << with_test << " with the occlusion test, " << without_test
            << " without\n";
  EXPECT_GT(without_test, 0.02);
  EXPECT_LT(with_test, 0.02);
  EXPECT_LT(with_test, 0.5 * without_test);
}

TEST_F(OccluderRoom, DepthEdgesFlagTheBoxOutlineNotTheOpenWall) {
  const std::vector<std::uint8_t> edges = NearDepthEdges(*dataset_, 2.0, 0.05);
  std::size_t total = 0;
  for (const StationData& station : dataset_->stations) total += station.scan.points_scanner.size();
  ASSERT_EQ(edges.size(), total);
  // Box points: its outline is a depth edge seen from both stations, so a good
  // share of them are flagged; points on the floor far from everything are not.
  std::size_t box = 0, box_flagged = 0, floor = 0, floor_flagged = 0;
  std::size_t offset = 0;
  for (std::size_t s = 0; s < dataset_->stations.size(); ++s) {
    for (std::size_t i = 0; i < recording_->truth[s].size(); ++i) {
      const auto label = static_cast<sim::SurfaceLabel>(recording_->truth[s][i].label);
      if (label == sim::SurfaceLabel::kClutter) {
        ++box;
        box_flagged += edges[offset + i];
      } else if (label == sim::SurfaceLabel::kFloor) {
        ++floor;
        floor_flagged += edges[offset + i];
      }
    }
    offset += recording_->truth[s].size();
  }
  std::cout << "depth edges: box " << box_flagged << "/" << box << ", floor " << floor_flagged
            << "/" << floor << "\n";
  EXPECT_GT(box_flagged, box / 4);
  EXPECT_LT(floor_flagged, floor / 2);
  // A wider radius flags a superset.
  const std::vector<std::uint8_t> wider = NearDepthEdges(*dataset_, 4.0, 0.05);
  for (std::size_t i = 0; i < total; ++i)
    if (edges[i]) {
      ASSERT_TRUE(wider[i]) << i;
    }
}

}  // namespace
}  // namespace thermo::hw::simbackend
