// Throughput of sim::SimulateScan on a cluttered room at the VZ-400's fine
// 0.04° step (a band of 900 columns, every row), against raw Embree on the
// same scene and the same ray directions in the same run: rtcIntersect1M with
// the coherent flag, and rtcIntersect8 / rtcIntersect16 packets of consecutive
// mirror rows. The raw loops generate directions exactly as the scanner does
// (per-row elevation tables, one azimuth rotation per column), so both pay the
// same, minimal, ray set-up and the ratio measures what the simulator adds.
// The simulator runs with its defaults: noise, bias, glass, mixed pixels,
// dropouts, range limits and per-point surface labels all on. It runs as a
// reused sim::Scanner (one per thread count, output capacity kept, as on a
// robot scanning station after station); the "cold" figures are a fresh
// SimulateScan per band (output allocated, and zeroed by the kernel, anew).
//
// BM_SimVsRaw interleaves the simulator (reused and cold) and the three raw
// variants inside one benchmark loop, after one untimed warm-up round, and
// reports the ratio simulator / best raw as a counter, by wall time and by
// process CPU time, so the ratio survives a machine shared
// with other jobs; --benchmark_out=… --benchmark_out_format=json records it
// (results/bench/scanner.json). For the profile breakdown: BM_SimulateScanParts
// runs the simulator with mixed pixels (model:1) or all noise (model:2) off,
// or the full model on the baseline-x86-64 build of its inner sweeps
// (model:3, no AVX2), and BM_OutputWrite writes one ScanPoint per ray into
// fresh (reuse:0) or reused (reuse:1) memory with no ray cast — the floor of
// any simulator returning a std::vector<ScanPoint>.
#include <benchmark/benchmark.h>
#include <embree3/rtcore.h>
#include <time.h>

#if defined(__linux__)
#include <sys/mman.h>
#endif

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "thermo/base/parallel.h"
#include "thermo/sim/room_spec.h"
#include "thermo/sim/scanner.h"
#include "thermo/sim/world.h"

namespace thermo::sim {
namespace {

constexpr double kStepDeg = 0.04;
// 36° of azimuth (900 × 2501 = 2.25 M rays) looking at the closed south window
// s1, the wall, floor, ceiling, a box and the heater; ~4 % of the rays meet glass.
constexpr std::uint32_t kColumns = 900;
constexpr std::uint32_t kFirstColumn = 6150;  // azimuth 246° in W (room yaw 17°)
constexpr std::uint32_t kChunk = 64;          // columns per work item of the raw loops

RoomSpec ClutteredRoom() {
  RoomSpec room;
  room.name = "bench_cluttered";
  room.seed = 2024;
  room.size = Eigen::Vector3d(6.0, 4.5, 3.0);
  room.yaw_deg = 17.0;
  auto window = [](const char* id, WallSide wall, double offset, WindowState state) {
    WindowSpec w;
    w.id = id;
    w.wall = wall;
    w.offset = offset;
    w.sill = 0.9;
    w.width = 1.4;
    w.height = 1.3;
    w.state = state;
    w.opening = 0.6;
    return w;
  };
  room.windows = {window("s1", WallSide::kSouth, 0.8, WindowState::kClosed),
                  window("s2", WallSide::kSouth, 3.4, WindowState::kOpen),
                  window("e1", WallSide::kEast, 1.5, WindowState::kTilted),
                  window("n1", WallSide::kNorth, 2.2, WindowState::kDamaged)};
  auto box = [](Eigen::Vector3d center, Eigen::Vector3d size, double yaw) {
    ObjectSpec o;
    o.kind = ObjectKind::kBox;
    o.center = center;
    o.size = size;
    o.yaw_deg = yaw;
    return o;
  };
  room.objects = {
      box({1.0, 3.6, 0.4}, {1.6, 0.8, 0.8}, 0.0), box({4.6, 3.2, 0.45}, {1.2, 0.6, 0.9}, 25.0),
      box({1.2, 1.0, 0.5}, {0.5, 0.5, 1.0}, -30.0), box({5.3, 1.0, 1.0}, {0.4, 0.8, 2.0}, 0.0),
      box({3.0, 3.0, 0.75}, {1.4, 0.8, 0.04}, 10.0)};
  ObjectSpec heater;
  heater.kind = ObjectKind::kHeater;
  heater.wall = WallSide::kSouth;
  heater.offset = 0.9;
  heater.width = 1.2;
  room.objects.push_back(heater);
  room.stations.push_back({Eigen::Vector3d(2.5, 2.0, 1.1), 0.0});
  return room;
}

const World& BenchWorld() {
  static const World world(ClutteredRoom());
  return world;
}

ScannerSpec BenchSpec() {
  ScannerSpec spec;
  spec.step_deg = kStepDeg;
  return spec;
}

// The same mesh in a raw Embree scene with the World's flags.
struct RawScene {
  RawScene() {
    const World& world = BenchWorld();
    device = rtcNewDevice(nullptr);
    scene = rtcNewScene(device);
    rtcSetSceneFlags(scene, RTC_SCENE_FLAG_ROBUST);
    rtcSetSceneBuildQuality(scene, RTC_BUILD_QUALITY_HIGH);
    RTCGeometry geometry = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    rtcSetGeometryBuildQuality(geometry, RTC_BUILD_QUALITY_HIGH);
    auto* vertices = static_cast<float*>(
        rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                3 * sizeof(float), world.vertices().size()));
    auto* indices = static_cast<unsigned*>(
        rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                3 * sizeof(unsigned), world.triangles().size()));
    for (std::size_t i = 0; i < world.vertices().size(); ++i) {
      for (int k = 0; k < 3; ++k) vertices[3 * i + k] = world.vertices()[i][k];
    }
    for (std::size_t i = 0; i < world.triangles().size(); ++i) {
      for (int k = 0; k < 3; ++k)
        indices[3 * i + k] = static_cast<unsigned>(world.triangles()[i][k]);
    }
    rtcCommitGeometry(geometry);
    rtcAttachGeometry(scene, geometry);
    rtcReleaseGeometry(geometry);
    rtcCommitScene(scene);
    if (rtcGetDeviceError(device) != RTC_ERROR_NONE) throw std::runtime_error("raw Embree failed");
  }
  ~RawScene() {
    rtcReleaseScene(scene);
    rtcReleaseDevice(device);
  }
  RTCDevice device;
  RTCScene scene;
};

