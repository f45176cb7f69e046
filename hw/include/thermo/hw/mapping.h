// Thermal mapping: every scan point of every station takes a temperature from
// the thermal images that see it, through the (estimated) calibration, with an
// occlusion test and fusion where images overlap; NaN and seen = 0 where none
// does. The result is the registered thermal cloud core/ consumes, in frame D,
// points in station order (station 0's points first, each in scan order).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "thermo/core/thermal_cloud.h"
#include "thermo/hw/dataset.h"

namespace thermo::hw {

struct MappingOptions {
  bool occlusion_test = true;
  double occlusion_tolerance_m = 0.05;  // a point farther than the nearest seen depth by this is hidden
};

struct MappingResult {
  bool ok = false;
  std::string failure;
  core::ThermalCloud cloud;
  std::vector<std::uint8_t> seen;  // 1 where at least one image coloured the point
};

// Uses dataset.calibration and each station's T_data_scanner as given.
MappingResult MapThermal(const Dataset& dataset, const MappingOptions& options);

}  // namespace thermo::hw
