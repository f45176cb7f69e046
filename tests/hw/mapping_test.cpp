// Tests of thermal mapping (hw/src/mapping.cpp, camera_projection.cpp): the
// projection against cv::projectPoints, mapped temperatures against the
// analytic field of the box-room devices, seen flags against a brute-force
// ray-cast visibility oracle, the occlusion test, and thread-count independence.
#include "thermo/hw/mapping.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <opencv2/calib3d.hpp>
#include <random>
#include <string>
#include <vector>

#include "test_util.h"
#include "thermo/hw/camera_projection.h"
#include "thermo/hw/threedtk.h"

namespace thermo::hw {
namespace {

TEST(Projection, MatchesOpenCvProjectPoints) {
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    CameraCalibration calib = synthetic::TestCalibration();
    calib.K(0, 1) = 0.0;
    calib.distortion = {0.2 * u(rng), 0.1 * u(rng), 0.01 * u(rng), 0.01 * u(rng), 0.05 * u(rng)};
    std::vector<cv::Point3d> object;
    for (int i = 0; i < 50; ++i) object.emplace_back(0.3 * u(rng), 0.2 * u(rng), 2.0 + u(rng));
    cv::Mat K(3, 3, CV_64F), dist(1, 5, CV_64F);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) K.at<double>(r, c) = calib.K(r, c);
    for (int i = 0; i < 5; ++i) dist.at<double>(0, i) = calib.distortion[i];
    std::vector<cv::Point2d> image;
    cv::projectPoints(object, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, dist, image);
    for (std::size_t i = 0; i < object.size(); ++i) {
      Eigen::Vector2d uv;
      ASSERT_TRUE(ProjectPoint(calib, Eigen::Vector3d(object[i].x, object[i].y, object[i].z), &uv));
      EXPECT_NEAR(uv.x(), image[i].x, 1e-9);
      EXPECT_NEAR(uv.y(), image[i].y, 1e-9);
    }
  }
  Eigen::Vector2d uv;
  EXPECT_FALSE(ProjectPoint(synthetic::TestCalibration(), Eigen::Vector3d(0, 0, -1), &uv));
}

TEST(Projection, PixelRayInvertsProjection) {
  const CameraCalibration calib = synthetic::TestCalibration();
  for (double u = 0; u < 160; u += 13.7)
    for (double v = 0; v < 120; v += 11.3) {
      const Eigen::Vector3d ray = PixelRay(calib, Eigen::Vector2d(u, v));
      Eigen::Vector2d uv;
      ASSERT_TRUE(ProjectPoint(calib, 3.0 * ray, &uv));
      EXPECT_NEAR(uv.x(), u, 1e-9);
      EXPECT_NEAR(uv.y(), v, 1e-9);
    }
}

class SyntheticMapping : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { dataset_ = new Dataset(testing::MakeSyntheticDataset(2, 0.5)); }
  static void TearDownTestSuite() { delete dataset_; }
  static std::vector<float> TrueTemperatures(const MappingResult& result) {
    std::vector<float> truth;
    const synthetic::BoxRoom room = testing::TestRoom();
    for (const Eigen::Vector3f& p : result.cloud.points_data)
      truth.push_back(static_cast<float>(synthetic::Temperature(room, p.cast<double>())));
    return truth;
  }
  static Dataset* dataset_;
};
Dataset* SyntheticMapping::dataset_ = nullptr;

TEST_F(SyntheticMapping, MappedTemperaturesMatchTheAnalyticField) {
  const MappingResult result = MapThermal(*dataset_, MappingOptions());
  ASSERT_TRUE(result.ok) << result.failure;
  ASSERT_TRUE(result.cloud.IsConsistent());
  const MappingErrorStats stats = ComputeMappingErrorStats(result, TrueTemperatures(result));
  // 9 images of 23°×17° cover roughly 207° × 17° of the 360° × 100° scan.
  EXPECT_GT(stats.seen_fraction, 0.08);
  EXPECT_LT(stats.seen_fraction, 0.4);
  // Optris quantization is 0.1 K; bilinear sampling of a smooth field adds little.
  EXPECT_LT(stats.median_abs_error_k, 0.05);
  EXPECT_LT(stats.p90_abs_error_k, 0.15);
  EXPECT_LT(std::abs(stats.bias_k), 0.1);
  for (std::size_t i = 0; i < result.cloud.size(); ++i)
    ASSERT_EQ(result.seen[i] == 1, std::isfinite(result.cloud.temperature_c[i])) << i;
  // Points come in station order: station 0 first, each in scan order.
  const StationData& s1 = dataset_->stations[1];
  const std::size_t offset = dataset_->stations[0].scan.points_scanner.size();
  const Eigen::Vector3d expected = s1.T_data_scanner * s1.scan.points_scanner[5].cast<double>();
  EXPECT_LT((result.cloud.points_data[offset + 5].cast<double>() - expected).norm(), 1e-5);
  std::cout << "synthetic mapping: seen " << stats.seen_fraction << ", median |err| "
            << stats.median_abs_error_k << " K, p90 " << stats.p90_abs_error_k << " K\n";
}

