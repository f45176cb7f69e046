// The Riegl VZ-400-like scanner (DESIGN.md §6). Columns (head azimuths) are
// processed in fixed chunks by std::threads; inside a chunk the primary hits of
// the previous, current and next column are kept, so depth edges in both scan
// directions are found from neighbours and checked with a few sub-rays over
// the beam footprint. Every random draw of column c comes from its own stream
// DeriveSeed(seed, kColumnStream, c), so the scan never depends on how many
// threads ran it. The output is column-major (all returns of column 0 from the
// top row down, then column 1, …).
#include "thermo/sim/scanner.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <exception>
#include <limits>
#include <memory>
#include <mutex>
#include <new>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>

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
constexpr std::uint32_t kChunkColumns = 32;  // columns per work item (2.5 MB of points at 0.04°)
constexpr float kGlassStep = 1e-4f;          // m, restart distance behind a pane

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

// Everything a worker needs, fixed for the whole scan.
struct ScanSetup {
  const World* world;
  const ScannerSpec* spec;
  const ScanOptions* options;
  ScanGrid grid;
  Eigen::Matrix3f R_world_scanner;
  Eigen::Vector3f origin_world;
  std::uint64_t seed;
  double bias_m;
  float half_divergence_rad;
  std::vector<float> cos_elevation, sin_elevation;  // per row
  double max_range2;                                // max_range_m²
  RTCScene scene;
};

// Unit direction of (row, col) in the scanner frame from the row tables.
Eigen::Vector3f Direction(const ScanSetup& setup, std::uint32_t row, float cos_a, float sin_a) {
  const float ce = setup.cos_elevation[row];
  return {ce * cos_a, ce * sin_a, setup.sin_elevation[row]};
}

// Primary hits of one column (world frame), straight into Embree's ray
// records: one coherent rtcIntersect1M stream per column.
void TraceColumn(const ScanSetup& setup, std::uint32_t col, std::vector<RTCRayHit>* rays) {
  const std::uint32_t rows = setup.grid.rows;
  rays->resize(rows);
  const double a = col * setup.grid.azimuth_step_rad;
  const float cos_a = static_cast<float>(std::cos(a)), sin_a = static_cast<float>(std::sin(a));
  for (std::uint32_t r = 0; r < rows; ++r) {
    internal::FillRayHit(setup.origin_world,
                         setup.R_world_scanner * Direction(setup, r, cos_a, sin_a), 0.0f,
                         std::numeric_limits<float>::infinity(), &(*rays)[r]);
  }
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  rtcIntersect1M(setup.scene, &context, rays->data(), rows, sizeof(RTCRayHit));
}

bool IsHit(const RTCRayHit& rayhit) { return rayhit.hit.geomID != RTC_INVALID_GEOMETRY_ID; }

// Hit point relative to the scanner origin.
Eigen::Vector3f HitOffset(const RTCRayHit& rayhit) {
  return rayhit.ray.tfar * Eigen::Vector3f(rayhit.ray.dir_x, rayhit.ray.dir_y, rayhit.ray.dir_z);
}

// True when the primary hit `other` lies off the plane (unit normal n_centre
// through p_centre, both relative to the origin) by more than gap — a depth
// discontinuity — or missed.
inline bool Discontinuous(const Eigen::Vector3f& p_centre, const Eigen::Vector3f& n_centre,
                          const RTCRayHit& other, float gap) {
  if (!IsHit(other)) return true;
  return std::abs(n_centre.dot(HitOffset(other) - p_centre)) > gap;
}

// The same for a sub-ray's hit along dir_other.
inline bool Discontinuous(const Eigen::Vector3f& p_centre, const Eigen::Vector3f& n_centre,
                          const RayHit& other, const Eigen::Vector3f& dir_other, float gap) {
  if (!other.hit) return true;
  return std::abs(n_centre.dot(other.distance * dir_other - p_centre)) > gap;
}

