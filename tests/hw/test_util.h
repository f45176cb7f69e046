// Shared helpers of the hw tests: a self-removing temporary folder and a small
// dataset acquired from the analytic box-room devices.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "thermo/hw/acquisition.h"
#include "thermo/hw/synthetic_devices.h"

namespace thermo::hw::testing {

class TempDir {
 public:
  explicit TempDir(const std::string& tag) {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name =
        tag + "_" + (info ? std::string(info->name()) : "x") + "_" + std::to_string(::getpid());
    for (char& c : name)
      if (c == '/') c = '_';
    path_ = std::filesystem::temp_directory_path() / ("thermo_hw_" + name);
    std::filesystem::remove_all(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

inline synthetic::BoxRoom TestRoom() {
  synthetic::BoxRoom room;
  room.obstacle_min = Eigen::Vector3d(1.2, -0.6, -1.1);
  room.obstacle_max = Eigen::Vector3d(1.8, 0.4, 0.2);
  return room;
}

// Station poses inside TestRoom(): station 0 at the origin of D.
inline Eigen::Isometry3d TestStationPose(int station) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  if (station == 1) {
    T.linear() = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    T.translation() = Eigen::Vector3d(-0.8, 1.0, 0.05);
  } else if (station >= 2) {
    T.linear() = Eigen::AngleAxisd(-0.3 * station, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    T.translation() = Eigen::Vector3d(0.5, -0.7, -0.02);
  }
  return T;
}

// A dataset of `stations` stations acquired from the synthetic devices.
// room: TestRoom() unless given.
inline Dataset MakeSyntheticDataset(int stations, double step_deg, int images = 9,
                                    const synthetic::BoxRoom& room = TestRoom()) {
  Dataset dataset;
  dataset.name = "synthetic_box";
  dataset.seed = 18446744073709551557ull;  // larger than any int: tests the seed text
  dataset.calibration = synthetic::TestCalibration();
  for (int s = 0; s < stations; ++s) {
    synthetic::SyntheticStation station;
    station.room = room;
    station.T_data_scanner = TestStationPose(s);
    station.calibration = dataset.calibration;
    station.scan_step_deg = step_deg;
    synthetic::SyntheticDevices devices(station);
    AcquisitionOptions options;
    options.scanner.step_deg = step_deg;
    options.head_angles_rad = EvenHeadAngles(images);
    AcquisitionResult result = AcquireStation(s, options, &devices.scanner(), &devices.head(),
                                              &devices.camera(), &devices.poses());
    EXPECT_TRUE(result.ok) << result.failure;
    dataset.stations.push_back(std::move(result.station));
  }
  return dataset;
}

}  // namespace thermo::hw::testing
