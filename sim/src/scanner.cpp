// The Riegl VZ-400-like scanner (sim/README.md). Columns (head azimuths) are
// processed in chunks of consecutive columns by worker threads
// (thermo/base/parallel.h RunWorkers). The primary rays
// of a column are traced as one coherent rtcIntersect1M stream down the
// mirror sweep and kept as (distance, primitive) per row for the previous,
// current and next column, so depth edges in both scan directions are found
// from neighbours (a branch-free sweep flags the rows whose neighbours hit
// another primitive) and checked with sub-rays over the beam footprint;
// beams through glass are traced on as one coherent stream per column and
// pane layer. A hit costs one lookup in a per-triangle table (unit normal,
// surface, material). Every random draw is counter-based: draw (row,
// purpose) of column c is SplitMix64 at that position of the stream
// DeriveSeed(seed, kColumnStream, c), and range noise comes from an
// interpolated inverse-CDF table, so the scan never depends on how many
// threads ran it, how the columns were chunked, or the order of the passes.
// After the glass pass, a column is finished by struct-of-arrays sweeps over
// its rows (branch-free where the outcome is a coin toss), and each return is
// written once, with non-temporal stores. The row sweep and the point output
// run in an AVX2 build where the CPU has it (scanner_kernels.cpp, picked at
// run time; the binary stays baseline x86-64 and both builds give the same
// bits). The output is column-major (all returns of column 0 from the top
// row down, then column 1, …), appended in column order; a chunk finished
// ahead of its turn keeps its columns as per-row arrays (13 bytes a row) and
// writes its points at their final place once the chunks before it are in.
// A sim::Scanner keeps the output's elements and all scratch between scans,
// so a repeated scan neither faults in nor zero-fills its output.
#include "thermo/sim/scanner.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <cstring>
#include <exception>
#include <limits>
#include <mutex>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "scan_rng.h"
#include "scanner_kernels.h"
#include "splitmix.h"
#include "thermo/base/parallel.h"
#include "world_access.h"

namespace thermo::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr std::uint64_t kColumnStream = 0x5CA11C01u;
constexpr std::uint64_t kBiasStream = 0xB1A5u;
// Columns per work item when several threads share the scan: at least
// kMinChunkColumns, so the two neighbour columns traced again at its ends
// cost little, and at most kMaxSharedChunkColumns (a chunk computed ahead of
// its turn is staged as per-row arrays, and smaller chunks keep the threads'
// shares even). One thread scans its whole span as one chunk.
constexpr std::uint32_t kMinChunkColumns = 16;
constexpr std::uint32_t kMaxSharedChunkColumns = 128;
constexpr std::uint32_t kMiss = 0xFFFFFFFFu;  // primitive of a beam that met nothing
constexpr float kGlassStep = 1e-4f;           // m, restart distance behind a pane
// How many chunks per thread a worker may run ahead of the output.
constexpr std::uint32_t kMaxChunksAhead = 2;

void Require(bool ok, const std::string& field, double value, const std::string& allowed) {
  if (ok) return;
  std::ostringstream out;
  out << "scanner: " << field << " must be " << allowed << ", got " << value;
  throw std::invalid_argument(out.str());
}

void ValidateOptions(const ScanOptions& o) {
  Require(o.threads >= 0, "threads", o.threads, ">= 0 (0 = all cores)");
  Require(o.glass_return_max >= 0.0 && o.glass_return_max <= 1.0, "glass_return_max",
          o.glass_return_max, "in [0, 1]");
  Require(o.max_glass_layers >= 1, "max_glass_layers", o.max_glass_layers, ">= 1");
  Require(o.grazing_cos > 0.0 && o.grazing_cos < 1.0, "grazing_cos", o.grazing_cos, "in (0, 1)");
  Require(o.grazing_dropout_max >= 0.0 && o.grazing_dropout_max <= 1.0, "grazing_dropout_max",
          o.grazing_dropout_max, "in [0, 1]");
  Require(o.dark_reflectance > 0.0, "dark_reflectance", o.dark_reflectance, "> 0");
  Require(o.dark_dropout_max >= 0.0 && o.dark_dropout_max <= 1.0, "dark_dropout_max",
          o.dark_dropout_max, "in [0, 1]");
  Require(o.reference_reflectance > 0.0, "reference_reflectance", o.reference_reflectance, "> 0");
  Require(o.reflectance_noise >= 0.0, "reflectance_noise", o.reflectance_noise, ">= 0");
  Require(o.mixed_probability >= 0.0 && o.mixed_probability <= 1.0, "mixed_probability",
          o.mixed_probability, "in [0, 1]");
  Require(o.edge_gap_m > 0.0, "edge_gap_m", o.edge_gap_m, "> 0");
}

// Asks Linux to back a large buffer with transparent huge pages (where the
// system allows it on request): a fine scan writes hundreds of MB, and 4 KiB
// page faults would cost as much as the ray casting.
void AdviseHugePages(void* data, std::size_t bytes) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  constexpr std::uintptr_t kHuge = 2u << 20;
  const auto begin = (reinterpret_cast<std::uintptr_t>(data) + kHuge - 1) & ~(kHuge - 1);
  const auto end = (reinterpret_cast<std::uintptr_t>(data) + bytes) & ~(kHuge - 1);
  if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#else
  (void)data;
  (void)bytes;
#endif
}

// What the scanner needs of a triangle, gathered once per scan so a hit costs
// one table load: unit normal (world frame, either orientation), surface,
// reflectance and whether it is glass.
struct TriangleInfo {
  Eigen::Vector3f normal_world = Eigen::Vector3f::Zero();
  std::uint32_t surface = 0;
  float reflectance = 0.0f;
  // max_range_m²·reflectance/reference_reflectance: the return is out of
  // range when range² > min(max_range_m², range2_per_cos·cosθ).
  float range2_per_cos = 0.0f;
  // Below this cosθ a dropout is possible (grazing or dark); 0 for glass.
  float dropout_cos = 0.0f;
  bool glass = false;
};

// Everything a worker needs, fixed for the whole scan.
struct ScanSetup {
  const World* world;
  const ScannerSpec* spec;
  const ScanOptions* options;
  ScanGrid grid;
  Eigen::Matrix3f R_world_scanner;
  Eigen::Vector3f origin_world;
  Eigen::Vector3f z_world_scanner;  // the head's axis, R_world_scanner·e_z
  std::uint64_t seed;
  double bias_m;
  float half_divergence_rad;
  float t_far;                                      // primary rays stop at max_range_m
  std::vector<float> cos_elevation, sin_elevation;  // per row
  std::vector<TriangleInfo> triangles;              // per Embree primitive, + 1 for a miss
  double max_range2;                                // max_range_m²
  float max_range2_f;
  RTCScene scene;
  // The triangles' fields the row sweep reads, as one array each (so a
  // vectorised sweep gathers them), and the kernels' build.
  struct Tables {
    std::vector<float> normal_x, normal_y, normal_z, range2_per_cos, reflectance, dropout_cos;
    std::vector<std::uint32_t> surface;
    std::vector<std::uint8_t> glass;  // 1 for a pane
  } tables;
  const internal::Kernels* kernels;
};

// The primary hits of one column: hit distance and Embree primitive per row
// (kMiss when the beam met nothing within max_range_m), the rows that landed
// on glass, and the column's azimuth rotation u = R_world_scanner·(cos a, sin a, 0).
struct ColumnHits {
  std::vector<float> t;
  std::vector<std::uint32_t> prim;
  std::vector<std::uint32_t> glass_rows;  // ascending; the first glass_count are valid
  std::vector<std::uint8_t> glass_flag;   // per row (+ 8 zero bytes): 1 on glass
  std::uint32_t glass_count = 0;
  Eigen::Vector3f u_world = Eigen::Vector3f::Zero();
  float cos_a = 1.0f, sin_a = 0.0f;
};