const RawScene& BenchRawScene() {
  static const RawScene raw;
  return raw;
}

// World-frame ray directions of the benchmark band, generated the way the
// scanner does: d = cos(e_r)·u_c + sin(e_r)·z_world_scanner, with
// u_c = R_world_scanner·(cos a_c, sin a_c, 0) once per column.
struct BenchRays {
  BenchRays() {
    const World& world = BenchWorld();
    grid = MakeScanGrid(BenchSpec());
    const Eigen::Isometry3d T_world_scanner = world.T_world_station(0);
    const Eigen::Matrix3f R_world_scanner = T_world_scanner.linear().cast<float>();
    origin_world = T_world_scanner.translation().cast<float>();
    z_world_scanner = R_world_scanner.col(2);
    for (std::uint32_t r = 0; r < grid.rows; ++r) {
      const double e = grid.elevation_max_rad - r * grid.elevation_step_rad;
      cos_e.push_back(static_cast<float>(std::cos(e)));
      sin_e.push_back(static_cast<float>(std::sin(e)));
    }
    for (std::uint32_t c = 0; c < kColumns; ++c) {
      const double a = (kFirstColumn + c) * grid.azimuth_step_rad;
      u.push_back(R_world_scanner.col(0) * static_cast<float>(std::cos(a)) +
                  R_world_scanner.col(1) * static_cast<float>(std::sin(a)));
    }
  }
  // Direction of row r in band column c (0 ≤ c < kColumns).
  Eigen::Vector3f Dir(std::uint32_t r, std::uint32_t c) const {
    return cos_e[r] * u[c] + sin_e[r] * z_world_scanner;
  }
  ScanGrid grid;
  Eigen::Vector3f origin_world, z_world_scanner;
  std::vector<float> cos_e, sin_e;
  std::vector<Eigen::Vector3f> u;
};

const BenchRays& Rays() {
  static const BenchRays rays;
  return rays;
}