TEST_F(SyntheticMapping, SeenFlagsAgreeWithRayCastVisibility) {
  MappingOptions options;
  options.cross_station = false;
  const MappingResult result = MapThermal(*dataset_, options);
  ASSERT_TRUE(result.ok) << result.failure;
  // Slow obvious oracle: a point is seen when it projects into one of its own
  // station's images and the ray from that camera hits it first.
  const synthetic::BoxRoom room = testing::TestRoom();
  std::size_t agree = 0, total = 0, offset = 0;
  for (std::size_t s = 0; s < dataset_->stations.size(); ++s) {
    const StationData& station = dataset_->stations[s];
    for (std::size_t i = 0; i < station.scan.points_scanner.size(); i += 7) {
      const Eigen::Vector3d p_data =
          station.T_data_scanner * station.scan.points_scanner[i].cast<double>();
      bool visible = false;
      for (std::size_t k = 0; k < station.images.size() && !visible; ++k) {
        const Eigen::Isometry3d T_data_camera =
            CameraPose(*dataset_, static_cast<int>(s), static_cast<int>(k));
        Eigen::Vector2d uv;
        const Eigen::Vector3d p_camera = T_data_camera.inverse() * p_data;
        if (!ProjectPoint(dataset_->calibration, p_camera, &uv) || uv.x() < -0.5 || uv.y() < -0.5 ||
            uv.x() >= 159.5 || uv.y() >= 119.5)
          continue;
        const Eigen::Vector3d dir = (p_data - T_data_camera.translation()).normalized();
        const double hit = synthetic::CastRay(room, T_data_camera.translation(), dir);
        visible = hit > (p_data - T_data_camera.translation()).norm() - 0.02;
      }
      agree += visible == (result.seen[offset + i] == 1);
      ++total;
    }
    offset += station.scan.points_scanner.size();
  }
  EXPECT_GT(static_cast<double>(agree) / total, 0.985) << agree << " of " << total;
}

TEST_F(SyntheticMapping, OcclusionTestKeepsHiddenWallsFromTheObstaclesColour) {
  MappingOptions with, without;
  without.occlusion_test = false;
  const MappingResult a = MapThermal(*dataset_, with);
  const MappingResult b = MapThermal(*dataset_, without);
  ASSERT_TRUE(a.ok && b.ok);
  const std::vector<float> truth = TrueTemperatures(a);
  auto large_errors = [&](const MappingResult& r) {
    std::size_t count = 0;
    for (std::size_t i = 0; i < truth.size(); ++i)
      count += r.seen[i] && std::abs(r.cloud.temperature_c[i] - truth[i]) > 3.0f;
    return count;
  };
  const std::size_t errors_with = large_errors(a), errors_without = large_errors(b);
  std::cout << "points off by > 3 K: " << errors_with << " with occlusion test, " << errors_without
            << " without\n";
  EXPECT_GT(errors_without, 200u);
  EXPECT_LT(errors_with * 10, errors_without);
}

TEST_F(SyntheticMapping, ResultDoesNotDependOnThreadCountOrFusionBreaksIt) {
  MappingOptions one, many;
  one.threads = 1;
  many.threads = 5;
  const MappingResult a = MapThermal(*dataset_, one);
  const MappingResult b = MapThermal(*dataset_, many);
  ASSERT_TRUE(a.ok && b.ok);
  EXPECT_EQ(a.seen, b.seen);
  ASSERT_EQ(a.cloud.size(), b.cloud.size());
  EXPECT_EQ(0, std::memcmp(a.cloud.temperature_c.data(), b.cloud.temperature_c.data(),
                           a.cloud.size() * sizeof(float)));
  MappingOptions central;
  central.fusion = FusionMode::kMostCentral;
  const MappingResult c = MapThermal(*dataset_, central);
  ASSERT_TRUE(c.ok);
  EXPECT_EQ(c.seen, a.seen);
  const MappingErrorStats stats = ComputeMappingErrorStats(c, TrueTemperatures(c));
  EXPECT_LT(stats.median_abs_error_k, 0.05);
}

