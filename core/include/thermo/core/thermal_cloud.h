// The thermal point cloud that the pipeline starts from: registered 3D points
// in the data frame D (the first station's frame: z up, the scanner's optical
// centre at the origin) with one temperature per point. This is the only input
// the pipeline ever sees; it carries no ground truth.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace thermo::core {

// Plain structure of arrays; all vectors have the same length.
struct ThermalCloud {
  std::vector<Eigen::Vector3f> points_data;  // metres, frame D
  std::vector<float> temperature_c;          // °C; NaN where no image saw the point
  std::vector<float> reflectance;            // 0..1 (relative), as the scanner reports it

  std::size_t size() const { return points_data.size(); }
  bool empty() const { return points_data.empty(); }
  // True when every array has the same length.
  bool IsConsistent() const {
    return temperature_c.size() == points_data.size() && reflectance.size() == points_data.size();
  }
};

}  // namespace thermo::core
