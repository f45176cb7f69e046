// The Riegl VZ-400-like scanner (DESIGN.md §6). Columns (head azimuths) are
// processed in chunks of consecutive columns by std::threads. Primary rays are
// traced in packets of 16 consecutive mirror rows (rtcIntersect16; the mirror
// sweep makes them coherent) and kept as (distance, primitive) per row for the
// previous, current and next column, so depth edges in both scan directions
// are found from neighbours and checked with a few sub-rays over the beam
// footprint; beams through glass are traced on as one coherent rtcIntersect1M
// stream per column. A hit costs one lookup in a per-triangle table (unit
// normal, surface, material). Every random draw of column c comes from its own
// xoshiro256** stream DeriveSeed(seed, kColumnStream, c) (normals by the
// ziggurat), so the scan never depends on how many threads ran it or how the
// columns were chunked. The output is column-major (all returns of column 0
// from the top row down, then column 1, …), appended in column order.
#include "thermo/sim/scanner.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <exception>
#include <limits>
#include <mutex>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

#include "scan_rng.h"
#include "splitmix.h"
#include "world_access.h"

namespace thermo::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr std::uint64_t kColumnStream = 0x5CA11C01u;
constexpr std::uint64_t kBiasStream = 0xB1A5u;
// Columns per work item: at least kMinChunkColumns, so the two neighbour
// columns traced again at its ends cost little; at most kMaxChunkColumns on
// one thread, and at most kMaxSharedChunkColumns when several threads share
// the scan (a chunk computed ahead of its turn is staged, and staging memory
// that stays small is cheap to fill and to move).
constexpr std::uint32_t kMinChunkColumns = 16;
constexpr std::uint32_t kMaxChunkColumns = 128;
constexpr std::uint32_t kMaxSharedChunkColumns = 32;
constexpr std::uint32_t kMiss = 0xFFFFFFFFu;  // primitive of a beam that met nothing
// How many chunks per thread a worker may run ahead of the output.
constexpr std::uint32_t kMaxChunksAhead = 2;
constexpr float kGlassStep = 1e-4f;  // m, restart distance behind a pane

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
  std::vector<TriangleInfo> triangles;              // per Embree primitive
  double max_range2;                                // max_range_m²
  float max_range2_f;
  RTCScene scene;
};

// The primary hits of one column: hit distance and Embree primitive per row
// (kMiss when the beam met nothing within max_range_m), the rows that landed
// on glass, and the column's azimuth rotation u = R_world_scanner·(cos a, sin a, 0).
struct ColumnHits {
  std::vector<float> t;
  std::vector<std::uint32_t> prim;
  std::vector<std::uint32_t> glass_rows;  // ascending
  Eigen::Vector3f u_world = Eigen::Vector3f::Zero();
  float cos_a = 1.0f, sin_a = 0.0f;
};

// World-frame unit direction of `row` in a column with azimuth rotation u:
// cos e·u + sin e·z_world_scanner (the same expression for every use, so a
// ray is bit-identical wherever it is rebuilt).
inline Eigen::Vector3f DirWorld(const ScanSetup& setup, const Eigen::Vector3f& u_world,
                                std::uint32_t row) {
  return setup.cos_elevation[row] * u_world + setup.sin_elevation[row] * setup.z_world_scanner;
}

