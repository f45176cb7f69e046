// A Riegl VZ-400-like terrestrial laser scanner (DESIGN.md §6): the head turns
// 360° about z, the mirror sweeps elevation_max…elevation_min; range noise,
// per-scan bias, minimum range, reflectance-dependent maximum range, dropouts,
// glass (returns from the pane or through it) and mixed pixels at depth edges.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "thermo/sim/room_spec.h"
#include "thermo/sim/world.h"

namespace thermo::sim {

struct ScanPoint {
  Eigen::Vector3f p_scanner = Eigen::Vector3f::Zero();  // metres, scanner frame
  float range_m = 0.0f;
  float reflectance = 0.0f;  // 0..1
  std::uint32_t row = 0;     // mirror (elevation) index, 0 = top
  std::uint32_t col = 0;     // head (azimuth) index
  std::uint32_t surface = 0; // ground truth: index into World::surfaces()
};

struct Scan {
  std::vector<ScanPoint> points;  // only returns; dropouts are absent
  std::uint32_t rows = 0, cols = 0;
  double range_bias_m = 0.0;      // the per-scan accuracy bias that was drawn
};

// Scans the world from T_world_scanner. The result depends only on the inputs
// and seed, never on the thread count.
Scan SimulateScan(const World& world, const Eigen::Isometry3d& T_world_scanner,
                  const ScannerSpec& spec, std::uint64_t seed);

}  // namespace thermo::sim
