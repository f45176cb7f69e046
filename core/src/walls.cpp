// Wall detection: the paper's Algorithm 1 (§III-A-2) and a robust variant
// (normal-angle histogram, area-weighted projection peaks chosen by area
// coverage and the neighbouring walls' extents, joint least squares).
#include "thermo/core/walls.h"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>

#include "geometry_util.h"

namespace thermo::core {

using internal::DegToRad;
using internal::Direction;
using internal::kPi;
using internal::RadToDeg;

bool WallDetectionOptions::IsValid(std::string* error) const {
  const auto fail = [error](const std::string& message) {
    if (error) *error = "walls." + message;
    return false;
  };
  if (!(theta1 > 0.0 && theta1 < kPi / 2)) return fail("theta1 must be in (0, pi/2) rad");
  if (!(theta2 > 0.0 && theta2 < kPi / 2)) return fail("theta2 must be in (0, pi/2) rad");
  if (!(epsilon > 0.0 && epsilon < 1.0)) return fail("epsilon must be in (0, 1)");
  if (!(axis_corridor > 0.0)) return fail("axis_corridor must be > 0 m");
  if (!(corner_radius > 0.0) || corner_min_points < 1)
    return fail("corner_radius must be > 0 m and corner_min_points >= 1");
  if (max_iterations < 1 || max_iterations > 10000 || literal_max_iterations < 1 ||
      literal_max_iterations > 10000)
    return fail("max_iterations and literal_max_iterations must be in [1, 10000]");
  if (!(literal_theta1 > 0.0 && literal_theta1 < kPi / 2) ||
      !(literal_theta2 > 0.0 && literal_theta2 < kPi / 2))
    return fail("literal_theta1 and literal_theta2 must be in (0, pi/2) rad");
  if (!(hit_gap_m > 0.0) || !(hit_min_fraction >= 0.0 && hit_min_fraction <= 1.0) ||
      hit_min_points < 1 || !(hit_mode_bin_m >= 0.0 && hit_mode_bin_m < hit_gap_m))
    return fail(
        "hit_gap_m must be > 0 m, hit_min_fraction in [0, 1], hit_min_points >= 1 and "
        "hit_mode_bin_m in [0, hit_gap_m)");
  if (!(min_line_support_fraction >= 0.0 && min_line_support_fraction <= 1.0))
    return fail("min_line_support_fraction must be in [0, 1]");
  if (!(angle_bin_deg > 0.0 && angle_bin_deg <= 10.0))
    return fail("angle_bin_deg must be in (0, 10]");
  if (!(normal_alignment_deg > 0.0 && normal_alignment_deg < 45.0))
    return fail("normal_alignment_deg must be in (0, 45)");
  if (!(offset_bin_m > 0.0)) return fail("offset_bin_m must be > 0");
  if (!(min_peak_fraction > 0.0 && min_peak_fraction <= 1.0))
    return fail("min_peak_fraction must be in (0, 1]");
  if (!(min_in_span_fraction >= 0.0 && min_in_span_fraction <= 1.0))
    return fail("min_in_span_fraction must be in [0, 1]");
  if (!(refine_distance_m > 0.0) || refine_iterations < 0)
    return fail("refine_distance_m must be > 0 and refine_iterations >= 0");
  if (!(support_distance_m > 0.0)) return fail("support_distance_m must be > 0");
  if (evidence_rank < 1 || evidence_rank > 100000)
    return fail("evidence_rank must be in [1, 100000]");
  if (!(min_lateral_coverage >= 0.0 && min_lateral_coverage <= 1.0) || !(coverage_cell_m > 0.0))
    return fail("min_lateral_coverage must be in [0, 1] and coverage_cell_m > 0");
  if (!(min_relative_coverage > 0.0 && min_relative_coverage <= 1.0) || max_peak_candidates < 1)
    return fail("min_relative_coverage must be in (0, 1] and max_peak_candidates >= 1");
  if (!(neighbour_extent_margin_m >= 0.0) || !(neighbour_gap_m > 0.0) || !(neighbour_snap_m >= 0.0))
    return fail("neighbour_extent_margin_m and neighbour_snap_m must be >= 0, neighbour_gap_m > 0");
  return true;
}

namespace {

// The line through a and b with its normal turned towards the origin (so the
// origin has n·0 − offset > 0); nullopt when a and b (nearly) coincide.
std::optional<WallLine> LineThrough(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d d = b - a;
  if (d.norm() < 1e-6) return std::nullopt;
  WallLine line;
  line.normal = Eigen::Vector2d(-d.y(), d.x()).normalized();
  line.offset = line.normal.dot(a);
  if (line.offset > 0.0) {
    line.normal = -line.normal;
    line.offset = -line.offset;
  }
  return line;
}

// Sorts walls counter-clockwise by the azimuth of their outward direction.
void SortCounterClockwise(std::array<WallLine, 4>* walls) {
  std::sort(walls->begin(), walls->end(), [](const WallLine& a, const WallLine& b) {
    return std::atan2(-a.normal.y(), -a.normal.x()) < std::atan2(-b.normal.y(), -b.normal.x());
  });
}

std::optional<Eigen::Vector2d> Intersect(const WallLine& a, const WallLine& b) {
  Eigen::Matrix2d m;
  m.row(0) = a.normal.transpose();
  m.row(1) = b.normal.transpose();
  if (std::abs(m.determinant()) < 1e-9) return std::nullopt;
  return Eigen::Vector2d(m.inverse() * Eigen::Vector2d(a.offset, b.offset));
}

void CountSupport(const std::vector<Eigen::Vector2d>& points, double distance,
                  std::array<WallLine, 4>* walls) {
  for (WallLine& wall : *walls) wall.support = 0;
  for (const Eigen::Vector2d& p : points)
    for (WallLine& wall : *walls)
      if (std::abs(wall.normal.dot(p) - wall.offset) <= distance) ++wall.support;
}

// Farthest points on the +x, +y, −x, −y axes after rotating the scan by phi
// (q = R(phi) p), returned in the original frame; nullopt when an axis has no
// point within the corridor.
std::optional<std::array<Eigen::Vector2d, 4>> AxisHits(const std::vector<Eigen::Vector2d>& points,
                                                       double phi, double corridor,
                                                       int* missing_axis) {
  const double c = std::cos(phi), s = std::sin(phi);
  std::array<double, 4> best;
  best.fill(-1.0);
  std::array<Eigen::Vector2d, 4> hits;
  for (const Eigen::Vector2d& p : points) {
    const double qx = c * p.x() - s * p.y();
    const double qy = s * p.x() + c * p.y();
    const std::array<double, 4> along{qx, qy, -qx, -qy};
    const std::array<double, 4> across{qy, qx, qy, qx};
    for (int k = 0; k < 4; ++k) {
      if (along[k] > 0.0 && std::abs(across[k]) < corridor && along[k] > best[k]) {
        best[k] = along[k];
        hits[k] = p;
      }
    }
  }
  for (int k = 0; k < 4; ++k) {
    if (best[k] < 0.0) {
      *missing_axis = k;
      return std::nullopt;
    }
  }
  return hits;
}

const char* AxisName(int k) {
  static const char* const kNames[4] = {"+x", "+y", "-x", "-y"};
  return kNames[k & 3];
}

}  // namespace

double CornerConfidence(const std::vector<Eigen::Vector2d>& points_floor,
                        const std::array<WallLine, 4>& walls, double corner_radius,
                        int corner_min_points) {
  std::array<std::optional<Eigen::Vector2d>, 4> corners;
  for (int k = 0; k < 4; ++k) corners[k] = Intersect(walls[k], walls[(k + 1) % 4]);
  std::array<int, 4> counts{0, 0, 0, 0};
  const double r2 = corner_radius * corner_radius;
  for (const Eigen::Vector2d& p : points_floor)
    for (int k = 0; k < 4; ++k)
      if (corners[k] && (p - *corners[k]).squaredNorm() <= r2) ++counts[k];
  int supported = 0;
  for (int k = 0; k < 4; ++k) supported += counts[k] >= corner_min_points ? 1 : 0;
  return supported / 4.0;
}

namespace {

// Algorithm 1 needs at least 8 wall points; false with result->failure
// saying so otherwise.
bool EnoughForAlgorithmOne(const std::vector<Eigen::Vector2d>& points_floor, WallResult* result) {
  if (points_floor.size() >= 8) return true;
  result->failure = "too few wall points (" + std::to_string(points_floor.size()) +
                    ") for Algorithm 1; need at least 8";
  return false;
}

// The line through a and b, Algorithm 1's wall of axis k; false with
// *reason naming the axis when the two points coincide.
bool AxisLine(const Eigen::Vector2d& a, const Eigen::Vector2d& b, int k, WallLine* line,
              std::string* reason) {
  const auto through = LineThrough(a, b);
  if (!through) {
    *reason = std::string("both points on the ") + AxisName(k) + " axis coincide";
    return false;
  }
  *line = *through;
  return true;
}

// Makes *result the accepted rectangle of `lines`: walls sorted counter-
// clockwise, each wall's point support counted, the corner confidence, ok.
// Leaves result's iterations, note and failure as they are.
void FinishRectangle(const std::vector<Eigen::Vector2d>& points_floor,
                     std::array<WallLine, 4> lines, const WallDetectionOptions& options,
                     WallResult* result) {
  SortCounterClockwise(&lines);
  result->walls = lines;
  CountSupport(points_floor, options.support_distance_m, &result->walls);
  result->confidence = CornerConfidence(points_floor, result->walls, options.corner_radius,
                                        options.corner_min_points);
  result->ok = true;
}

}  // namespace

WallResult DetectWallsPaperLiteral(const std::vector<Eigen::Vector2d>& points_floor,
                                   const WallDetectionOptions& options) {
  WallResult result;
  if (!EnoughForAlgorithmOne(points_floor, &result)) return result;
  std::string last_reason;
  for (int iteration = 0; iteration < options.literal_max_iterations; ++iteration) {
    result.iterations = iteration + 1;
    const double phi = iteration * options.literal_theta1;  // the scan rotated by θ1 per retry
    int missing = -1;
    const auto first = AxisHits(points_floor, phi, options.axis_corridor, &missing);
    const auto second = first ? AxisHits(points_floor, phi + options.literal_theta2,
                                         options.axis_corridor, &missing)
                              : std::nullopt;
    if (!first || !second) {
      last_reason = std::string("no point on the ") + AxisName(missing) + " axis";
      continue;
    }
    std::array<WallLine, 4> lines;
    bool valid = true;
    for (int k = 0; k < 4 && valid; ++k) {
      valid = AxisLine((*first)[k], (*second)[k], k, &lines[k], &last_reason);
    }
    if (!valid) continue;
    // Slope test of Algorithm 1 on the pairs (+x, +y) and (−x, −y), in the
    // scale-free form |cos| (see WallDetectionOptions::epsilon).
    const double cos01 = std::abs(lines[0].normal.dot(lines[1].normal));
    const double cos23 = std::abs(lines[2].normal.dot(lines[3].normal));
    if (!(cos01 < options.epsilon && cos23 < options.epsilon)) {
      std::ostringstream reason;
      reason << "slope test failed (|cos| " << cos01 << ", " << cos23 << " >= epsilon "
             << options.epsilon << ")";
      last_reason = reason.str();
      continue;
    }
    FinishRectangle(points_floor, lines, options, &result);
    return result;
  }
  result.failure = "Algorithm 1 found no rectangle in " +
                   std::to_string(options.literal_max_iterations) +
                   " rotations by theta1 (last attempt: " + last_reason +
                   "); is the scanner inside a rectangular room?";
  return result;
}

namespace {

// Paper Algorithm 1, at its best: the points of one axis corridor sorted by
// their distance along the axis (farthest first).
struct AxisCorridor {
  std::vector<std::pair<double, std::uint32_t>> along;  // (distance, point index)
};

// The corridors of the +x, +y, −x, −y axes after rotating the scan by phi.
std::array<AxisCorridor, 4> AxisCorridors(const std::vector<Eigen::Vector2d>& points, double phi,
                                          double corridor) {
  const double c = std::cos(phi), s = std::sin(phi);
  std::array<AxisCorridor, 4> axes;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector2d& p = points[i];
    const double qx = c * p.x() - s * p.y();
    const double qy = s * p.x() + c * p.y();
    const std::array<double, 4> along{qx, qy, -qx, -qy};
    const std::array<double, 4> across{qy, qx, qy, qx};
    for (int k = 0; k < 4; ++k)
      if (along[k] > 0.0 && std::abs(across[k]) < corridor)
        axes[k].along.emplace_back(along[k], static_cast<std::uint32_t>(i));
  }
  for (AxisCorridor& axis : axes)
    std::sort(axis.along.begin(), axis.along.end(),
              [](const auto& a, const auto& b) { return a.first > b.first; });
  return axes;
}

// The corridor's points fall into runs along the axis (a gap of more than
// gap ends a run): clutter, the wall (with the wall above and below a window),
// the outdoors seen through a window. The hit comes from the farthest run
// holding at least min_points and min_fraction of the largest run's points: a
// lone return, or a facade seen through a window far beyond the wall's own
// points, is not taken. With mode_bin 0 the hit is that run's far end. With
// mode_bin > 0 it is the mean of the run's points within half a bin of the
// median point of its most populated bin of mode_bin along the axis: the wall
// plane, which the wall above and below a window fills, rather than the far
// end that a reveal or a pane recessed behind the plane reaches (the mean of
// the plane's points also averages their range noise). nullopt when no run
// qualifies.
std::optional<Eigen::Vector2d> SupportedFarthest(const std::vector<Eigen::Vector2d>& points,
                                                 const AxisCorridor& axis, double gap,
                                                 double min_fraction, int min_points,
                                                 double mode_bin) {
  const auto& a = axis.along;
  std::vector<std::pair<std::size_t, std::size_t>> runs;  // [first, last] indices, far to near
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (runs.empty() || a[i - 1].first - a[i].first > gap) runs.emplace_back(i, i);
    runs.back().second = i;
  }
  std::size_t largest = 0;
  for (const auto& run : runs) largest = std::max(largest, run.second - run.first + 1);
  const double needed =
      std::max(static_cast<double>(min_points), min_fraction * static_cast<double>(largest));
  for (const auto& [first, last] : runs) {
    if (static_cast<double>(last - first + 1) < needed) continue;
    if (!(mode_bin > 0.0)) return points[a[first].second];
    // Bins counted from the run's far end; the first most populated bin wins
    // (the farthest of equal ones).
    const double far = a[first].first;
    std::size_t best_begin = first, best_end = first, bin_begin = first;
    long bin = 0;
    for (std::size_t i = first; i <= last + 1; ++i) {
      const long b = i <= last ? static_cast<long>((far - a[i].first) / mode_bin) : bin + 1;
      if (b == bin) continue;
      if (i - bin_begin > best_end - best_begin) best_begin = bin_begin, best_end = i;
      bin = b;
      bin_begin = i;
    }
    // Re-centred on the bin's median point, so that the bins' arbitrary phase
    // does not split the plane.
    const double centre = a[best_begin + (best_end - best_begin) / 2].first;
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    int count = 0;
    for (std::size_t i = first; i <= last; ++i) {
      if (std::abs(a[i].first - centre) > 0.5 * mode_bin) continue;
      sum += points[a[i].second];
      ++count;
    }
    return sum / count;
  }
  return std::nullopt;
}