// Traces the primary rays of column `col` in packets of 16 consecutive mirror
// rows (rtcIntersect16, coherent), keeping only distance and primitive.
void TraceColumn(const ScanSetup& setup, std::uint32_t col, ColumnHits* out) {
  const std::uint32_t rows = setup.grid.rows;
  out->t.resize(rows);
  out->prim.resize(rows);
  out->glass_rows.clear();
  const double a = col * setup.grid.azimuth_step_rad;
  out->cos_a = static_cast<float>(std::cos(a));
  out->sin_a = static_cast<float>(std::sin(a));
  out->u_world =
      setup.R_world_scanner.col(0) * out->cos_a + setup.R_world_scanner.col(1) * out->sin_a;
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  alignas(64) RTCRayHit16 packet;
  alignas(64) int valid[16];
  const Eigen::Vector3f& o = setup.origin_world;
  for (std::uint32_t r0 = 0; r0 < rows; r0 += 16) {
    const std::uint32_t n = std::min<std::uint32_t>(16, rows - r0);
    for (std::uint32_t k = 0; k < 16; ++k) {
      const std::uint32_t r = std::min(rows - 1, r0 + k);
      valid[k] = k < n ? -1 : 0;
      const Eigen::Vector3f d = DirWorld(setup, out->u_world, r);
      packet.ray.org_x[k] = o.x();
      packet.ray.org_y[k] = o.y();
      packet.ray.org_z[k] = o.z();
      packet.ray.dir_x[k] = d.x();
      packet.ray.dir_y[k] = d.y();
      packet.ray.dir_z[k] = d.z();
      packet.ray.tnear[k] = 0.0f;
      packet.ray.tfar[k] = setup.t_far;
      packet.ray.time[k] = 0.0f;
      packet.ray.mask[k] = 0xFFFFFFFFu;
      packet.ray.id[k] = 0;
      packet.ray.flags[k] = 0;
      packet.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
      packet.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
    }
    rtcIntersect16(valid, setup.scene, &context, &packet);
    for (std::uint32_t k = 0; k < n; ++k) {
      const bool hit = packet.hit.geomID[k] != RTC_INVALID_GEOMETRY_ID;
      const std::uint32_t prim = hit ? packet.hit.primID[k] : kMiss;
      out->t[r0 + k] = packet.ray.tfar[k];
      out->prim[r0 + k] = prim;
      if (hit && setup.triangles[prim].glass) out->glass_rows.push_back(r0 + k);
    }
  }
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

// Per-worker scratch of FinishColumn, sized on first use.
struct ColumnScratch {
  std::vector<std::uint8_t> through;  // per row, 1: the beam went through a pane first
  std::vector<float> through_t;       // final hit of such rows (valid where through)
  std::vector<std::uint32_t> through_prim;
  std::vector<std::uint32_t> touched;                // rows with through set
  std::vector<std::uint32_t> pending, next_pending;  // rows on a pane, in row order
  std::vector<RTCRayHit> batch;                      // continuation rays behind panes
};

// Computes the returns of column `col` given the primary hits of it and of
// its neighbours and appends them to `sink`, in row order. Precondition: sink
// has capacity for one more point per row (it never reallocates).
void FinishColumn(const ScanSetup& setup, std::uint32_t col, const ColumnHits& prev,
                  const ColumnHits& cur, const ColumnHits& next, ColumnScratch* scratch,
                  std::vector<ScanPoint>* sink) {
  const ScannerSpec& spec = *setup.spec;
  const ScanOptions& opt = *setup.options;
  const TriangleInfo* triangles = setup.triangles.data();
  const float gap = static_cast<float>(opt.edge_gap_m);
  internal::Xoshiro256 rng(internal::DeriveSeed(setup.seed, kColumnStream, col));
  const internal::ZigguratTables& ziggurat = internal::ZigguratTables::Get();
  const std::uint32_t rows = setup.grid.rows;
  const Eigen::Vector3f& u = cur.u_world;

  // Pass 1, glass: a pane returns with probability glass_return_max·cos²θ;
  // the other beams continue through it, traced layer by layer as one
  // coherent stream per column.
  scratch->through.resize(rows, 0);
  scratch->through_t.resize(rows);
  scratch->through_prim.resize(rows);
  scratch->touched.clear();
  scratch->pending.assign(cur.glass_rows.begin(), cur.glass_rows.end());
  for (int layer = 0; layer < opt.max_glass_layers && !scratch->pending.empty(); ++layer) {
    scratch->batch.clear();
    scratch->next_pending.clear();
    for (std::uint32_t r : scratch->pending) {
      const bool through = scratch->through[r] != 0;
      const std::uint32_t prim = through ? scratch->through_prim[r] : cur.prim[r];
      const float t = through ? scratch->through_t[r] : cur.t[r];
      const Eigen::Vector3f dir = DirWorld(setup, u, r);
      const double cos_theta = std::abs(static_cast<double>(triangles[prim].normal_world.dot(dir)));
      if (rng.Uniform() < opt.glass_return_max * cos_theta * cos_theta) continue;  // the pane
      scratch->next_pending.push_back(r);
      scratch->batch.emplace_back();
      internal::FillRayHit(setup.origin_world, dir, t + kGlassStep, setup.t_far,
                           &scratch->batch.back());
    }
    if (scratch->batch.empty()) break;
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    rtcIntersect1M(setup.scene, &context, scratch->batch.data(),
                   static_cast<unsigned>(scratch->batch.size()), sizeof(RTCRayHit));
    scratch->pending.clear();
    for (std::size_t k = 0; k < scratch->batch.size(); ++k) {
      const std::uint32_t r = scratch->next_pending[k];
      const RTCRayHit& rayhit = scratch->batch[k];
      const bool hit = rayhit.hit.geomID != RTC_INVALID_GEOMETRY_ID;
      const std::uint32_t prim = hit ? rayhit.hit.primID : kMiss;  // a miss: no return
      if (scratch->through[r] == 0) scratch->touched.push_back(r);
      scratch->through[r] = 1;
      scratch->through_t[r] = rayhit.ray.tfar;
      scratch->through_prim[r] = prim;
      if (hit && triangles[prim].glass) scratch->pending.push_back(r);
    }
  }

  // Pass 2: range limits, dropouts, mixed pixels, noise.
  const bool mixing = spec.noise && setup.half_divergence_rad > 0.0f && opt.mixed_probability > 0.0;
  const double kSqrt3 = std::sqrt(3.0);
  const float inf = std::numeric_limits<float>::infinity();
  for (std::uint32_t r = 0; r < rows; ++r) {
    const bool through_glass = scratch->through[r] != 0;
    const std::uint32_t prim = through_glass ? scratch->through_prim[r] : cur.prim[r];
    if (prim == kMiss) continue;  // sky, or nothing behind a pane
    const float t = through_glass ? scratch->through_t[r] : cur.t[r];
    const TriangleInfo& triangle = triangles[prim];
    const Eigen::Vector3f dir = DirWorld(setup, u, r);
    const float cos_theta = std::min(1.0f, std::abs(triangle.normal_world.dot(dir)));
    // range > max_range·sqrt(min(1, ρcosθ/ρ_ref)), squared to spare the sqrt.
    const float range2 = t * t;
    if (range2 > setup.max_range2_f || range2 > triangle.range2_per_cos * cos_theta) continue;
    const double rho_eff = static_cast<double>(triangle.reflectance) * cos_theta;
    double range = t;
    // Dropouts; a pane that returned already passed its own cos²θ draw.
    if (cos_theta < triangle.dropout_cos) {
      double p_drop = 0.0;
      if (cos_theta < opt.grazing_cos) {
        p_drop += opt.grazing_dropout_max * (1.0 - cos_theta / opt.grazing_cos);
      }
      if (rho_eff < opt.dark_reflectance) {
        p_drop += opt.dark_dropout_max * (1.0 - rho_eff / opt.dark_reflectance);
      }
      if (p_drop > 0.0 && rng.Uniform() < p_drop) continue;
    }

    double reflectance = rho_eff;
    if (spec.noise) {
      // Mixed pixels: only where a neighbour shows a depth edge, confirmed by
      // sub-rays at the rim of the beam footprint.
      if (mixing && !through_glass) {
        const Eigen::Vector3f p_centre = t * dir;
        const Eigen::Vector3f& n = triangle.normal_world;
        // Which neighbours lie across a depth edge: row above (+up), row
        // below (−up), previous column (−side, lower azimuth), next (+side).
        const bool edge_up = r > 0 && Discontinuous(setup, prim, p_centre, n, cur, r - 1, gap);
        const bool edge_down =
            r + 1 < rows && Discontinuous(setup, prim, p_centre, n, cur, r + 1, gap);
        const bool edge_prev = Discontinuous(setup, prim, p_centre, n, prev, r, gap);
        const bool edge_next = Discontinuous(setup, prim, p_centre, n, next, r, gap);
        // The mixing draw comes first, so sub-rays are cast only for returns
        // that would mix; the distribution is the same.
        if ((edge_up || edge_down || edge_prev || edge_next) &&
            rng.Uniform() < opt.mixed_probability) {
          Eigen::Vector3f side = setup.z_world_scanner.cross(dir);
          if (side.norm() < 1e-6f) side = setup.R_world_scanner.col(0);
          side.normalize();
          const Eigen::Vector3f up = dir.cross(side).normalized();
          const float h = setup.half_divergence_rad;
          float other_distance = -1.0f;
          // One sub-ray at the footprint's rim towards each edge neighbour.
          const std::pair<bool, Eigen::Vector3f> towards[4] = {
              {edge_up, up}, {edge_down, -up}, {edge_prev, -side}, {edge_next, side}};
          for (const auto& [edge, offset] : towards) {
            if (!edge) continue;
            const Eigen::Vector3f sub_dir = (dir + h * offset).normalized();
            RTCIntersectContext context;
            rtcInitIntersectContext(&context);
            RTCRayHit sub;
            internal::FillRayHit(setup.origin_world, sub_dir, 0.0f, inf, &sub);
            rtcIntersect1(setup.scene, &context, &sub);
            if (sub.hit.geomID != RTC_INVALID_GEOMETRY_ID &&
                std::abs(n.dot(sub.ray.tfar * sub_dir - p_centre)) > gap) {
              other_distance = sub.ray.tfar;
              break;
            }
          }
          if (other_distance > 0.0f) {
            range = range + rng.Uniform() * (static_cast<double>(other_distance) - range);
          }
        }
      }
      range += setup.bias_m + spec.range_noise_m * rng.Normal(ziggurat);
      // Uniform on ±√3·σ: the stated 1σ at the price of one draw.
      reflectance += opt.reflectance_noise * kSqrt3 * (2.0 * rng.Uniform() - 1.0);
    }
    if (range < spec.min_range_m) continue;
    ScanPoint* point = &sink->emplace_back();
    const float ce = setup.cos_elevation[r];
    point->range_m = static_cast<float>(range);
    point->p_scanner =
        point->range_m * Eigen::Vector3f(ce * cur.cos_a, ce * cur.sin_a, setup.sin_elevation[r]);
    point->reflectance = static_cast<float>(std::clamp(reflectance, 0.0, 1.0));
    point->row = r;
    point->col = col;
    point->surface = triangle.surface;
  }
  for (std::uint32_t r : scratch->touched) scratch->through[r] = 0;
}

// The unit normal, surface and material of every triangle of the world.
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
  ValidateOptions(options);
  if (!T_world_scanner.matrix().allFinite()) {
    throw std::invalid_argument("scanner: T_world_scanner must be finite (a station pose is NaN)");
  }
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
                  internal::WorldAccess::Scene(world)};
  for (std::uint32_t r = 0; r < setup.grid.rows; ++r) {
    const double e = setup.grid.elevation_max_rad - r * setup.grid.elevation_step_rad;
    setup.cos_elevation.push_back(static_cast<float>(std::cos(e)));
    setup.sin_elevation.push_back(static_cast<float>(std::sin(e)));
  }
  const std::uint32_t cols = setup.grid.cols;
  const std::uint32_t col_begin = options.col_begin;
  const std::uint32_t col_end = options.col_end == 0 ? cols : options.col_end;
  if (col_begin >= col_end || col_end > cols) {
    throw std::invalid_argument("scanner: column range [" + std::to_string(col_begin) + ", " +
                                std::to_string(col_end) + ") must be non-empty and within the " +
                                std::to_string(cols) + " columns of the scan");
  }

  Scan scan;
  scan.rows = setup.grid.rows;
  scan.cols = cols;
  if (spec.noise && spec.range_bias_max_m > 0.0) {
    std::mt19937_64 bias_rng(internal::DeriveSeed(seed, kBiasStream, 0));
    setup.bias_m = std::uniform_real_distribution<double>(-spec.range_bias_max_m,
                                                          spec.range_bias_max_m)(bias_rng);
  }
  scan.range_bias_m = setup.bias_m;
  // Upper bound: one return per ray. Pages never written are never committed.
  scan.points.reserve(static_cast<std::size_t>(col_end - col_begin) * setup.grid.rows);
  AdviseHugePages(scan.points.data(), scan.points.capacity() * sizeof(ScanPoint));

  const unsigned hardware = std::max(1u, std::thread::hardware_concurrency());
  const unsigned threads = options.threads > 0 ? static_cast<unsigned>(options.threads) : hardware;
  // Work items of consecutive columns: long enough that re-tracing the two
  // neighbour columns at each end costs little, short enough that every
  // thread gets several. The size never changes a result (every column's
  // draws come from its own stream).
  const std::uint32_t span = col_end - col_begin;
  const std::uint32_t chunk_columns =
      std::clamp<std::uint32_t>(span / (4 * threads), kMinChunkColumns,
                                threads == 1 ? kMaxChunkColumns : kMaxSharedChunkColumns);
  const std::uint32_t num_chunks = (span + chunk_columns - 1) / chunk_columns;
  const std::size_t rows = setup.grid.rows;

  // Workers take chunks in order, and the output is appended strictly in
  // chunk order. The worker whose chunk is next in line ("the head", chunk ==
  // appended) writes its points straight into the output; a worker ahead of
  // the head keeps its columns in a staging buffer, and switches to writing
  // straight through as soon as the chunks before its own are in. A staged
  // chunk that finishes before its turn is left for whoever completes the
  // chunk before it, so no worker ever waits for another except when it runs
  // more than kMaxChunksAhead·threads chunks ahead (which bounds the memory held
  // in staging). The output is the same for any thread count, and a single
  // thread writes every point once.
  std::atomic<std::uint32_t> next_chunk{0};
  std::atomic<std::uint32_t> appended{0};  // chunks in scan.points; written under order_mutex
  std::mutex order_mutex;
  std::condition_variable ahead_cv;
  std::atomic<bool> failed{false};
  std::exception_ptr failure;                              // guarded by order_mutex
  std::vector<std::vector<ScanPoint>> staged(num_chunks);  // finished early; guarded
  std::vector<std::uint8_t> done(num_chunks, 0);           // staged[k] is complete; guarded
  std::vector<std::vector<ScanPoint>> free_buffers;        // staging to reuse; guarded
  const std::uint32_t max_ahead = kMaxChunksAhead * threads;
  // Appends every finished staged chunk that is next in line. Caller holds order_mutex.
  auto advance = [&]() {
    for (std::uint32_t k = appended.load(); k < num_chunks && done[k] != 0; ++k) {
      scan.points.insert(scan.points.end(), staged[k].begin(), staged[k].end());
      staged[k].clear();
      free_buffers.push_back(std::move(staged[k]));
      appended.store(k + 1, std::memory_order_release);
    }
  };
  auto worker = [&]() {
    try {
      ColumnHits slots[3];
      ColumnScratch scratch;
      for (;;) {
        const std::uint32_t chunk = next_chunk.fetch_add(1);
        if (chunk >= num_chunks || failed.load()) return;
        std::vector<ScanPoint> staging;
        {
          std::unique_lock<std::mutex> lock(order_mutex);
          ahead_cv.wait(lock, [&] { return chunk < appended.load() + max_ahead || failed.load(); });
          if (failed.load()) return;
          if (!free_buffers.empty()) {
            staging = std::move(free_buffers.back());
            free_buffers.pop_back();
          }
        }
        bool head = appended.load(std::memory_order_acquire) == chunk;
        if (!head && staging.capacity() == 0) {
          staging.reserve(chunk_columns * rows);
          AdviseHugePages(staging.data(), staging.capacity() * sizeof(ScanPoint));
        }
        const std::uint32_t c0 = col_begin + chunk * chunk_columns;
        const std::uint32_t c1 = std::min(col_end, c0 + chunk_columns);
        // Slots rotate: prev, current, next.
        ColumnHits* prev = &slots[0];
        ColumnHits* cur = &slots[1];
        ColumnHits* nxt = &slots[2];
        TraceColumn(setup, (c0 + cols - 1) % cols, prev);
        TraceColumn(setup, c0, cur);
        for (std::uint32_t c = c0; c < c1; ++c) {
          TraceColumn(setup, (c + 1) % cols, nxt);
          if (!head && appended.load(std::memory_order_acquire) == chunk) {
            head = true;  // the chunks before ours are in: move what we staged
            scan.points.insert(scan.points.end(), staging.begin(), staging.end());
            staging.clear();
          }
          // Only the head touches scan.points, and the reserve above means
          // the vector never reallocates.
          FinishColumn(setup, c, *prev, *cur, *nxt, &scratch, head ? &scan.points : &staging);
          std::swap(prev, cur);
          std::swap(cur, nxt);
        }
        {
          std::lock_guard<std::mutex> lock(order_mutex);
          if (head) {
            appended.store(chunk + 1, std::memory_order_release);
            if (staging.capacity() > 0) free_buffers.push_back(std::move(staging));
          } else {
            staged[chunk] = std::move(staging);
            done[chunk] = 1;
          }
          advance();
        }
        ahead_cv.notify_all();
      }
    } catch (...) {
      {
        std::lock_guard<std::mutex> lock(order_mutex);
        if (!failure) failure = std::current_exception();
        failed.store(true);
      }
      ahead_cv.notify_all();
    }
  };
  const unsigned pool_size = std::min<unsigned>(threads, num_chunks);
  std::vector<std::thread> pool;
  for (unsigned i = 1; i < pool_size; ++i) pool.emplace_back(worker);
  worker();
  for (std::thread& thread : pool) thread.join();
  if (failure) std::rethrow_exception(failure);
  return scan;
}

}  // namespace thermo::sim
