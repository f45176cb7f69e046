// Throughput of the simulated Optris camera on a cluttered room: RenderThermal
// with the default 3×3 supersampling (and with 1 ray per pixel), against the
// bare ray cast of the same rays through World::IntersectMany in the same run
// (so the shading/radiometry overhead survives a noisy machine as a ratio), and
// the OSMesa rasterizer (OsmesaRenderer::Render, shading included). Reports
// frames per second and writes them as JSON to results/bench/thermal.json when
// run from the repository root, or to --thermal_json=PATH.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "thermo/sim/osmesa_renderer.h"
#include "thermo/sim/room_spec.h"
#include "thermo/sim/thermal_camera.h"
#include "thermo/sim/world.h"

namespace thermo::sim {
namespace {

RoomSpec ClutteredRoom() {
  RoomSpec room;
  room.name = "bench_thermal";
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
    w.leak_severity = 0.6;
    w.leak_edges = {LeakEdge::kTop, LeakEdge::kLeft};
    return w;
  };
  room.windows = {window("s1", WallSide::kSouth, 0.8, WindowState::kDamaged),
                  window("s2", WallSide::kSouth, 3.4, WindowState::kOpen),
                  window("e1", WallSide::kEast, 1.5, WindowState::kTilted),
                  window("n1", WallSide::kNorth, 2.2, WindowState::kClosed)};
  ObjectSpec box;
  box.center = {1.2, 1.0, 0.5};
  box.size = {0.5, 0.5, 1.0};
  box.yaw_deg = -30.0;
  room.objects.push_back(box);
  ObjectSpec heater;
  heater.kind = ObjectKind::kHeater;
  heater.wall = WallSide::kSouth;
  heater.offset = 3.4;
  heater.width = 1.2;
  heater.temp_c = 55.0;
  room.objects.push_back(heater);
  room.stations.push_back({Eigen::Vector3d(2.5, 2.0, 1.1), 0.0});
  return room;
}

const World& BenchWorld() {
  static const World world(ClutteredRoom());
  return world;
}

// The camera looking at the south wall (head turned by −90°) from the station.
Eigen::Isometry3d BenchPose(const CameraModel& camera) {
  Eigen::Isometry3d T_station_head = Eigen::Isometry3d::Identity();
  T_station_head.linear() =
      Eigen::AngleAxisd(-0.5 * 3.14159265358979323846, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return BenchWorld().T_world_station(0) * T_station_head * camera.T_head_camera;
}

CameraModel BenchCamera(int supersample, int threads) {
  CameraModel camera = MakeCameraModel(CameraSpec(), 7);
  camera.supersample = supersample;
  camera.threads = threads;
  return camera;
}

void BM_RenderThermal(benchmark::State& state) {
  const CameraModel camera =
      BenchCamera(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  const Eigen::Isometry3d T_world_camera = BenchPose(camera);
  std::uint64_t seed = 0;
  for (auto _ : state)
    benchmark::DoNotOptimize(RenderThermal(BenchWorld(), T_world_camera, camera, seed++));
  state.counters["frames_per_second"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["rays_per_frame"] =
      camera.width * camera.height * camera.supersample * camera.supersample;
}
BENCHMARK(BM_RenderThermal)
    ->ArgNames({"supersample", "threads"})
    ->Args({3, 1})
    ->Args({3, 2})
    ->Args({1, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The bare cast of the same supersampled rays (one thread), without shading.
void BM_CastOnly(benchmark::State& state) {
  const CameraModel camera = BenchCamera(static_cast<int>(state.range(0)), 1);
  const Eigen::Isometry3d T_world_camera = BenchPose(camera);
  const int n = camera.supersample;
  std::vector<Eigen::Vector3f> dirs;
  for (int v = 0; v < camera.height; ++v) {
    for (int u = 0; u < camera.width; ++u) {
      for (int k = 0; k < n * n; ++k) {
        const double su = u + (k % n + 0.5) / n - 0.5, sv = v + (k / n + 0.5) / n - 0.5;
        dirs.push_back(
            (T_world_camera.linear() * PixelRay(camera, su, sv)).normalized().cast<float>());
      }
    }
  }
  const std::vector<Eigen::Vector3f> origins(dirs.size(),
                                             T_world_camera.translation().cast<float>());
  std::vector<RayHit> hits;
  for (auto _ : state) {
    BenchWorld().IntersectMany(origins, dirs, 1e-3f, 1e4f, &hits);
    benchmark::DoNotOptimize(hits.data());
  }
  state.counters["frames_per_second"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_CastOnly)
    ->ArgNames({"supersample"})
    ->Arg(3)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_Osmesa(benchmark::State& state) {
  CameraModel camera = BenchCamera(1, 1);
  camera.distortion = {};
  const Eigen::Isometry3d T_world_camera = BenchPose(camera);
  OsmesaRenderer renderer(camera.width, camera.height);
  for (auto _ : state)
    benchmark::DoNotOptimize(renderer.Render(BenchWorld(), T_world_camera, camera));
  state.counters["frames_per_second"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Osmesa)->Unit(benchmark::kMillisecond)->UseRealTime();

// Console output plus the frames-per-second counter of every run, for the JSON file.
class CollectingReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& run : runs) {
      const auto it = run.counters.find("frames_per_second");
      if (it != run.counters.end() && run.run_type == Run::RT_Iteration) {
        fps[run.benchmark_name()] = it->second;
        // CPU time per frame (GetAdjustedCPUTime is per iteration, in the run's unit: ms).
        cpu_ms[run.benchmark_name()] = run.GetAdjustedCPUTime();
      }
    }
    ConsoleReporter::ReportRuns(runs);
  }
  std::map<std::string, double> fps, cpu_ms;
};

}  // namespace
}  // namespace thermo::sim

int main(int argc, char** argv) {
  // Default: results/bench/thermal.json when run from the repository root (as
  // tools/regenerate_results.sh does); --thermal_json=PATH elsewhere, "" for none.
  std::string json_path;
  std::error_code error;
  if (std::filesystem::is_directory("results/bench", error)) {
    json_path = "results/bench/thermal.json";
  }
  std::vector<char*> args;
  for (int i = 0; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.rfind("--thermal_json=", 0) == 0) {
      json_path = arg.substr(15);
    } else {
      args.push_back(argv[i]);
    }
  }
  int n = static_cast<int>(args.size());
  benchmark::Initialize(&n, args.data());
  if (benchmark::ReportUnrecognizedArguments(n, args.data())) return 1;
  std::cout << "machine: " << std::thread::hardware_concurrency() << " hardware threads\n";
  thermo::sim::CollectingReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  if (!json_path.empty()) {
    std::ofstream out(json_path);
    if (!out) {
      std::cerr << "thermal_bench: cannot write " << json_path << "\n";
      return 1;
    }
    auto get = [&](const std::string& name) {
      const auto it = reporter.fps.find(name);
      return it == reporter.fps.end() ? 0.0 : it->second;
    };
    const double ss3 = get("BM_RenderThermal/supersample:3/threads:1/real_time");
    const double cast3 = get("BM_CastOnly/supersample:3/real_time");
    out << "{\n  \"machine\": {\"hardware_threads\": " << std::thread::hardware_concurrency()
        << "},\n"
        << "  \"camera\": \"" << thermo::sim::CameraSpec().model << " 160x120, lens "
        << thermo::sim::CameraSpec().lens << "\",\n  \"frames_per_second\": {\n";
    bool first = true;
    for (const auto& [name, value] : reporter.fps) {
      out << (first ? "" : ",\n") << "    \"" << name << "\": " << value;
      first = false;
    }
    out << "\n  },\n  \"cpu_ms_per_frame\": {\n";
    first = true;
    for (const auto& [name, value] : reporter.cpu_ms) {
      out << (first ? "" : ",\n") << "    \"" << name << "\": " << value;
      first = false;
    }
    out << "\n  },\n  \"load_note\": \"frames_per_second is wall-clock on a shared machine; "
           "cpu_ms_per_frame is the calling thread's CPU time (render worker threads and "
           "llvmpipe's own threads not counted)\",\n  \"thermal_fps_supersample3_1thread\": "
        << ss3 << ",\n  \"thermal_fps_supersample3_2threads\": "
        << get("BM_RenderThermal/supersample:3/threads:2/real_time")
        << ",\n  \"osmesa_fps\": " << get("BM_Osmesa/real_time")
        << ",\n  \"render_over_cast_time_ratio_supersample3\": " << (ss3 > 0 ? cast3 / ss3 : 0.0)
        << "\n}\n";
  }
  return 0;
}
