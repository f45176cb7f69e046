// A Riegl VZ-400-like terrestrial laser scanner (sim/README.md): the head turns
// 360° about z, the mirror sweeps elevation_max…elevation_min; range noise,
// per-scan bias, minimum range, reflectance-dependent maximum range, dropouts,
// glass (returns from the pane or through it) and mixed pixels at depth edges.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <vector>

#include "thermo/sim/room_spec.h"
#include "thermo/sim/world.h"

namespace thermo::sim {

struct ScanPoint {
  Eigen::Vector3f p_scanner = Eigen::Vector3f::Zero();  // metres, scanner frame
  float range_m = 0.0f;
  float reflectance = 0.0f;   // 0..1
  std::uint32_t row = 0;      // mirror (elevation) index, 0 = top
  std::uint32_t col = 0;      // head (azimuth) index
  std::uint32_t surface = 0;  // ground truth: index into World::surfaces()
};

struct Scan {
  std::vector<ScanPoint> points;  // only returns; dropouts are absent
  std::uint32_t rows = 0, cols = 0;
  double range_bias_m = 0.0;  // the per-scan accuracy bias that was drawn
};

// Scans the world from T_world_scanner. The result depends only on the inputs
// and seed, never on the thread count.
Scan SimulateScan(const World& world, const Eigen::Isometry3d& T_world_scanner,
                  const ScannerSpec& spec, std::uint64_t seed);

// The angular grid of a scan: cols = round(360/step), rows =
// round((elevation_max − elevation_min)/step) + 1; column c looks at azimuth
// c·360°/cols, row r at elevation elevation_max − r·(elevation span)/(rows − 1).
struct ScanGrid {
  std::uint32_t rows = 0, cols = 0;
  double azimuth_step_rad = 0.0;
  double elevation_max_rad = 0.0;
  double elevation_step_rad = 0.0;
};
// Throws std::invalid_argument naming the ScannerSpec field that is out of range.
ScanGrid MakeScanGrid(const ScannerSpec& spec);
// Unit direction of (row, col) in the scanner frame: (cos e cos a, cos e sin a, sin e).
Eigen::Vector3d ScanDirection(const ScanGrid& grid, std::uint32_t row, std::uint32_t col);

// Model constants beyond ScannerSpec (defaults documented in sim/README.md)
// and execution options. None of them changes with the thread count.
struct ScanOptions {
  int threads = 0;  // worker threads; 0 = std::thread::hardware_concurrency()
  // Column subrange [col_begin, col_end) to scan (benchmarks); col_end 0 = all.
  std::uint32_t col_begin = 0, col_end = 0;
  // Glass: the pane returns with probability glass_return_max·cos²θ, otherwise
  // the beam continues through it; at most max_glass_layers panes per beam.
  double glass_return_max = 0.6;
  int max_glass_layers = 4;
  // Dropouts: probability grazing_dropout_max·(1 − cosθ/grazing_cos) below
  // grazing_cos, plus dark_dropout_max·(1 − ρcosθ/dark_reflectance) below
  // dark_reflectance.
  double grazing_cos = 0.1;
  double grazing_dropout_max = 0.9;
  double dark_reflectance = 0.1;
  double dark_dropout_max = 0.5;
  // Maximum range max_range_m·sqrt(ρcosθ / reference_reflectance), capped at
  // max_range_m (VZ-400: 350 m at ≥ 90 %, 160 m at ≥ 20 %, sim/README.md).
  double reference_reflectance = 0.9;
  double reflectance_noise = 0.01;  // 1σ on the reported reflectance (noise on)
  // Mixed pixels: when a sub-ray of the beam footprint (± divergence/2) hits a
  // point farther than edge_gap_m off the centre hit's plane, the return lands
  // uniformly between the two depths with probability mixed_probability.
  double mixed_probability = 0.5;
  double edge_gap_m = 0.01;
  // Run the scanner's inner sweeps in their AVX2 build where the CPU has AVX2
  // (chosen at run time; the binary stays baseline x86-64). false forces the
  // baseline build. The output is bit-identical either way.
  bool allow_avx2 = true;
};

// SimulateScan with explicit model constants and execution options.
Scan SimulateScan(const World& world, const Eigen::Isometry3d& T_world_scanner,
                  const ScannerSpec& spec, std::uint64_t seed, const ScanOptions& options);

// A scanner that keeps its memory across scans, as a robot scanning station
// after station would: Run writes into a caller-owned Scan whose point
// capacity (and elements, which are overwritten) are reused, and the
// per-worker scratch and staging buffers stay allocated, so a repeated scan
// pays neither for fresh (kernel-zeroed) pages nor for zero-filling them.
// Run gives exactly the points of SimulateScan with the same arguments,
// whatever the thread count. Not safe to Run concurrently on one Scanner;
// separate Scanners are independent.
class Scanner {
 public:
  // Throws std::invalid_argument naming the ScanOptions field out of range.
  explicit Scanner(const ScanOptions& options = ScanOptions());
  ~Scanner();
  Scanner(Scanner&&) noexcept;
  Scanner& operator=(Scanner&&) noexcept;
  Scanner(const Scanner&) = delete;
  Scanner& operator=(const Scanner&) = delete;

  // Scans `world` from T_world_scanner into *scan, replacing its points and
  // keeping their capacity. Throws std::invalid_argument for a non-finite
  // pose, a ScannerSpec field out of range or an empty column range; *scan is
  // then left empty.
  void Run(const World& world, const Eigen::Isometry3d& T_world_scanner, const ScannerSpec& spec,
           std::uint64_t seed, Scan* scan);

  const ScanOptions& options() const { return options_; }

 private:
  struct Workspace;
  ScanOptions options_;
  std::unique_ptr<Workspace> workspace_;
};

}  // namespace thermo::sim