// Points within distance of each line and between its two corners (its
// segment of the rectangle, extended by distance at both ends).
std::array<std::size_t, 4> SegmentSupport(const std::vector<Eigen::Vector2d>& points,
                                          const std::array<WallLine, 4>& lines, double distance) {
  std::array<std::size_t, 4> support{};
  for (const Eigen::Vector2d& p : points) {
    std::array<double, 4> r;
    for (int k = 0; k < 4; ++k) r[k] = lines[k].normal.dot(p) - lines[k].offset;
    for (int k = 0; k < 4; ++k)
      if (std::abs(r[k]) <= distance && r[(k + 1) % 4] >= -distance && r[(k + 3) % 4] >= -distance)
        ++support[k];
  }
  return support;
}

}  // namespace

WallResult DetectWallsPaper(const std::vector<Eigen::Vector2d>& points_floor,
                            const WallDetectionOptions& options) {
  WallResult result;
  if (!EnoughForAlgorithmOne(points_floor, &result)) return result;
  // Rotating by a quarter turn only renames the axes: the distinct attempts
  // cover [0, 90°).
  const int attempts =
      std::min(options.max_iterations, static_cast<int>(std::ceil(kPi / 2 / options.theta1)));
  std::string last_reason;
  bool have_best = false;
  WallResult best;
  std::size_t best_support = 0;
  for (int iteration = 0; iteration < attempts; ++iteration) {
    result.iterations = iteration + 1;
    const double phi = iteration * options.theta1;  // the scan rotated by θ1 per retry
    const auto first_axes = AxisCorridors(points_floor, phi, options.axis_corridor);
    const auto second_axes =
        AxisCorridors(points_floor, phi + options.theta2, options.axis_corridor);
    std::array<WallLine, 4> lines;
    bool valid = true;
    for (int k = 0; k < 4 && valid; ++k) {
      const auto a = SupportedFarthest(points_floor, first_axes[k], options.hit_gap_m,
                                       options.hit_min_fraction, options.hit_min_points,
                                       options.hit_mode_bin_m);
      const auto b = SupportedFarthest(points_floor, second_axes[k], options.hit_gap_m,
                                       options.hit_min_fraction, options.hit_min_points,
                                       options.hit_mode_bin_m);
      if (!a || !b) {
        valid = false;
        last_reason = std::string("no supported point on the ") + AxisName(k) + " axis";
        break;
      }
      valid = AxisLine(*a, *b, k, &lines[k], &last_reason);
    }
    if (!valid) continue;
    // The hard constraint of §III-A-2: each line perpendicular to the two it
    // meets and parallel to the one opposite (|cos| resp. |sin| < ε, see
    // WallDetectionOptions::epsilon). Lines k and k+1 meet (axes in turn).
    double worst_perpendicular = 0.0, worst_parallel = 0.0;
    for (int k = 0; k < 4; ++k) {
      const WallLine& a = lines[k];
      worst_perpendicular =
          std::max(worst_perpendicular, std::abs(a.normal.dot(lines[(k + 1) % 4].normal)));
      const Eigen::Vector2d& n = lines[(k + 2) % 4].normal;
      const double sine = std::abs(a.normal.x() * n.y() - a.normal.y() * n.x());
      // Opposite walls face each other (inward normals anti-parallel).
      worst_parallel = std::max(worst_parallel, a.normal.dot(n) < 0.0 ? sine : 1.0);
    }
    if (!(worst_perpendicular < options.epsilon && worst_parallel < options.epsilon)) {
      std::ostringstream reason;
      reason << "slope test failed (worst |cos| of meeting lines " << worst_perpendicular
             << ", worst |sin| of opposite lines " << worst_parallel << ", epsilon "
             << options.epsilon << ")";
      last_reason = reason.str();
      continue;
    }
    // A line through a point seen through a window (a facade metres beyond)
    // holds few points between its corners: every line must hold at least
    // min_line_support_fraction of the best supported one's.
    const std::array<std::size_t, 4> support =
        SegmentSupport(points_floor, lines, options.support_distance_m);
    const std::size_t strongest = *std::max_element(support.begin(), support.end());
    const std::size_t weakest = *std::min_element(support.begin(), support.end());
    if (static_cast<double>(weakest) <
        options.min_line_support_fraction * static_cast<double>(strongest)) {
      last_reason = "a line holds " + std::to_string(weakest) + " points against " +
                    std::to_string(strongest) + " on the best supported one";
      continue;
    }
    WallResult attempt;
    FinishRectangle(points_floor, lines, options, &attempt);
    attempt.iterations = iteration + 1;
    const std::size_t total = support[0] + support[1] + support[2] + support[3];
    if (!have_best || attempt.confidence > best.confidence ||
        (attempt.confidence == best.confidence && total > best_support)) {
      best = attempt;
      best_support = total;
      have_best = true;
    }
    // Every corner supported: accepted. Otherwise rotate on (the corner
    // support is the soft constraint; the best rectangle is kept).
    if (attempt.confidence >= 1.0) return attempt;
    last_reason = "corner support " + std::to_string(attempt.confidence);
  }
  if (have_best) {
    best.iterations = result.iterations;
    best.note = "no rotation gave four supported corners; the rectangle with most (confidence " +
                std::to_string(best.confidence) + ") is accepted";
    return best;
  }
  result.failure = "Algorithm 1 found no rectangle in " + std::to_string(attempts) +
                   " rotations by theta1 (last attempt: " + last_reason +
                   "); is the scanner inside a rectangular room?";
  return result;
}

