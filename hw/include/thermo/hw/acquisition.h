// Acquisition of one station, as on the robot: configure and run the scan,
// then turn the head to each of the images_per_turn head angles and grab a
// thermal image, and read the odometry pose.
#pragma once

#include <string>
#include <vector>

#include "thermo/hw/dataset.h"
#include "thermo/hw/devices.h"

namespace thermo::hw {

struct AcquisitionOptions {
  ScannerSettings scanner;
  std::vector<double> head_angles_rad;  // one image per angle, in this order
};

struct AcquisitionResult {
  bool ok = false;
  std::string failure;  // which device failed and why
  StationData station;
};

// Head angles of n images evenly spaced over one turn, starting at 0: 2πk/n.
std::vector<double> EvenHeadAngles(int n);

// Scan, then one image per head angle, then the odometry pose of `station`.
// Fails with the device's message; never throws.
AcquisitionResult AcquireStation(int station, const AcquisitionOptions& options,
                                 LaserScanner* scanner, ScannerHead* head, ThermalCamera* camera,
                                 PoseSource* poses);

}  // namespace thermo::hw
