// Tests of the camera model half of sim/src/thermal_camera.cpp: lens presets,
// projection against cv::projectPoints, the distortion inverse, the head mount,
// head angles, Optris encoding and quantization, and the NETD noise statistics
// of the sensor stage (ApplySensor, the real noise code RenderThermal runs).
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/calib3d.hpp>
#include <random>
#include <stdexcept>
#include <vector>

#include "thermo/sim/thermal_camera.h"

namespace thermo::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

CameraModel Model(const std::string& lens, std::uint64_t seed = 5) {
  CameraSpec spec;
  spec.lens = lens;
  return MakeCameraModel(spec, seed);
}

TEST(CameraModelTest, LensPresetsGiveTheirFieldsOfView) {
  const std::vector<std::string> presets = LensPresets();
  ASSERT_EQ(presets.size(), 4u);
  EXPECT_EQ(presets[0], "23x17");
  for (const std::string& lens : presets) {
    const CameraModel c = Model(lens);
    const double hfov = std::stod(lens.substr(0, lens.find('x')));
    const double vfov = std::stod(lens.substr(lens.find('x') + 1));
    EXPECT_EQ(c.width, 160);
    EXPECT_EQ(c.height, 120);
    EXPECT_NEAR(c.fx, 80.0 / std::tan(hfov * kPi / 360.0), 0.0101 * c.fx) << lens;
    EXPECT_NEAR(c.fy, 60.0 / std::tan(vfov * kPi / 360.0), 0.0101 * c.fy) << lens;
    EXPECT_NEAR(c.cx, 79.5, 1.5);
    EXPECT_NEAR(c.cy, 59.5, 1.5);
    EXPECT_LT(std::abs(c.offset_k), 1.0);
    // Distortion at the image corner stays small: < 2 % for the default, < 15 % wide.
    const double r2 = std::pow(80.0 / c.fx, 2) + std::pow(60.0 / c.fy, 2);
    const double radial = std::abs(c.distortion[0] * r2 + c.distortion[1] * r2 * r2);
    EXPECT_LT(radial, lens == "72x52" ? 0.15 : (lens == "48x37" ? 0.05 : 0.02)) << lens;
  }
  // The narrow lens has less distortion than the default, the wide ones more.
  EXPECT_LT(std::abs(Model("6x5").distortion[0]), std::abs(Model("23x17").distortion[0]));
  EXPECT_GT(std::abs(Model("48x37").distortion[0]), std::abs(Model("23x17").distortion[0]));
}

TEST(CameraModelTest, UnknownLensAndBadSpecsAreRejected) {
  CameraSpec spec;
  spec.lens = "30x20";
  try {
    MakeCameraModel(spec, 0);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("30x20"), std::string::npos) << what;
    EXPECT_NE(what.find("23x17"), std::string::npos) << what;
  }
  spec = CameraSpec();
  spec.images_per_turn = 0;
  EXPECT_THROW(MakeCameraModel(spec, 0), std::invalid_argument);
}

TEST(CameraModelTest, SeededAndDeterministic) {
  const CameraModel a = Model("23x17", 9), b = Model("23x17", 9), c = Model("23x17", 10);
  EXPECT_EQ(a.fx, b.fx);
  EXPECT_EQ(a.cx, b.cx);
  EXPECT_EQ(a.offset_k, b.offset_k);
  EXPECT_TRUE(a.T_head_camera.isApprox(b.T_head_camera, 0.0));
  EXPECT_NE(a.cx, c.cx);
  EXPECT_NE(a.offset_k, c.offset_k);
}

TEST(CameraModelTest, ProjectPointMatchesOpenCv) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> xy(-0.7, 0.7), z(0.5, 20.0);
  for (const std::string& lens : LensPresets()) {
    const CameraModel c = Model(lens, 17);
    std::vector<cv::Point3d> points;
    for (int i = 0; i < 500; ++i) {
      const double depth = z(rng);
      points.emplace_back(xy(rng) * depth, xy(rng) * depth * 0.75, depth);
    }
    const cv::Matx33d K(c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1);
    const std::vector<double> dist(c.distortion.begin(), c.distortion.end());
    std::vector<cv::Point2d> pixels;
    cv::projectPoints(points, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, dist, pixels);
    for (std::size_t i = 0; i < points.size(); ++i) {
      const Eigen::Vector2d uv = ProjectPoint(c, {points[i].x, points[i].y, points[i].z});
      EXPECT_NEAR(uv.x(), pixels[i].x, 0.01) << lens;
      EXPECT_NEAR(uv.y(), pixels[i].y, 0.01) << lens;
    }
  }
  EXPECT_TRUE(std::isnan(ProjectPoint(Model("23x17"), {0, 0, -1}).x()));
}

