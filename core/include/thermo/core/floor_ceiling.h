// Stage 1b of the paper's pre-processing (§III-A-1): drop points on the floor
// and the ceiling by their normals, and estimate the room's vertical span.
//
// Deviation from the paper, on purpose: the paper tests the normal against the
// x axis a = (1, 0, 0) ("a·n = cos θ ∈ 80°…100°"), which also removes every
// wall whose normal is near y. Its stated intent is "normal perpendicular to
// the x-y plane", so we test the angle between the normal and the vertical z
// axis: a point is floor/ceiling when that angle is within max_angle_deg
// (paper: 10°) of 0° or 180°.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace thermo::core {

struct FloorCeilingOptions {
  double max_angle_deg = 10.0;  // paper §III-A-1: "threshold ≥ 10°"
  double height_bin_m = 0.02;   // histogram bin for the floor/ceiling heights
  // A height peak counts as floor (ceiling) when it holds at least this fraction
  // of the largest horizontal-surface peak below (above) the origin; the lowest
  // (highest) such peak wins, so table tops do not pass for the floor.
  double min_peak_fraction = 0.3;
  bool IsValid(std::string* error) const;
};

struct FloorCeilingResult {
  std::vector<std::uint32_t> kept;     // indices of points that are not floor/ceiling
  std::vector<std::uint32_t> removed;  // floor, ceiling and other horizontal surfaces
  bool has_floor = false;              // a horizontal peak below the origin was found
  bool has_ceiling = false;            // ... above the origin
  double floor_z = 0.0;                // metres in frame D (valid when has_floor)
  double ceiling_z = 0.0;              // (valid when has_ceiling)
};

// Splits points by their normals (zero normals count as not horizontal, so they
// are kept). Precondition: normals.size() == points.size().
FloorCeilingResult RemoveFloorCeiling(const std::vector<Eigen::Vector3f>& points,
                                      const std::vector<Eigen::Vector3f>& normals,
                                      const FloorCeilingOptions& options);

}  // namespace thermo::core