namespace {

// One wall direction's peak search. Points vote when their normal is aligned
// with d and (if lateral bounds are given) their coordinate along lateral lies
// within [lateral_min, lateral_max]; with min_offset finite, only peaks at
// least that far along d are walls (see neighbour_extent_margin_m).
struct PeakSearch {
  Eigen::Vector2d d;
  Eigen::Vector2d lateral;
  double lateral_min = -std::numeric_limits<double>::infinity();
  double lateral_max = std::numeric_limits<double>::infinity();
  double min_offset = -std::numeric_limits<double>::infinity();
  // Peaks up to here (just beyond the neighbours' far ends) are preferred.
  double preferred_max = std::numeric_limits<double>::infinity();
};

// How a direction's wall is chosen among the projection peaks.
enum class PeakRule {
  kLargest,   // the peak with most points (first pass, before the room's extent is known)
  kFarthest,  // the farthest peak covering enough of the wall's area
};

// A candidate plane: bins [bin − 1, bin + 1] of the projection histogram.
struct PeakCandidate {
  std::size_t bin = 0;
  double area = 0.0;        // weighted in-span votes of the three bins
  std::uint32_t count = 0;  // in-span votes of the three bins
  double sum = 0.0;         // of d·p over its in-span voters
  std::size_t voters = 0;
  std::vector<char> occupied;  // coverage cells
};

// The points that vote in a direction's peak search and their projection
// histogram along d (bins of offset_bin_m), with three-bin sums so a plane
// straddling two bins keeps its strength.
struct PeakHistogram {
  std::vector<char> votes;    // point i votes
  std::vector<char> spanned;  // point i lies inside the vertical span (or no span is known)
  std::size_t bins = 0;
  std::vector<double> a3;         // weighted in-span votes of bins b − 1 … b + 1
  std::vector<std::uint32_t> s3;  // in-span votes of bins b − 1 … b + 1
  std::vector<char> plausible;    // enough points, enough of them in the span
  double largest = 0.0;           // max a3 over plausible bins
  std::uint32_t most = 0;         // max s3 over plausible bins
  std::size_t BinOf(const WallInput& input, const PeakSearch& search, double bin,
                    std::size_t i) const {
    return std::min(bins - 1, static_cast<std::size_t>(search.d.dot(input.points_floor[i]) / bin));
  }
};

PeakHistogram BuildPeakHistogram(const WallInput& input, const PeakSearch& search, bool use_span,
                                 const WallDetectionOptions& options) {
  const double cos_align = std::cos(DegToRad(options.normal_alignment_deg));
  const double span_margin = 0.1;
  const std::size_t n = input.points_floor.size();
  const bool weighted = input.weights.size() == n;
  PeakHistogram h;
  h.votes.assign(n, 0);
  h.spanned.assign(n, 0);
  double s_max = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d& p = input.points_floor[i];
    const double s = search.d.dot(p);
    if (!(s > 0.0)) continue;
    if (std::abs(input.normals_floor[i].dot(search.d)) < cos_align) continue;
    const double w = search.lateral.dot(p);
    if (w < search.lateral_min || w > search.lateral_max) continue;
    h.votes[i] = 1;
    h.spanned[i] = !use_span || (input.heights[i] >= input.floor_z - span_margin &&
                                 input.heights[i] <= input.ceiling_z + span_margin);
    s_max = std::max(s_max, s);
  }
  const double bin = options.offset_bin_m;
  h.bins = std::min<std::size_t>(static_cast<std::size_t>(s_max / bin) + 3, 4000000);
  std::vector<std::uint32_t> count(h.bins, 0), spanned(h.bins, 0);
  std::vector<double> area(h.bins, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    if (!h.votes[i]) continue;
    const std::size_t b = h.BinOf(input, search, bin, i);
    ++count[b];
    if (!h.spanned[i]) continue;
    ++spanned[b];
    area[b] += weighted ? static_cast<double>(input.weights[i]) : 1.0;
  }
  const std::size_t bins = h.bins;
  const auto sum3 = [bins](const auto& v, std::size_t b) {
    return v[b] + (b > 0 ? v[b - 1] : 0) + (b + 1 < bins ? v[b + 1] : 0);
  };
  h.a3.assign(bins, 0.0);
  h.s3.assign(bins, 0);
  h.plausible.assign(bins, 0);
  for (std::size_t b = 0; b < bins; ++b) {
    h.a3[b] = sum3(area, b);
    h.s3[b] = sum3(spanned, b);
    const std::uint32_t c3 = sum3(count, b);
    // Enough points inside the vertical span (a facade seen through a window
    // extends far above and below the room).
    h.plausible[b] = c3 >= options.min_wall_points &&
                     h.s3[b] >= options.min_in_span_fraction * static_cast<double>(c3);
    if (!h.plausible[b]) continue;
    h.largest = std::max(h.largest, h.a3[b]);
    h.most = std::max(h.most, h.s3[b]);
  }
  return h;
}

