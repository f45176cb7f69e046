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

WallReference OneSidedWallReference(const std::vector<double>& values, double sign) {
  // Mirrored so that the windows' side is below: w = −sign·t.
  std::vector<double> mirrored;
  mirrored.reserve(values.size());
  for (const double v : values) mirrored.push_back(-sign * v);
  const double median = internal::Quantile(&mirrored, 0.5);
  const double lo = internal::Quantile(&mirrored, 0.005);
  const double hi = internal::Quantile(&mirrored, 0.995);
  constexpr double kBin = 0.05;    // K
  constexpr long kHalfWindow = 2;  // smoothing over 5 bins = 0.25 K
  constexpr double kMaxBins = 4000.0;
  double bin = kBin;
  while ((hi - lo) / bin + 1.0 > kMaxBins) bin *= 2.0;
  const long bins = static_cast<long>((hi - lo) / bin) + 1;
  std::vector<std::size_t> count(static_cast<std::size_t>(bins), 0);
  for (const double w : mirrored)
    if (w >= lo && w <= hi)
      ++count[static_cast<std::size_t>(std::min(bins - 1, static_cast<long>((w - lo) / bin)))];
  // The smoothed histogram's peak among the bins at or beyond the median.
  const long first = std::min(bins - 1, static_cast<long>((median - lo) / bin));
  long best = first;
  std::size_t best_sum = 0;
  for (long b = first; b < bins; ++b) {
    std::size_t sum = 0;
    for (long c = std::max(0L, b - kHalfWindow); c <= std::min(bins - 1, b + kHalfWindow); ++c)
      sum += count[static_cast<std::size_t>(c)];
    if (sum > best_sum) {  // ties: the bin nearest the median
      best_sum = sum;
      best = b;
    }
  }
  const double mode = std::max(median, lo + (static_cast<double>(best) + 0.5) * bin);
  std::vector<double> beyond;
  for (const double w : mirrored)
    if (w >= mode) beyond.push_back(w - mode);
  WallReference out;
  out.reference_c = -sign * mode;
  out.sigma_c = beyond.empty() ? 0.0 : 1.4826 * internal::Quantile(&beyond, 0.5);
  return out;
}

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
    // The paper variants count with their own statistics: the points beyond
    // μ ∓ sigma_factor·σ (the tails their threshold keeps); the robust
    // variant beyond median ∓ auto_tail_sigma robust σ.
    const bool paper_rule = options.variant != Variant::kRobust;
    const double centre = paper_rule ? result.mean_c : global.median;
    const double spread = std::max(paper_rule ? result.sigma_c : global.sigma, 1e-3);
    const double k = paper_rule ? options.sigma_factor : options.auto_tail_sigma;
    std::size_t cold = 0, warm = 0;
    for (const double t : finite) {
      if (t < centre - k * spread) ++cold;
      if (t > centre + k * spread) ++warm;
    }
    result.season = cold >= warm ? Season::kHeating : Season::kCooling;
  }
  const double sign = result.season == Season::kHeating ? -1.0 : 1.0;
  WallReference global_reference{global.median, global.sigma};
  if (options.variant == Variant::kRobust && options.one_sided_reference)
    global_reference = OneSidedWallReference(finite, sign);
  for (int k = 0; k < 4; ++k) {
    if (options.variant == Variant::kPaper) {
      result.wall_reference_c[k] = result.mean_c;
      result.wall_threshold_c[k] = result.mean_c + sign * options.sigma_factor * result.sigma_c;
    } else {
      WallReference stats = global_reference;
      if (per_wall[k].size() >= options.min_points_per_wall) {
        if (options.one_sided_reference) {
          stats = OneSidedWallReference(per_wall[k], sign);
        } else {
          const RobustStats robust = Robust(per_wall[k]);
          stats = {robust.median, robust.sigma};
        }
      }
      const double contrast =
          std::max(options.robust_sigma_factor * stats.sigma_c, options.min_contrast_c);
      result.wall_reference_c[k] = stats.reference_c;
      result.wall_threshold_c[k] = stats.reference_c + sign * contrast;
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
