// Stage 3 (paper §III-A-2): the four walls of a rectangular room as lines in
// the floor plane of frame D. Three variants:
//  - kPaper: Algorithm 1 with every choice the text leaves open made in its
//    favour (docs/paper-baseline.md). Farthest points on the ±x/±y axes, a
//    second set after rotating the scan by θ2 and back, four lines through the
//    point pairs. An axis point is the far end of the farthest well supported
//    run of points along the axis (a lone return or a facade seen through a
//    window is not a wall; see hit_gap_m). The hard constraint: each line
//    perpendicular to the two it meets and parallel to the one opposite, and
//    every line holding min_line_support_fraction of the best line's points
//    between its corners (a line through a facade seen through a window holds
//    few). The soft constraint: points at all four corners; confidence =
//    supported corners / 4. While a constraint fails the scan is rotated by
//    θ1, over the distinct rotations [0, 90°) within max_iterations; when no
//    rotation has four supported corners, the rectangle with the most is
//    accepted with its confidence.
//  - kPaperLiteral: Algorithm 1 as printed — the farthest point on each axis,
//    the slope test on the pairs (+x, +y) and (−x, −y) only, the first
//    rectangle passing it accepted whatever its corner support.
//  - kRobust: dominant direction from a histogram of normal angles mod 90°,
//    per direction a histogram of projections weighted by the surface area
//    each point stands for (range² / |cos incidence|, so a far wall is not
//    outvoted by a densely sampled near box face); among its peaks inside the
//    room's vertical span and at or beyond the far ends of the two
//    neighbouring walls, the farthest that covers enough of the wall's area
//    (length × height; recessed glass, reveals and facades seen through
//    windows cover little of it), then a joint least-squares fit of the
//    rectangle (one angle, four offsets).
//    A wall that no candidate supports (completely occluded by clutter from
//    every station) is inferred, when the three others are found, at the
//    room's observed extent towards it: the farthest wall, floor or ceiling
//    point between its neighbouring walls, or the neighbours' far ends if
//    farther. Such a wall is a lower bound on the true one; it is flagged
//    (WallLine::inferred, WallResult::note) and the confidence is halved.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "thermo/core/types.h"

namespace thermo::core {

struct WallDetectionOptions {
  Variant variant = Variant::kRobust;

  // --- Algorithm 1 (kPaper, kPaperLiteral) ---
  double theta1 = 1.0 * 3.14159265358979323846 / 180.0;  // kPaper: retry rotation, rad
  // Second-point rotation, rad. kPaper: 8° (chosen on the dev suite's
  // hand-written rooms over 15°: both points of a line on the same wall more
  // often); kPaperLiteral: literal_theta2.
  double theta2 = 8.0 * 3.14159265358979323846 / 180.0;
  double literal_theta2 = 15.0 * 3.14159265358979323846 / 180.0;
  // Tolerance of the slope test. The paper's S1 + 1/S2 equals
  // (d1·d2)/(d1x·d2y) for line directions d1, d2, which overflows for walls
  // parallel to an axis; the scale-free |d1·d2|/(|d1||d2|) = |cos| < ε is
  // tested instead (ε = sin of the angular tolerance; 0.035 ≈ 2°), and for
  // opposite lines (kPaper) |sin| < ε.
  double epsilon = 0.035;
  double axis_corridor = 0.03;  // m: points within this of an axis count as "on" it
  double corner_radius = 0.15;  // m: corner support radius for the confidence
  int corner_min_points = 10;   // points within corner_radius for a supported corner
  int max_iterations = 90;      // kPaper: rotations by theta1 before giving up
  // kPaperLiteral's retry rotation and bound (180° in 5° steps).
  double literal_theta1 = 5.0 * 3.14159265358979323846 / 180.0;
  int literal_max_iterations = 36;
  // kPaper: the axis point is the far end of the farthest run of corridor
  // points (runs split by gaps > hit_gap_m along the axis) holding at least
  // hit_min_points and hit_min_fraction of the corridor's largest run (the
  // paper's "considerable number of points", applied to the points that define
  // the lines; a facade seen through a window holds few).
  double hit_gap_m = 0.3;
  double hit_min_fraction = 0.3;
  int hit_min_points = 10;
  // kPaper: within that run, the axis point is the middle point of its most
  // populated bin of hit_mode_bin_m along the axis (the wall plane, filled by
  // the wall above and below a window) instead of the run's far end (which a
  // reveal or a recessed pane behind the plane reaches); 0 takes the far end.
  double hit_mode_bin_m = 0.02;
  // kPaper: each line's points between its corners (within support_distance_m)
  // at least this fraction of the best supported line's.
  double min_line_support_fraction = 0.1;