// The histogram's plausible local maxima that are strong by area (a far wall)
// or by points (a near one; a facade seen through a window has a large area
// from few points): at most max_peak_candidates of them, the largest by area,
// in bin order.
std::vector<PeakCandidate> PeakCandidates(const PeakHistogram& h,
                                          const WallDetectionOptions& options) {
  std::vector<PeakCandidate> candidates;
  const std::vector<double>& a3 = h.a3;
  for (std::size_t b = 0; b < h.bins; ++b) {
    const bool local_max = (b + 1 >= h.bins || a3[b] > a3[b + 1]) && (b == 0 || a3[b] >= a3[b - 1]);
    if (!local_max || !h.plausible[b] ||
        (a3[b] < options.min_peak_fraction * h.largest &&
         h.s3[b] < options.min_peak_fraction * static_cast<double>(h.most)))
      continue;
    PeakCandidate candidate;
    candidate.bin = b;
    candidate.area = a3[b];
    candidate.count = h.s3[b];
    candidates.push_back(std::move(candidate));
  }
  if (candidates.size() > options.max_peak_candidates) {
    std::stable_sort(
        candidates.begin(), candidates.end(),
        [](const PeakCandidate& a, const PeakCandidate& b) { return a.area > b.area; });
    candidates.resize(options.max_peak_candidates);
    std::sort(candidates.begin(), candidates.end(),
              [](const PeakCandidate& a, const PeakCandidate& b) { return a.bin < b.bin; });
  }
  return candidates;
}