// Writes the rows whose flag (0 or 1) is set to `rows_out`, ascending, and
// returns their number. Flagged rows are rare, so 8 flags are skipped at a time
// while they are all zero; preconditions: `flags` has 8 zero bytes past
// `rows`, and `rows_out` has room for `rows` entries (every row is written at
// the next free place, which advances only for a flagged row).
inline std::uint32_t ListFlaggedRows(const std::uint8_t* flags, std::uint32_t rows,
                                     std::uint32_t* rows_out) {
  std::uint32_t count = 0;
  for (std::uint32_t r0 = 0; r0 < rows; r0 += 8) {
    std::uint64_t word;
    std::memcpy(&word, flags + r0, sizeof(word));
    if (word == 0) continue;
    for (std::uint32_t r = r0; r < std::min(rows, r0 + 8); ++r) {
      rows_out[count] = r;
      count += flags[r];
    }
  }
  return count;
}

// World-frame unit direction of `row` in a column with azimuth rotation u:
// cos e·u + sin e·z_world_scanner (the same expression for every use, so a
// ray is bit-identical wherever it is rebuilt).
inline Eigen::Vector3f DirWorld(const ScanSetup& setup, const Eigen::Vector3f& u_world,
                                std::uint32_t row) {
  return setup.cos_elevation[row] * u_world + setup.sin_elevation[row] * setup.z_world_scanner;
}

// The column's azimuth cos a and sin a, the same bits wherever computed.
inline void ColumnAzimuth(const ScanSetup& setup, std::uint32_t col, float* cos_a, float* sin_a) {
  const double a = col * setup.grid.azimuth_step_rad;
  *cos_a = static_cast<float>(std::cos(a));
  *sin_a = static_cast<float>(std::sin(a));
}

// Makes `stream` one primary ray per row with every field a column never
// changes (origin, tnear, time, mask, id, flags) set for this scan, so
// TraceColumn writes only what differs between columns; rtcIntersect1M
// writes nothing but tfar and the hit, so the fields stay valid for every
// column a worker traces with it.
void PrepareStream(const ScanSetup& setup, std::vector<RTCRayHit>* stream) {
  stream->resize(setup.grid.rows);
  for (RTCRayHit& rayhit : *stream) {
    internal::FillRayHit(setup.origin_world, Eigen::Vector3f::UnitZ(), 0.0f, setup.t_far, &rayhit);
  }
}

// Traces the primary rays of column `col` as one coherent rtcIntersect1M
// stream down the mirror sweep (the raw benchmark's fastest mode on these
// scenes), keeping only distance and primitive per row. `stream` is scratch
// made by PrepareStream for this scan; only directions, tfar and the hit
// record are written here.
void TraceColumn(const ScanSetup& setup, std::uint32_t col, std::vector<RTCRayHit>* stream,
                 ColumnHits* out) {
  const std::uint32_t rows = setup.grid.rows;
  out->t.resize(rows);
  out->prim.resize(rows);
  ColumnAzimuth(setup, col, &out->cos_a, &out->sin_a);
  out->u_world =
      setup.R_world_scanner.col(0) * out->cos_a + setup.R_world_scanner.col(1) * out->sin_a;
  RTCRayHit* rays = stream->data();
  // DirWorld spelled out on locals (the stores cannot alias them), the same
  // products and sums in the same order, so the same bits.
  const float ux = out->u_world.x(), uy = out->u_world.y(), uz = out->u_world.z();
  const float zx = setup.z_world_scanner.x(), zy = setup.z_world_scanner.y(),
              zz = setup.z_world_scanner.z();
  const float* const cos_elevation = setup.cos_elevation.data();
  const float* const sin_elevation = setup.sin_elevation.data();
  const float t_far = setup.t_far;
  for (std::uint32_t r = 0; r < rows; ++r) {
    const float ce = cos_elevation[r], se = sin_elevation[r];
    RTCRayHit& rayhit = rays[r];
    rayhit.ray.dir_x = ce * ux + se * zx;
    rayhit.ray.dir_y = ce * uy + se * zy;
    rayhit.ray.dir_z = ce * uz + se * zz;
    rayhit.ray.tfar = t_far;
    rayhit.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rayhit.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  }
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  rtcIntersect1M(setup.scene, &context, rays, rows, sizeof(RTCRayHit));
  const std::uint8_t* const glass = setup.tables.glass.data();
  const std::uint32_t miss_index = static_cast<std::uint32_t>(setup.triangles.size() - 1);
  // A flag per row for a hit on glass (the miss entry is not glass), then
  // the glass rows listed by skipping 8 flags at a time while they are all
  // zero (they are few, and the 8 bytes past `rows` stay zero).
  if (out->glass_flag.size() < rows + 8) out->glass_flag.resize(rows + 8);
  std::uint8_t* const glass_flag = out->glass_flag.data();
  float* const t = out->t.data();
  std::uint32_t* const prim_of_row = out->prim.data();
  for (std::uint32_t r = 0; r < rows; ++r) {
    const bool hit = rays[r].hit.geomID != RTC_INVALID_GEOMETRY_ID;
    const std::uint32_t prim = hit ? rays[r].hit.primID : kMiss;
    t[r] = rays[r].ray.tfar;
    prim_of_row[r] = prim;
    glass_flag[r] = glass[hit ? prim : miss_index];
  }
  std::fill(glass_flag + rows, glass_flag + rows + 8, std::uint8_t{0});
  if (out->glass_rows.size() < rows) out->glass_rows.resize(rows);
  out->glass_count = ListFlaggedRows(glass_flag, rows, out->glass_rows.data());
}

// True when the primary hit of `row` in `other` lies off the plane through
// p_centre with normal n_centre (both relative to the origin) by more than
// gap — a depth discontinuity — or missed. A hit on the centre's own
// (planar) triangle never is.
inline bool Discontinuous(const ScanSetup& setup, std::uint32_t prim_centre,
                          const Eigen::Vector3f& p_centre, const Eigen::Vector3f& n_centre,
                          const ColumnHits& other, std::uint32_t row, float gap) {
  const std::uint32_t prim = other.prim[row];
  if (prim == prim_centre) return false;
  if (prim == kMiss) return true;
  const Eigen::Vector3f p_other = other.t[row] * DirWorld(setup, other.u_world, row);
  return std::abs(n_centre.dot(p_other - p_centre)) > gap;
}

// What each random draw of a ray is for: draw (row, purpose) of column c is
// CounterBits(DeriveSeed(seed, kColumnStream, c), purpose·2³² + row), so the
// draws never depend on the order the passes below make them in.
enum Draw : std::uint64_t {
  kDrawDropout = 1,
  kDrawMix = 2,       // whether an edge return mixes
  kDrawMixPlace = 3,  // where between the two depths it lands
  kDrawNoise = 4,     // low 32 bits: range normal; high 32: reflectance noise
  kDrawGlass = 16,    // + layer: the pane returns or the beam goes on
};

inline std::uint64_t DrawCounter(std::uint32_t row, std::uint64_t purpose) {
  return (purpose << 32) | row;
}

// Per-worker scratch of FinishColumn, sized on first use.
struct ColumnScratch {
  std::vector<std::uint8_t> through;  // per row, 1: the beam went through a pane first
  std::vector<float> final_t;         // per row: distance of the hit that may return
  std::vector<std::uint32_t> final_prim;
  std::vector<std::uint32_t> touched;                // rows with through set
  std::vector<std::uint32_t> pending, next_pending;  // rows on a pane, in row order
  std::vector<RTCRayHit> batch;                      // continuation rays (grows only)
  std::vector<RTCRayHit> sub_rays;                   // footprint sub-rays
  std::vector<std::uint32_t> mixing;                 // rows whose return mixes
  std::vector<std::uint8_t> mixing_edges;            // their edge directions, bit mask
  std::vector<std::uint32_t> sub_owner;              // sub-ray k belongs to mixing[...]
  std::vector<std::uint8_t> special;                 // per row: may lie on a depth edge (mixing on)
  // Per row: noisy range and reflectance, cosθ, surface, and whether it returns.
  std::vector<float> range, reflectance, cos_theta;
  std::vector<std::uint32_t> surface;
  std::vector<std::uint8_t> keep;
  std::vector<std::uint32_t> slow;      // rows that may drop out or lie on an edge
  std::vector<std::uint8_t> slow_flag;  // per row (+ 8 zero bytes): 1 for a slow row
};

