// Tests of point-to-plane ICP registration (hw/src/registration.cpp): from
// perturbed odometry back to the true poses, on the analytic box room and on
// a simulated room with the scanner's noise; thread-count independence and
// the failure for scans that do not overlap.
#include "thermo/hw/registration.h"

#include <gtest/gtest.h>

#include <cmath>

#include "sim_test_util.h"
#include "test_util.h"
#include "thermo/hw/sim/sim_backend.h"

namespace thermo::hw {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct PoseError {
  double translation_m;
  double rotation_deg;
};

PoseError ErrorOf(const Eigen::Isometry3d& estimate, const Eigen::Isometry3d& truth) {
  const Eigen::Isometry3d d = truth.inverse() * estimate;
  return {d.translation().norm(), Eigen::AngleAxisd(d.linear()).angle() * 180.0 / kPi};
}

Eigen::Isometry3d Perturbation(double yaw_deg, const Eigen::Vector3d& axis,
                               const Eigen::Vector3d& t) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw_deg * kPi / 180.0, axis.normalized()).toRotationMatrix();
  T.translation() = t;
  return T;
}

TEST(Registration, RecoversTruePosesInTheBoxRoom) {
  Dataset dataset = testing::MakeSyntheticDataset(3, 1.0, 1);
  std::vector<Eigen::Isometry3d> truth;
  for (const auto& s : dataset.stations) truth.push_back(s.T_data_scanner);
  dataset.stations[1].T_data_scanner = truth[1] * Perturbation(1.5, Eigen::Vector3d(0.2, 0.1, 1),
                                                               Eigen::Vector3d(0.06, -0.04, 0.02));
  dataset.stations[2].T_data_scanner = truth[2] * Perturbation(-1.0, Eigen::Vector3d(-0.1, 0.3, 1),
                                                               Eigen::Vector3d(-0.05, 0.03, -0.01));
  const RegistrationResult result = RegisterStations(dataset, RegistrationOptions());
  ASSERT_TRUE(result.ok) << result.failure;
  for (std::size_t s = 1; s < 3; ++s) {
    const PoseError before = ErrorOf(dataset.stations[s].T_data_scanner, truth[s]);
    const PoseError after = ErrorOf(result.stations[s].T_data_scanner, truth[s]);
    std::cout << "box room station " << s << ": " << before.translation_m << " m, "
              << before.rotation_deg << " deg -> " << after.translation_m << " m, "
              << after.rotation_deg << " deg in " << result.stations[s].iterations
              << " iterations\n";
    EXPECT_LT(after.translation_m, 0.003);
    EXPECT_LT(after.rotation_deg, 0.03);
  }
  EXPECT_TRUE(result.stations[0].T_data_scanner.isApprox(Eigen::Isometry3d::Identity(), 0));
  const Dataset registered = WithRegisteredPoses(dataset, result);
  EXPECT_EQ(registered.stations[2].T_data_scanner.matrix(),
            result.stations[2].T_data_scanner.matrix());
}

TEST(Registration, ImprovesNoisyOdometryInASimulatedRoom) {
  sim::RoomSpec spec = testing::SmallRoomSpec();
  spec.pose_noise_translation_m = 0.03;
  spec.pose_noise_rotation_deg = 1.0;
  const sim::World world(spec);
  const simbackend::SimulatedRecording recording = simbackend::SimulateRecording(world, 11);
  RegistrationOptions one_thread;
  one_thread.threads = 1;
  const RegistrationResult result = RegisterStations(recording.dataset, one_thread);
  ASSERT_TRUE(result.ok) << result.failure;
  const PoseError before =
      ErrorOf(recording.dataset.stations[1].T_data_scanner, recording.T_data_station_true[1]);
  const PoseError after =
      ErrorOf(result.stations[1].T_data_scanner, recording.T_data_station_true[1]);
  std::cout << "simulated room: odometry " << before.translation_m << " m, " << before.rotation_deg
            << " deg -> ICP " << after.translation_m << " m, " << after.rotation_deg << " deg, rms "
            << result.stations[1].rms_m << " m\n";
  EXPECT_LT(after.translation_m, 0.01);
  EXPECT_LT(after.rotation_deg, 0.1);
  EXPECT_LT(after.translation_m, 0.5 * before.translation_m);
  RegistrationOptions three_threads;
  three_threads.threads = 3;
  const RegistrationResult again = RegisterStations(recording.dataset, three_threads);
  ASSERT_TRUE(again.ok);
  EXPECT_EQ(again.stations[1].T_data_scanner.matrix(), result.stations[1].T_data_scanner.matrix());
}

TEST(Registration, FailsClearlyWithoutOverlap) {
  Dataset dataset = testing::MakeSyntheticDataset(2, 2.0, 1);
  dataset.stations[1].T_data_scanner.translation() += Eigen::Vector3d(100, 0, 0);
  const RegistrationResult result = RegisterStations(dataset, RegistrationOptions());
  EXPECT_FALSE(result.ok);
  EXPECT_NE(result.failure.find("station 1 has only"), std::string::npos) << result.failure;
  RegistrationOptions bad;
  bad.voxel_m = 0;
  EXPECT_FALSE(RegisterStations(dataset, bad).ok);
}

}  // namespace
}  // namespace thermo::hw
