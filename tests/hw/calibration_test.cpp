// Tests of the light-bulb board calibration (hw/src/calibration.cpp) on the
// simulated board session (hw/sim/src/board_session.cpp): blob centroids and
// the scan's board pose against the simulator's truth, and the calibrated
// camera against the true camera model (and against the datasheet guess).
#include "thermo/hw/calibration.h"

#include <gtest/gtest.h>

#include <cmath>

#include "thermo/hw/camera_projection.h"
#include "thermo/hw/sim/sim_backend.h"

namespace thermo::hw {
namespace {

constexpr double kPi = 3.14159265358979323846;

class BoardCalibration : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    spec_ = new sim::CameraSpec();
    camera_ = new sim::CameraModel(sim::MakeCameraModel(*spec_, 1234));
    session_ = new simbackend::BoardSession(simbackend::SimulateBoardSession(
        *camera_, sim::ScannerSpec(), simbackend::BoardSessionOptions(), 99));
  }
  static void TearDownTestSuite() {
    delete session_;
    delete camera_;
    delete spec_;
  }
  static CalibrationOptions Options() {
    CalibrationOptions options;
    options.initial = simbackend::DatasheetCalibration(*spec_);
    return options;
  }
  static sim::CameraSpec* spec_;
  static sim::CameraModel* camera_;
  static simbackend::BoardSession* session_;
};
sim::CameraSpec* BoardCalibration::spec_ = nullptr;
sim::CameraModel* BoardCalibration::camera_ = nullptr;
simbackend::BoardSession* BoardCalibration::session_ = nullptr;

TEST(BoardGeometry, BulbGridIsCentredWithTheSpacing) {
  const std::vector<Eigen::Vector3d> bulbs = BulbPositionsBoard(BoardGeometry());
  ASSERT_EQ(bulbs.size(), 30u);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& b : bulbs) mean += b;
  EXPECT_LT(mean.norm(), 1e-12);
  EXPECT_NEAR((bulbs[1] - bulbs[0]).norm(), 0.10, 1e-12);
  EXPECT_NEAR((bulbs[6] - bulbs[0]).norm(), 0.10, 1e-12);
}

TEST_F(BoardCalibration, BlobCentroidsLieOnTheTrueBulbProjections) {
  const CameraCalibration truth = simbackend::ToCalibration(*camera_);
  const std::vector<Eigen::Vector3d> bulbs = BulbPositionsBoard(BoardGeometry());
  double worst = 0;
  for (std::size_t v = 0; v < session_->views.size(); ++v) {
    const BoardView& view = session_->views[v];
    std::vector<Eigen::Vector2d> blobs;
    std::string error;
    ASSERT_TRUE(DetectBulbBlobs(view.image, Options(), &blobs, &error)) << error;
    EXPECT_EQ(blobs.size(), 30u) << "view " << v;
    const Eigen::Isometry3d T_camera_scanner =
        (Eigen::AngleAxisd(view.image.head_angle_rad, Eigen::Vector3d::UnitZ()) *
         truth.T_head_camera)
            .inverse();
    for (const Eigen::Vector2d& blob : blobs) {
      double nearest = 1e300;
      for (const auto& b : bulbs) {
        Eigen::Vector2d uv;
        ProjectPoint(truth, T_camera_scanner * session_->T_scanner_board_true[v] * b, &uv);
        nearest = std::min(nearest, (uv - blob).norm());
      }
      worst = std::max(worst, nearest);
    }
  }
  std::cout << "worst blob centroid error " << worst << " px\n";
  EXPECT_LT(worst, 0.35);
}

TEST_F(BoardCalibration, BoardPoseFromTheScanMatchesTheTruth) {
  for (std::size_t v = 0; v < session_->views.size(); ++v) {
    Eigen::Isometry3d T;
    double rms = 0;
    std::string error;
    ASSERT_TRUE(FitBoardInScan(session_->views[v].scan, BoardGeometry(), &T, &rms, &error))
        << error;
    const Eigen::Isometry3d& truth = session_->T_scanner_board_true[v];
    EXPECT_LT((T.translation() - truth.translation()).norm(), 0.006) << "view " << v;
    const double normal_deg =
        std::acos(std::min(1.0, T.linear().col(2).dot(truth.linear().col(2)))) * 180 / kPi;
    EXPECT_LT(normal_deg, 0.3) << "view " << v;
    const double x_deg =
        std::acos(std::min(1.0, std::abs(T.linear().col(0).dot(truth.linear().col(0))))) * 180 /
        kPi;
    EXPECT_LT(x_deg, 0.6) << "view " << v;
    EXPECT_LT(rms, 0.005);
  }
  ScanFrame few;
  few.points_scanner.resize(10, Eigen::Vector3f(1, 0, 0));
  Eigen::Isometry3d T;
  double rms;
  std::string error;
  EXPECT_FALSE(FitBoardInScan(few, BoardGeometry(), &T, &rms, &error));
  EXPECT_NE(error.find("at least 50"), std::string::npos) << error;
}

