// The thermal point cloud that the pipeline starts from: registered 3D points
// in the data frame D (the first station's frame: z up, the scanner's optical
// centre at the origin) with one temperature per point. This is the only input
// the pipeline ever sees; it carries no ground truth.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace thermo::core {

// Plain structure of arrays; all vectors have the same length.
struct ThermalCloud {
  std::vector<Eigen::Vector3f> points_data;  // metres, frame D
  std::vector<float> temperature_c;          // °C; NaN where no image saw the point
  std::vector<float> reflectance;            // 0..1 (relative), as the scanner reports it
  // Optional: the station each point was scanned from (an index into
  // station_origins_data, the scanners' optical centres in D). Empty when
  // unknown; then every ray is taken to start at the origin of D.
  std::vector<std::uint16_t> station;
  std::vector<Eigen::Vector3f> station_origins_data;

  std::size_t size() const { return points_data.size(); }
  bool empty() const { return points_data.empty(); }
  // True when every array has the same length.
  bool IsConsistent() const {
    if (temperature_c.size() != points_data.size() || reflectance.size() != points_data.size()) {
      return false;
    }
    if (station.empty()) return true;
    if (station.size() != points_data.size()) return false;
    for (std::uint16_t s : station) {
      if (s >= station_origins_data.size()) return false;
    }
    return true;
  }
};

}  // namespace thermo::core