// Runs `column_fn(c)` for every band column c in chunks on `threads` threads.
template <typename ColumnFn>
void ForColumns(int threads, const ColumnFn& column_fn) {
  thermo::base::ParallelFor(kColumns, kChunk, threads, [&](std::size_t begin, std::size_t end) {
    for (std::size_t c = begin; c < end; ++c) column_fn(static_cast<std::uint32_t>(c));
  });
}

// Raw Embree, one coherent rtcIntersect1M stream per column; returns the hits.
std::size_t RawTrace1M(int threads) {
  const RTCScene scene = BenchRawScene().scene;
  const BenchRays& rays = Rays();
  const std::uint32_t rows = rays.grid.rows;
  std::atomic<std::size_t> hits{0};
  ForColumns(threads, [&](std::uint32_t c) {
    thread_local std::vector<RTCRayHit> column;
    column.resize(rows);
    for (std::uint32_t r = 0; r < rows; ++r) {
      const Eigen::Vector3f d = rays.Dir(r, c);
      RTCRayHit& rh = column[r];
      rh.ray.org_x = rays.origin_world.x();
      rh.ray.org_y = rays.origin_world.y();
      rh.ray.org_z = rays.origin_world.z();
      rh.ray.dir_x = d.x();
      rh.ray.dir_y = d.y();
      rh.ray.dir_z = d.z();
      rh.ray.tnear = 0.0f;
      rh.ray.tfar = std::numeric_limits<float>::infinity();
      rh.ray.time = 0.0f;
      rh.ray.mask = 0xFFFFFFFFu;
      rh.ray.id = 0;
      rh.ray.flags = 0;
      rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
      rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    }
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    rtcIntersect1M(scene, &context, column.data(), rows, sizeof(RTCRayHit));
    std::size_t n = 0;
    for (const RTCRayHit& rh : column) n += rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
    hits += n;
  });
  return hits.load();
}

// Packet types and entry points of rtcIntersect8 and rtcIntersect16.
template <int W>
struct Packet;
template <>
struct Packet<8> {
  using Type = RTCRayHit8;
  static void Intersect(const int* valid, RTCScene scene, RTCIntersectContext* context,
                        Type* packet) {
    rtcIntersect8(valid, scene, context, packet);
  }
};
template <>
struct Packet<16> {
  using Type = RTCRayHit16;
  static void Intersect(const int* valid, RTCScene scene, RTCIntersectContext* context,
                        Type* packet) {
    rtcIntersect16(valid, scene, context, packet);
  }
};

// Raw Embree, packets of W consecutive rows per call; returns the hits.
template <int W>
std::size_t RawTracePackets(int threads) {
  const RTCScene scene = BenchRawScene().scene;
  const BenchRays& rays = Rays();
  const std::uint32_t rows = rays.grid.rows;
  std::atomic<std::size_t> hits{0};
  ForColumns(threads, [&](std::uint32_t c) {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    std::size_t n = 0;
    for (std::uint32_t r0 = 0; r0 < rows; r0 += W) {
      alignas(64) typename Packet<W>::Type packet;
      alignas(64) int valid[W];
      for (int k = 0; k < W; ++k) {
        const std::uint32_t r = std::min(rows - 1, r0 + static_cast<std::uint32_t>(k));
        valid[k] = r0 + k < rows ? -1 : 0;
        const Eigen::Vector3f d = rays.Dir(r, c);
        packet.ray.org_x[k] = rays.origin_world.x();
        packet.ray.org_y[k] = rays.origin_world.y();
        packet.ray.org_z[k] = rays.origin_world.z();
        packet.ray.dir_x[k] = d.x();
        packet.ray.dir_y[k] = d.y();
        packet.ray.dir_z[k] = d.z();
        packet.ray.tnear[k] = 0.0f;
        packet.ray.tfar[k] = std::numeric_limits<float>::infinity();
        packet.ray.time[k] = 0.0f;
        packet.ray.mask[k] = 0xFFFFFFFFu;
        packet.ray.id[k] = 0;
        packet.ray.flags[k] = 0;
        packet.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
        packet.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
      }
      Packet<W>::Intersect(valid, scene, &context, &packet);
      for (int k = 0; k < W; ++k) n += valid[k] && packet.hit.geomID[k] != RTC_INVALID_GEOMETRY_ID;
    }
    hits += n;
  });
  return hits.load();
}