TEST_F(SyntheticMapping, CrossStationColoursMorePoints) {
  MappingOptions own;
  own.cross_station = false;
  const MappingResult a = MapThermal(*dataset_, own);
  const MappingResult b = MapThermal(*dataset_, MappingOptions());
  const MappingErrorStats sa = ComputeMappingErrorStats(a, TrueTemperatures(a));
  const MappingErrorStats sb = ComputeMappingErrorStats(b, TrueTemperatures(b));
  EXPECT_GT(sb.seen, sa.seen);
  EXPECT_LT(sb.median_abs_error_k, 0.05);
}

// Coloured (point, view) pairs whose view cannot see the point: the ray from
// the view's camera centre hits a room or obstacle surface more than 2 cm
// before the point (slow obvious oracle over every coloured point).
std::pair<std::size_t, std::size_t> HiddenSources(const Dataset& dataset,
                                                  const synthetic::BoxRoom& room,
                                                  const MappingResult& result) {
  std::size_t hidden = 0, pairs = 0;
  for (std::size_t i = 0; i < result.cloud.size(); ++i)
    for (std::size_t v = 0; v < result.views.size(); ++v) {
      if (!result.ColouredBy(i, v)) continue;
      const Eigen::Vector3d centre =
          CameraPose(dataset, result.views[v].station, result.views[v].image).translation();
      const Eigen::Vector3d p_data = result.cloud.points_data[i].cast<double>();
      const double distance = (p_data - centre).norm();
      hidden += synthetic::CastRay(room, centre, (p_data - centre) / distance) < distance - 0.02;
      ++pairs;
    }
  return {hidden, pairs};
}

TEST(CrossStationMapping, ScanLineOfSightRejectsPointsBehindUnscannedSurfaces) {
  // A low obstacle whose top (0.03 m) lies between the scanners' heights (0 and
  // 0.05 m) and the cameras' (0.12 m above): no scan samples the top, so the depth buffers
  // are empty where each camera sees it, and the other station's points behind
  // it would take its colour without the imaging station's line-of-sight check.
  synthetic::BoxRoom room = testing::TestRoom();
  room.obstacle_min.x() = 0.6;
  room.obstacle_max.x() = 1.2;
  room.obstacle_max.z() = 0.03;
  const Dataset dataset = testing::MakeSyntheticDataset(2, 0.5, 9, room);
  MappingOptions without;
  without.cross_station_scan_check = false;
  const MappingResult a = MapThermal(dataset, MappingOptions());
  const MappingResult b = MapThermal(dataset, without);
  ASSERT_TRUE(a.ok && b.ok) << a.failure << b.failure;
  const auto [hidden_with, pairs_with] = HiddenSources(dataset, room, a);
  const auto [hidden_without, pairs_without] = HiddenSources(dataset, room, b);
  std::cout << "hidden sources: " << hidden_with << " of " << pairs_with << " with the check, "
            << hidden_without << " of " << pairs_without << " without\n";
  EXPECT_GT(hidden_without, 100u);  // the case is not trivial (measured 154 vs 10)
  EXPECT_LT(hidden_with * 10, hidden_without);
  EXPECT_LT(static_cast<double>(hidden_with), 0.002 * static_cast<double>(pairs_with));
  // The check costs few sources: only lines of sight the scan contradicts.
  EXPECT_GT(static_cast<double>(pairs_with), 0.9 * static_cast<double>(pairs_without));
}

TEST_F(SyntheticMapping, WrongCalibrationShiftsTemperatures) {
  // A 3° error in the mount must show up as larger mapping errors: the test can fail.
  Dataset wrong = *dataset_;
  wrong.calibration.T_head_camera.linear() =
      Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
      wrong.calibration.T_head_camera.linear();
  const MappingResult good = MapThermal(*dataset_, MappingOptions());
  const MappingResult bad = MapThermal(wrong, MappingOptions());
  const auto g = ComputeMappingErrorStats(good, TrueTemperatures(good));
  const auto b = ComputeMappingErrorStats(bad, TrueTemperatures(bad));
  EXPECT_GT(b.mean_abs_error_k, 3 * g.mean_abs_error_k);
}