  // --- robust ---
  double angle_bin_deg = 0.5;         // normal-angle histogram bin (mod 90°)
  double normal_alignment_deg = 20;   // a point votes for a wall direction within this angle
  double offset_bin_m = 0.02;         // projection histogram bin
  double min_peak_fraction = 0.1;     // of the side's largest peak, to count as a wall candidate
  double min_in_span_fraction = 0.8;  // of a candidate's points inside the vertical span
  // A candidate covering at least this fraction of the wall's (u, z) area in
  // coverage_cell_m squares is always acceptable (see min_relative_coverage).
  double min_lateral_coverage = 0.6;
  double coverage_cell_m = 0.10;
  // Among the candidate planes of one direction (beyond the neighbouring
  // walls' far ends, see neighbour_extent_margin_m), the wall is the farthest
  // whose area coverage (fraction of coverage_cell_m squares of the wall's
  // length × room height holding a point) is at least this fraction of the
  // best candidate's: recessed glass spans much of a wall's length but little
  // of its area, a facade through a window less still.
  double min_relative_coverage = 0.75;
  std::size_t max_peak_candidates = 32;  // strongest peaks examined per direction
  // A wall lies at or beyond the far ends of its two neighbouring walls (the
  // end of their contiguous run of points along its direction, a gap of
  // neighbour_gap_m ending the run), less this margin: a box face in front of
  // an occluded wall is not the wall when the side walls visibly run past it.
  double neighbour_extent_margin_m = 0.45;  // > a window reveal (wall thickness)
  double neighbour_gap_m = 1.0;
  // Candidates no farther than the neighbours' far ends plus this are
  // preferred (the wall meets its neighbours at the corners; a facade seen
  // through a window lies metres beyond); the others count only when there is
  // none (the neighbours' far ends are occluded).
  double neighbour_snap_m = 0.5;
  std::size_t min_wall_points = 30;  // fewer supporting points: that wall is missing
  double refine_distance_m = 0.05;   // inlier band of the least-squares refinement
  int refine_iterations = 5;

  double support_distance_m = 0.10;  // WallLine::support counts points within this
  // robust: infer one completely occluded wall (see the file comment) instead
  // of failing; at least min_wall_points points must lie towards it.
  bool infer_occluded_wall = true;
  // The inferred wall lies at the evidence_rank-th farthest evidence point
  // (a few stray returns do not push it out).
  std::size_t evidence_rank = 5;
  bool IsValid(std::string* error) const;
};

// Input of the wall stage: floor-plane points (after floor/ceiling removal),
// optionally their horizontal normals and heights (the robust variant needs the
// normals; heights and the span make it reject facades seen through windows).
struct WallInput {
  std::vector<Eigen::Vector2d> points_floor;
  std::vector<Eigen::Vector2d> normals_floor;  // empty, or one per point ((0,0) = unknown)
  std::vector<double> heights;                 // empty, or z per point
  // Empty, or per point the surface area it stands for up to a constant
  // (range² / |cos incidence|, see SurfaceWeights): the robust variant's peaks
  // then measure area rather than point count, so a far wall is not outvoted
  // by a near box face that the scanner sampled 30 times more densely.
  std::vector<float> weights;
  // Empty, or the floor-plane positions and heights of the horizontal-surface
  // points (floor, ceiling) removed before this stage: only the inference of
  // an occluded wall reads them (the ceiling runs up to the walls).
  std::vector<Eigen::Vector2d> horizontal_points_floor;
  std::vector<double> horizontal_heights;
  bool has_span = false;  // floor_z / ceiling_z valid
  double floor_z = 0.0;
  double ceiling_z = 0.0;
};

// Detects four walls around the origin. Returns ok == false with a reason when
// no rectangle is found (origin outside the room, a wall completely occluded,
// Algorithm 1 exhausting its rotations).
WallResult DetectWalls(const WallInput& input, const WallDetectionOptions& options);

// Per point the surface area its sample stands for, up to the scanner's
// constant angular step: r² / max(|cos incidence|, 0.25), r the distance to
// the point's station (origins_data[station[i]], or the origin of D when
// station is empty). Points with an unknown normal get r².
std::vector<float> SurfaceWeights(const std::vector<Eigen::Vector3f>& points_data,
                                  const std::vector<Eigen::Vector3f>& normals,
                                  const std::vector<std::uint16_t>& station,
                                  const std::vector<Eigen::Vector3f>& origins_data,
                                  const std::vector<std::uint32_t>& indices);

// Algorithm 1 at its best (kPaper; ignores options.variant).
WallResult DetectWallsPaper(const std::vector<Eigen::Vector2d>& points_floor,
                            const WallDetectionOptions& options);

// Algorithm 1 as printed (kPaperLiteral; ignores options.variant).
WallResult DetectWallsPaperLiteral(const std::vector<Eigen::Vector2d>& points_floor,
                                   const WallDetectionOptions& options);

// Robust variant only (ignores options.variant).
WallResult DetectWallsRobust(const WallInput& input, const WallDetectionOptions& options);

// Paper confidence: the fraction of the four corners (intersections of
// consecutive walls) with at least corner_min_points within corner_radius.
double CornerConfidence(const std::vector<Eigen::Vector2d>& points_floor,
                        const std::array<WallLine, 4>& walls, double corner_radius,
                        int corner_min_points);

}  // namespace thermo::core