// Coverage cells over the wall's length × the room's height (the length only
// when the span or the lateral bounds are unknown): columns × rows.
struct CoverageGrid {
  std::size_t columns = 1, rows = 1;
  double cell = 1.0;
};

CoverageGrid MakeCoverageGrid(const WallInput& input, const PeakSearch& search, bool use_span,
                              const WallDetectionOptions& options) {
  const bool bounded = std::isfinite(search.lateral_min) && std::isfinite(search.lateral_max) &&
                       search.lateral_max > search.lateral_min;
  CoverageGrid grid;
  grid.cell = options.coverage_cell_m;
  if (bounded) {
    grid.columns = std::clamp<std::size_t>(
        static_cast<std::size_t>((search.lateral_max - search.lateral_min) / grid.cell), 1, 100000);
  }
  if (use_span) {
    grid.rows = std::clamp<std::size_t>(
        static_cast<std::size_t>((input.ceiling_z - input.floor_z) / grid.cell), 1, 100000);
  }
  return grid;
}

// Adds every voting in-span point to the candidates whose three bins hold it:
// the sum of d·p, the voter count and (need_coverage) its coverage cell.
void AccumulateVoters(const WallInput& input, const PeakSearch& search, const PeakHistogram& h,
                      bool use_span, const CoverageGrid& grid, bool need_coverage,
                      const WallDetectionOptions& options, std::vector<PeakCandidate>* candidates) {
  // Bin → candidate (candidates are local maxima, so at most two share a bin
  // of their three-bin windows; the owner table keeps both).
  std::vector<std::array<int, 2>> owner(h.bins, {-1, -1});
  for (std::size_t c = 0; c < candidates->size(); ++c) {
    PeakCandidate& candidate = (*candidates)[c];
    if (need_coverage) candidate.occupied.assign(grid.columns * grid.rows, 0);
    const std::size_t b = candidate.bin;
    for (std::size_t k = (b > 0 ? b - 1 : 0); k <= std::min(h.bins - 1, b + 1); ++k)
      owner[k][owner[k][0] < 0 ? 0 : 1] = static_cast<int>(c);
  }
  for (std::size_t i = 0; i < input.points_floor.size(); ++i) {
    if (!h.votes[i] || !h.spanned[i]) continue;
    const std::size_t b = h.BinOf(input, search, options.offset_bin_m, i);
    for (const int c : owner[b]) {
      if (c < 0) continue;
      PeakCandidate& candidate = (*candidates)[static_cast<std::size_t>(c)];
      candidate.sum += search.d.dot(input.points_floor[i]);
      ++candidate.voters;
      if (!need_coverage) continue;
      const double w = (search.lateral.dot(input.points_floor[i]) - search.lateral_min) / grid.cell;
      const std::size_t column =
          std::min(grid.columns - 1, static_cast<std::size_t>(std::max(0.0, w)));
      const double z = use_span ? (input.heights[i] - input.floor_z) / grid.cell : 0.0;
      const std::size_t row = std::min(grid.rows - 1, static_cast<std::size_t>(std::max(0.0, z)));
      candidate.occupied[row * grid.columns + column] = 1;
    }
  }
}

// A candidate's plane offset along d: the mean d·p of its voters, or its
// bin's centre without voters.
double PeakOffset(const PeakCandidate& c, double bin) {
  return c.voters > 0 ? c.sum / static_cast<double>(c.voters)
                      : (static_cast<double>(c.bin) + 0.5) * bin;
}

// PeakRule::kFarthest among candidates already accumulated: only planes at or
// beyond the neighbouring walls' far ends, and of those the ones just beyond
// (where the neighbours end: the corners) when any; then the farthest plane
// covering enough of the wall's area (recessed glass, reveals and facades
// seen through windows cover little of it, clutter in front lies nearer).
std::optional<double> FarthestPeak(const std::vector<PeakCandidate>& candidates,
                                   const PeakSearch& search, bool need_coverage,
                                   const WallDetectionOptions& options) {
  const auto mean_of = [&options](const PeakCandidate& c) {
    return PeakOffset(c, options.offset_bin_m);
  };
  std::vector<const PeakCandidate*> beyond, near;
  for (const PeakCandidate& c : candidates) {
    const double s = mean_of(c);
    if (s < search.min_offset) continue;
    beyond.push_back(&c);
    if (s <= search.preferred_max) near.push_back(&c);
  }
  if (beyond.empty()) return std::nullopt;
  if (!near.empty()) beyond = near;
  if (!need_coverage) return mean_of(*beyond.back());
  std::vector<double> coverage(beyond.size(), 0.0);
  double best_coverage = 0.0;
  for (std::size_t c = 0; c < beyond.size(); ++c) {
    std::size_t filled = 0;
    for (const char o : beyond[c]->occupied) filled += o ? 1 : 0;
    coverage[c] = static_cast<double>(filled) / static_cast<double>(beyond[c]->occupied.size());
    best_coverage = std::max(best_coverage, coverage[c]);
  }
  const double needed =
      std::min(options.min_lateral_coverage, options.min_relative_coverage * best_coverage);
  for (std::size_t c = beyond.size(); c-- > 0;)
    if (coverage[c] >= needed) return mean_of(*beyond[c]);
  return mean_of(*beyond.back());
}

