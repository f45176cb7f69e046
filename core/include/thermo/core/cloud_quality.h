// Plausibility checks of a thermal cloud before detection: the length unit,
// judged from the room's robust extent, and range outliers far outside the
// room. RunPipeline runs them first and reports them in PipelineResult::quality.
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "thermo/core/thermal_cloud.h"

namespace thermo::core {

struct CloudQuality {
  bool checked = false;
  std::size_t points = 0;  // points with finite coordinates
  // Extent of the central 90 % of the points per axis (5th to 95th percentile),
  // in the cloud's units.
  std::array<double, 3> robust_extent{};
  // "m" when the extent is that of a room in metres, else the unit it looks
  // like ("mm" or "cm"); the pipeline then refuses the cloud.
  std::string units = "m";
  // Points dropped as range outliers: farther outside the central box than
  // outlier_distance.
  std::size_t range_outliers = 0;
  double outlier_distance = 0.0;
  std::vector<std::string> warnings;  // one line per finding, for the user
};

// The largest robust extent, in metres, that a room scan can have: the
// scenario schema's and a real building's largest rooms (halls) are below
// 100 m across; 200 m leaves room for the central 90 % box of a hall with its
// outside. A cloud beyond it is not in metres.
inline constexpr double kMaxRoomExtentM = 200.0;

// Checks the cloud (CloudQuality's fields). Returns false with *failure when
// its units are not metres; otherwise *kept holds the cloud without the range
// outliers when there are any (kept untouched when there are none, so that a
// clean cloud runs unchanged).
bool ScreenCloud(const ThermalCloud& cloud, ThermalCloud* kept, CloudQuality* quality,
                 std::string* failure);

}  // namespace thermo::core
