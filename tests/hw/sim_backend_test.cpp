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
  EXPECT_EQ(recording_->dataset.board_views.size(), 12u);
  const CameraCalibration truth = ToCalibration(recording_->camera_true);
  EXPECT_NE(recording_->dataset.calibration.K, truth.K);  // estimated, not copied
  const CalibrationErrors errors = CompareCalibrations(recording_->dataset.calibration, truth);
  std::cout << "recording calibration: max pixel shift " << errors.max_pixel_shift_px
            << " px, focal " << errors.focal_px << " px, rotation " << errors.rotation_deg
            << " deg, translation " << errors.translation_m << " m\n";
  EXPECT_LT(errors.max_pixel_shift_px, 1.0);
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
  }
  EXPECT_EQ(read.calibration.K, recording_->dataset.calibration.K);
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

}  // namespace
}  // namespace thermo::hw::simbackend