TEST(CameraModelTest, PixelRayInvertsTheDistortion) {
  for (const std::string& lens : LensPresets()) {
    const CameraModel c = Model(lens, 3);
    double worst = 0;
    for (double v = -0.5; v <= 119.5; v += 7.0) {
      for (double u = -0.5; u <= 159.5; u += 5.0) {
        const Eigen::Vector3d ray = PixelRay(c, u, v);
        EXPECT_NEAR(ray.norm(), 1.0, 1e-12);
        const Eigen::Vector2d back = ProjectPoint(c, 3.0 * ray);
        worst = std::max(worst, (back - Eigen::Vector2d(u, v)).norm());
      }
    }
    EXPECT_LT(worst, 1e-6) << lens;
  }
  // Without distortion the ray is the plain pinhole ray.
  CameraModel c = Model("23x17");
  c.distortion = {};
  const Eigen::Vector3d ray = PixelRay(c, 10.0, 100.0);
  EXPECT_NEAR(ray.x() / ray.z(), (10.0 - c.cx) / c.fx, 1e-14);
  EXPECT_NEAR(ray.y() / ray.z(), (100.0 - c.cy) / c.fy, 1e-14);
}

TEST(CameraModelTest, MountLooksAlongHeadXWithSmallMisalignment) {
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    const CameraModel c = Model("23x17", seed);
    const Eigen::Matrix3d R = c.T_head_camera.linear();
    EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
    auto angle = [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
      return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) * 180.0 / kPi;
    };
    EXPECT_LE(angle(R.col(2), Eigen::Vector3d::UnitX()), 0.5 + 1e-9);   // z → +x
    EXPECT_LE(angle(R.col(0), -Eigen::Vector3d::UnitY()), 0.5 + 1e-9);  // x → −y
    EXPECT_LE(angle(R.col(1), -Eigen::Vector3d::UnitZ()), 0.5 + 1e-9);  // y → −z
    EXPECT_NEAR(c.T_head_camera.translation().z(), 0.12, 0.0051);
    EXPECT_LT(c.T_head_camera.translation().head<2>().norm(), 0.0072);
  }
}

TEST(CameraModelTest, HeadAnglesSplitTheTurn) {
  CameraModel c = Model("23x17");
  ASSERT_EQ(c.images_per_turn, 9);
  EXPECT_DOUBLE_EQ(HeadAngle(c, 0), 0.0);
  EXPECT_NEAR(HeadAngle(c, 3), 2.0 * kPi / 3.0, 1e-12);
  EXPECT_NEAR(HeadAngle(c, 9), 2.0 * kPi, 1e-12);
}

TEST(OptrisEncodingTest, RoundTripsExactly) {
  for (int raw = 800; raw <= 2000; ++raw) {
    const auto r = static_cast<std::uint16_t>(raw);
    EXPECT_EQ(EncodeOptris(DecodeOptris(r)), r);
  }
  EXPECT_EQ(EncodeOptris(21.34), 1213);
  EXPECT_EQ(EncodeOptris(-20.0), 800);
  EXPECT_DOUBLE_EQ(DecodeOptris(1213), 21.3);
  EXPECT_THROW(EncodeOptris(std::nan("")), std::invalid_argument);
}

CameraModel TinyCamera(double netd, bool noise) {
  CameraModel c = Model("23x17");
  c.width = 16;
  c.height = 12;
  c.netd_k = netd;
  c.noise = noise;
  c.offset_k = 0.0;
  return c;
}