std::optional<double> FindWallPeak(const WallInput& input, const PeakSearch& search, PeakRule rule,
                                   const WallDetectionOptions& options) {
  const bool use_span = input.has_span && input.heights.size() == input.points_floor.size() &&
                        input.ceiling_z > input.floor_z;
  const PeakHistogram histogram = BuildPeakHistogram(input, search, use_span, options);
  std::vector<PeakCandidate> candidates = PeakCandidates(histogram, options);
  if (candidates.empty()) return std::nullopt;
  const CoverageGrid grid = MakeCoverageGrid(input, search, use_span, options);
  const bool need_coverage = rule == PeakRule::kFarthest && grid.columns * grid.rows > 1;
  AccumulateVoters(input, search, histogram, use_span, grid, need_coverage, options, &candidates);
  if (rule == PeakRule::kLargest) {
    const PeakCandidate* best = &candidates.front();
    for (const PeakCandidate& c : candidates)
      if (c.count > best->count) best = &c;
    return PeakOffset(*best, options.offset_bin_m);
  }
  return FarthestPeak(candidates, search, need_coverage, options);
}

// How far the wall line {p : side·p = offset} visibly runs along d: its
// points (within band, normals aligned with side, inside the span) in cells of
// 0.1 m along d, walked outward from the first occupied cell at d·p ≥ 0 until
// a gap of neighbour_gap_m; the far end of the last occupied cell (a cell
// needs two points). Points seen through a window beyond the far wall (a
// facade 12 m away) lie past such a gap. −inf when the line has too few points.
double NeighbourExtent(const WallInput& input, const Eigen::Vector2d& side, double offset,
                       const Eigen::Vector2d& d, double band, const WallDetectionOptions& options) {
  const double cos_align = std::cos(DegToRad(options.normal_alignment_deg));
  const bool use_span = input.has_span && input.heights.size() == input.points_floor.size() &&
                        input.ceiling_z > input.floor_z;
  constexpr double kCell = 0.1;
  std::vector<std::uint32_t> cells;
  std::size_t total = 0;
  for (std::size_t i = 0; i < input.points_floor.size(); ++i) {
    const Eigen::Vector2d& p = input.points_floor[i];
    if (std::abs(side.dot(p) - offset) > band) continue;
    if (std::abs(input.normals_floor[i].dot(side)) < cos_align) continue;
    if (use_span &&
        (input.heights[i] < input.floor_z - 0.1 || input.heights[i] > input.ceiling_z + 0.1))
      continue;
    const double s = d.dot(p);
    if (!(s >= 0.0) || s > 1.0e4) continue;
    const std::size_t cell = static_cast<std::size_t>(s / kCell);
    if (cell >= cells.size()) cells.resize(cell + 1, 0);
    ++cells[cell];
    ++total;
  }
  if (total < options.min_wall_points) return -std::numeric_limits<double>::infinity();
  const std::size_t max_gap =
      std::max<std::size_t>(1, static_cast<std::size_t>(options.neighbour_gap_m / kCell));
  std::size_t last = cells.size();
  for (std::size_t c = 0; c < cells.size(); ++c) {
    if (cells[c] < 2) continue;
    if (last != cells.size() && c - last > max_gap) break;
    last = c;
  }
  if (last == cells.size()) return -std::numeric_limits<double>::infinity();
  return static_cast<double>(last + 1) * kCell;
}

// The room's observed extent along d between the lateral bounds (the
// evidence_rank-th largest d·p over the wall and horizontal points inside the
// vertical span): every point seen lies inside the room, so an occluded wall
// lies at least this far. nullopt when fewer than min_wall_points lie towards d.
std::optional<double> ObservedExtent(const WallInput& input, const Eigen::Vector2d& d,
                                     const Eigen::Vector2d& lateral, double lateral_min,
                                     double lateral_max, const WallDetectionOptions& options) {
  const bool use_span = input.has_span && input.ceiling_z > input.floor_z;
  std::vector<double> along;
  const auto add = [&](const std::vector<Eigen::Vector2d>& points,
                       const std::vector<double>& heights) {
    const bool heights_known = heights.size() == points.size();
    for (std::size_t i = 0; i < points.size(); ++i) {
      if (use_span && heights_known &&
          (heights[i] < input.floor_z - 0.1 || heights[i] > input.ceiling_z + 0.1))
        continue;
      const double s = d.dot(points[i]);
      const double w = lateral.dot(points[i]);
      if (!(s > 0.0) || w < lateral_min || w > lateral_max) continue;
      along.push_back(s);
    }
  };
  add(input.points_floor, input.heights);
  if (input.horizontal_heights.size() == input.horizontal_points_floor.size())
    add(input.horizontal_points_floor, input.horizontal_heights);
  if (along.size() < options.min_wall_points || along.empty()) return std::nullopt;
  const std::size_t rank = std::min(along.size(), std::max<std::size_t>(1, options.evidence_rank));
  std::nth_element(along.begin(), along.begin() + static_cast<long>(rank - 1), along.end(),
                   std::greater<double>());
  return along[rank - 1];
}

}  // namespace

std::vector<float> SurfaceWeights(const std::vector<Eigen::Vector3f>& points_data,
                                  const std::vector<Eigen::Vector3f>& normals,
                                  const std::vector<std::uint16_t>& station,
                                  const std::vector<Eigen::Vector3f>& origins_data,
                                  const std::vector<std::uint32_t>& indices) {
  std::vector<float> weights(indices.size(), 1.0f);
  const bool per_station = station.size() == points_data.size() && !origins_data.empty();
  for (std::size_t j = 0; j < indices.size(); ++j) {
    const std::uint32_t i = indices[j];
    Eigen::Vector3f ray = points_data[i];
    if (per_station && station[i] < origins_data.size()) ray -= origins_data[station[i]];
    const float r2 = ray.squaredNorm();
    float cosine = 1.0f;
    if (i < normals.size() && normals[i].squaredNorm() > 0.25f && r2 > 0.0f)
      cosine = std::abs(normals[i].dot(ray)) / (normals[i].norm() * std::sqrt(r2));
    weights[j] = r2 / std::max(cosine, 0.25f);
  }
  return weights;
}