// Which parts of the model run (for the profile breakdown): everything, all
// but mixed pixels, or neither noise nor mixed pixels (glass and dropouts stay).
// kBaselineIsa: the full model with the scanner's inner sweeps forced to
// their baseline x86-64 build (ScanOptions::allow_avx2 = false).
enum class Model { kFull, kNoMixedPixels, kNoNoise, kBaselineIsa };

// The simulator over the band; returns the number of returns. With `reuse`
// (the default) one sim::Scanner and one output Scan per thread count serve
// every call, as on a robot that scans station after station: the output
// pages and scratch are warm. Without it every call is a fresh SimulateScan
// that allocates (and the kernel zeroes) its output anew.
std::size_t SimTrace(int threads, Model model = Model::kFull, bool reuse = true) {
  const World& world = BenchWorld();
  ScanOptions options;
  options.threads = threads;
  options.col_begin = kFirstColumn;
  options.col_end = kFirstColumn + kColumns;
  ScannerSpec spec = BenchSpec();
  if (model == Model::kNoMixedPixels) options.mixed_probability = 0.0;
  if (model == Model::kNoNoise) spec.noise = false;
  if (model == Model::kBaselineIsa) options.allow_avx2 = false;
  if (!reuse) {
    const Scan scan = SimulateScan(world, world.T_world_station(0), spec, 1, options);
    benchmark::DoNotOptimize(scan.points.data());
    return scan.points.size();
  }
  struct Reused {
    Scanner scanner;
    Scan scan;
  };
  static std::map<std::pair<int, int>, Reused> reused;
  auto it = reused.find({threads, static_cast<int>(model)});
  if (it == reused.end()) {
    it = reused
             .emplace(std::make_pair(threads, static_cast<int>(model)),
                      Reused{Scanner(options), Scan()})
             .first;
  }
  it->second.scanner.Run(world, world.T_world_station(0), spec, 1, &it->second.scan);
  benchmark::DoNotOptimize(it->second.scan.points.data());
  return it->second.scan.points.size();
}

double RaysPerColumnBand() { return static_cast<double>(Rays().grid.rows) * kColumns; }

void SetRate(benchmark::State& state) {
  const double rays = RaysPerColumnBand();
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * rays));
  state.counters["rays_per_s"] =
      benchmark::Counter(rays, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["rays"] = rays;
}