TEST(SensorTest, QuantizesClipsAndEncodes) {
  CameraModel c = TinyCamera(0.08, false);
  c.offset_k = 0.25;
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> temp(-40.0, 130.0);
  std::vector<double> apparent(16 * 12);
  for (double& t : apparent) t = temp(rng);
  const ThermalFrame frame = ApplySensor(c, apparent, 0);
  ASSERT_EQ(frame.celsius.size(), apparent.size());
  for (std::size_t i = 0; i < apparent.size(); ++i) {
    const double expected =
        std::clamp(std::round(10.0 * (apparent[i] + 0.25)) / 10.0, -20.0, 100.0);
    EXPECT_NEAR(frame.celsius[i], expected, 1e-5);
    EXPECT_EQ(frame.raw[i], EncodeOptris(expected));
    EXPECT_EQ(static_cast<float>(DecodeOptris(frame.raw[i])), frame.celsius[i]);
  }
  EXPECT_THROW(ApplySensor(c, std::vector<double>(10), 0), std::invalid_argument);
}

// Per-pixel temporal standard deviation over many frames of a static scene.
std::vector<double> TemporalStd(const CameraModel& c, const std::vector<double>& apparent,
                                int frames) {
  std::vector<double> sum(apparent.size()), sum2(apparent.size());
  for (int k = 0; k < frames; ++k) {
    const ThermalFrame f = ApplySensor(c, apparent, 1000 + static_cast<std::uint64_t>(k));
    for (std::size_t i = 0; i < apparent.size(); ++i) {
      const double d = f.celsius[i] - apparent[i];
      sum[i] += d;
      sum2[i] += d * d;
    }
  }
  std::vector<double> std_k(apparent.size());
  for (std::size_t i = 0; i < apparent.size(); ++i) {
    const double mean = sum[i] / frames;
    std_k[i] = std::sqrt(std::max(sum2[i] / frames - mean * mean, 0.0));
  }
  return std_k;
}

TEST(SensorTest, TemporalNoiseEqualsNetd) {
  std::vector<double> apparent(16 * 12);
  for (std::size_t i = 0; i < apparent.size(); ++i)
    apparent[i] = 15.0 + 0.0137 * static_cast<double>(i);
  for (double netd : {0.08, 0.2}) {
    const std::vector<double> s = TemporalStd(TinyCamera(netd, true), apparent, 10000);
    // Quantization to 0.1 °C adds 0.1²/12 of variance on top of NETD².
    const double expected = std::sqrt(netd * netd + 0.01 / 12.0);
    double mean = 0;
    for (double v : s) {
      EXPECT_NEAR(v, netd, 0.1 * netd);
      EXPECT_NEAR(v, expected, 0.04 * expected);
      mean += v / static_cast<double>(s.size());
    }
    EXPECT_NEAR(mean, expected, 0.01 * expected) << netd;
  }
  // Noise off: every frame is identical and within half a step of the truth.
  const std::vector<double> quiet = TemporalStd(TinyCamera(0.08, false), apparent, 50);
  for (double v : quiet) EXPECT_LT(v, 1e-6);
}

TEST(SensorTest, NoiseIsSeededAndUncorrelated) {
  const CameraModel c = TinyCamera(0.5, true);
  const std::vector<double> apparent(16 * 12, 20.0);
  const ThermalFrame a = ApplySensor(c, apparent, 77), b = ApplySensor(c, apparent, 77);
  const ThermalFrame other = ApplySensor(c, apparent, 78);
  EXPECT_EQ(a.raw, b.raw);
  EXPECT_NE(a.raw, other.raw);
  // Neighbouring pixels and consecutive frames are uncorrelated.
  double xy = 0, xx = 0, ab = 0;
  for (int k = 0; k < 200; ++k) {
    const ThermalFrame f = ApplySensor(c, apparent, static_cast<std::uint64_t>(k));
    const ThermalFrame g = ApplySensor(c, apparent, static_cast<std::uint64_t>(k + 1000));
    for (std::size_t i = 0; i + 1 < f.celsius.size(); ++i) {
      const double d0 = f.celsius[i] - 20.0, d1 = f.celsius[i + 1] - 20.0;
      xy += d0 * d1;
      xx += d0 * d0;
      ab += d0 * (g.celsius[i] - 20.0);
    }
  }
  EXPECT_LT(std::abs(xy / xx), 0.03);
  EXPECT_LT(std::abs(ab / xx), 0.03);
}

}  // namespace
}  // namespace thermo::sim
