// Benchmarks of the hardware layer: the hand-written projection against
// cv::projectPoints on the same points (a ratio that survives a noisy machine),
// MapThermal throughput on the analytic box room, and dataset I/O throughput.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>
#include <opencv2/calib3d.hpp>
#include <random>
#include <thread>

#include "thermo/hw/acquisition.h"
#include "thermo/hw/camera_projection.h"
#include "thermo/hw/mapping.h"
#include "thermo/hw/synthetic_devices.h"

namespace {

using namespace thermo::hw;

Dataset MakeDataset(double step_deg) {
  Dataset dataset;
  dataset.name = "bench";
  dataset.calibration = synthetic::TestCalibration();
  synthetic::SyntheticStation station;
  station.room.obstacle_min = Eigen::Vector3d(1.2, -0.6, -1.1);
  station.room.obstacle_max = Eigen::Vector3d(1.8, 0.4, 0.2);
  station.calibration = dataset.calibration;
  station.scan_step_deg = step_deg;
  synthetic::SyntheticDevices devices(station);
  AcquisitionOptions options;
  options.scanner.step_deg = step_deg;
  options.head_angles_rad = EvenHeadAngles(9);
  dataset.stations.push_back(AcquireStation(0, options, &devices.scanner(), &devices.head(),
                                            &devices.camera(), &devices.poses())
                                 .station);
  return dataset;
}

std::vector<cv::Point3d> RandomPoints(int n) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<cv::Point3d> points;
  for (int i = 0; i < n; ++i) points.emplace_back(0.4 * u(rng), 0.3 * u(rng), 2.0 + u(rng));
  return points;
}

void BM_ProjectPoint(benchmark::State& state) {
  const CameraCalibration calib = synthetic::TestCalibration();
  const auto points = RandomPoints(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    double sum = 0;
    for (const auto& p : points) {
      Eigen::Vector2d uv;
      ProjectPoint(calib, Eigen::Vector3d(p.x, p.y, p.z), &uv);
      sum += uv.x();
    }
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_ProjectPoint)->Arg(1 << 16);

void BM_CvProjectPoints(benchmark::State& state) {
  const CameraCalibration calib = synthetic::TestCalibration();
  const auto points = RandomPoints(static_cast<int>(state.range(0)));
  cv::Mat K(3, 3, CV_64F), dist(1, 5, CV_64F);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) K.at<double>(r, c) = calib.K(r, c);
  for (int i = 0; i < 5; ++i) dist.at<double>(0, i) = calib.distortion[i];
  std::vector<cv::Point2d> image;
  for (auto _ : state) {
    cv::projectPoints(points, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, dist, image);
    benchmark::DoNotOptimize(image.data());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_CvProjectPoints)->Arg(1 << 16);

void BM_MapThermal(benchmark::State& state) {
  static const Dataset dataset = MakeDataset(0.2);  // 900k rays, like a default VZ-400 scan
  MappingOptions options;
  options.threads = static_cast<int>(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(MapThermal(dataset, options).seen.data());
  state.SetItemsProcessed(state.iterations() *
                          static_cast<long>(dataset.stations[0].scan.points_scanner.size()));
}
BENCHMARK(BM_MapThermal)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);

void BM_WriteReadDataset(benchmark::State& state) {
  static const Dataset dataset = MakeDataset(0.5);
  const auto dir =
      std::filesystem::temp_directory_path() / ("thermo_hw_bench_" + std::to_string(::getpid()));
  for (auto _ : state) {
    std::string error;
    std::filesystem::remove_all(dir);
    WriteDataset(dataset, dir, false, &error);
    Dataset back;
    ReadDataset(dir, &back, &error);
    benchmark::DoNotOptimize(back.stations.size());
  }
  std::filesystem::remove_all(dir);
  state.SetItemsProcessed(state.iterations() *
                          static_cast<long>(dataset.stations[0].scan.points_scanner.size()));
}
BENCHMARK(BM_WriteReadDataset)->UseRealTime()->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  benchmark::AddCustomContext("hardware_concurrency",
                              std::to_string(std::thread::hardware_concurrency()));
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
