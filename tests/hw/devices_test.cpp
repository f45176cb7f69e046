// One parameterized suite over every back-end of the device interfaces
// (devices.h): the analytic box-room double, the replay of a dataset folder
// written and read back, and the simulator. Each must deliver consistent
// scans, images at the requested head angles, identity odometry for station 0
// and the same data when acquired twice.
#include "thermo/hw/devices.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <memory>

#include "sim_test_util.h"
#include "test_util.h"
#include "thermo/hw/acquisition.h"
#include "thermo/hw/replay.h"
#include "thermo/hw/sim/sim_backend.h"

namespace thermo::hw {
namespace {

// A back-end under test: devices for a station plus the head angles to use.
struct Backend {
  virtual ~Backend() = default;
  virtual int stations() const = 0;
  virtual std::vector<double> HeadAngles() const = 0;
  virtual ScannerSettings Settings() const = 0;
  // Acquires station s through freshly made devices.
  virtual AcquisitionResult Acquire(int s) = 0;
};

struct SyntheticBackend : Backend {
  int stations() const override { return 2; }
  std::vector<double> HeadAngles() const override { return EvenHeadAngles(5); }
  ScannerSettings Settings() const override {
    ScannerSettings settings;
    settings.step_deg = 2.0;
    return settings;
  }
  AcquisitionResult Acquire(int s) override {
    synthetic::SyntheticStation station;
    station.room = testing::TestRoom();
    station.T_data_scanner = testing::TestStationPose(s);
    station.calibration = synthetic::TestCalibration();
    synthetic::SyntheticDevices devices(station);
    AcquisitionOptions options{Settings(), HeadAngles()};
    return AcquireStation(s, options, &devices.scanner(), &devices.head(), &devices.camera(),
                          &devices.poses());
  }
};

struct ReplayBackend : Backend {
  ReplayBackend() : dir("replay_backend") {
    std::string error;
    const Dataset recorded = testing::MakeSyntheticDataset(2, 2.0, 5);
    EXPECT_TRUE(WriteDataset(recorded, dir.path(), false, &error)) << error;
    EXPECT_TRUE(ReadDataset(dir.path(), &dataset, &error)) << error;
  }
  int stations() const override { return 2; }
  std::vector<double> HeadAngles() const override { return EvenHeadAngles(5); }
  ScannerSettings Settings() const override { return ScannerSettings(); }
  AcquisitionResult Acquire(int s) override {
    ReplayDevices devices(dataset, s);
    AcquisitionOptions options{Settings(), HeadAngles()};
    return AcquireStation(s, options, &devices.scanner(), &devices.head(), &devices.camera(),
                          &devices.poses());
  }
  testing::TempDir dir;
  Dataset dataset;
};

struct SimBackend : Backend {
  SimBackend() : world(testing::SmallRoomSpec()) {
    camera = sim::MakeCameraModel(world.spec().camera, 3);
  }
  int stations() const override { return 2; }
  std::vector<double> HeadAngles() const override {
    std::vector<double> angles;
    for (int k = 0; k < 3; ++k) angles.push_back(sim::HeadAngle(camera, k));
    return angles;
  }
  ScannerSettings Settings() const override {
    ScannerSettings settings;
    settings.step_deg = 2.0;
    return settings;
  }
  AcquisitionResult Acquire(int s) override {
    simbackend::SimDevices devices(world, s, camera, 3);
    AcquisitionOptions options{Settings(), HeadAngles()};
    return AcquireStation(s, options, &devices.scanner(), &devices.head(), &devices.camera(),
                          &devices.poses());
  }
  sim::World world;
  sim::CameraModel camera;
};

using BackendFactory = std::function<std::unique_ptr<Backend>()>;

class DeviceBackends : public ::testing::TestWithParam<std::pair<const char*, BackendFactory>> {
 protected:
  void SetUp() override { backend_ = GetParam().second(); }
  std::unique_ptr<Backend> backend_;
};

TEST_P(DeviceBackends, ScansAreConsistent) {
  for (int s = 0; s < backend_->stations(); ++s) {
    const AcquisitionResult result = backend_->Acquire(s);
    ASSERT_TRUE(result.ok) << result.failure;
    const ScanFrame& scan = result.station.scan;
    ASSERT_GT(scan.points_scanner.size(), 1000u);
    ASSERT_EQ(scan.reflectance.size(), scan.points_scanner.size());
    ASSERT_EQ(scan.row.size(), scan.points_scanner.size());
    ASSERT_EQ(scan.col.size(), scan.points_scanner.size());
    EXPECT_GT(scan.rows, 0u);
    EXPECT_GT(scan.cols, 0u);
    EXPECT_GE(scan.timestamp_end_s, scan.timestamp_start_s);
    for (std::size_t i = 0; i < scan.points_scanner.size(); ++i) {
      ASSERT_LT(scan.row[i], scan.rows);
      ASSERT_LT(scan.col[i], scan.cols);
      ASSERT_TRUE(scan.points_scanner[i].allFinite());
      ASSERT_GT(scan.points_scanner[i].norm(), 0.1f);
      ASSERT_GE(scan.reflectance[i], 0.0f);
      ASSERT_LE(scan.reflectance[i], 1.0f);
    }
  }
}

TEST_P(DeviceBackends, ImagesAreTakenAtTheRequestedHeadAngles) {
  const AcquisitionResult result = backend_->Acquire(1);
  ASSERT_TRUE(result.ok) << result.failure;
  const std::vector<double> angles = backend_->HeadAngles();
  ASSERT_EQ(result.station.images.size(), angles.size());
  double previous_time = -1e300;
  for (std::size_t k = 0; k < angles.size(); ++k) {
    const ThermalImage& image = result.station.images[k];
    EXPECT_EQ(image.head_angle_rad, angles[k]);
    ASSERT_EQ(image.raw.size(), static_cast<std::size_t>(image.width) * image.height);
    ASSERT_EQ(image.celsius.size(), image.raw.size());
    for (std::size_t i = 0; i < image.raw.size(); ++i)
      ASSERT_EQ(image.celsius[i], DecodeOptrisRaw(image.raw[i]));
    EXPECT_GT(image.timestamp_s, previous_time);
    previous_time = image.timestamp_s;
    // Indoor scenes: plausible temperatures.
    double mean = 0;
    for (float t : image.celsius) mean += t;
    mean /= image.celsius.size();
    EXPECT_GT(mean, -20.0);
    EXPECT_LT(mean, 60.0);
  }
}

TEST_P(DeviceBackends, OdometryOfStationZeroIsTheIdentity) {
  const AcquisitionResult first = backend_->Acquire(0);
  ASSERT_TRUE(first.ok) << first.failure;
  EXPECT_TRUE(first.station.T_data_scanner.isApprox(Eigen::Isometry3d::Identity(), 1e-15));
  const AcquisitionResult second = backend_->Acquire(1);
  ASSERT_TRUE(second.ok) << second.failure;
  EXPECT_FALSE(second.station.T_data_scanner.isApprox(Eigen::Isometry3d::Identity(), 1e-3));
}

TEST_P(DeviceBackends, AcquiringTwiceGivesTheSameData) {
  const AcquisitionResult a = backend_->Acquire(1);
  const AcquisitionResult b = backend_->Acquire(1);
  ASSERT_TRUE(a.ok && b.ok);
  EXPECT_EQ(a.station.scan.points_scanner, b.station.scan.points_scanner);
  EXPECT_EQ(a.station.scan.reflectance, b.station.scan.reflectance);
  ASSERT_EQ(a.station.images.size(), b.station.images.size());
  for (std::size_t k = 0; k < a.station.images.size(); ++k)
    EXPECT_EQ(a.station.images[k].raw, b.station.images[k].raw);
  EXPECT_EQ(a.station.T_data_scanner.matrix(), b.station.T_data_scanner.matrix());
}

INSTANTIATE_TEST_SUITE_P(
    AllBackends, DeviceBackends,
    ::testing::Values(
        std::make_pair("synthetic",
                       BackendFactory([] { return std::make_unique<SyntheticBackend>(); })),
        std::make_pair("replay", BackendFactory([] { return std::make_unique<ReplayBackend>(); })),
        std::make_pair("sim", BackendFactory([] { return std::make_unique<SimBackend>(); }))),
    [](const auto& info) { return std::string(info.param.first); });

TEST(ReplayDevices, CameraFailsForAHeadAngleThatWasNotRecorded) {
  const Dataset recorded = testing::MakeSyntheticDataset(1, 4.0, 3);
  ReplayDevices devices(recorded, 0);
  std::string error;
  ASSERT_TRUE(devices.head().TurnTo(0.123, &error));
  ThermalImage image;
  EXPECT_FALSE(devices.camera().Grab(&image, &error));
  EXPECT_NE(error.find("no image at head angle 0.123"), std::string::npos) << error;
  Eigen::Isometry3d T;
  EXPECT_FALSE(devices.poses().Odometry(4, &T, &error));
  EXPECT_NE(error.find("no station 4"), std::string::npos) << error;
}

TEST(Acquisition, DeviceFailureIsReportedWithItsStation) {
  synthetic::SyntheticStation station;
  station.room = testing::TestRoom();
  station.calibration = synthetic::TestCalibration();
  synthetic::SyntheticDevices devices(station);
  AcquisitionOptions options;
  options.scanner.step_deg = -1.0;
  const AcquisitionResult result = AcquireStation(3, options, &devices.scanner(), &devices.head(),
                                                  &devices.camera(), &devices.poses());
  EXPECT_FALSE(result.ok);
  EXPECT_NE(result.failure.find("station 3: scanner configuration"), std::string::npos)
      << result.failure;
  EXPECT_FALSE(AcquireStation(0, AcquisitionOptions(), nullptr, nullptr, nullptr, nullptr).ok);
}

}  // namespace
}  // namespace thermo::hw