TEST_F(BoardCalibration, CalibrationRecoversTheTrueCamera) {
  const CalibrationResult result = CalibrateCamera(session_->views, Options());
  ASSERT_TRUE(result.ok) << result.failure;
  EXPECT_GE(result.views_used, 10);
  const CameraCalibration truth = simbackend::ToCalibration(*camera_);
  const CalibrationErrors before = CompareCalibrations(Options().initial, truth);
  const CalibrationErrors after = CompareCalibrations(result.calibration, truth);
  std::cout << "calibration: rms " << result.rms_px << " px (OpenCV init " << result.opencv_rms_px
            << "); focal " << before.focal_px << " -> " << after.focal_px << " px, principal "
            << before.principal_px << " -> " << after.principal_px << " px, translation "
            << before.translation_m << " -> " << after.translation_m << " m, rotation "
            << before.rotation_deg << " -> " << after.rotation_deg << " deg, max shift at 3 m "
            << before.max_pixel_shift_px << " -> " << after.max_pixel_shift_px << " px\n";
  EXPECT_LT(result.rms_px, 0.5);
  EXPECT_LT(after.focal_px, 1.0);
  EXPECT_LT(after.focal_px, 0.5 * before.focal_px);
  // With a narrow lens a principal point shift δ and a mount rotation δ/fx are
  // nearly the same image motion (only distortion and perspective tell them
  // apart), so each alone is weakly determined; their combination, the pixel
  // shift below, is what mapping needs and is tightly determined.
  EXPECT_LT(after.principal_px, 2.0);
  EXPECT_LT(after.rotation_deg, 0.5);
  EXPECT_LT(after.translation_m, 0.01);
  EXPECT_LT(after.max_pixel_shift_px, 1.0);
  EXPECT_LT(after.max_pixel_shift_px, 0.5 * before.max_pixel_shift_px);
  // Temperature offset against the panel's contact-thermometer reference: the
  // camera's offset (drawn within ±1 K) recovered within 0.05 K (thermometer
  // 0.05 K per view, NETD 0.08 K and 0.1 K steps averaged over ~240 samples).
  std::cout << "offset: true " << camera_->offset_k << " K, estimated "
            << result.calibration.temperature_offset_k << " K from " << result.offset_samples
            << " samples in " << result.offset_views << " views (MAD " << result.offset_spread_k
            << " K)\n";
  EXPECT_EQ(result.offset_views, result.views_used);
  EXPECT_GE(result.offset_samples, 100);
  EXPECT_LT(after.offset_k, 0.05);
  EXPECT_GT(before.offset_k, 0.1);  // the case is not trivial: the camera has an offset
}

TEST_F(BoardCalibration, OffsetRecoveryTracksTheCameraAndNeedsAReference) {
  // Another offset on the same session: the estimate follows it.
  for (double offset : {-0.8, 0.0, 0.6}) {
    sim::CameraModel camera = *camera_;
    camera.offset_k = offset;
    simbackend::BoardSessionOptions session_options;
    session_options.views = 12;  // half the default session keeps the test short
    const simbackend::BoardSession session =
        simbackend::SimulateBoardSession(camera, sim::ScannerSpec(), session_options, 7);
    const CalibrationResult result = CalibrateCamera(session.views, Options());
    ASSERT_TRUE(result.ok) << result.failure;
    EXPECT_NEAR(result.calibration.temperature_offset_k, offset, 0.05) << offset;
  }
  // Without references the offset stays at the initial guess's (0), and says so.
  std::vector<BoardView> views = session_->views;
  for (BoardView& view : views) view.reference_c = std::nan("");
  const CalibrationResult result = CalibrateCamera(views, Options());
  ASSERT_TRUE(result.ok) << result.failure;
  EXPECT_EQ(result.calibration.temperature_offset_k, 0.0);
  EXPECT_EQ(result.offset_samples, 0);
}

TEST_F(BoardCalibration, DeterministicAndFailsClearlyWithTooFewViews) {
  const CalibrationResult a = CalibrateCamera(session_->views, Options());
  const CalibrationResult b = CalibrateCamera(session_->views, Options());
  // Same views, same answer. Compared to 1e-12 relative, not bit for bit: one
  // CI-like run under load differed in the last bits (cause not found; OpenCV's
  // thread pool is now off, see calibration.cpp). Suite-level bit identity is
  // tested by suite_resume_test.
  EXPECT_TRUE(a.calibration.K.isApprox(b.calibration.K, 1e-12)) << a.calibration.K << "\n"
                                                                << b.calibration.K;
  EXPECT_TRUE(
      a.calibration.T_head_camera.matrix().isApprox(b.calibration.T_head_camera.matrix(), 1e-12));
  std::vector<BoardView> two(session_->views.begin(), session_->views.begin() + 2);
  const CalibrationResult c = CalibrateCamera(two, Options());
  EXPECT_FALSE(c.ok);
  EXPECT_NE(c.failure.find("at least 3 usable board views, got 2"), std::string::npos) << c.failure;
  std::vector<BoardView> blank = two;
  for (float& t : blank[0].image.celsius) t = 20.0f;
  blank.push_back(session_->views[2]);
  const CalibrationResult d = CalibrateCamera(blank, Options());
  EXPECT_FALSE(d.ok);
  EXPECT_NE(d.failure.find("view 0: no hot blobs"), std::string::npos) << d.failure;
}

TEST(NominalCalibration, ParsesLensAndRejectsNonsense) {
  CameraCalibration calib;
  std::string error;
  ASSERT_TRUE(NominalCalibration("23x17", 160, 120, 0.12, &calib, &error)) << error;
  EXPECT_NEAR(calib.K(0, 0), 80.0 / std::tan(11.5 * kPi / 180.0), 1e-9);
  EXPECT_NEAR(calib.K(1, 2), 59.5, 1e-12);
  EXPECT_FALSE(NominalCalibration("wide", 160, 120, 0.12, &calib, &error));
  EXPECT_NE(error.find("'wide'"), std::string::npos);
}

}  // namespace
}  // namespace thermo::hw
