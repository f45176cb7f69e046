// Acquisition of one station through the device interfaces (acquisition.h).
#include "thermo/hw/acquisition.h"

#include <cmath>

namespace thermo::hw {

std::vector<double> EvenHeadAngles(int n) {
  constexpr double kTwoPi = 6.28318530717958647692;
  std::vector<double> angles;
  for (int k = 0; k < n; ++k) angles.push_back(kTwoPi * k / n);
  return angles;
}

AcquisitionResult AcquireStation(int station, const AcquisitionOptions& options,
                                 LaserScanner* scanner, ScannerHead* head, ThermalCamera* camera,
                                 PoseSource* poses) {
  AcquisitionResult result;
  const std::string where = "station " + std::to_string(station) + ": ";
  if (!scanner || !head || !camera || !poses) {
    result.failure = where + "AcquireStation needs a scanner, a head, a camera and a pose source";
    return result;
  }
  std::string error;
  if (!scanner->Configure(options.scanner, &error)) {
    result.failure = where + "scanner configuration: " + error;
    return result;
  }
  if (!scanner->Scan(&result.station.scan, &error)) {
    result.failure = where + "scan: " + error;
    return result;
  }
  for (std::size_t k = 0; k < options.head_angles_rad.size(); ++k) {
    const double angle = options.head_angles_rad[k];
    if (!std::isfinite(angle)) {
      result.failure = where + "head angle " + std::to_string(k) + " is not finite";
      return result;
    }
    if (!head->TurnTo(angle, &error)) {
      result.failure = where + "head: " + error;
      return result;
    }
    ThermalImage image;
    if (!camera->Grab(&image, &error)) {
      result.failure = where + "thermal image " + std::to_string(k) + ": " + error;
      return result;
    }
    result.station.images.push_back(std::move(image));
  }
  if (!poses->Odometry(station, &result.station.T_data_scanner, &error)) {
    result.failure = where + "odometry: " + error;
    return result;
  }
  result.ok = true;
  return result;
}

}  // namespace thermo::hw