// The stream stores of FinishColumn write a ScanPoint as
// (x, y, z, range, reflectance, row, col, surface), 4 bytes each.
static_assert(sizeof(ScanPoint) == 32 && sizeof(Eigen::Vector3f) == 12,
              "ScanPoint must stay 8 packed 4-byte fields");

// Output that appends to a vector of points and reuses its elements: the
// vector's own size only grows (value-initialising new room once per
// element), `size` counts the points written, and the owner trims the vector
// to `size` when the scan is done. A Scanner that scans again thus writes
// every point once, with no zero-fill first.
struct PointSink {
  std::vector<ScanPoint>* points = nullptr;
  std::size_t size = 0;
  // Room for n points at data() + size; it never reallocates while the
  // vector's capacity covers size + n.
  ScanPoint* Room(std::size_t n) {
    if (points->size() < size + n) points->resize(size + n);
    return points->data() + size;
  }
};

// The finished columns of a chunk computed ahead of its turn, kept as
// struct-of-arrays (13 bytes a row instead of a 32-byte point): column j of
// the chunk (column first_col + j) holds rows [j·rows, (j + 1)·rows). The
// points are written from them at their final place once the chunks before
// are in (EmitStaged). The arrays only grow, so reused staging is never
// zero-filled again.
struct StagedColumns {
  std::vector<float> range, reflectance;
  std::vector<std::uint32_t> surface;
  std::vector<std::uint8_t> keep;
  std::uint32_t first_col = 0, columns = 0;
  // Room for `n` rows in all.
  void Reserve(std::size_t n) {
    if (range.size() < n) {
      range.resize(n);
      reflectance.resize(n);
      surface.resize(n);
      keep.resize(n);
    }
  }
};

// Writes the kept rows of column `col` (noisy range, reflectance, surface and
// keep flag per row) as ScanPoints at the sink's end, in row order: every
// row's point is written at the next free place and the place advances only
// for a kept return, so dropouts compact away without a branch. The sink
// has room for one point per row, made once per vector and reused by later
// scans.
void EmitColumn(const ScanSetup& setup, std::uint32_t col, float cos_a, float sin_a,
                const float* range, const float* reflectance, const std::uint32_t* surface,
                const std::uint8_t* keep, PointSink* sink) {
  const std::uint32_t rows = setup.grid.rows;
  const float* const cos_elevation = setup.cos_elevation.data();
  const float* const sin_elevation = setup.sin_elevation.data();
  ScanPoint* const column = sink->Room(rows);
  std::uint32_t count = 0;
#if defined(__SSE2__)
  // Non-temporal stores: the points go to memory without first reading the
  // lines they overwrite (the output is far larger than any cache), as two
  // 16-byte halves, (x, y, z, range) = range·(ce·cos a, ce·sin a, se, 1) and
  // (reflectance, row, col, surface); the AVX2 build where the CPU has it.
  // Bit-identical to the plain stores below.
  if ((reinterpret_cast<std::uintptr_t>(column) & 15u) == 0 &&
      setup.kernels->stream_points != nullptr) {
    internal::PointsIo io;
    io.rows = rows;
    io.col = col;
    io.range = range;
    io.reflectance = reflectance;
    io.surface = surface;
    io.keep = keep;
    io.cos_elevation = cos_elevation;
    io.sin_elevation = sin_elevation;
    io.cos_a = cos_a;
    io.sin_a = sin_a;
    io.out = reinterpret_cast<float*>(column);
    count = setup.kernels->stream_points(io);
    _mm_sfence();  // the points are visible before the sink hands them on
    sink->size += count;
    return;
  }
  if ((reinterpret_cast<std::uintptr_t>(column) & 15u) == 0) {
    const __m128i col_lane = _mm_set1_epi32(static_cast<std::int32_t>(col));
    for (std::uint32_t r = 0; r < rows; ++r) {
      const float ce = cos_elevation[r];
      const __m128 xyzr = _mm_mul_ps(_mm_set1_ps(range[r]),
                                     _mm_set_ps(1.0f, sin_elevation[r], ce * sin_a, ce * cos_a));
      const __m128i rest = _mm_unpacklo_epi64(
          _mm_unpacklo_epi32(_mm_castps_si128(_mm_set_ss(reflectance[r])),
                             _mm_cvtsi32_si128(static_cast<std::int32_t>(r))),
          _mm_unpacklo_epi32(col_lane, _mm_cvtsi32_si128(static_cast<std::int32_t>(surface[r]))));
      float* const out = reinterpret_cast<float*>(column + count);
      _mm_stream_ps(out, xyzr);
      _mm_stream_si128(reinterpret_cast<__m128i*>(out + 4), rest);
      count += keep[r];
    }
    _mm_sfence();  // the points are visible before the sink hands them on
    sink->size += count;
    return;
  }
#endif
  for (std::uint32_t r = 0; r < rows; ++r) {
    const float range_r = range[r];
    const float ce = cos_elevation[r];
    ScanPoint& point = column[count];
    point.p_scanner =
        Eigen::Vector3f(range_r * (ce * cos_a), range_r * (ce * sin_a), range_r * sin_elevation[r]);
    point.range_m = range_r;
    point.reflectance = reflectance[r];
    point.row = r;
    point.col = col;
    point.surface = surface[r];
    count += keep[r];
  }
  sink->size += count;
}

// Writes the points of every staged column at the sink's end and empties
// the staging.
void EmitStaged(const ScanSetup& setup, StagedColumns* staged, PointSink* sink) {
  const std::size_t rows = setup.grid.rows;
  for (std::uint32_t j = 0; j < staged->columns; ++j) {
    const std::uint32_t col = staged->first_col + j;
    float cos_a, sin_a;
    ColumnAzimuth(setup, col, &cos_a, &sin_a);
    EmitColumn(setup, col, cos_a, sin_a, staged->range.data() + j * rows,
               staged->reflectance.data() + j * rows, staged->surface.data() + j * rows,
               staged->keep.data() + j * rows, sink);
  }
  staged->columns = 0;
}

// Where FinishColumn puts a column: its points at the sink's end, or (no
// sink) its arrays as the next column of `staged`.
struct ColumnOut {
  PointSink* sink = nullptr;
  StagedColumns* staged = nullptr;
};

// The hits that may return, per row of one column: the primary ones, or
// the copies in ColumnScratch that the glass pass updated.
struct FinalHits {
  const float* t = nullptr;
  const std::uint32_t* prim = nullptr;
};

