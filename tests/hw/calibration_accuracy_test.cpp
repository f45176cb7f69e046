// Accuracy study of the light-bulb board calibration (hw/src/calibration.cpp)
// over many simulated cameras: the calibration targets on default noise — focal
// length within 0.5 %, principal point within 1 px, extrinsic translation
// within 1 cm and rotation within 0.2°, and the temperature offset — measured
// on every seed of the default lens and of the common 23°×17° one. Prints one
// line per camera and the worst case (results/hw/calibration.txt quotes it).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "thermo/hw/calibration.h"
#include "thermo/hw/sim/sim_backend.h"

namespace thermo::hw {
namespace {

struct Worst {
  double focal_rel = 0, principal_px = 0, translation_m = 0, rotation_deg = 0, offset_k = 0;
};

Worst Study(const std::string& lens, int seeds, double prior_px = -1) {
  Worst worst;
  sim::CameraSpec spec;
  spec.lens = lens;
  for (int seed = 1; seed <= seeds; ++seed) {
    // The camera and session exactly as SimulateRecording draws them for a room seed.
    const sim::CameraModel camera = sim::MakeCameraModel(spec, static_cast<std::uint64_t>(seed));
    const simbackend::BoardSession session = simbackend::SimulateBoardSession(
        camera, sim::ScannerSpec(), simbackend::BoardSessionOptions(),
        simbackend::DeriveSeed(static_cast<std::uint64_t>(seed), 5));
    CalibrationOptions options;
    options.initial = simbackend::DatasheetCalibration(spec);
    if (prior_px >= 0) options.principal_prior_px = prior_px;
    const CalibrationResult result = CalibrateCamera(session.views, options);
    EXPECT_TRUE(result.ok) << lens << " seed " << seed << ": " << result.failure;
    if (!result.ok) continue;
    const CameraCalibration truth = simbackend::ToCalibration(camera);
    const CalibrationErrors e = CompareCalibrations(result.calibration, truth);
    const double focal_rel = e.focal_px / std::min(truth.K(0, 0), truth.K(1, 1));
    std::printf(
        "%s seed %2d: focal %.3f %%, principal %.3f px, translation %.2f mm, rotation %.3f deg, "
        "offset %.3f K, rms %.3f px\n",
        lens.c_str(), seed, 100 * focal_rel, e.principal_px, 1000 * e.translation_m, e.rotation_deg,
        e.offset_k, result.rms_px);
    worst.focal_rel = std::max(worst.focal_rel, focal_rel);
    worst.principal_px = std::max(worst.principal_px, e.principal_px);
    worst.translation_m = std::max(worst.translation_m, e.translation_m);
    worst.rotation_deg = std::max(worst.rotation_deg, e.rotation_deg);
    worst.offset_k = std::max(worst.offset_k, e.offset_k);
  }
  std::printf(
      "%s worst of %d: focal %.3f %%, principal %.3f px, translation %.2f mm, rotation %.3f deg, "
      "offset %.3f K\n",
      lens.c_str(), seeds, 100 * worst.focal_rel, worst.principal_px, 1000 * worst.translation_m,
      worst.rotation_deg, worst.offset_k);
  return worst;
}

// The calibration targets: focal length within 0.5 %, principal point within 1 px,
// extrinsic translation within 1 cm and rotation within 0.2°, on the worst of
// the seeds (results/hw/calibration.txt quotes the printed figures).
void ExpectTargets(const Worst& worst) {
  EXPECT_LT(worst.focal_rel, 0.005);
  EXPECT_LT(worst.principal_px, 1.0);
  EXPECT_LT(worst.translation_m, 0.01);
  EXPECT_LT(worst.rotation_deg, 0.2);
  EXPECT_LT(worst.offset_k, 0.05);
}

TEST(CalibrationAccuracy, DefaultLensOnEverySeed) { ExpectTargets(Study("48x37", 8)); }

TEST(CalibrationAccuracy, NarrowLensOnEverySeed) { ExpectTargets(Study("23x17", 8)); }

}  // namespace
}  // namespace thermo::hw
