// Conversion of the simulator's camera model into the hardware layer's
// calibration record.
#include "thermo/hw/sim/sim_backend.h"

namespace thermo::hw::simbackend {

CameraCalibration ToCalibration(const sim::CameraModel& camera) {
  CameraCalibration calib;
  calib.width = camera.width;
  calib.height = camera.height;
  calib.K << camera.fx, 0.0, camera.cx, 0.0, camera.fy, camera.cy, 0.0, 0.0, 1.0;
  calib.distortion = camera.distortion;
  calib.T_head_camera = camera.T_head_camera;
  calib.temperature_offset_k = camera.offset_k;
  return calib;
}

}  // namespace thermo::hw::simbackend
