// Floor and ceiling removal by normal direction (paper §III-A-1, tested against
// the vertical axis; see the header for the deviation) and the heights of the
// floor and ceiling from a histogram of the removed points.
#include "thermo/core/floor_ceiling.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "geometry_util.h"

namespace thermo::core {

bool FloorCeilingOptions::IsValid(std::string* error) const {
  if (!(max_angle_deg > 0.0 && max_angle_deg < 45.0)) {
    if (error) *error = "floor_ceiling.max_angle_deg must be in (0, 45)";
    return false;
  }
  if (!(height_bin_m > 0.0) || !(min_peak_fraction > 0.0 && min_peak_fraction <= 1.0)) {
    if (error) *error = "floor_ceiling.height_bin_m must be > 0 and min_peak_fraction in (0, 1]";
    return false;
  }
  return true;
}

namespace {

// Height of the outermost histogram peak (lowest when below, else highest)
// that holds at least min_fraction of the side's largest bin; false if none.
bool OutermostPeak(const std::map<long, std::size_t>& histogram, bool below, double bin,
                   double min_fraction, double* height) {
  std::size_t largest = 0;
  for (const auto& [key, count] : histogram) largest = std::max(largest, count);
  if (largest == 0) return false;
  const auto good = [&](const std::pair<const long, std::size_t>& entry) {
    return static_cast<double>(entry.second) >= min_fraction * static_cast<double>(largest);
  };
  if (below) {
    for (const auto& entry : histogram)
      if (good(entry)) {
        *height = (static_cast<double>(entry.first) + 0.5) * bin;
        return true;
      }
  } else {
    for (auto it = histogram.rbegin(); it != histogram.rend(); ++it)
      if (good(*it)) {
        *height = (static_cast<double>(it->first) + 0.5) * bin;
        return true;
      }
  }
  return false;
}

}  // namespace

FloorCeilingResult RemoveFloorCeiling(const std::vector<Eigen::Vector3f>& points,
                                      const std::vector<Eigen::Vector3f>& normals,
                                      const FloorCeilingOptions& options) {
  FloorCeilingResult result;
  const double cos_limit = std::cos(internal::DegToRad(options.max_angle_deg));
  std::map<long, std::size_t> below, above;
  const std::size_t n = std::min(points.size(), normals.size());
  result.kept.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3f& normal = normals[i];
    const bool horizontal_surface =
        normal.squaredNorm() > 0.25f && std::abs(normal.z()) >= cos_limit * normal.norm();
    if (!horizontal_surface) {
      result.kept.push_back(static_cast<std::uint32_t>(i));
      continue;
    }
    result.removed.push_back(static_cast<std::uint32_t>(i));
    const double z = points[i].z();
    const long key = static_cast<long>(std::floor(z / options.height_bin_m));
    (z < 0.0 ? below : above)[key]++;
  }
  result.has_floor =
      OutermostPeak(below, true, options.height_bin_m, options.min_peak_fraction, &result.floor_z);
  result.has_ceiling = OutermostPeak(above, false, options.height_bin_m, options.min_peak_fraction,
                                     &result.ceiling_z);
  return result;
}

}  // namespace thermo::core
