// libFuzzer target: the camera calibration reader (calibration/camera.yaml,
// ReadCalibration) on arbitrary bytes, through a temporary camera.yaml. A
// rejection must name the file; an accepted calibration must have a finite K
// with positive focal lengths, an image size of at least one pixel and a
// finite camera pose.
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "fuzz_util.h"
#include "thermo/hw/dataset.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::filesystem::path file = thermo::fuzz::WriteTempInput(data, size, "camera.yaml");
  thermo::hw::CameraCalibration calib;
  std::string error;
  const bool ok = thermo::hw::ReadCalibration(file, &calib, &error);
  thermo::fuzz::CheckRejection(ok, error, file.string());
  if (ok && (!calib.K.allFinite() || calib.K(0, 0) <= 0 || calib.K(1, 1) <= 0 || calib.width <= 0 ||
             calib.height <= 0 || !calib.T_head_camera.matrix().allFinite() ||
             !std::isfinite(calib.temperature_offset_k))) {
    std::fprintf(stderr, "fuzz: accepted calibration is not usable\n");
    std::abort();
  }
  return 0;
}
