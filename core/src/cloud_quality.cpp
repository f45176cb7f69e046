// ScreenCloud (cloud_quality.h).
//
// Range outliers: a room scan's returns lie inside the room or, through
// openings, on what is outside it in the scanner's sight (a facade across
// the street 10–30 m away, the ground near the building). A return needs a
// target facing the beam: grazing ground returns fade within tens of metres
// (the return power falls with cos θ / r²), so returns more than
// max(100 m, 10 room extents) beyond the room's central box are not explained
// by the room or its surroundings: multipath, mixed pixels or a corrupted
// range. They are dropped.
#include "thermo/core/cloud_quality.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace thermo::core {

namespace {

constexpr double kLowPercentile = 0.05, kHighPercentile = 0.95;
constexpr double kOutlierMinDistanceM = 100.0;
constexpr double kOutlierExtents = 10.0;

double Quantile(std::vector<float>* values, double q) {
  const std::size_t k = static_cast<std::size_t>(q * static_cast<double>(values->size() - 1));
  std::nth_element(values->begin(), values->begin() + static_cast<std::ptrdiff_t>(k),
                   values->end());
  return (*values)[k];
}

std::string Format(double v, int digits) {
  char text[64];
  std::snprintf(text, sizeof(text), "%.*f", digits, v);
  return text;
}

}  // namespace

bool ScreenCloud(const ThermalCloud& cloud, ThermalCloud* kept, CloudQuality* quality,
                 std::string* failure) {
  CloudQuality q;
  if (!cloud.IsConsistent()) {  // the input stage reports it
    *quality = q;
    return true;
  }
  q.checked = true;
  std::array<std::vector<float>, 3> axes;
  for (const Eigen::Vector3f& p : cloud.points_data) {
    if (!p.allFinite()) continue;
    for (int k = 0; k < 3; ++k) axes[static_cast<std::size_t>(k)].push_back(p[k]);
  }
  q.points = axes[0].size();
  if (q.points < 20) {  // too few to judge; the input stage reports it
    *quality = q;
    return true;
  }
  std::array<double, 3> lo{}, hi{};
  for (std::size_t k = 0; k < 3; ++k) {
    lo[k] = Quantile(&axes[k], kLowPercentile);
    hi[k] = Quantile(&axes[k], kHighPercentile);
    q.robust_extent[k] = hi[k] - lo[k];
  }
  const double extent = std::max({q.robust_extent[0], q.robust_extent[1], q.robust_extent[2]});
  if (extent > kMaxRoomExtentM) {
    // A room of 1.5–100 m in millimetres spans 1500–100000, in centimetres
    // 150–10000: name the unit that gives a room-sized extent, mm first.
    q.units = extent / 1000.0 >= 1.0 && extent / 1000.0 <= 100.0 ? "mm" : "cm";
    const double scale = q.units == "mm" ? 1000.0 : 100.0;
    *failure = "the cloud's robust extent (central 90 % of the points) is " +
               Format(q.robust_extent[0], 0) + " x " + Format(q.robust_extent[1], 0) + " x " +
               Format(q.robust_extent[2], 0) + " in its units, more than a room's " +
               Format(kMaxRoomExtentM, 0) + " m: the coordinates look like " +
               (q.units == "mm" ? "millimetres" : "centimetres") + " (" +
               Format(q.robust_extent[0] / scale, 1) + " x " +
               Format(q.robust_extent[1] / scale, 1) + " x " +
               Format(q.robust_extent[2] / scale, 1) +
               " m read so); write the cloud in metres (file-formats.md)";
    q.warnings.push_back("units: " + *failure);
    *quality = q;
    return false;
  }
  q.outlier_distance = std::max(kOutlierMinDistanceM, kOutlierExtents * extent);
  const auto outside = [&](const Eigen::Vector3f& p) {
    double d2 = 0.0;
    for (int k = 0; k < 3; ++k) {
      const double v = p[k];
      const double d = v < lo[static_cast<std::size_t>(k)]   ? lo[static_cast<std::size_t>(k)] - v
                       : v > hi[static_cast<std::size_t>(k)] ? v - hi[static_cast<std::size_t>(k)]
                                                             : 0.0;
      d2 += d * d;
    }
    return d2 > q.outlier_distance * q.outlier_distance;
  };
  for (const Eigen::Vector3f& p : cloud.points_data)
    if (p.allFinite() && outside(p)) ++q.range_outliers;
  if (q.range_outliers > 0) {
    ThermalCloud out;
    out.station_origins_data = cloud.station_origins_data;
    const bool stations = !cloud.station.empty();
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      if (cloud.points_data[i].allFinite() && outside(cloud.points_data[i])) continue;
      out.points_data.push_back(cloud.points_data[i]);
      out.temperature_c.push_back(cloud.temperature_c[i]);
      out.reflectance.push_back(cloud.reflectance[i]);
      if (stations) out.station.push_back(cloud.station[i]);
    }
    *kept = std::move(out);
    q.warnings.push_back("range outliers: " + std::to_string(q.range_outliers) + " of " +
                         std::to_string(q.points) + " points lie more than " +
                         Format(q.outlier_distance, 0) +
                         " m outside the room's central box and are dropped");
  }
  *quality = q;
  return true;
}

}  // namespace thermo::core