// Pass 1, glass: a pane returns with probability glass_return_max·cos²θ;
// the other beams continue through it, traced layer by layer as one
// coherent stream per column. Returns the final hit per row; rows whose beam
// went through a pane have scratch->through set and are listed in
// scratch->touched (the caller clears through afterwards).
FinalHits TraceGlass(const ScanSetup& setup, const ColumnHits& cur, std::uint64_t key,
                     ColumnScratch* scratch) {
  const ScanOptions& opt = *setup.options;
  const TriangleInfo* triangles = setup.triangles.data();
  const std::uint32_t rows = setup.grid.rows;
  const Eigen::Vector3f& u = cur.u_world;
  scratch->through.resize(rows, 0);
  const bool any_glass = cur.glass_count > 0;
  if (any_glass) {
    scratch->final_t.assign(cur.t.begin(), cur.t.end());
    scratch->final_prim.assign(cur.prim.begin(), cur.prim.end());
  }
  const float* final_t = any_glass ? scratch->final_t.data() : cur.t.data();
  const std::uint32_t* final_prim = any_glass ? scratch->final_prim.data() : cur.prim.data();
  scratch->touched.clear();
  scratch->pending.assign(cur.glass_rows.begin(), cur.glass_rows.begin() + cur.glass_count);
  for (int layer = 0; layer < opt.max_glass_layers && !scratch->pending.empty(); ++layer) {
    // Every pending beam's ray is written at the next free place, which
    // advances only for a beam that goes on (the draw is a coin toss, so a
    // branch on it would mispredict half the time).
    const std::size_t pending = scratch->pending.size();
    if (scratch->batch.size() < pending) scratch->batch.resize(pending);
    if (scratch->next_pending.size() < pending) scratch->next_pending.resize(pending);
    std::size_t going_on = 0;
    for (std::uint32_t r : scratch->pending) {
      const std::uint32_t prim = final_prim[r];
      const float t = final_t[r];
      const Eigen::Vector3f dir = DirWorld(setup, u, r);
      const double cos_theta = std::abs(static_cast<double>(triangles[prim].normal_world.dot(dir)));
      const double draw = internal::UniformFromBits(internal::CounterBits(
          key, DrawCounter(r, kDrawGlass + static_cast<std::uint64_t>(layer))));
      scratch->next_pending[going_on] = r;
      internal::FillRayHit(setup.origin_world, dir, t + kGlassStep, setup.t_far,
                           &scratch->batch[going_on]);
      // Otherwise the pane returns.
      going_on += !(draw < opt.glass_return_max * cos_theta * cos_theta);
    }
    if (going_on == 0) break;
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    rtcIntersect1M(setup.scene, &context, scratch->batch.data(), static_cast<unsigned>(going_on),
                   sizeof(RTCRayHit));
    scratch->pending.clear();
    for (std::size_t k = 0; k < going_on; ++k) {
      const std::uint32_t r = scratch->next_pending[k];
      const RTCRayHit& rayhit = scratch->batch[k];
      const bool hit = rayhit.hit.geomID != RTC_INVALID_GEOMETRY_ID;
      const std::uint32_t prim = hit ? rayhit.hit.primID : kMiss;  // a miss: no return
      if (scratch->through[r] == 0) scratch->touched.push_back(r);
      scratch->through[r] = 1;
      scratch->final_t[r] = rayhit.ray.tfar;
      scratch->final_prim[r] = prim;
      if (hit && triangles[prim].glass) scratch->pending.push_back(r);
    }
  }

  return {final_t, final_prim};
}

// Marks in scratch->special the rows of `cur` that may lie on a depth edge:
// a neighbour's primary primitive differs (one branch-free sweep), and the
// beam did not pass a pane first (scratch->touched). All zero when mixed
// pixels are off.
void MarkEdgeCandidates(std::uint32_t rows, bool mixing, const ColumnHits& prev,
                        const ColumnHits& cur, const ColumnHits& next, ColumnScratch* scratch) {
  scratch->special.resize(rows);
  std::uint8_t* const special = scratch->special.data();
  if (mixing) {
    const std::uint32_t* p = cur.prim.data();
    const std::uint32_t* p_prev = prev.prim.data();
    const std::uint32_t* p_next = next.prim.data();
    special[0] = (rows > 1 && p[0] != p[1]) | (p[0] != p_prev[0]) | (p[0] != p_next[0]);
    for (std::uint32_t r = 1; r + 1 < rows; ++r) {
      special[r] = static_cast<std::uint8_t>((p[r] != p[r - 1]) | (p[r] != p[r + 1]) |
                                             (p[r] != p_prev[r]) | (p[r] != p_next[r]));
    }
    if (rows > 1) {
      const std::uint32_t r = rows - 1;
      special[r] = (p[r] != p[r - 1]) | (p[r] != p_prev[r]) | (p[r] != p_next[r]);
    }
    for (std::uint32_t r : scratch->touched) special[r] = 0;
  } else {
    std::fill(special, special + rows, std::uint8_t{0});
  }
}

// The noise and range terms of pass 2 and 3. With noise off every noise term
// is an exact zero, so one sweep serves both.
struct ReturnTerms {
  float reflectance_half_width;
  float bias_m;
  float sigma_m;
  float min_range_m;
};

ReturnTerms ReturnTermsOf(const ScanSetup& setup) {
  const ScannerSpec& spec = *setup.spec;
  const bool noise = spec.noise;
  return {noise ? static_cast<float>(setup.options->reflectance_noise * std::sqrt(3.0)) : 0.0f,
          noise ? static_cast<float>(setup.bias_m) : 0.0f,
          noise ? static_cast<float>(spec.range_noise_m) : 0.0f,
          static_cast<float>(spec.min_range_m)};
}

// Where pass 2 writes the per-row results of a column: the scratch arrays
// when the column goes straight to the sink, else the column's place in the
// staging (it waits for its turn).
struct RowArrays {
  float* range;
  float* cos_incidence;
  float* reflectance;
  std::uint32_t* surface;
  std::uint8_t* keep;
  std::uint8_t* slow_flag;  // rows + 8 bytes
};

RowArrays ColumnRowArrays(std::uint32_t rows, ColumnScratch* scratch, ColumnOut out) {
  scratch->range.resize(rows);
  scratch->reflectance.resize(rows);
  scratch->cos_theta.resize(rows);
  scratch->surface.resize(rows);
  scratch->keep.resize(rows);
  scratch->slow_flag.resize(rows + 8);
  const std::size_t staged_at = out.sink == nullptr ? std::size_t{out.staged->columns} * rows : 0;
  const bool direct = out.sink != nullptr;
  return {direct ? scratch->range.data() : out.staged->range.data() + staged_at,
          scratch->cos_theta.data(),
          direct ? scratch->reflectance.data() : out.staged->reflectance.data() + staged_at,
          direct ? scratch->surface.data() : out.staged->surface.data() + staged_at,
          direct ? scratch->keep.data() : out.staged->keep.data() + staged_at,
          scratch->slow_flag.data()};
}

// Pass 2's main sweep (the kernel of setup.kernels): every row gets its
// noisy range and reflectance, cosθ, surface and a keep flag, and a slow flag
// for the rows that may drop out or are edge candidates (special).
void SweepRows(const ScanSetup& setup, const Eigen::Vector3f& u, std::uint64_t key, FinalHits hits,
               const std::uint8_t* special, const ReturnTerms& terms, const RowArrays& a) {
  internal::SweepIo io;
  io.rows = setup.grid.rows;
  io.t = hits.t;
  io.prim = hits.prim;
  io.special = special;
  io.cos_elevation = setup.cos_elevation.data();
  io.sin_elevation = setup.sin_elevation.data();
  const ScanSetup::Tables& tables = setup.tables;
  io.normal_x = tables.normal_x.data();
  io.normal_y = tables.normal_y.data();
  io.normal_z = tables.normal_z.data();
  io.range2_per_cos = tables.range2_per_cos.data();
  io.reflectance_of = tables.reflectance.data();
  io.dropout_cos = tables.dropout_cos.data();
  io.surface_of = tables.surface.data();
  io.miss_index = static_cast<std::uint32_t>(setup.triangles.size() - 1);
  io.normal_segments = internal::InverseNormalTable::Get().segment.data();
  io.key = key;
  io.ux = u.x();
  io.uy = u.y();
  io.uz = u.z();
  io.zx = setup.z_world_scanner.x();
  io.zy = setup.z_world_scanner.y();
  io.zz = setup.z_world_scanner.z();
  io.max_range2 = setup.max_range2_f;
  io.bias_m = terms.bias_m;
  io.sigma_m = terms.sigma_m;
  io.reflectance_half_width = terms.reflectance_half_width;
  io.min_range_m = terms.min_range_m;
  io.range = a.range;
  io.cos_theta = a.cos_incidence;
  io.reflectance = a.reflectance;
  io.surface = a.surface;
  io.keep = a.keep;
  io.slow = a.slow_flag;
  setup.kernels->sweep_column(io);
}