void BM_SimulateScan(benchmark::State& state) {
  std::size_t points = 0;
  for (auto _ : state) {
    points = SimTrace(static_cast<int>(state.range(0)), Model::kFull, state.range(1) != 0);
  }
  SetRate(state);
  state.counters["points_per_s"] = benchmark::Counter(
      static_cast<double>(points), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["returns_per_ray"] = static_cast<double>(points) / RaysPerColumnBand();
}

// Breakdown: the simulator with parts of the model off (one thread).
void BM_SimulateScanParts(benchmark::State& state) {
  const auto model = static_cast<Model>(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(SimTrace(1, model));
  SetRate(state);
}

// The floor of any simulator that returns a std::vector<ScanPoint>: writing
// one point per ray of the band, with no ray cast at all, into fresh memory
// (reserved and advised for transparent huge pages, as SimulateScan does;
// reuse:0) or into a vector whose capacity is reused as sim::Scanner does
// (reuse:1).
void BM_OutputWrite(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(RaysPerColumnBand());
  const bool reuse = state.range(0) != 0;
  std::vector<ScanPoint> reused;
  for (auto _ : state) {
    std::vector<ScanPoint> fresh;
    std::vector<ScanPoint>& points = reuse ? reused : fresh;
    points.clear();
    points.reserve(n);
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    constexpr std::uintptr_t kHuge = 2u << 20;
    const auto data = reinterpret_cast<std::uintptr_t>(points.data());
    const auto begin = (data + kHuge - 1) & ~(kHuge - 1);
    const auto end = (data + n * sizeof(ScanPoint)) & ~(kHuge - 1);
    if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#endif
    for (std::size_t i = 0; i < n; ++i) {
      ScanPoint& point = points.emplace_back();
      point.range_m = static_cast<float>(i);
      point.p_scanner = Eigen::Vector3f(point.range_m, 1.0f, 2.0f);
      point.reflectance = 0.5f;
      point.row = static_cast<std::uint32_t>(i % 2501);
      point.col = static_cast<std::uint32_t>(i / 2501);
      point.surface = 3;
    }
    benchmark::DoNotOptimize(points.data());
    benchmark::ClobberMemory();
  }
  SetRate(state);
}

void BM_RawEmbree1M(benchmark::State& state) {
  std::size_t hits = 0;
  for (auto _ : state) hits = RawTrace1M(static_cast<int>(state.range(0)));
  benchmark::DoNotOptimize(hits);
  SetRate(state);
}

template <int W>
void BM_RawEmbreePacket(benchmark::State& state) {
  std::size_t hits = 0;
  for (auto _ : state) hits = RawTracePackets<W>(static_cast<int>(state.range(0)));
  benchmark::DoNotOptimize(hits);
  SetRate(state);
}
void BM_RawEmbree8(benchmark::State& state) { BM_RawEmbreePacket<8>(state); }
void BM_RawEmbree16(benchmark::State& state) { BM_RawEmbreePacket<16>(state); }

double ProcessCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// Wall and process-CPU seconds accumulated by one contender of BM_SimVsRaw.
struct Timing {
  double wall_s = 0.0, cpu_s = 0.0;
  template <typename Fn>
  void Add(const Fn& fn) {
    const double cpu0 = ProcessCpuSeconds();
    const auto wall0 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(fn());
    wall_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    cpu_s += ProcessCpuSeconds() - cpu0;
  }
};

// The simulator and every raw variant in turn, each iteration, on range(0)
// threads. Counters: rays/s of each (wall), the best raw, and the ratios
// simulator / best raw by wall time and by process CPU time.
void BM_SimVsRaw(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  Timing sim, sim_cold, raw1m, raw8, raw16;
  // One untimed round first, so every contender starts warm (the reused
  // Scanner's output has been faulted in, the raw loops' buffers exist).
  SimTrace(threads);
  RawTrace1M(threads);
  RawTracePackets<8>(threads);
  RawTracePackets<16>(threads);
  for (auto _ : state) {
    sim.Add([&] { return SimTrace(threads); });
    sim_cold.Add([&] { return SimTrace(threads, Model::kFull, false); });
    raw1m.Add([&] { return RawTrace1M(threads); });
    raw8.Add([&] { return RawTracePackets<8>(threads); });
    raw16.Add([&] { return RawTracePackets<16>(threads); });
  }
  const double rays = RaysPerColumnBand() * static_cast<double>(state.iterations());
  const Timing* best = &raw1m;
  for (const Timing* t : {&raw8, &raw16}) {
    if (t->wall_s < best->wall_s) best = t;
  }
  const double best_cpu_s = std::min({raw1m.cpu_s, raw8.cpu_s, raw16.cpu_s});
  state.counters["sim_rays_per_s"] = rays / sim.wall_s;
  state.counters["raw1M_rays_per_s"] = rays / raw1m.wall_s;
  state.counters["raw8_rays_per_s"] = rays / raw8.wall_s;
  state.counters["raw16_rays_per_s"] = rays / raw16.wall_s;
  state.counters["raw_best_rays_per_s"] = rays / best->wall_s;
  state.counters["ratio"] = best->wall_s / sim.wall_s;
  state.counters["sim_cpu_rays_per_s"] = rays / sim.cpu_s;
  state.counters["raw_best_cpu_rays_per_s"] = rays / best_cpu_s;
  state.counters["ratio_cpu"] = best_cpu_s / sim.cpu_s;
  // The same for a fresh SimulateScan per band (output allocated anew).
  state.counters["sim_cold_rays_per_s"] = rays / sim_cold.wall_s;
  state.counters["ratio_cold"] = best->wall_s / sim_cold.wall_s;
  state.counters["ratio_cold_cpu"] = best_cpu_s / sim_cold.cpu_s;
}

BENCHMARK(BM_SimulateScan)
    ->ArgNames({"threads", "reuse"})
    ->Args({1, 1})
    ->Args({2, 1})
    ->Args({1, 0})
    ->Args({2, 0})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_SimulateScanParts)
    ->ArgName("model")
    ->Arg(static_cast<int>(Model::kNoMixedPixels))
    ->Arg(static_cast<int>(Model::kNoNoise))
    ->Arg(static_cast<int>(Model::kBaselineIsa))
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_OutputWrite)
    ->ArgName("reuse")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_RawEmbree1M)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_RawEmbree8)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_RawEmbree16)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_SimVsRaw)->Arg(1)->Arg(2)->Iterations(3)->Unit(benchmark::kMillisecond)->UseRealTime();

