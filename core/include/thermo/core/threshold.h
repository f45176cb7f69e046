// Stage 5 (paper §III-B): window candidates by temperature. The paper keeps the
// points beyond thres = μ ± σ of all wall-point temperatures (cold tail in the
// heating season, warm tail in the cooling season). The robust variant uses one
// threshold per wall from robust statistics: median ∓ max(k·1.4826·MAD,
// min_contrast_c), so a wall without a window yields (almost) no candidates and
// a large window does not inflate the spread it is measured against.
//
// Season::kAuto decides from the data: with the global median m and robust
// spread s, it counts points below m − auto_tail_sigma·s (cold tail) and above
// m + auto_tail_sigma·s (warm tail) and picks heating when the cold tail holds
// at least as many points, cooling otherwise (windows are the largest
// anomalous surfaces; a heater smaller than the windows does not flip it).
// The paper variants count with their own statistics, m = μ, s = σ and
// sigma_factor for auto_tail_sigma: the season whose μ ± σ tail holds more
// points (chosen on the train suite: 18 of 120 rooms wrong against 21 with
// the robust rule; docs/paper-baseline.md).
// Points with NaN temperature are ignored here.
//
// With one_sided_reference (default) the robust wall
// statistics are one-sided. A wall's own temperature is the mode of the half of
// its points on the far side of the median from the windows (the warm half in
// the heating season): the peak at or beyond the median of a 0.05 K histogram
// smoothed over 0.25 K. Its spread is 1.4826 × the median distance to that mode
// of the points beyond it (σ for a normal wall).
// Windows and the cold air falling from open ones can cover more than half of
// a wall's seen points; the median and MAD then sit inside the cold region and
// the threshold (median − 4·s) fell below the window temperatures (measured:
// regression_gen_0029, two tilted windows per wall, median 13.9 °C on a 17.0 °C
// wall, threshold −0.8 °C).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "thermo/core/types.h"

namespace thermo::core {

struct ThresholdOptions {
  Variant variant = Variant::kRobust;
  Season season = Season::kAuto;
  double sigma_factor = 1.0;             // kPaper: thres = μ ∓ sigma_factor·σ (paper: 1)
  double robust_sigma_factor = 4.0;      // kRobust: k of median ∓ max(k·s_w, min_contrast_c)
  double min_contrast_c = 1.0;           // kRobust: smallest accepted contrast to the wall, K
  std::size_t min_points_per_wall = 50;  // kRobust: sparser walls use the global statistics
  double auto_tail_sigma = 3.0;          // kAuto: tail boundary in robust σ
  bool one_sided_reference = true;       // kRobust: one-sided wall statistics (see above)
  bool IsValid(std::string* error) const;
};

struct ThresholdResult {
  bool ok = false;
  std::string failure;
  Season season = Season::kHeating;          // the season used (kAuto resolved)
  std::vector<std::uint32_t> candidates;     // indices into the cloud, ascending
  std::vector<int> candidate_wall;           // wall of each candidate
  std::size_t finite_points = 0;             // wall points with a finite temperature
  double mean_c = 0.0;                       // μ over finite wall points
  double sigma_c = 0.0;                      // σ over finite wall points
  std::array<double, 4> wall_threshold_c{};  // threshold applied on each wall
  // Added: each wall's own temperature the threshold is measured from (kRobust:
  // median or one-sided mode; kPaper: μ).
  std::array<double, 4> wall_reference_c{};
};

// Added: the one-sided reference of values (see one_sided_reference): the
// mode of the half beyond the median on the side opposite to sign (sign < 0:
// windows are cold, the warm half) and the spread of the points beyond the
// mode; for normal values the mean and σ. O(n). values is not changed.
// Precondition: !values.empty().
struct WallReference {
  double reference_c = 0.0;
  double sigma_c = 0.0;
};
WallReference OneSidedWallReference(const std::vector<double>& values, double sign);

// Thresholds the wall points indices (into temperature_c) with their wall
// assignment wall (same length, values 0..3). ok == false when no wall point
// has a finite temperature.
ThresholdResult ThresholdTemperatures(const std::vector<float>& temperature_c,
                                      const std::vector<std::uint32_t>& indices,
                                      const std::vector<int>& wall,
                                      const ThresholdOptions& options);

}  // namespace thermo::core