// Settles the slow rows (listed from the slow flags by skipping 8 flags at a
// time while they are all zero; the 8 bytes past `rows` are kept zero):
// dropout draws, and the depth-edge plane tests against the four
// neighbours. An edge return that draws to mix goes to scratch->mixing (with
// its edge directions) for pass 3; every other surviving row keeps its
// return when it is at least the minimum range.
void SettleSlowRows(const ScanSetup& setup, std::uint64_t key, const ColumnHits& prev,
                    const ColumnHits& cur, const ColumnHits& next, FinalHits hits,
                    const ReturnTerms& terms, const RowArrays& a, ColumnScratch* scratch) {
  const ScanOptions& opt = *setup.options;
  const TriangleInfo* triangles = setup.triangles.data();
  const float gap = static_cast<float>(opt.edge_gap_m);
  const std::uint32_t rows = setup.grid.rows;
  const Eigen::Vector3f& u = cur.u_world;
  const float* final_t = hits.t;
  const std::uint32_t* final_prim = hits.prim;
  const std::uint8_t* const special = scratch->special.data();
  const float min_range_m = terms.min_range_m;
  const float* const range = a.range;
  const float* const cos_incidence = a.cos_incidence;
  std::uint8_t* const keep = a.keep;
  std::uint8_t* const slow_flag = a.slow_flag;
  scratch->slow.resize(rows);
  std::fill(slow_flag + rows, slow_flag + rows + 8, std::uint8_t{0});
  const std::uint32_t slow_count = ListFlaggedRows(slow_flag, rows, scratch->slow.data());
  scratch->slow.resize(slow_count);
  scratch->mixing.clear();
  scratch->mixing_edges.clear();
  for (std::uint32_t r : scratch->slow) {
    const std::uint32_t prim = final_prim[r];
    const TriangleInfo& triangle = triangles[prim];
    const float cos_theta = cos_incidence[r];
    const float rho_eff = triangle.reflectance * cos_theta;
    if (cos_theta < triangle.dropout_cos) {
      double p_drop = 0.0;
      if (cos_theta < opt.grazing_cos) {
        p_drop += opt.grazing_dropout_max * (1.0 - cos_theta / opt.grazing_cos);
      }
      if (rho_eff < opt.dark_reflectance) {
        p_drop += opt.dark_dropout_max * (1.0 - rho_eff / opt.dark_reflectance);
      }
      if (p_drop > 0.0 && internal::UniformFromBits(
                              internal::CounterBits(key, DrawCounter(r, kDrawDropout))) < p_drop) {
        continue;  // keep[r] stays 0
      }
    }
    if (special[r] != 0) {
      const float t = final_t[r];
      const Eigen::Vector3f p_centre = t * DirWorld(setup, u, r);
      const Eigen::Vector3f& n = triangle.normal_world;
      // Which neighbours lie across a depth edge: row above (+up), row
      // below (−up), previous column (−side, lower azimuth), next (+side).
      const unsigned edges =
          (r > 0 && Discontinuous(setup, prim, p_centre, n, cur, r - 1, gap) ? 1u : 0u) |
          (r + 1 < rows && Discontinuous(setup, prim, p_centre, n, cur, r + 1, gap) ? 2u : 0u) |
          (Discontinuous(setup, prim, p_centre, n, prev, r, gap) ? 4u : 0u) |
          (Discontinuous(setup, prim, p_centre, n, next, r, gap) ? 8u : 0u);
      if (edges != 0 && internal::UniformFromBits(internal::CounterBits(
                            key, DrawCounter(r, kDrawMix))) < opt.mixed_probability) {
        scratch->mixing.push_back(r);
        scratch->mixing_edges.push_back(static_cast<std::uint8_t>(edges));
        continue;  // finished in pass 3
      }
    }
    keep[r] = static_cast<std::uint8_t>(range[r] >= min_range_m);
  }
}

// Pass 3, mixed pixels: one sub-ray at the footprint's rim towards each
// edge neighbour of every row in scratch->mixing, all of the column's in one
// stream; the first of them (in the order up, down, previous, next) that
// lands off the centre's plane moves the return uniformly between the two
// depths. Then its noise; a return that ends below the minimum range is
// dropped. Nothing to do when scratch->mixing is empty.
void MixPixels(const ScanSetup& setup, const Eigen::Vector3f& u, std::uint64_t key, FinalHits hits,
               const ReturnTerms& terms, const RowArrays& a, ColumnScratch* scratch) {
  const TriangleInfo* triangles = setup.triangles.data();
  const float gap = static_cast<float>(setup.options->edge_gap_m);
  const internal::InverseNormalTable& normal = internal::InverseNormalTable::Get();
  const float* final_t = hits.t;
  const std::uint32_t* final_prim = hits.prim;
  const float bias_m = terms.bias_m;
  const float sigma_m = terms.sigma_m;
  const float min_range_m = terms.min_range_m;
  float* const range = a.range;
  std::uint8_t* const keep = a.keep;
  if (!scratch->mixing.empty()) {
    const float h = setup.half_divergence_rad;
    const float inf = std::numeric_limits<float>::infinity();
    scratch->sub_rays.clear();
    scratch->sub_owner.clear();
    for (std::size_t m = 0; m < scratch->mixing.size(); ++m) {
      const Eigen::Vector3f dir = DirWorld(setup, u, scratch->mixing[m]);
      Eigen::Vector3f side = setup.z_world_scanner.cross(dir);
      if (side.norm() < 1e-6f) side = setup.R_world_scanner.col(0);
      side.normalize();
      const Eigen::Vector3f up = dir.cross(side).normalized();
      const Eigen::Vector3f towards[4] = {up, -up, -side, side};
      for (int e = 0; e < 4; ++e) {
        if ((scratch->mixing_edges[m] & (1u << e)) == 0) continue;
        scratch->sub_rays.emplace_back();
        internal::FillRayHit(setup.origin_world, (dir + h * towards[e]).normalized(), 0.0f, inf,
                             &scratch->sub_rays.back());
        scratch->sub_owner.push_back(static_cast<std::uint32_t>(m));
      }
    }
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    rtcIntersect1M(setup.scene, &context, scratch->sub_rays.data(),
                   static_cast<unsigned>(scratch->sub_rays.size()), sizeof(RTCRayHit));
    std::size_t k = 0;
    for (std::size_t m = 0; m < scratch->mixing.size(); ++m) {
      const std::uint32_t r = scratch->mixing[m];
      const float t = final_t[r];  // the centre hit
      const Eigen::Vector3f p_centre = t * DirWorld(setup, u, r);
      const Eigen::Vector3f& n = triangles[final_prim[r]].normal_world;
      float other_distance = -1.0f;
      for (; k < scratch->sub_rays.size() && scratch->sub_owner[k] == m; ++k) {
        const RTCRayHit& sub = scratch->sub_rays[k];
        if (other_distance > 0.0f || sub.hit.geomID == RTC_INVALID_GEOMETRY_ID) continue;
        const Eigen::Vector3f sub_dir(sub.ray.dir_x, sub.ray.dir_y, sub.ray.dir_z);
        if (std::abs(n.dot(sub.ray.tfar * sub_dir - p_centre)) > gap) {
          other_distance = sub.ray.tfar;
        }
      }
      if (other_distance > 0.0f) {
        const double place =
            internal::UniformFromBits(internal::CounterBits(key, DrawCounter(r, kDrawMixPlace)));
        const auto mixed =
            static_cast<float>(t + place * (static_cast<double>(other_distance) - t));
        const std::uint64_t bits = internal::CounterBits(key, DrawCounter(r, kDrawNoise));
        range[r] = mixed + (bias_m + sigma_m * normal.Normal(static_cast<std::uint32_t>(bits)));
      }
      keep[r] = static_cast<std::uint8_t>(range[r] >= min_range_m);
    }
  }
}