// Console output as usual, and the counters of every run kept for the summary.
class SummaryReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& run : runs) {
      // With --benchmark_repetitions, keep only the medians.
      if (run.run_type == Run::RT_Aggregate && run.aggregate_name != "median") continue;
      std::string name = run.run_name.str();
      for (const auto& [key, counter] : run.counters) counters[name][key] = counter.value;
    }
  }
  std::map<std::string, std::map<std::string, double>> counters;
};

std::string CpuModel() {
  std::ifstream cpuinfo("/proc/cpuinfo");
  std::string line;
  while (std::getline(cpuinfo, line)) {
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  }
  return "unknown";
}

}  // namespace
}  // namespace thermo::sim

int main(int argc, char** argv) {
  using thermo::sim::SummaryReporter;
  benchmark::Initialize(&argc, argv);
  const std::string cpu = thermo::sim::CpuModel();
  const unsigned cores = std::thread::hardware_concurrency();
  const thermo::sim::ScanGrid grid = thermo::sim::MakeScanGrid(thermo::sim::BenchSpec());
  benchmark::AddCustomContext("cpu_model", cpu);
  benchmark::AddCustomContext("embree", std::to_string(RTC_VERSION_MAJOR) + "." +
                                            std::to_string(RTC_VERSION_MINOR) + "." +
                                            std::to_string(RTC_VERSION_PATCH));
  benchmark::AddCustomContext(
      "scene", std::to_string(thermo::sim::BenchWorld().triangles().size()) + " triangles, " +
                   std::to_string(thermo::sim::kColumns) + " columns x " +
                   std::to_string(grid.rows) + " rows at 0.04 deg");
  std::printf("machine: %s, %u hardware threads; Embree %d.%d.%d\n", cpu.c_str(), cores,
              RTC_VERSION_MAJOR, RTC_VERSION_MINOR, RTC_VERSION_PATCH);
  std::printf("scene: %zu triangles; rays: %u columns x %u rows at %.2f deg\n",
              thermo::sim::BenchWorld().triangles().size(), thermo::sim::kColumns, grid.rows,
              thermo::sim::kStepDeg);
  SummaryReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  // The interleaved ratios, and a full 0.04° panorama extrapolated from them.
  const double full_rays = static_cast<double>(grid.rows) * grid.cols;
  std::map<int, std::map<std::string, double>> by_threads;
  for (int threads : {1, 2}) {
    const std::string name = "BM_SimVsRaw/" + std::to_string(threads) + "/iterations:3/real_time";
    const auto it = reporter.counters.find(name);
    if (it == reporter.counters.end()) continue;
    auto c = it->second;
    by_threads[threads] = c;
    const double sim = c["sim_rays_per_s"];
    std::printf(
        "%d thread(s): simulator %.3g rays/s, best raw Embree %.3g rays/s, ratio %.3f "
        "(by CPU time %.3f); full 0.04 deg scan (%.1f M rays) in %.1f s\n",
        threads, sim, c["raw_best_rays_per_s"], c["ratio"], c["ratio_cpu"], full_rays * 1e-6,
        sim > 0.0 ? full_rays / sim : 0.0);
  }
  if (by_threads.count(1) && by_threads.count(2)) {
    auto& one = by_threads[1];
    auto& two = by_threads[2];
    // Speed-up by wall time, and CPU efficiency (rays per CPU-second at two
    // threads over one: 1.0 means the second core adds its full share).
    std::printf(
        "1 -> 2 threads: simulator speed-up %.2f (CPU efficiency %.2f), raw Embree speed-up %.2f "
        "(CPU efficiency %.2f)\n",
        two["sim_rays_per_s"] / one["sim_rays_per_s"],
        two["sim_cpu_rays_per_s"] / one["sim_cpu_rays_per_s"],
        two["raw_best_rays_per_s"] / one["raw_best_rays_per_s"],
        two["raw_best_cpu_rays_per_s"] / one["raw_best_cpu_rays_per_s"]);
  }
  return 0;
}