// The hit of an Embree ray record, normal unit and facing the ray origin.
RayHit ToRayHit(const RTCRayHit& rayhit, const std::vector<std::uint32_t>& triangle_surfaces) {
  RayHit hit;
  hit.hit = IsHit(rayhit);
  if (!hit.hit) return hit;
  const Eigen::Vector3f dir(rayhit.ray.dir_x, rayhit.ray.dir_y, rayhit.ray.dir_z);
  hit.distance = rayhit.ray.tfar;
  hit.normal_world =
      Eigen::Vector3f(rayhit.hit.Ng_x, rayhit.hit.Ng_y, rayhit.hit.Ng_z).normalized();
  if (hit.normal_world.dot(dir) > 0.0f) hit.normal_world = -hit.normal_world;
  hit.surface = triangle_surfaces[rayhit.hit.primID];
  return hit;
}

// Per-worker scratch of FinishColumn, sized on first use.
struct ColumnScratch {
  std::vector<RayHit> hits;                          // final hit of each row
  std::vector<std::uint8_t> through;                 // 1: the beam went through a pane first
  std::vector<std::uint32_t> pending, next_pending;  // rows on a pane, in row order
  std::vector<RTCRayHit> batch;                      // continuation rays behind panes
};

// Computes the returns of column `col` given the primary hits of it and of
// its neighbours, constructing them in out[0 .. *count) (uninitialised room for
// one per row).
void FinishColumn(const ScanSetup& setup, std::uint32_t col, const std::vector<RTCRayHit>& prev,
                  const std::vector<RTCRayHit>& rays, const std::vector<RTCRayHit>& next,
                  ColumnScratch* scratch, ScanPoint* out, std::uint32_t* count) {
  *count = 0;
  const ScannerSpec& spec = *setup.spec;
  const ScanOptions& opt = *setup.options;
  const std::vector<Surface>& surfaces = setup.world->surfaces();
  const std::vector<std::uint32_t>& triangle_surfaces = setup.world->triangle_surfaces();
  const float inf = std::numeric_limits<float>::infinity();
  const float gap = static_cast<float>(opt.edge_gap_m);
  internal::Xoshiro256 rng(internal::DeriveSeed(setup.seed, kColumnStream, col));
  const std::uint32_t rows = setup.grid.rows;
  const double a = col * setup.grid.azimuth_step_rad;
  const float cos_a = static_cast<float>(std::cos(a)), sin_a = static_cast<float>(std::sin(a));

  // Pass 1, glass: a pane returns with probability glass_return_max·cos²θ;
  // the other beams continue through it, traced layer by layer as one
  // coherent stream per column.
  std::vector<RayHit>& hits = scratch->hits;
  hits.resize(rows);
  scratch->through.assign(rows, 0);
  scratch->pending.clear();
  for (std::uint32_t r = 0; r < rows; ++r) {
    hits[r] = ToRayHit(rays[r], triangle_surfaces);
    if (hits[r].hit && surfaces[hits[r].surface].glass) scratch->pending.push_back(r);
  }
  for (int layer = 0; layer < opt.max_glass_layers && !scratch->pending.empty(); ++layer) {
    scratch->batch.clear();
    scratch->next_pending.clear();
    for (std::uint32_t r : scratch->pending) {
      const RTCRayHit& primary = rays[r];
      const Eigen::Vector3f dir(primary.ray.dir_x, primary.ray.dir_y, primary.ray.dir_z);
      const double cos_theta = std::abs(static_cast<double>(hits[r].normal_world.dot(dir)));
      if (rng.Uniform() < opt.glass_return_max * cos_theta * cos_theta) continue;  // the pane
      scratch->next_pending.push_back(r);
      scratch->batch.emplace_back();
      internal::FillRayHit(setup.origin_world, dir, hits[r].distance + kGlassStep, inf,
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
      hits[r] = ToRayHit(scratch->batch[k], triangle_surfaces);  // a miss: no return
      scratch->through[r] = 1;
      if (hits[r].hit && surfaces[hits[r].surface].glass) scratch->pending.push_back(r);
    }
  }

  // Pass 2: range limits, dropouts, mixed pixels, noise.
  for (std::uint32_t r = 0; r < rows; ++r) {
    const RayHit& hit = hits[r];
    if (!hit.hit) continue;  // sky, or nothing behind a pane
    const RTCRayHit& primary = rays[r];
    const Eigen::Vector3f dir(primary.ray.dir_x, primary.ray.dir_y, primary.ray.dir_z);
    const bool through_glass = scratch->through[r] != 0;
    const Surface& surface = surfaces[hit.surface];
    const double cos_theta =
        std::min(1.0, std::abs(static_cast<double>(hit.normal_world.dot(dir))));
    const double rho_eff = surface.reflectance * cos_theta;
    double range = hit.distance;
    // range > max_range·sqrt(min(1, ρcosθ/ρ_ref)), squared to spare the sqrt.
    const double range2 = range * range;
    if (range2 > setup.max_range2 ||
        range2 * opt.reference_reflectance > setup.max_range2 * rho_eff) {
      continue;
    }
    // Dropouts; a pane that returned already passed its own cos²θ draw.
    double p_drop = 0.0;
    if (!surface.glass && cos_theta < opt.grazing_cos) {
      p_drop += opt.grazing_dropout_max * (1.0 - cos_theta / opt.grazing_cos);
    }
    if (!surface.glass && rho_eff < opt.dark_reflectance) {
      p_drop += opt.dark_dropout_max * (1.0 - rho_eff / opt.dark_reflectance);
    }
    if (p_drop > 0.0 && rng.Uniform() < p_drop) continue;

    double reflectance = rho_eff;
    if (spec.noise) {
      // Mixed pixels: only where a neighbour shows a depth edge, confirmed by
      // sub-rays at the rim of the beam footprint.
      if (!through_glass && setup.half_divergence_rad > 0.0f && opt.mixed_probability > 0.0) {
        const Eigen::Vector3f p_centre = hit.distance * dir;
        const Eigen::Vector3f& n = hit.normal_world;
        // Which neighbours lie across a depth edge: row above (+up), row
        // below (−up), previous column (−side, lower azimuth), next (+side).
        const bool edge_up = r > 0 && Discontinuous(p_centre, n, rays[r - 1], gap);
        const bool edge_down = r + 1 < rows && Discontinuous(p_centre, n, rays[r + 1], gap);
        const bool edge_prev = Discontinuous(p_centre, n, prev[r], gap);
        const bool edge_next = Discontinuous(p_centre, n, next[r], gap);
        // The mixing draw comes first, so sub-rays are cast only for returns
        // that would mix; the distribution is the same.
        if ((edge_up || edge_down || edge_prev || edge_next) &&
            rng.Uniform() < opt.mixed_probability) {
          Eigen::Vector3f side = setup.R_world_scanner.col(2).cross(dir);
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
            const RayHit sub = setup.world->Intersect(setup.origin_world, sub_dir, 0.0f, inf);
            if (sub.hit && Discontinuous(p_centre, n, sub, sub_dir, gap)) {
              other_distance = sub.distance;
              break;
            }
          }
          if (other_distance > 0.0f) {
            range = range + rng.Uniform() * (static_cast<double>(other_distance) - range);
          }
        }
      }
      range += setup.bias_m + spec.range_noise_m * rng.Normal();
      // Uniform on ±√3·σ: the stated 1σ at the price of one draw.
      reflectance += opt.reflectance_noise * std::sqrt(3.0) * (2.0 * rng.Uniform() - 1.0);
    }
    if (range < spec.min_range_m) continue;
    ScanPoint point;
    const Eigen::Vector3f dir_scanner = Direction(setup, r, cos_a, sin_a);
    point.range_m = static_cast<float>(range);
    point.p_scanner = point.range_m * dir_scanner;
    point.reflectance = static_cast<float>(std::clamp(reflectance, 0.0, 1.0));
    point.row = r;
    point.col = col;
    point.surface = hit.surface;
    ::new (static_cast<void*>(out + *count)) ScanPoint(point);
    ++*count;
  }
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
  ScanSetup setup{&world,
                  &spec,
                  &options,
                  MakeScanGrid(spec),
                  T_world_scanner.linear().cast<float>(),
                  T_world_scanner.translation().cast<float>(),
                  seed,
                  0.0,
                  static_cast<float>(0.5e-3 * spec.beam_divergence_mrad),
                  {},
                  {},
                  spec.max_range_m * spec.max_range_m,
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
  const std::uint32_t num_chunks = (col_end - col_begin + kChunkColumns - 1) / kChunkColumns;
  const std::size_t rows = setup.grid.rows;

  // Workers take chunks in order, trace them into a private, cache-sized
  // buffer, then append them to the output strictly in chunk order (a ticket:
  // the owner of chunk k appends once chunks 0..k−1 are in), so the output is
  // the same for any thread count and is written once.
  std::atomic<std::uint32_t> next_chunk{0};
  std::mutex order_mutex;
  std::condition_variable order_cv;
  std::uint32_t appended = 0;  // chunks appended so far (guarded by order_mutex)
  bool failed = false;         // guarded by order_mutex
  std::exception_ptr failure;  // guarded by order_mutex
  auto worker = [&]() {
    // Uninitialised storage: a point is constructed where it is written.
    struct ChunkBuffer {
      explicit ChunkBuffer(std::size_t n)
          : capacity(n), points(std::allocator<ScanPoint>().allocate(n)) {}
      ~ChunkBuffer() { std::allocator<ScanPoint>().deallocate(points, capacity); }
      ChunkBuffer(const ChunkBuffer&) = delete;
      ChunkBuffer& operator=(const ChunkBuffer&) = delete;
      std::size_t capacity;
      ScanPoint* points;
    };
    try {
      ChunkBuffer buffer(kChunkColumns * rows);
      std::uint32_t counts[kChunkColumns];
      std::vector<RTCRayHit> rays[3];
      ColumnScratch scratch;
      for (;;) {
        const std::uint32_t chunk = next_chunk.fetch_add(1);
        if (chunk >= num_chunks) return;
        const std::uint32_t c0 = col_begin + chunk * kChunkColumns;
        const std::uint32_t c1 = std::min(col_end, c0 + kChunkColumns);
        // Slots rotate: prev, current, next.
        int prev = 0, cur = 1, nxt = 2;
        TraceColumn(setup, (c0 + cols - 1) % cols, &rays[prev]);
        TraceColumn(setup, c0, &rays[cur]);
        for (std::uint32_t c = c0; c < c1; ++c) {
          TraceColumn(setup, (c + 1) % cols, &rays[nxt]);
          FinishColumn(setup, c, rays[prev], rays[cur], rays[nxt], &scratch,
                       buffer.points + (c - c0) * rows, &counts[c - c0]);
          const int old_prev = prev;
          prev = cur;
          cur = nxt;
          nxt = old_prev;
        }
        {
          std::unique_lock<std::mutex> lock(order_mutex);
          order_cv.wait(lock, [&] { return appended == chunk || failed; });
          if (failed) return;
        }
        // Our turn: no other thread touches scan.points until `appended` moves
        // on, and the reserve above means the vector never reallocates.
        for (std::uint32_t c = c0; c < c1; ++c) {
          const ScanPoint* first = buffer.points + (c - c0) * rows;
          scan.points.insert(scan.points.end(), first, first + counts[c - c0]);
        }
        {
          std::lock_guard<std::mutex> lock(order_mutex);
          ++appended;
        }
        order_cv.notify_all();
      }
    } catch (...) {
      {
        std::lock_guard<std::mutex> lock(order_mutex);
        if (!failure) failure = std::current_exception();
        failed = true;
      }
      order_cv.notify_all();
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
