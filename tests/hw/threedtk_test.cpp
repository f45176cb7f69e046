// Tests of the 3DTK file boundary (hw/src/threedtk.cpp): the axis and unit
// conversion against hand-computed points, the pose convention against 3DTK's
// own EulerToMatrix4 written out, round trips, and errors naming file and line.
#include "thermo/hw/threedtk.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>
#include <sstream>

#include "test_util.h"

namespace thermo::hw::threedtk {
namespace {

constexpr double kPi = 3.14159265358979323846;

// 3DTK's EulerToMatrix4 (src/slam6d/globals.icc), column-major 4×4, angles in rad.
Eigen::Matrix4d EulerToMatrix4(const double* rPos, const double* rPosTheta) {
  const double sx = std::sin(rPosTheta[0]), cx = std::cos(rPosTheta[0]);
  const double sy = std::sin(rPosTheta[1]), cy = std::cos(rPosTheta[1]);
  const double sz = std::sin(rPosTheta[2]), cz = std::cos(rPosTheta[2]);
  double alignxf[16];
  alignxf[0] = cy * cz;
  alignxf[1] = sx * sy * cz + cx * sz;
  alignxf[2] = -cx * sy * cz + sx * sz;
  alignxf[3] = 0.0;
  alignxf[4] = -cy * sz;
  alignxf[5] = -sx * sy * sz + cx * cz;
  alignxf[6] = cx * sy * sz + sx * cz;
  alignxf[7] = 0.0;
  alignxf[8] = sy;
  alignxf[9] = -sx * cy;
  alignxf[10] = cx * cy;
  alignxf[11] = 0.0;
  alignxf[12] = rPos[0];
  alignxf[13] = rPos[1];
  alignxf[14] = rPos[2];
  alignxf[15] = 1;
  return Eigen::Map<Eigen::Matrix4d>(alignxf);  // Eigen is column-major too
}

Eigen::Isometry3d RandomPose(std::mt19937_64* rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::Vector3d axis(u(*rng), u(*rng), u(*rng));
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(3.0 * u(*rng), axis.normalized()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(5 * u(*rng), 5 * u(*rng), 2 * u(*rng));
  return T;
}

TEST(ThreeDtk, AxisConversionMatchesHandComputedPoint) {
  // x_3dtk = −100·y, y_3dtk = 100·z, z_3dtk = 100·x.
  const Eigen::Vector3d p_3dtk = ToThreeDtk(Eigen::Vector3d(1.0, 2.0, 3.0));
  EXPECT_DOUBLE_EQ(p_3dtk.x(), -200.0);
  EXPECT_DOUBLE_EQ(p_3dtk.y(), 300.0);
  EXPECT_DOUBLE_EQ(p_3dtk.z(), 100.0);
  const Eigen::Vector3d p = FromThreeDtk(Eigen::Vector3d(-200.0, 300.0, 100.0));
  EXPECT_DOUBLE_EQ(p.x(), 1.0);
  EXPECT_DOUBLE_EQ(p.y(), 2.0);
  EXPECT_DOUBLE_EQ(p.z(), 3.0);
}

TEST(ThreeDtk, ConversionFlipsHandedness) {
  const Eigen::Vector3d ex = ToThreeDtk(Eigen::Vector3d::UnitX());
  const Eigen::Vector3d ey = ToThreeDtk(Eigen::Vector3d::UnitY());
  const Eigen::Vector3d ez = ToThreeDtk(Eigen::Vector3d::UnitZ());
  // Right-handed x × y = z becomes x × y = −z in the left-handed 3DTK frame.
  EXPECT_TRUE((ex.cross(ey) / 100.0).isApprox(-ez));
}

TEST(ThreeDtk, YawBecomesNegativeRotationAboutY) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(30.0 * kPi / 180.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(1.0, 2.0, 3.0);
  const Pose pose = PoseToThreeDtk(T);
  EXPECT_NEAR(pose.euler_deg.x(), 0.0, 1e-12);
  EXPECT_NEAR(pose.euler_deg.y(), -30.0, 1e-12);
  EXPECT_NEAR(pose.euler_deg.z(), 0.0, 1e-12);
  EXPECT_NEAR(pose.position_cm.x(), -200.0, 1e-12);
  EXPECT_NEAR(pose.position_cm.y(), 300.0, 1e-12);
  EXPECT_NEAR(pose.position_cm.z(), 100.0, 1e-12);
}

TEST(ThreeDtk, PoseMatchesThreeDtkEulerToMatrix4) {
  // A point moved by T then converted equals the converted point moved by 3DTK's matrix.
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Isometry3d T = RandomPose(&rng);
    const Pose pose = PoseToThreeDtk(T);
    const Eigen::Vector3d theta = pose.euler_deg * (kPi / 180.0);
    const Eigen::Matrix4d M = EulerToMatrix4(pose.position_cm.data(), theta.data());
    const Eigen::Vector3d p(0.3, -1.2, 2.5);
    const Eigen::Vector3d expected = ToThreeDtk(T * p);
    const Eigen::Vector3d actual = (M * ToThreeDtk(p).homogeneous()).head<3>();
    EXPECT_LT((expected - actual).norm(), 1e-9) << "trial " << trial;
    EXPECT_GE(pose.euler_deg.y(), -90.0);
    EXPECT_LE(pose.euler_deg.y(), 90.0);
  }
}

TEST(ThreeDtk, PoseRoundTripsIncludingGimbalLock) {
  std::mt19937_64 rng(11);
  std::vector<Eigen::Isometry3d> poses;
  for (int i = 0; i < 100; ++i) poses.push_back(RandomPose(&rng));
  // R_3dtk = Rx(a)·Ry(90°)·Rz(c): gimbal lock.
  Pose lock;
  lock.euler_deg = Eigen::Vector3d(20.0, 90.0, 35.0);
  lock.position_cm = Eigen::Vector3d(1, 2, 3);
  poses.push_back(PoseFromThreeDtk(lock));
  for (const Eigen::Isometry3d& T : poses) {
    const Eigen::Isometry3d back = PoseFromThreeDtk(PoseToThreeDtk(T));
    EXPECT_LT((back.matrix() - T.matrix()).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(ThreeDtk, PoseFileRoundTripsAndHasTwoLinesOfThree) {
  testing::TempDir dir("pose");
  std::filesystem::create_directories(dir.path());
  std::mt19937_64 rng(3);
  const Eigen::Isometry3d T = RandomPose(&rng);
  const auto file = dir.path() / "scan001.pose";
  std::string error;
  ASSERT_TRUE(WritePoseFile(T, file, &error)) << error;
  std::ifstream in(file);
  std::string line;
  int lines = 0;
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    double v;
    int count = 0;
    while (fields >> v) ++count;
    EXPECT_EQ(count, 3);
    ++lines;
  }
  EXPECT_EQ(lines, 2);
  Eigen::Isometry3d back;
  ASSERT_TRUE(ReadPoseFile(file, &back, &error)) << error;
  EXPECT_LT((back.matrix() - T.matrix()).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(ThreeDtk, UosrWritesHandComputedLineAndRoundTripsBitExactly) {
  testing::TempDir dir("uosr");
  std::filesystem::create_directories(dir.path());
  ScanFrame scan;
  scan.points_scanner = {Eigen::Vector3f(1.25f, -0.5f, 0.75f)};
  scan.reflectance = {0.5f};
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<float> u(-30.0f, 30.0f);
  for (int i = 0; i < 2000; ++i) {
    scan.points_scanner.emplace_back(u(rng), u(rng), u(rng));
    scan.reflectance.push_back(std::abs(u(rng)) / 30.0f);
  }
  const auto file = dir.path() / "scan000.3d";
  std::string error;
  ASSERT_TRUE(WriteUosr(scan, file, &error)) << error;
  std::ifstream in(file);
  std::string first;
  std::getline(in, first);
  EXPECT_EQ(first, "50 75 125 0.5");
  ScanFrame back;
  ASSERT_TRUE(ReadUosr(file, &back, &error)) << error;
  ASSERT_EQ(back.points_scanner.size(), scan.points_scanner.size());
  for (std::size_t i = 0; i < scan.points_scanner.size(); ++i) {
    ASSERT_EQ(back.points_scanner[i], scan.points_scanner[i]) << i;
    ASSERT_EQ(back.reflectance[i], scan.reflectance[i]) << i;
  }
}

TEST(ThreeDtk, BadLineIsReportedWithFileAndLineNumber) {
  testing::TempDir dir("badline");
  std::filesystem::create_directories(dir.path());
  const auto file = dir.path() / "scan000.3d";
  std::ofstream(file) << "1 2 3 0.5\n4 5 6 0.5\n7 8 9\n";
  ScanFrame scan;
  std::string error;
  EXPECT_FALSE(ReadUosr(file, &scan, &error));
  EXPECT_NE(error.find(file.string() + ":3:"), std::string::npos) << error;
  std::ofstream(file) << "1 2 3 0.5\n1 2 x 0.5\n";
  EXPECT_FALSE(ReadUosr(file, &scan, &error));
  EXPECT_NE(error.find(file.string() + ":2:"), std::string::npos) << error;
  std::ofstream(file) << "1 2 3 0.5 7\n";
  EXPECT_FALSE(ReadUosr(file, &scan, &error));
  EXPECT_NE(error.find(file.string() + ":1:"), std::string::npos) << error;
  EXPECT_FALSE(ReadUosr(dir.path() / "missing.3d", &scan, &error));
  EXPECT_NE(error.find("missing.3d: missing file"), std::string::npos) << error;
  Eigen::Isometry3d T;
  std::ofstream(dir.path() / "bad.pose") << "1 2 3\n4 5\n";
  EXPECT_FALSE(ReadPoseFile(dir.path() / "bad.pose", &T, &error));
  EXPECT_NE(error.find("bad.pose:2:"), std::string::npos) << error;
}

TEST(ThreeDtk, UosRrgbtRoundTripsWithUnseenSentinel) {
  testing::TempDir dir("rrgbt");
  std::filesystem::create_directories(dir.path());
  std::vector<ColoredPoint> points(3);
  points[0].p_scanner = Eigen::Vector3f(1, 2, 3);
  points[0].reflectance = 0.25f;
  points[0].rgb = {10, 20, 30};
  points[0].temperature_c = 18.5f;
  points[1].p_scanner = Eigen::Vector3f(-1, 0.5f, 0);
  points[1].temperature_c = std::nanf("");
  points[1].rgb = {1, 2, 3};
  points[2].p_scanner = Eigen::Vector3f(0.1f, 0.2f, 0.3f);
  points[2].temperature_c = -5.25f;
  const auto file = dir.path() / "scan000.3d";
  std::string error;
  ASSERT_TRUE(WriteUosRrgbt(points, file, &error)) << error;
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "-200 300 100 0.25 10 20 30 18.5");
  std::getline(in, line);
  EXPECT_EQ(line, "-50 0 -100 0 0 0 0 -273.15");
  std::vector<ColoredPoint> back;
  ASSERT_TRUE(ReadUosRrgbt(file, &back, &error)) << error;
  ASSERT_EQ(back.size(), 3u);
  EXPECT_EQ(back[0].p_scanner, points[0].p_scanner);
  EXPECT_EQ(back[0].rgb, points[0].rgb);
  EXPECT_EQ(back[0].temperature_c, 18.5f);
  EXPECT_TRUE(std::isnan(back[1].temperature_c));
  EXPECT_EQ(back[2].temperature_c, -5.25f);
  std::ofstream(file) << "1 2 3 0.5 10 20 300 4\n";
  EXPECT_FALSE(ReadUosRrgbt(file, &back, &error));
  EXPECT_NE(error.find(":1:"), std::string::npos) << error;
}

}  // namespace
}  // namespace thermo::hw::threedtk
