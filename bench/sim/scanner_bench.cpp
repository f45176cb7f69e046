// Throughput of sim::SimulateScan on a cluttered room at the VZ-400's fine
// 0.04° step (a subrange of columns, every row), against raw Embree on the
// same scene and the same rays in the same run: rtcIntersect1M with the
// coherent flag, and rtcIntersect16 packets. Reports rays/s and, after the run,
// the ratio scanner / raw for each thread count; --scanner_json=PATH writes
// them as JSON (results/bench/scanner.json).
#include <benchmark/benchmark.h>
#include <embree3/rtcore.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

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
constexpr std::uint32_t kChunk = 64;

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

// Runs `column_fn(col)` over the benchmark's columns in chunks on `threads` threads.
template <typename ColumnFn>
void ForColumns(int threads, const ColumnFn& column_fn) {
  std::atomic<std::uint32_t> next{0};
  auto worker = [&]() {
    for (;;) {
      const std::uint32_t chunk = next.fetch_add(kChunk);
      if (chunk >= kColumns) return;
      for (std::uint32_t c = chunk; c < std::min(kColumns, chunk + kChunk); ++c) {
        column_fn(kFirstColumn + c);
      }
    }
  };
  std::vector<std::thread> pool;
  for (int i = 1; i < threads; ++i) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
}

void SetRate(benchmark::State& state, std::uint32_t rows) {
  const double rays = static_cast<double>(rows) * kColumns;
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * rays));
  state.counters["rays_per_s"] =
      benchmark::Counter(rays, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["rays"] = rays;
}

void BM_SimulateScan(benchmark::State& state) {
  const World& world = BenchWorld();
  const ScannerSpec spec = BenchSpec();
  ScanOptions options;
  options.threads = static_cast<int>(state.range(0));
  options.col_begin = kFirstColumn;
  options.col_end = kFirstColumn + kColumns;
  const Eigen::Isometry3d T_world_scanner = world.T_world_station(0);
  std::size_t points = 0;
  for (auto _ : state) {
    const Scan scan = SimulateScan(world, T_world_scanner, spec, 1, options);
    points = scan.points.size();
    benchmark::DoNotOptimize(scan.points.data());
  }
  SetRate(state, MakeScanGrid(spec).rows);
  state.counters["points_per_s"] = benchmark::Counter(
      static_cast<double>(points), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["returns_per_ray"] =
      static_cast<double>(points) / (static_cast<double>(MakeScanGrid(spec).rows) * kColumns);
}

void FillRay(const Eigen::Vector3f& origin, const Eigen::Vector3f& dir, RTCRayHit* rh) {
  rh->ray.org_x = origin.x();
  rh->ray.org_y = origin.y();
  rh->ray.org_z = origin.z();
  rh->ray.dir_x = dir.x();
  rh->ray.dir_y = dir.y();
  rh->ray.dir_z = dir.z();
  rh->ray.tnear = 0.0f;
  rh->ray.tfar = std::numeric_limits<float>::infinity();
  rh->ray.time = 0.0f;
  rh->ray.mask = 0xFFFFFFFFu;
  rh->ray.id = 0;
  rh->ray.flags = 0;
  rh->hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh->hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
}

void BM_RawEmbree1M(benchmark::State& state) {
  const World& world = BenchWorld();
  const RTCScene scene = BenchRawScene().scene;
  const ScanGrid grid = MakeScanGrid(BenchSpec());
  const Eigen::Isometry3d T = world.T_world_station(0);
  const Eigen::Matrix3f R = T.linear().cast<float>();
  const Eigen::Vector3f origin = T.translation().cast<float>();
  std::atomic<std::size_t> hits{0};
  for (auto _ : state) {
    ForColumns(static_cast<int>(state.range(0)), [&](std::uint32_t c) {
      thread_local std::vector<RTCRayHit> rays;
      rays.resize(grid.rows);
      for (std::uint32_t r = 0; r < grid.rows; ++r) {
        FillRay(origin, R * ScanDirection(grid, r, c).cast<float>(), &rays[r]);
      }
      RTCIntersectContext context;
      rtcInitIntersectContext(&context);
      context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
      rtcIntersect1M(scene, &context, rays.data(), grid.rows, sizeof(RTCRayHit));
      std::size_t n = 0;
      for (const RTCRayHit& rh : rays) n += rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
      hits += n;
    });
  }
  benchmark::DoNotOptimize(hits.load());
  SetRate(state, grid.rows);
}

void BM_RawEmbree16(benchmark::State& state) {
  const World& world = BenchWorld();
  const RTCScene scene = BenchRawScene().scene;
  const ScanGrid grid = MakeScanGrid(BenchSpec());
  const Eigen::Isometry3d T = world.T_world_station(0);
  const Eigen::Matrix3f R = T.linear().cast<float>();
  const Eigen::Vector3f origin = T.translation().cast<float>();
  std::atomic<std::size_t> hits{0};
  for (auto _ : state) {
    ForColumns(static_cast<int>(state.range(0)), [&](std::uint32_t c) {
      RTCIntersectContext context;
      rtcInitIntersectContext(&context);
      context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
      std::size_t n = 0;
      for (std::uint32_t r0 = 0; r0 < grid.rows; r0 += 16) {
        alignas(64) RTCRayHit16 packet;
        alignas(64) int valid[16];
        for (int k = 0; k < 16; ++k) {
          const std::uint32_t r = std::min(grid.rows - 1, r0 + static_cast<std::uint32_t>(k));
          valid[k] = r0 + k < grid.rows ? -1 : 0;
          const Eigen::Vector3f d = R * ScanDirection(grid, r, c).cast<float>();
          packet.ray.org_x[k] = origin.x();
          packet.ray.org_y[k] = origin.y();
          packet.ray.org_z[k] = origin.z();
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
        rtcIntersect16(valid, scene, &context, &packet);
        for (int k = 0; k < 16; ++k)
          n += valid[k] && packet.hit.geomID[k] != RTC_INVALID_GEOMETRY_ID;
      }
      hits += n;
    });
  }
  benchmark::DoNotOptimize(hits.load());
  SetRate(state, grid.rows);
}

BENCHMARK(BM_SimulateScan)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_RawEmbree1M)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_RawEmbree16)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