namespace {

// The robust detection's sides in frame order: wall k faces direction
// theta + k·90°.
constexpr const char* kSideNames[4] = {"+u", "+v", "-u", "-v"};

// The dominant wall direction theta (mod 90°) of the horizontal normals: a
// histogram of normal azimuths mod 90°, circularly smoothed, then the
// circular mean of 4α near the peak. nullopt with *failure when too few
// normals are horizontal.
std::optional<double> DominantWallDirection(const WallInput& input,
                                            const WallDetectionOptions& options,
                                            std::string* failure) {
  const int bins = std::max(4, static_cast<int>(std::lround(90.0 / options.angle_bin_deg)));
  const double bin_rad = (kPi / 2) / bins;
  std::vector<double> histogram(bins, 0.0);
  std::size_t voters = 0;
  for (const Eigen::Vector2d& normal : input.normals_floor) {
    if (normal.squaredNorm() < 0.25) continue;
    double a = std::fmod(std::atan2(normal.y(), normal.x()), kPi / 2);
    if (a < 0) a += kPi / 2;
    histogram[std::min(bins - 1, static_cast<int>(a / bin_rad))] += 1.0;
    ++voters;
  }
  if (voters < 4 * options.min_wall_points) {
    *failure = "too few points with horizontal normals (" + std::to_string(voters) +
               ") to find the wall direction";
    return std::nullopt;
  }
  int peak = 0;
  double peak_value = -1.0;
  for (int b = 0; b < bins; ++b) {
    const double v = histogram[(b + bins - 1) % bins] + histogram[b] + histogram[(b + 1) % bins];
    if (v > peak_value) {
      peak_value = v;
      peak = b;
    }
  }
  const double alpha0 = (peak + 0.5) * bin_rad;
  Eigen::Vector2d sum4 = Eigen::Vector2d::Zero();
  for (const Eigen::Vector2d& normal : input.normals_floor) {
    if (normal.squaredNorm() < 0.25) continue;
    const double a = std::atan2(normal.y(), normal.x());
    const double diff = std::remainder(a - alpha0, kPi / 2);
    if (std::abs(diff) <= DegToRad(2.0) + bin_rad) sum4 += Direction(4.0 * a);
  }
  return std::atan2(sum4.y(), sum4.x()) / 4.0;
}

// The four wall offsets c (wall k along Direction(theta + k·90°)) and which
// walls are inferred: per direction, first the largest-area peak (a rough
// rectangle), then three times the farthest peak that covers enough of the
// wall's area and lies at or beyond the far ends of the neighbouring walls,
// counting only the points between the neighbouring walls of the previous
// pass. With options.infer_occluded_wall one wall without a candidate is
// placed at the room's observed extent. False with *error naming the
// direction when a wall is found nowhere.
bool RoughRectangle(const WallInput& input, const WallDetectionOptions& options, double theta,
                    std::array<double, 4>* c, std::array<bool, 4>* inferred, std::string* error) {
  for (int pass = 0; pass < 4; ++pass) {
    std::array<double, 4> next{};
    std::array<bool, 4> next_inferred{false, false, false, false};
    for (int k = 0; k < 4; ++k) {
      double extent = -std::numeric_limits<double>::infinity();
      PeakSearch search;
      search.d = Direction(theta + k * kPi / 2);
      search.lateral = Direction(theta + (k + 1) * kPi / 2);
      if (pass > 0) {
        const double margin = 0.1;
        search.lateral_min = -(*c)[(k + 3) % 4] - margin;
        search.lateral_max = (*c)[(k + 1) % 4] + margin;
        // The neighbouring walls run up to this wall: it lies at or beyond
        // their far ends.
        const double band = options.refine_distance_m;
        extent = std::max(NeighbourExtent(input, Direction(theta + (k + 1) * kPi / 2),
                                          (*c)[(k + 1) % 4], search.d, band, options),
                          NeighbourExtent(input, Direction(theta + (k + 3) * kPi / 2),
                                          (*c)[(k + 3) % 4], search.d, band, options));
        search.min_offset = extent - options.neighbour_extent_margin_m;
        search.preferred_max = extent + options.neighbour_snap_m;
      }
      std::optional<double> offset = FindWallPeak(
          input, search, pass == 0 ? PeakRule::kLargest : PeakRule::kFarthest, options);
      const bool another_inferred =
          std::find(next_inferred.begin(), next_inferred.end(), true) != next_inferred.end();
      if (!offset && options.infer_occluded_wall && !another_inferred) {
        // No wall candidate: infer the wall at the room's observed extent.
        const auto observed = ObservedExtent(input, search.d, search.lateral, search.lateral_min,
                                             search.lateral_max, options);
        if (observed && std::max(*observed, extent) > 0.0) {
          offset = std::max(*observed, extent);
          next_inferred[k] = true;
        }
      }
      if (!offset) {
        std::ostringstream failure;
        failure << "no wall found towards azimuth "
                << std::lround(RadToDeg(std::atan2(search.d.y(), search.d.x())))
                << " deg of frame D";
        if (std::isfinite(search.min_offset))
          failure << " at or beyond the far ends of its neighbouring walls ("
                  << std::lround(100.0 * std::max(0.0, search.min_offset)) / 100.0 << " m)";
        failure << ": the first station may be outside the room, or that wall is completely "
                   "occluded";
        *error = failure.str();
        return false;
      }
      next[k] = *offset;
    }
    *c = next;
    *inferred = next_inferred;
  }
  return true;
}

// Joint Gauss–Newton fit of one angle and four offsets: r = d_k(θ)·p − c_k
// over the points near each seen wall (inferred walls keep their offset).
// *iterations counts the steps taken; false with *failure when a seen wall
// keeps too few supporting points.
bool RefineRectangle(const WallInput& input, const WallDetectionOptions& options,
                     const std::array<bool, 4>& inferred, double* theta_io,
                     std::array<double, 4>* c_io, int* iterations, std::string* failure) {
  const std::size_t n = input.points_floor.size();
  double& theta = *theta_io;
  std::array<double, 4>& c = *c_io;
  const double cos_align = std::cos(DegToRad(options.normal_alignment_deg));
  const bool use_span =
      input.has_span && input.heights.size() == n && input.ceiling_z > input.floor_z;
  for (int iteration = 0; iteration < options.refine_iterations; ++iteration) {
    Eigen::Matrix<double, 5, 5> jtj = Eigen::Matrix<double, 5, 5>::Zero();
    Eigen::Matrix<double, 5, 1> jtr = Eigen::Matrix<double, 5, 1>::Zero();
    std::array<std::size_t, 4> inliers{0, 0, 0, 0};
    std::array<Eigen::Vector2d, 4> d, lateral;
    for (int k = 0; k < 4; ++k) {
      d[k] = Direction(theta + k * kPi / 2);
      lateral[k] = Direction(theta + (k + 1) * kPi / 2);
    }
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector2d& p = input.points_floor[i];
      if (use_span &&
          (input.heights[i] < input.floor_z - 0.1 || input.heights[i] > input.ceiling_z + 0.1))
        continue;
      for (int k = 0; k < 4; ++k) {
        if (inferred[k]) continue;  // no points: its offset is held fixed
        const double r = d[k].dot(p) - c[k];
        if (std::abs(r) > options.refine_distance_m) continue;
        if (std::abs(input.normals_floor[i].dot(d[k])) < cos_align) continue;
        const double w = lateral[k].dot(p);
        if (w < -c[(k + 3) % 4] || w > c[(k + 1) % 4]) continue;
        Eigen::Matrix<double, 5, 1> j = Eigen::Matrix<double, 5, 1>::Zero();
        j(0) = lateral[k].dot(p);  // ∂(d_k(θ)·p)/∂θ = d_{k+1}·p
        j(1 + k) = -1.0;
        jtj += j * j.transpose();
        jtr += j * r;
        ++inliers[k];
      }
    }
    for (int k = 0; k < 4; ++k) {
      if (inferred[k]) {
        jtj(1 + k, 1 + k) += 1.0;  // step 0 for the inferred offset
        continue;
      }
      if (inliers[k] < options.min_wall_points) {
        *failure = "wall " + std::string(kSideNames[k]) + " has only " +
                   std::to_string(inliers[k]) + " supporting points after refinement";
        return false;
      }
    }
    const Eigen::Matrix<double, 5, 1> step = jtj.ldlt().solve(-jtr);
    if (!step.allFinite()) break;
    theta += step(0);
    for (int k = 0; k < 4; ++k) c[k] += step(1 + k);
    *iterations = iteration + 1;
    if (step.cwiseAbs().maxCoeff() < 1e-9) break;
  }
  return true;
}