// Computes the returns of column `col` given the primary hits of it and of
// its neighbours and appends them to `out`, in row order. Precondition: the
// sink's vector has capacity for one more point per row (it never
// reallocates), or the staging room for one more column. Passes: glass (per
// pane layer, one coherent stream), range limits, dropouts and noise, mixed
// pixels (one stream of footprint sub-rays), and the output.
void FinishColumn(const ScanSetup& setup, std::uint32_t col, const ColumnHits& prev,
                  const ColumnHits& cur, const ColumnHits& next, ColumnScratch* scratch,
                  ColumnOut out) {
  const ScannerSpec& spec = *setup.spec;
  const ScanOptions& opt = *setup.options;
  const std::uint64_t key = internal::DeriveSeed(setup.seed, kColumnStream, col);
  const std::uint32_t rows = setup.grid.rows;
  const FinalHits hits = TraceGlass(setup, cur, key, scratch);

  // Pass 2: range limits, dropouts, noise and the output, as struct-of-arrays
  // sweeps over the column's rows. The main sweep is branch-free: every row
  // gets its noisy range and reflectance and a keep flag; the rare rows that
  // may drop out or lie on a depth edge (seen from a neighbour) are listed and
  // settled afterwards, and pass 3 finishes those that mix. The output sweep
  // then writes each kept return once, compacting the dropouts away.
  const bool mixing = spec.noise && setup.half_divergence_rad > 0.0f && opt.mixed_probability > 0.0;
  const ReturnTerms terms = ReturnTermsOf(setup);
  MarkEdgeCandidates(rows, mixing, prev, cur, next, scratch);
  const RowArrays arrays = ColumnRowArrays(rows, scratch, out);
  SweepRows(setup, cur.u_world, key, hits, scratch->special.data(), terms, arrays);
  SettleSlowRows(setup, key, prev, cur, next, hits, terms, arrays, scratch);
  MixPixels(setup, cur.u_world, key, hits, terms, arrays, scratch);

  for (std::uint32_t r : scratch->touched) scratch->through[r] = 0;
  if (out.sink != nullptr) {
    EmitColumn(setup, col, cur.cos_a, cur.sin_a, arrays.range, arrays.reflectance, arrays.surface,
               arrays.keep, out.sink);
  } else {
    ++out.staged->columns;
  }
}

// The unit normal, surface and material of every triangle of the world, and
// one (zero) entry past the last for beams that met nothing.
std::vector<TriangleInfo> GatherTriangles(const World& world, const ScannerSpec& spec,
                                          const ScanOptions& opt) {
  const std::vector<Eigen::Vector3f>& vertices = world.vertices();
  const std::vector<Eigen::Vector3i>& tris = world.triangles();
  const std::vector<std::uint32_t>& triangle_surfaces = world.triangle_surfaces();
  const std::vector<Surface>& surfaces = world.surfaces();
  std::vector<TriangleInfo> out(tris.size());
  for (std::size_t i = 0; i < tris.size(); ++i) {
    const Eigen::Vector3d v0 = vertices[tris[i][0]].cast<double>();
    const Eigen::Vector3d n =
        (vertices[tris[i][1]].cast<double>() - v0).cross(vertices[tris[i][2]].cast<double>() - v0);
    const double norm = n.norm();
    if (norm > 0.0) out[i].normal_world = (n / norm).cast<float>();
    out[i].surface = triangle_surfaces[i];
    out[i].reflectance = surfaces[triangle_surfaces[i]].reflectance;
    out[i].glass = surfaces[triangle_surfaces[i]].glass;
    out[i].range2_per_cos = static_cast<float>(spec.max_range_m * spec.max_range_m *
                                               out[i].reflectance / opt.reference_reflectance);
    out[i].dropout_cos =
        out[i].glass
            ? 0.0f
            : static_cast<float>(std::max(
                  opt.grazing_cos,
                  opt.dark_reflectance / std::max(1e-9, static_cast<double>(out[i].reflectance))));
  }
  out.emplace_back();  // the entry a miss reads in branch-free sweeps
  return out;
}

}  // namespace

ScanGrid MakeScanGrid(const ScannerSpec& spec) {
  Require(std::isfinite(spec.step_deg) && spec.step_deg > 0.0 && spec.step_deg <= 45.0, "step_deg",
          spec.step_deg, "in (0, 45] degrees");
  Require(spec.elevation_max_deg <= 90.0, "elevation_max_deg", spec.elevation_max_deg, "<= 90");
  Require(spec.elevation_min_deg >= -90.0 && spec.elevation_min_deg < spec.elevation_max_deg,
          "elevation_min_deg", spec.elevation_min_deg,
          "in [-90, elevation_max_deg = " + std::to_string(spec.elevation_max_deg) + ")");
  Require(spec.range_noise_m >= 0.0, "range_noise_m", spec.range_noise_m, ">= 0");
  Require(spec.range_bias_max_m >= 0.0, "range_bias_max_m", spec.range_bias_max_m, ">= 0");
  Require(spec.min_range_m >= 0.0, "min_range_m", spec.min_range_m, ">= 0");
  Require(spec.max_range_m > spec.min_range_m, "max_range_m", spec.max_range_m,
          "> min_range_m = " + std::to_string(spec.min_range_m));
  Require(spec.beam_divergence_mrad >= 0.0 && spec.beam_divergence_mrad < 100.0,
          "beam_divergence_mrad", spec.beam_divergence_mrad, "in [0, 100)");
  ScanGrid grid;
  grid.cols = static_cast<std::uint32_t>(std::lround(360.0 / spec.step_deg));
  const double span_deg = spec.elevation_max_deg - spec.elevation_min_deg;
  grid.rows = static_cast<std::uint32_t>(std::lround(span_deg / spec.step_deg)) + 1;
  grid.azimuth_step_rad = 2.0 * kPi / grid.cols;
  grid.elevation_max_rad = spec.elevation_max_deg * kPi / 180.0;
  grid.elevation_step_rad = grid.rows > 1 ? span_deg * kPi / 180.0 / (grid.rows - 1) : 0.0;
  return grid;
}

Eigen::Vector3d ScanDirection(const ScanGrid& grid, std::uint32_t row, std::uint32_t col) {
  const double a = col * grid.azimuth_step_rad;
  const double e = grid.elevation_max_rad - row * grid.elevation_step_rad;
  return {std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e)};
}

Scan SimulateScan(const World& world, const Eigen::Isometry3d& T_world_scanner,
                  const ScannerSpec& spec, std::uint64_t seed) {
  return SimulateScan(world, T_world_scanner, spec, seed, ScanOptions());
}

Scan SimulateScan(const World& world, const Eigen::Isometry3d& T_world_scanner,
                  const ScannerSpec& spec, std::uint64_t seed, const ScanOptions& options) {
  Scan scan;
  Scanner(options).Run(world, T_world_scanner, spec, seed, &scan);
  return scan;
}

namespace {

// One scanning thread's state, kept between scans: its column slots and
// scratch. A cache line of its own: no false sharing.
struct alignas(64) ScanWorker {
  ColumnHits slots[3];
  ColumnScratch scratch;
  std::vector<RTCRayHit> stream;  // primary rays of one column
  // Within one scan: the stream has been prepared, and (resume) the slots
  // slot_prev and slot_cur hold columns resume_col − 1 and resume_col, the
  // two a chunk starting at resume_col would trace first.
  bool prepared = false, resume = false;
  std::uint32_t resume_col = 0;
  unsigned slot_prev = 0, slot_cur = 1;
};

}  // namespace