TEST_F(SyntheticMapping, TemperatureOffsetIsSubtractedAndSourcesAreRecorded) {
  // A camera reading 0.7 K high, calibrated as such, maps to the same cloud as
  // a perfect one: every sample is corrected by the estimated offset.
  Dataset offset = *dataset_;
  for (StationData& station : offset.stations)
    for (ThermalImage& image : station.images)
      for (float& t : image.celsius) t += 0.75f;
  offset.calibration.temperature_offset_k = 0.75;
  const MappingResult plain = MapThermal(*dataset_, MappingOptions());
  const MappingResult corrected = MapThermal(offset, MappingOptions());
  ASSERT_TRUE(plain.ok && corrected.ok);
  EXPECT_EQ(plain.seen, corrected.seen);
  double worst = 0;
  for (std::size_t i = 0; i < plain.cloud.size(); ++i)
    if (plain.seen[i])
      worst = std::max(worst, std::abs(static_cast<double>(corrected.cloud.temperature_c[i]) -
                                       plain.cloud.temperature_c[i]));
  EXPECT_LT(worst, 1e-4);
  Dataset uncorrected = offset;
  uncorrected.calibration.temperature_offset_k = 0.0;
  const MappingResult shifted = MapThermal(uncorrected, MappingOptions());
  const auto stats = ComputeMappingErrorStats(shifted, TrueTemperatures(shifted));
  EXPECT_NEAR(stats.bias_k, 0.75, 0.1);
  // Sources: one bit per view, set exactly for seen points; the views list
  // every image in station order.
  ASSERT_EQ(plain.views.size(), 18u);
  EXPECT_EQ(plain.views[9].station, 1);
  EXPECT_EQ(plain.views[9].image, 0);
  ASSERT_EQ(plain.source_words, 1u);
  ASSERT_EQ(plain.sources.size(), plain.cloud.size());
  for (std::size_t i = 0; i < plain.cloud.size(); ++i)
    ASSERT_EQ(plain.seen[i] == 1, plain.sources[i] != 0) << i;
  MappingOptions central;
  central.fusion = FusionMode::kMostCentral;
  const MappingResult one = MapThermal(*dataset_, central);
  for (std::size_t i = 0; i < one.cloud.size(); ++i) {
    ASSERT_EQ(one.seen[i] == 1, __builtin_popcountll(one.sources[i]) == 1) << i;
    if (one.seen[i]) {
      ASSERT_NE(plain.sources[i] & one.sources[i], 0u) << i;
    }
  }
}

TEST_F(SyntheticMapping, InvalidInputFailsWithAMessage) {
  Dataset broken = *dataset_;
  broken.stations[1].images[2].celsius.resize(10);
  const MappingResult result = MapThermal(broken, MappingOptions());
  EXPECT_FALSE(result.ok);
  EXPECT_NE(result.failure.find("station 1 image 2"), std::string::npos) << result.failure;
  MappingOptions bad;
  bad.splat_radius_px = -1;
  EXPECT_FALSE(MapThermal(*dataset_, bad).ok);
}

TEST_F(SyntheticMapping, WritesMappedFolder) {
  testing::TempDir dir("mapped_folder");
  const MappingResult result = MapThermal(*dataset_, MappingOptions());
  std::string error;
  ASSERT_TRUE(WriteMappedFolder(*dataset_, result, dir.path(), &error)) << error;
  core::ThermalCloud cloud;
  std::vector<std::uint8_t> seen;
  ASSERT_TRUE(ReadMappedCloud(dir.path() / "mapped/cloud.ply", &cloud, &seen, &error)) << error;
  EXPECT_EQ(seen, result.seen);
  EXPECT_EQ(cloud.points_data, result.cloud.points_data);
  std::vector<threedtk::ColoredPoint> points;
  ASSERT_TRUE(threedtk::ReadUosRrgbt(dir.path() / "mapped/scan001.3d", &points, &error)) << error;
  const std::size_t offset = dataset_->stations[0].scan.points_scanner.size();
  ASSERT_EQ(points.size(), dataset_->stations[1].scan.points_scanner.size());
  for (std::size_t i = 0; i < points.size(); i += 101) {
    EXPECT_EQ(points[i].p_scanner, dataset_->stations[1].scan.points_scanner[i]);
    if (result.seen[offset + i]) {
      EXPECT_EQ(points[i].temperature_c, result.cloud.temperature_c[offset + i]);
    } else {
      EXPECT_TRUE(std::isnan(points[i].temperature_c));
    }
  }
}

}  // namespace
}  // namespace thermo::hw

