// Internal helpers shared by the detection stages: constants, 2D rotations and
// quantiles.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <vector>

namespace thermo::core::internal {

inline constexpr double kPi = 3.14159265358979323846;

inline double DegToRad(double degrees) { return degrees * kPi / 180.0; }
inline double RadToDeg(double radians) { return radians * 180.0 / kPi; }

// Unit vector at angle radians from the x axis.
inline Eigen::Vector2d Direction(double radians) {
  return Eigen::Vector2d(std::cos(radians), std::sin(radians));
}

// The q-quantile (0..1) of values by linear interpolation; values is reordered.
// Precondition: !values.empty().
inline double Quantile(std::vector<double>* values, double q) {
  const double position = q * static_cast<double>(values->size() - 1);
  const std::size_t lower = static_cast<std::size_t>(std::floor(position));
  const std::size_t upper = std::min(values->size() - 1, lower + 1);
  std::nth_element(values->begin(), values->begin() + static_cast<long>(lower), values->end());
  const double a = (*values)[lower];
  if (upper == lower) return a;
  const double b = *std::min_element(values->begin() + static_cast<long>(upper), values->end());
  return a + (position - static_cast<double>(lower)) * (b - a);
}

}  // namespace thermo::core::internal