// Console output as usual, and the rays/s of every run kept for the ratios.
class RateReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& run : runs) {
      // With --benchmark_repetitions, keep only the medians (named "…_median").
      if (run.run_type == Run::RT_Aggregate && run.aggregate_name != "median") continue;
      const auto it = run.counters.find("rays_per_s");
      if (it != run.counters.end()) rates[run.benchmark_name()] = it->second.value;
      // Main-thread CPU time: the fair single-thread measure on a shared machine.
      const auto rays = run.counters.find("rays");
      const double cpu_s =
          run.GetAdjustedCPUTime() / benchmark::GetTimeUnitMultiplier(run.time_unit);
      if (rays != run.counters.end() && cpu_s > 0.0) {
        cpu_rates[run.benchmark_name()] = rays->second.value / cpu_s;
      }
    }
  }
  std::map<std::string, double> rates;
  std::map<std::string, double> cpu_rates;  // rays per second of main-thread CPU
};

std::string CpuModel() {
  std::ifstream cpuinfo("/proc/cpuinfo");
  std::string line;
  while (std::getline(cpuinfo, line)) {
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  }
  return "unknown";
}

// The rate of `name`: its median over repetitions when there were any.
const double* FindRate(const std::map<std::string, double>& rates, const std::string& name) {
  auto it = rates.find(name + "_median");
  if (it == rates.end()) it = rates.find(name);
  return it == rates.end() ? nullptr : &it->second;
}

}  // namespace
}  // namespace thermo::sim

