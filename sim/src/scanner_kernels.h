// Internal: the scanner's per-row inner sweeps (sim/README.md), compiled twice
// — once for baseline x86-64 (SSE2) and once with AVX2 (without FMA, so no
// a·b + c is ever contracted and both builds give the same bits) — and picked
// once per process by the CPU's features. The binary stays baseline x86-64;
// only these sweeps use AVX2 where the CPU has it. Every float a kernel
// writes is an element-wise function of its row (no floating-point
// reduction), so the vectorised and the scalar builds compute every value by
// the same IEEE operations in the same order and their outputs are
// bit-identical (scanner_test checks it on whole scans).
#pragma once

#include <cstdint>

#include "scan_rng.h"

namespace thermo::sim::internal {

// Inputs and outputs of SweepColumn, one entry per row of a column unless
// said otherwise. The triangle tables are indexed by min(prim, miss_index):
// a beam that met nothing (prim 0xFFFFFFFF) reads the zero entry past the
// last triangle.
struct SweepIo {
  std::uint32_t rows = 0;
  // Per row: final hit (distance, Embree primitive), and 1 when the row may
  // lie on a depth edge.
  const float* t = nullptr;
  const std::uint32_t* prim = nullptr;
  const std::uint8_t* special = nullptr;
  const float* cos_elevation = nullptr;
  const float* sin_elevation = nullptr;
  // Per triangle (+ the miss entry): world-frame unit normal, max_range²·ρ/ρ_ref,
  // reflectance, cosθ below which a dropout is possible, surface.
  const float* normal_x = nullptr;
  const float* normal_y = nullptr;
  const float* normal_z = nullptr;
  const float* range2_per_cos = nullptr;
  const float* reflectance_of = nullptr;
  const float* dropout_cos = nullptr;
  const std::uint32_t* surface_of = nullptr;
  std::uint32_t miss_index = 0;
  // InverseNormalTable::Get().segment.data().
  const InverseNormalTable::Segment* normal_segments = nullptr;
  std::uint64_t key = 0;         // the column's counter-RNG key
  float ux = 0, uy = 0, uz = 0;  // the column's azimuth direction (world)
  float zx = 0, zy = 0, zz = 0;  // the head's axis (world)
  float max_range2 = 0, bias_m = 0, sigma_m = 0, reflectance_half_width = 0, min_range_m = 0;
  // Outputs: noisy range, cosθ, noisy reflectance, surface, 1 when the return
  // is kept as it is, 1 when it must be settled by the slow path (dropout
  // draw or depth-edge test).
  float* range = nullptr;
  float* cos_theta = nullptr;
  float* reflectance = nullptr;
  std::uint32_t* surface = nullptr;
  std::uint8_t* keep = nullptr;
  std::uint8_t* slow = nullptr;
};

// Inputs of Kernels::stream_points, per row of a column unless said otherwise.
struct PointsIo {
  std::uint32_t rows = 0, col = 0;
  const float* range = nullptr;
  const float* reflectance = nullptr;
  const std::uint32_t* surface = nullptr;
  const std::uint8_t* keep = nullptr;  // 1: the return is written
  const float* cos_elevation = nullptr;
  const float* sin_elevation = nullptr;
  float cos_a = 1, sin_a = 0;  // the column's azimuth
  // Output: room for `rows` ScanPoints (8 packed 4-byte fields), 16-byte aligned.
  float* out = nullptr;
};

// The kernels of one build, as a table fetched once per scan.
struct Kernels {
  // Range limits, noise and reflectance of every row of a column (the
  // scanner's pass 2, branch-free); the noise draw of row r is
  // CounterBits(key, 4·2³² + r). Preconditions: every pointer covers `rows`
  // entries (the tables, every triangle and the miss entry), and the
  // outputs alias neither each other nor the inputs.
  void (*sweep_column)(const SweepIo& io);
  // Writes the kept rows' ScanPoints (x, y, z, range, reflectance, row, col,
  // surface), with (x, y, z) = range·(ce·cos a, ce·sin a, se), one after the
  // other from io.out by non-temporal stores, and returns how many; the
  // caller fences. Null in the baseline build (scanner.cpp has its loop).
  std::uint32_t (*stream_points)(const PointsIo& io);
  bool avx2;  // this is the AVX2 build
};

// True when the CPU running us has AVX2 (and the OS saves its registers).
bool CpuHasAvx2();

// The AVX2 build when `allow_avx2` and CpuHasAvx2(), otherwise the baseline
// one; both give bit-identical outputs.
const Kernels& KernelsFor(bool allow_avx2);

}  // namespace thermo::sim::internal
