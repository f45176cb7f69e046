// Temperature threshold for window candidates (paper §III-B, "thres = μ ± σ"),
// with a per-wall robust variant and the automatic season choice.
#include "thermo/core/threshold.h"

#include <algorithm>
#include <cmath>

#include "geometry_util.h"

namespace thermo::core {

bool ThresholdOptions::IsValid(std::string* error) const {
  if (!(sigma_factor > 0.0) || !(robust_sigma_factor > 0.0) || !(min_contrast_c >= 0.0) ||
      !(auto_tail_sigma > 0.0)) {
    if (error)
      *error =
          "threshold: sigma_factor, robust_sigma_factor, auto_tail_sigma must be > 0 and "
          "min_contrast_c >= 0";
    return false;
  }
  return true;
}

namespace {

struct RobustStats {
  double median = 0.0;
  double sigma = 0.0;  // 1.4826·MAD
};

RobustStats Robust(std::vector<double> values) {
  RobustStats stats;
  if (values.empty()) return stats;
  stats.median = internal::Quantile(&values, 0.5);
  for (double& v : values) v = std::abs(v - stats.median);
  stats.sigma = 1.4826 * internal::Quantile(&values, 0.5);
  return stats;
}

}  // namespace

ThresholdResult ThresholdTemperatures(const std::vector<float>& temperature_c,
                                      const std::vector<std::uint32_t>& indices,
                                      const std::vector<int>& wall,
                                      const ThresholdOptions& options) {
  ThresholdResult result;
  std::vector<double> finite;
  std::array<std::vector<double>, 4> per_wall;
  finite.reserve(indices.size());
  double sum = 0.0;
  for (std::size_t j = 0; j < indices.size(); ++j) {
    const float t = temperature_c[indices[j]];
    if (!std::isfinite(t)) continue;
    finite.push_back(t);
    sum += t;
    if (wall[j] >= 0 && wall[j] < 4) per_wall[wall[j]].push_back(t);
  }
  result.finite_points = finite.size();
  if (finite.empty()) {
    result.failure = "none of the " + std::to_string(indices.size()) +
                     " wall points has a finite temperature: no thermal image covered the walls "
                     "(check the thermal mapping / camera calibration)";
    return result;
  }
  result.mean_c = sum / static_cast<double>(finite.size());
  double squares = 0.0;
  for (const double t : finite) squares += (t - result.mean_c) * (t - result.mean_c);
  result.sigma_c = std::sqrt(squares / static_cast<double>(finite.size()));  // paper: 1/N

  const RobustStats global = Robust(finite);
  result.season = options.season;
  if (result.season == Season::kAuto) {
    const double spread = std::max(global.sigma, 1e-3);
    std::size_t cold = 0, warm = 0;
    for (const double t : finite) {
      if (t < global.median - options.auto_tail_sigma * spread) ++cold;
      if (t > global.median + options.auto_tail_sigma * spread) ++warm;
    }
    result.season = cold >= warm ? Season::kHeating : Season::kCooling;
  }
  const double sign = result.season == Season::kHeating ? -1.0 : 1.0;
  for (int k = 0; k < 4; ++k) {
    if (options.variant == Variant::kPaper) {
      result.wall_threshold_c[k] = result.mean_c + sign * options.sigma_factor * result.sigma_c;
    } else {
      const RobustStats stats =
          per_wall[k].size() >= options.min_points_per_wall ? Robust(per_wall[k]) : global;
      const double contrast =
          std::max(options.robust_sigma_factor * stats.sigma, options.min_contrast_c);
      result.wall_threshold_c[k] = stats.median + sign * contrast;
    }
  }
  for (std::size_t j = 0; j < indices.size(); ++j) {
    const float t = temperature_c[indices[j]];
    if (!std::isfinite(t) || wall[j] < 0 || wall[j] > 3) continue;
    const double threshold = result.wall_threshold_c[wall[j]];
    const bool beyond = sign < 0 ? t < threshold : t > threshold;
    if (!beyond) continue;
    result.candidates.push_back(indices[j]);
    result.candidate_wall.push_back(wall[j]);
  }
  result.ok = true;
  return result;
}

}  // namespace thermo::core