namespace thermo::hw {
namespace {

// Fills a frame's raw values and their decoded temperatures.
void SetRaw(ThermalImage* image,
            const std::function<std::uint16_t(std::size_t, std::uint16_t)>& f) {
  for (std::size_t i = 0; i < image->raw.size(); ++i) {
    image->raw[i] = f(i, image->raw[i]);
    image->celsius[i] = DecodeOptrisRaw(image->raw[i]);
  }
}

TEST_F(SyntheticMapping, FaultyFramesAreDroppedAndHealthyFramesKept) {
  const MappingResult clean = MapThermal(*dataset_, MappingOptions());
  ASSERT_TRUE(clean.ok) << clean.failure;
  EXPECT_EQ(clean.frames_checked, clean.views.size());
  EXPECT_TRUE(clean.dropped_frames.empty()) << clean.dropped_frames.front().reason;
  Dataset faulty = *dataset_;
  SetRaw(&faulty.stations[0].images[2], [](std::size_t, std::uint16_t) { return 0; });
  SetRaw(&faulty.stations[0].images[4], [](std::size_t, std::uint16_t) { return 1200; });
  SetRaw(&faulty.stations[1].images[3],
         [](std::size_t i, std::uint16_t v) { return i % 3 == 0 ? std::uint16_t{65535} : v; });
  const MappingResult result = MapThermal(faulty, MappingOptions());
  ASSERT_TRUE(result.ok) << result.failure;
  std::vector<std::string> found;
  for (const DroppedFrame& f : result.dropped_frames)
    found.push_back(std::to_string(f.station) + "/" + std::to_string(f.image) + " " + f.reason);
  EXPECT_EQ(found, (std::vector<std::string>{"0/2 dead", "0/4 constant", "1/3 saturated"}));
  EXPECT_EQ(result.warnings.size(), 3u);
  // No point keeps a temperature from a dropped frame.
  for (std::size_t i = 0; i < result.cloud.size(); ++i) {
    for (const std::size_t v : {std::size_t{2}, std::size_t{4}})
      EXPECT_FALSE(result.ColouredBy(i, v));
  }
  // Without screening the dead frame's −100 °C reaches the cloud.
  MappingOptions unscreened;
  unscreened.screen_frames = false;
  const MappingResult raw = MapThermal(faulty, unscreened);
  float coldest = 0.0f;
  for (const float t : raw.cloud.temperature_c)
    if (std::isfinite(t)) coldest = std::min(coldest, t);
  EXPECT_LT(coldest, -50.0f);
}

// A frame 10 K warmer than the frames it overlaps (a camera that lost its
// offset) disagrees with them: dropped when it overlaps two or more frames,
// else (one overlapping frame: which one is wrong is unknown) both are kept
// with a warning naming it. Never another frame dropped.
TEST_F(SyntheticMapping, FrameThatDisagreesWithItsNeighboursIsDroppedOrWarned) {
  int dropped = 0;
  for (std::size_t k = 0; k < dataset_->stations[0].images.size(); ++k) {
    Dataset trial = *dataset_;
    SetRaw(&trial.stations[0].images[k],
           [](std::size_t, std::uint16_t v) { return static_cast<std::uint16_t>(v + 100); });
    const MappingResult result = MapThermal(trial, MappingOptions());
    ASSERT_TRUE(result.ok) << result.failure;
    for (const DroppedFrame& f : result.dropped_frames) {
      EXPECT_EQ(f.reason, "disagrees");
      EXPECT_EQ(f.station, 0);
      EXPECT_EQ(f.image, static_cast<int>(k));
      ++dropped;
    }
    const std::string stem = ImageStem(0, static_cast<int>(k));
    ASSERT_EQ(result.warnings.size(), 1u) << k;
    EXPECT_NE(result.warnings[0].find(stem), std::string::npos) << result.warnings[0];
  }
  EXPECT_GE(dropped, 1);
}

}  // namespace
}  // namespace thermo::hw