// Places every inferred wall again at the observed extent, in the refined
// directions; returns the note that says so (empty when none is inferred).
std::string PlaceInferredWalls(const WallInput& input, const WallDetectionOptions& options,
                               double theta, const std::array<bool, 4>& inferred,
                               std::array<double, 4>* c_io) {
  std::array<double, 4>& c = *c_io;
  std::ostringstream note;
  for (int k = 0; k < 4; ++k) {
    if (!inferred[k]) continue;
    const Eigen::Vector2d d = Direction(theta + k * kPi / 2);
    const Eigen::Vector2d lateral = Direction(theta + (k + 1) * kPi / 2);
    const double band = options.refine_distance_m;
    const double extent =
        std::max(NeighbourExtent(input, lateral, c[(k + 1) % 4], d, band, options),
                 NeighbourExtent(input, Direction(theta + (k + 3) * kPi / 2), c[(k + 3) % 4], d,
                                 band, options));
    const auto observed =
        ObservedExtent(input, d, lateral, -c[(k + 3) % 4] - 0.1, c[(k + 1) % 4] + 0.1, options);
    if (observed) c[k] = std::max(*observed, extent);
    note << "wall towards azimuth " << std::lround(RadToDeg(std::atan2(d.y(), d.x())))
         << " deg of frame D inferred, not seen: no wall candidate at or beyond its neighbouring "
            "walls' far ends (completely occluded?); placed at the room's observed extent "
         << std::lround(100.0 * c[k]) / 100.0 << " m (a lower bound), confidence halved";
  }
  return note.str();
}

}  // namespace

WallResult DetectWallsRobust(const WallInput& input, const WallDetectionOptions& options) {
  WallResult result;
  const std::size_t n = input.points_floor.size();
  if (input.normals_floor.size() != n) {
    result.failure = "robust wall detection needs one floor-plane normal per point (got " +
                     std::to_string(input.normals_floor.size()) + " for " + std::to_string(n) +
                     " points)";
    return result;
  }
  if (n < 4 * options.min_wall_points) {
    result.failure = "too few wall points (" + std::to_string(n) + ") to find four walls; need " +
                     std::to_string(4 * options.min_wall_points);
    return result;
  }
  const std::optional<double> direction = DominantWallDirection(input, options, &result.failure);
  if (!direction) return result;
  double theta = *direction;
  std::array<double, 4> c{};
  std::array<bool, 4> inferred{false, false, false, false};
  if (!RoughRectangle(input, options, theta, &c, &inferred, &result.failure)) return result;
  if (!RefineRectangle(input, options, inferred, &theta, &c, &result.iterations, &result.failure)) {
    return result;
  }
  const std::string note = PlaceInferredWalls(input, options, theta, inferred, &c);
  for (int k = 0; k < 4; ++k) {
    if (!(c[k] > 0.0)) {
      result.failure = "the origin is not inside the fitted rectangle (wall " +
                       std::string(kSideNames[k]) + "): the first station must be inside the room";
      return result;
    }
    result.walls[k].normal = -Direction(theta + k * kPi / 2);
    result.walls[k].offset = -c[k];
    result.walls[k].inferred = inferred[k];
  }
  SortCounterClockwise(&result.walls);
  CountSupport(input.points_floor, options.support_distance_m, &result.walls);
  result.confidence = CornerConfidence(input.points_floor, result.walls, options.corner_radius,
                                       options.corner_min_points);
  if (std::find(inferred.begin(), inferred.end(), true) != inferred.end()) {
    result.confidence *= 0.5;
    result.note = note;
  }
  result.ok = true;
  return result;
}

WallResult DetectWalls(const WallInput& input, const WallDetectionOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) {
    WallResult result;
    result.failure = error;
    return result;
  }
  switch (options.variant) {
    case Variant::kPaper:
      return DetectWallsPaper(input.points_floor, options);
    case Variant::kPaperLiteral:
      return DetectWallsPaperLiteral(input.points_floor, options);
    case Variant::kRobust:
      break;
  }
  return DetectWallsRobust(input, options);
}

}  // namespace thermo::core
