// The simulated devices over sim::World: a Riegl-like scanner (sim::SimulateScan),
// an Optris-like camera on the turning head (sim::RenderThermal) and odometry
// with the scenario's pose noise (sim_backend.h).
#include <cmath>
#include <random>
#include <stdexcept>

#include "thermo/hw/sim/sim_backend.h"
#include "thermo/sim/scanner.h"
#include "thermo/sim/thermal_camera.h"

namespace thermo::hw::simbackend {

namespace {

constexpr double kPi = 3.14159265358979323846;
enum Purpose : std::uint64_t { kScan = 1, kImage = 2, kOdometry = 3 };

std::uint64_t SplitMix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// Station i's time line: scan at 600·i s, images after it (seconds).
constexpr double kStationPeriodS = 600.0;
constexpr double kImagePeriodS = 2.0;

}  // namespace

std::uint64_t DeriveSeed(std::uint64_t seed, std::uint64_t purpose, std::uint64_t index) {
  return SplitMix64(SplitMix64(SplitMix64(seed) ^ purpose) ^ index);
}

Eigen::Isometry3d NoisyOdometry(const Eigen::Isometry3d& T_data_station_true, int station,
                                double translation_m, double rotation_deg, std::uint64_t seed) {
  if (station == 0) return Eigen::Isometry3d::Identity();
  std::mt19937_64 rng(DeriveSeed(seed, kOdometry, static_cast<std::uint64_t>(station)));
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::Vector3d dt, dr;
  for (int a = 0; a < 3; ++a) dt[a] = translation_m * normal(rng);
  for (int a = 0; a < 3; ++a) dr[a] = rotation_deg * kPi / 180.0 * normal(rng);
  Eigen::Isometry3d noise = Eigen::Isometry3d::Identity();
  if (dr.norm() > 0)
    noise.linear() = Eigen::AngleAxisd(dr.norm(), dr.normalized()).toRotationMatrix();
  noise.translation() = dt;
  return T_data_station_true * noise;
}

namespace {

class SimScanner final : public LaserScanner {
 public:
  SimScanner(const sim::World* world, const Eigen::Isometry3d& T_world_scanner, int station,
             std::uint64_t seed, int threads)
      : world_(world),
        T_world_scanner_(T_world_scanner),
        spec_(world->spec().scanner),
        station_(station),
        seed_(seed),
        threads_(threads) {}
  bool Configure(const ScannerSettings& settings, std::string* error) override {
    sim::ScannerSpec spec = spec_;
    spec.step_deg = settings.step_deg;
    spec.elevation_min_deg = settings.elevation_min_deg;
    spec.elevation_max_deg = settings.elevation_max_deg;
    try {
      sim::MakeScanGrid(spec);
    } catch (const std::exception& e) {
      *error = std::string("scanner settings: ") + e.what();
      return false;
    }
    spec_ = spec;
    return true;
  }
  bool Scan(ScanFrame* frame, std::string* error) override {
    sim::Scan scan;
    try {
      sim::ScanOptions options;
      options.threads = threads_;
      scan = sim::SimulateScan(*world_, T_world_scanner_, spec_,
                               DeriveSeed(seed_, kScan, static_cast<std::uint64_t>(station_)),
                               options);
    } catch (const std::exception& e) {
      *error = std::string("simulated scan failed: ") + e.what();
      return false;
    }
    *frame = ScanFrame();
    const std::size_t n = scan.points.size();
    frame->points_scanner.resize(n);
    frame->reflectance.resize(n);
    frame->row.resize(n);
    frame->col.resize(n);
    surfaces_.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const sim::ScanPoint& p = scan.points[i];
      frame->points_scanner[i] = p.p_scanner;
      frame->reflectance[i] = p.reflectance;
      frame->row[i] = p.row;
      frame->col[i] = p.col;
      surfaces_[i] = p.surface;
    }
    frame->rows = scan.rows;
    frame->cols = scan.cols;
    // VZ-400: 122 000 measurements/s (datasheet).
    frame->timestamp_start_s = kStationPeriodS * station_;
    frame->timestamp_end_s =
        frame->timestamp_start_s + static_cast<double>(scan.rows) * scan.cols / 122000.0;
    last_end_s_ = frame->timestamp_end_s;
    return true;
  }
  const std::vector<std::uint32_t>& surfaces() const { return surfaces_; }
  double last_end_s() const { return last_end_s_; }