// What a Scanner keeps between scans: each worker's state, the chunks of the
// current scan and the staging buffers of chunks finished ahead of their turn.
struct Scanner::Workspace {
  std::vector<ScanWorker> workers;
  std::vector<std::uint32_t> chunk_begin;  // first column of each chunk, then the end
  // Staging per chunk of the current scan.
  std::vector<StagedColumns> staged;
  std::vector<StagedColumns> free_buffers;  // staging to reuse
};

namespace {

// Empties a Scan's points when Run leaves by an exception (until then they
// are kept, to be overwritten in place).
struct EmptyOnError {
  std::vector<ScanPoint>* points;
  bool done = false;
  ~EmptyOnError() {
    if (!done) points->clear();
  }
};

// The scan's constants: grid, pose, triangle tables, per-row elevation
// cosines and sines, and the scan's range bias (drawn from its own stream when
// noise is on).
ScanSetup MakeScanSetup(const World& world, const Eigen::Isometry3d& T_world_scanner,
                        const ScannerSpec& spec, const ScanOptions& options, std::uint64_t seed) {
  const Eigen::Matrix3f R_world_scanner = T_world_scanner.linear().cast<float>();
  ScanSetup setup{&world,
                  &spec,
                  &options,
                  MakeScanGrid(spec),
                  R_world_scanner,
                  T_world_scanner.translation().cast<float>(),
                  R_world_scanner.col(2),
                  seed,
                  0.0,
                  static_cast<float>(0.5e-3 * spec.beam_divergence_mrad),
                  static_cast<float>(spec.max_range_m),
                  {},
                  {},
                  GatherTriangles(world, spec, options),
                  spec.max_range_m * spec.max_range_m,
                  static_cast<float>(spec.max_range_m * spec.max_range_m),
                  internal::WorldAccess::Scene(world),
                  {},
                  &internal::KernelsFor(options.allow_avx2)};
  for (const TriangleInfo& triangle : setup.triangles) {
    ScanSetup::Tables& tables = setup.tables;
    tables.normal_x.push_back(triangle.normal_world.x());
    tables.normal_y.push_back(triangle.normal_world.y());
    tables.normal_z.push_back(triangle.normal_world.z());
    tables.range2_per_cos.push_back(triangle.range2_per_cos);
    tables.reflectance.push_back(triangle.reflectance);
    tables.dropout_cos.push_back(triangle.dropout_cos);
    tables.surface.push_back(triangle.surface);
    tables.glass.push_back(triangle.glass ? 1 : 0);
  }
  for (std::uint32_t r = 0; r < setup.grid.rows; ++r) {
    const double e = setup.grid.elevation_max_rad - r * setup.grid.elevation_step_rad;
    setup.cos_elevation.push_back(static_cast<float>(std::cos(e)));
    setup.sin_elevation.push_back(static_cast<float>(std::sin(e)));
  }
  if (spec.noise && spec.range_bias_max_m > 0.0) {
    std::mt19937_64 bias_rng(internal::DeriveSeed(seed, kBiasStream, 0));
    setup.bias_m = std::uniform_real_distribution<double>(-spec.range_bias_max_m,
                                                          spec.range_bias_max_m)(bias_rng);
  }
  return setup;
}

// Splits the columns [col_begin, col_end) into work items of consecutive
// columns: *chunk_begin gets each item's first column, then col_end. Items
// are long enough that re-tracing the two neighbour columns at each end costs
// little, short enough that every thread gets several; one thread takes the
// whole span at once (it never stages, and traces only two columns twice).
// Shared chunks shrink towards the end of the span (each is 1/(2·threads) of
// what is left, within [kMinChunkColumns, kMaxSharedChunkColumns]), so the
// threads run out of work nearly together: the last items are small. The
// sizes never change a result (every column's draws come from its own
// stream).
void SplitIntoChunks(std::uint32_t col_begin, std::uint32_t col_end, unsigned threads,
                     std::vector<std::uint32_t>* chunk_begin) {
  chunk_begin->clear();
  for (std::uint32_t c = col_begin; c < col_end;) {
    chunk_begin->push_back(c);
    const std::uint32_t left = col_end - c;
    c += threads == 1
             ? left
             : std::min(left, std::clamp<std::uint32_t>((left + 2 * threads - 1) / (2 * threads),
                                                        kMinChunkColumns, kMaxSharedChunkColumns));
  }
  chunk_begin->push_back(col_end);
}

// The columns [c0, c1) of one chunk, traced and finished in order by
// `mine`. While *head is false the columns go to `staging`; as soon as
// `appended` reaches `chunk` (the chunks before it are in the output) the
// staged columns are written to `out` and the rest go straight there, with
// *head set. Leaves mine's slots holding columns c1 − 1 and c1 for a chunk
// that starts at c1.
void ScanChunk(const ScanSetup& setup, std::uint32_t chunk, std::uint32_t c0, std::uint32_t c1,
               const std::atomic<std::uint32_t>& appended, bool* head, ScanWorker* mine,
               StagedColumns* staging, PointSink* out) {
  const std::uint32_t cols = setup.grid.cols;
  // Slots rotate: prev, current, next. A chunk that starts where this
  // worker's last one ended has its first two columns traced already.
  ColumnHits* prev = &mine->slots[0];
  ColumnHits* cur = &mine->slots[1];
  ColumnHits* nxt = &mine->slots[2];
  if (!mine->prepared) {
    PrepareStream(setup, &mine->stream);
    mine->prepared = true;
  }
  if (mine->resume && mine->resume_col == c0) {
    prev = &mine->slots[mine->slot_prev];
    cur = &mine->slots[mine->slot_cur];
    nxt = &mine->slots[3 - mine->slot_prev - mine->slot_cur];
  } else {
    TraceColumn(setup, (c0 + cols - 1) % cols, &mine->stream, prev);
    TraceColumn(setup, c0, &mine->stream, cur);
  }
  mine->resume = false;  // until this chunk is done
  for (std::uint32_t c = c0; c < c1; ++c) {
    TraceColumn(setup, (c + 1) % cols, &mine->stream, nxt);
    if (!*head && appended.load(std::memory_order_acquire) == chunk) {
      *head = true;  // the chunks before ours are in: write what we staged
      EmitStaged(setup, staging, out);
    }
    // Only the head touches `out`, and the caller's reserve means the
    // vector never reallocates.
    ColumnOut column_out;
    if (*head) {
      column_out.sink = out;
    } else {
      column_out.staged = staging;
    }
    FinishColumn(setup, c, *prev, *cur, *nxt, &mine->scratch, column_out);
    std::swap(prev, cur);
    std::swap(cur, nxt);
  }
  mine->resume = true;
  mine->resume_col = c1;
  mine->slot_prev = static_cast<unsigned>(prev - mine->slots);
  mine->slot_cur = static_cast<unsigned>(cur - mine->slots);
}

// The chunks of one scan, taken in order by the workers, with the output
// appended strictly in chunk order. The worker whose chunk is next in line
// ("the head", chunk == appended) writes its points straight into the
// output; a worker ahead of the head keeps its columns' per-row arrays in a
// staging buffer (StagedColumns), and writes their points out and switches
// to writing straight through as soon as the chunks before its own are in. A
// staged chunk that finishes before its turn is left for whoever completes
// the chunk before it, so no worker ever waits for another except when it
// runs more than kMaxChunksAhead·threads chunks ahead (which bounds the
// memory held in staging). The output is the same for any thread count, and
// a single thread writes every point once.
class OrderedChunks {
 public:
  OrderedChunks(const ScanSetup& setup, const std::vector<std::uint32_t>& chunk_begin,
                unsigned threads, std::vector<StagedColumns>* staged,
                std::vector<StagedColumns>* free_buffers, std::vector<ScanPoint>* points)
      : setup_(setup),
        chunk_begin_(chunk_begin),
        num_chunks_(static_cast<std::uint32_t>(chunk_begin.size() - 1)),
        max_ahead_(kMaxChunksAhead * threads),
        out_{points, 0},
        staged_(*staged),
        free_buffers_(*free_buffers),
        done_(num_chunks_, 0) {
    staged_.resize(num_chunks_);
  }

