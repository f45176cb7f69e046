// The ironbow-like false-colour palette and the display range of previews.
#include "thermo/hw/palette.h"

#include <algorithm>
#include <cmath>

namespace thermo::hw {

std::array<std::uint8_t, 3> Ironbow(double s) {
  if (!std::isfinite(s)) return {0, 0, 0};
  s = std::clamp(s, 0.0, 1.0);
  // Control points (position, R, G, B) of an ironbow-like ramp.
  static constexpr double kStops[][4] = {
      {0.00, 0, 0, 0},     {0.15, 32, 0, 96},    {0.35, 128, 0, 160},  {0.55, 220, 40, 60},
      {0.75, 250, 140, 0}, {0.90, 255, 220, 40}, {1.00, 255, 255, 235}};
  constexpr int kCount = sizeof(kStops) / sizeof(kStops[0]);
  int i = 0;
  while (i < kCount - 2 && s > kStops[i + 1][0]) ++i;
  const double w = (s - kStops[i][0]) / (kStops[i + 1][0] - kStops[i][0]);
  std::array<std::uint8_t, 3> rgb{};
  for (int c = 0; c < 3; ++c) {
    const double v = (1.0 - w) * kStops[i][c + 1] + w * kStops[i + 1][c + 1];
    rgb[c] = static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0, 255.0)));
  }
  return rgb;
}

std::array<double, 2> DisplayRange(const std::vector<float>& celsius) {
  std::vector<float> finite;
  finite.reserve(celsius.size());
  for (float t : celsius)
    if (std::isfinite(t)) finite.push_back(t);
  if (finite.empty()) return {0.0, 1.0};
  const std::size_t lo = finite.size() / 100;
  const std::size_t hi = finite.size() - 1 - finite.size() / 100;
  std::nth_element(finite.begin(), finite.begin() + lo, finite.end());
  const double t_lo = finite[lo];
  std::nth_element(finite.begin(), finite.begin() + hi, finite.end());
  double t_hi = finite[hi];
  if (!(t_hi > t_lo)) t_hi = t_lo + 1.0;
  return {t_lo, t_hi};
}

}  // namespace thermo::hw