 private:
  const sim::World* world_;
  Eigen::Isometry3d T_world_scanner_;
  sim::ScannerSpec spec_;
  int station_;
  std::uint64_t seed_;
  int threads_;
  std::vector<std::uint32_t> surfaces_;
  double last_end_s_ = 0.0;
};

class SimCamera final : public ThermalCamera {
 public:
  SimCamera(const sim::World* world, const Eigen::Isometry3d& T_world_scanner,
            const sim::CameraModel& camera, const ScannerHead* head, const SimScanner* scanner,
            int station, std::uint64_t seed)
      : world_(world),
        T_world_scanner_(T_world_scanner),
        camera_(camera),
        head_(head),
        scanner_(scanner),
        station_(station),
        seed_(seed) {}
  bool Grab(ThermalImage* image, std::string* error) override {
    const Eigen::Isometry3d T_world_camera =
        T_world_scanner_ * Eigen::AngleAxisd(head_->Angle(), Eigen::Vector3d::UnitZ()) *
        camera_.T_head_camera;
    sim::ThermalFrame frame;
    try {
      frame = sim::RenderThermal(
          *world_, T_world_camera, camera_,
          DeriveSeed(seed_, kImage, (static_cast<std::uint64_t>(station_) << 16) + frames_));
    } catch (const std::exception& e) {
      *error = std::string("simulated thermal image failed: ") + e.what();
      return false;
    }
    const std::size_t pixels = static_cast<std::size_t>(frame.width) * frame.height;
    if (frame.raw.size() != pixels) {
      *error = "simulated thermal frame has " + std::to_string(frame.raw.size()) +
               " raw values for " + std::to_string(frame.width) + "x" +
               std::to_string(frame.height) + " pixels";
      return false;
    }
    image->width = frame.width;
    image->height = frame.height;
    image->raw = std::move(frame.raw);
    image->celsius.resize(pixels);
    // Decode with the one hw decoder, so replayed images are bit-identical.
    for (std::size_t i = 0; i < pixels; ++i) image->celsius[i] = DecodeOptrisRaw(image->raw[i]);
    image->head_angle_rad = head_->Angle();
    image->timestamp_s = scanner_->last_end_s() + kImagePeriodS * (frames_ + 1);
    ++frames_;
    return true;
  }

 private:
  const sim::World* world_;
  Eigen::Isometry3d T_world_scanner_;
  sim::CameraModel camera_;
  const ScannerHead* head_;
  const SimScanner* scanner_;
  int station_;
  std::uint64_t seed_;
  std::uint64_t frames_ = 0;
};

class SimPoses final : public PoseSource {
 public:
  SimPoses(const sim::World* world, std::uint64_t seed) : world_(world), seed_(seed) {}
  bool Odometry(int station, Eigen::Isometry3d* T_data_scanner, std::string* error) override {
    const int count = static_cast<int>(world_->spec().stations.size());
    if (station < 0 || station >= count) {
      *error = "the room has no station " + std::to_string(station);
      return false;
    }
    const Eigen::Isometry3d T_data_station_true =
        world_->T_world_station(0).inverse(Eigen::Isometry) * world_->T_world_station(station);
    *T_data_scanner =
        NoisyOdometry(T_data_station_true, station, world_->spec().pose_noise_translation_m,
                      world_->spec().pose_noise_rotation_deg, seed_);
    return true;
  }

 private:
  const sim::World* world_;
  std::uint64_t seed_;
};

}  // namespace

struct SimDevices::Impl {
  sim::CameraModel camera_model;
  std::unique_ptr<ExactHead> head;
  std::unique_ptr<SimScanner> scanner;
  std::unique_ptr<SimCamera> camera;
  std::unique_ptr<SimPoses> poses;
};

SimDevices::SimDevices(const sim::World& world, int station, const sim::CameraModel& camera,
                       std::uint64_t seed, int threads)
    : impl_(std::make_unique<Impl>()) {
  const Eigen::Isometry3d T_world_scanner = world.T_world_station(station);
  impl_->camera_model = camera;
  impl_->camera_model.threads = threads;
  impl_->head = std::make_unique<ExactHead>();
  impl_->scanner = std::make_unique<SimScanner>(&world, T_world_scanner, station, seed, threads);
  impl_->camera =
      std::make_unique<SimCamera>(&world, T_world_scanner, impl_->camera_model, impl_->head.get(),
                                  impl_->scanner.get(), station, seed);
  impl_->poses = std::make_unique<SimPoses>(&world, seed);
}

SimDevices::~SimDevices() = default;
LaserScanner& SimDevices::scanner() { return *impl_->scanner; }
ScannerHead& SimDevices::head() { return *impl_->head; }
ThermalCamera& SimDevices::camera() { return *impl_->camera; }
PoseSource& SimDevices::poses() { return *impl_->poses; }

std::vector<double> SimDevices::HeadAngles() const {
  std::vector<double> angles;
  for (int k = 0; k < impl_->camera_model.images_per_turn; ++k)
    angles.push_back(sim::HeadAngle(impl_->camera_model, k));
  return angles;
}

const std::vector<std::uint32_t>& SimDevices::LastScanSurfaces() const {
  return impl_->scanner->surfaces();
}

}  // namespace thermo::hw::simbackend