  // Takes chunks until none is left or a worker failed; catches its own
  // exceptions (the first one is kept for Finish).
  void Work(ScanWorker* mine) {
    try {
      for (;;) {
        const std::uint32_t chunk = next_chunk_.fetch_add(1);
        if (chunk >= num_chunks_ || failed_.load()) return;
        StagedColumns staging;
        {
          std::unique_lock<std::mutex> lock(order_mutex_);
          ahead_cv_.wait(lock,
                         [&] { return chunk < appended_.load() + max_ahead_ || failed_.load(); });
          if (failed_.load()) return;
          if (!free_buffers_.empty()) {
            staging = std::move(free_buffers_.back());
            free_buffers_.pop_back();
          }
        }
        bool head = appended_.load(std::memory_order_acquire) == chunk;
        const std::uint32_t c0 = chunk_begin_[chunk];
        const std::uint32_t c1 = chunk_begin_[chunk + 1];
        if (!head) staging.Reserve(static_cast<std::size_t>(c1 - c0) * setup_.grid.rows);
        staging.first_col = c0;
        staging.columns = 0;
        ScanChunk(setup_, chunk, c0, c1, appended_, &head, mine, &staging, &out_);
        {
          std::unique_lock<std::mutex> lock(order_mutex_);
          if (head) {
            appended_.store(chunk + 1, std::memory_order_release);
            if (!staging.range.empty()) free_buffers_.push_back(std::move(staging));
          } else {
            staged_[chunk] = std::move(staging);
            done_[chunk] = 1;
          }
          Advance(lock);
        }
        ahead_cv_.notify_all();
      }
    } catch (...) {
      {
        std::lock_guard<std::mutex> lock(order_mutex_);
        if (!failure_) failure_ = std::current_exception();
        failed_.store(true);
      }
      ahead_cv_.notify_all();
    }
  }

  // After every worker returned: staging left over by a failed scan goes
  // back to the pool of buffers, a worker's exception is rethrown, and
  // otherwise the number of points written.
  std::size_t Finish() {
    for (StagedColumns& buffer : staged_) {
      if (!buffer.range.empty()) free_buffers_.push_back(std::move(buffer));
    }
    staged_.clear();
    if (failure_) std::rethrow_exception(failure_);
    return out_.size;
  }

 private:
  // Writes the points of every finished staged chunk that is next in line.
  // `lock` holds order_mutex_; it is released while the points are written,
  // so the other workers never wait for it. Meanwhile nobody else touches
  // those chunks or the points: appended_ moves on only after, so no worker
  // can become the head, and a second caller leaves the work to the first
  // (which looks again for chunks finished meanwhile).
  void Advance(std::unique_lock<std::mutex>& lock) {
    if (appending_) return;
    appending_ = true;
    for (;;) {
      const std::uint32_t first = appended_.load();
      std::uint32_t last = first;
      while (last < num_chunks_ && done_[last] != 0) ++last;
      if (last == first) break;
      lock.unlock();
      for (std::uint32_t k = first; k < last; ++k) {
        EmitStaged(setup_, &staged_[k], &out_);
      }
      lock.lock();
      for (std::uint32_t k = first; k < last; ++k) {
        free_buffers_.push_back(std::move(staged_[k]));
      }
      appended_.store(last, std::memory_order_release);
      ahead_cv_.notify_all();
    }
    appending_ = false;
  }

  const ScanSetup& setup_;
  const std::vector<std::uint32_t>& chunk_begin_;  // + span end
  const std::uint32_t num_chunks_;
  const std::uint32_t max_ahead_;
  std::atomic<std::uint32_t> next_chunk_{0};
  std::atomic<std::uint32_t> appended_{0};  // chunks in out_; written under order_mutex_
  PointSink out_;                           // the scan's points, in column order
  std::mutex order_mutex_;
  std::condition_variable ahead_cv_;
  std::atomic<bool> failed_{false};
  std::exception_ptr failure_;                // guarded by order_mutex_
  std::vector<StagedColumns>& staged_;        // finished early; guarded
  std::vector<StagedColumns>& free_buffers_;  // guarded
  std::vector<std::uint8_t> done_;            // staged_[k] is complete; guarded
  bool appending_ = false;                    // a worker is writing staged chunks out; guarded
};

}  // namespace

Scanner::Scanner(const ScanOptions& options)
    : options_(options), workspace_(std::make_unique<Workspace>()) {
  ValidateOptions(options_);
}
Scanner::~Scanner() = default;
Scanner::Scanner(Scanner&&) noexcept = default;
Scanner& Scanner::operator=(Scanner&&) noexcept = default;

void Scanner::Run(const World& world, const Eigen::Isometry3d& T_world_scanner,
                  const ScannerSpec& spec, std::uint64_t seed, Scan* scan_out) {
  if (scan_out == nullptr) throw std::invalid_argument("scanner: Run needs an output Scan");
  Scan& scan = *scan_out;
  EmptyOnError empty_on_error{&scan.points};
  scan.rows = scan.cols = 0;
  scan.range_bias_m = 0.0;
  const ScanOptions& options = options_;
  Workspace& workspace = *workspace_;
  if (!T_world_scanner.matrix().allFinite()) {
    throw std::invalid_argument("scanner: T_world_scanner must be finite (a station pose is NaN)");
  }
  const ScanSetup setup = MakeScanSetup(world, T_world_scanner, spec, options, seed);
  const std::uint32_t cols = setup.grid.cols;
  const std::uint32_t col_begin = options.col_begin;
  const std::uint32_t col_end = options.col_end == 0 ? cols : options.col_end;
  if (col_begin >= col_end || col_end > cols) {
    throw std::invalid_argument("scanner: column range [" + std::to_string(col_begin) + ", " +
                                std::to_string(col_end) + ") must be non-empty and within the " +
                                std::to_string(cols) + " columns of the scan");
  }
  scan.rows = setup.grid.rows;
  scan.cols = cols;
  scan.range_bias_m = setup.bias_m;
  // Upper bound: one return per ray. Pages never written are never committed;
  // a reused Scan keeps its (already faulted-in) capacity.
  const std::size_t capacity = static_cast<std::size_t>(col_end - col_begin) * setup.grid.rows;
  if (scan.points.capacity() < capacity) {
    scan.points = std::vector<ScanPoint>();  // nothing worth copying
    scan.points.reserve(capacity);
    AdviseHugePages(scan.points.data(), scan.points.capacity() * sizeof(ScanPoint));
  }

  const unsigned threads = static_cast<unsigned>(base::ResolveThreads(options.threads));
  SplitIntoChunks(col_begin, col_end, threads, &workspace.chunk_begin);
  const auto num_chunks = static_cast<std::uint32_t>(workspace.chunk_begin.size() - 1);
  const unsigned pool_size = std::min<unsigned>(threads, num_chunks);
  if (workspace.workers.size() < pool_size) workspace.workers.resize(pool_size);
  for (ScanWorker& w : workspace.workers) w.prepared = w.resume = false;  // a new scan
  OrderedChunks chunks(setup, workspace.chunk_begin, threads, &workspace.staged,
                       &workspace.free_buffers, &scan.points);
  base::RunWorkers(static_cast<int>(pool_size),
                   [&](int i) { chunks.Work(&workspace.workers[static_cast<unsigned>(i)]); });
  scan.points.resize(chunks.Finish());  // trims the elements kept from an earlier scan
  empty_on_error.done = true;
}

}  // namespace thermo::sim