int main(int argc, char** argv) {
  using thermo::sim::RateReporter;
  std::string json_path;
  std::vector<char*> args;
  for (int i = 0; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.rfind("--scanner_json=", 0) == 0) {
      json_path = arg.substr(15);
    } else {
      args.push_back(argv[i]);
    }
  }
  int filtered_argc = static_cast<int>(args.size());
  benchmark::Initialize(&filtered_argc, args.data());
  const std::string cpu = thermo::sim::CpuModel();
  const unsigned cores = std::thread::hardware_concurrency();
  std::printf("machine: %s, %u hardware threads; Embree %d.%d.%d\n", cpu.c_str(), cores,
              RTC_VERSION_MAJOR, RTC_VERSION_MINOR, RTC_VERSION_PATCH);
  std::printf("scene: %zu triangles; rays: %u columns x %u rows at %.2f deg\n",
              thermo::sim::BenchWorld().triangles().size(), thermo::sim::kColumns,
              thermo::sim::MakeScanGrid(thermo::sim::BenchSpec()).rows, thermo::sim::kStepDeg);
  RateReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();

  std::ostringstream json;
  json << "{\n  \"benchmark\": \"scanner_bench\",\n  \"machine\": {\"cpu\": \"" << cpu
       << "\", \"hardware_threads\": " << cores << "},\n  \"step_deg\": " << thermo::sim::kStepDeg
       << ",\n  \"columns\": " << thermo::sim::kColumns << ",\n  \"rays_per_s\": {";
  bool first = true;
  for (const auto& [name, rate] : reporter.rates) {
    json << (first ? "\n" : ",\n") << "    \"" << name << "\": " << rate;
    first = false;
  }
  json << "\n  },\n  \"ratios\": {";
  first = true;
  using thermo::sim::FindRate;
  for (int threads : {1, 2}) {
    const std::string suffix = "/" + std::to_string(threads) + "/real_time";
    const double* scan = FindRate(reporter.rates, "BM_SimulateScan" + suffix);
    for (const char* raw : {"BM_RawEmbree1M", "BM_RawEmbree16"}) {
      const double* base = FindRate(reporter.rates, raw + suffix);
      if (scan == nullptr || base == nullptr) continue;
      const double ratio = *scan / *base;
      std::printf("scanner / %s at %d thread(s): %.3f\n", raw, threads, ratio);
      json << (first ? "\n" : ",\n") << "    \"" << raw << "_threads" << threads << "\": " << ratio;
      first = false;
    }
  }
  {
    const double* scan = FindRate(reporter.cpu_rates, "BM_SimulateScan/1/real_time");
    for (const char* raw : {"BM_RawEmbree1M", "BM_RawEmbree16"}) {
      const double* base = FindRate(reporter.cpu_rates, std::string(raw) + "/1/real_time");
      if (scan == nullptr || base == nullptr) continue;
      const double ratio = *scan / *base;
      std::printf("scanner / %s at 1 thread, by CPU time: %.3f\n", raw, ratio);
      json << (first ? "\n" : ",\n") << "    \"" << raw << "_threads1_cpu\": " << ratio;
      first = false;
    }
  }
  for (const char* name : {"BM_SimulateScan", "BM_RawEmbree1M", "BM_RawEmbree16"}) {
    const double* one = FindRate(reporter.rates, std::string(name) + "/1/real_time");
    const double* two = FindRate(reporter.rates, std::string(name) + "/2/real_time");
    if (one == nullptr || two == nullptr) continue;
    std::printf("%s speed-up 1 -> 2 threads: %.2f\n", name, *two / *one);
    json << (first ? "\n" : ",\n") << "    \"" << name << "_speedup_2_over_1\": " << *two / *one;
    first = false;
  }
  json << "\n  }\n}\n";
  if (!json_path.empty()) {
    std::ofstream out(json_path);
    if (!out) {
      std::fprintf(stderr, "scanner_bench: cannot write %s\n", json_path.c_str());
      return 1;
    }
    out << json.str();
  }
  return 0;
}
