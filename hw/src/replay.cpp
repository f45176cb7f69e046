// The replay back-end: devices that deliver a recorded dataset (replay.h).
#include "thermo/hw/replay.h"

#include <cmath>

#include "thermo/hw/acquisition.h"

namespace thermo::hw {

namespace {

class ReplayScanner final : public LaserScanner {
 public:
  explicit ReplayScanner(const StationData* station) : station_(station) {}
  // A recording cannot be rescanned with other settings: they are accepted and ignored.
  bool Configure(const ScannerSettings&, std::string*) override { return true; }
  bool Scan(ScanFrame* frame, std::string*) override {
    *frame = station_->scan;
    return true;
  }

 private:
  const StationData* station_;
};

class ReplayCamera final : public ThermalCamera {
 public:
  ReplayCamera(const StationData* station, const ScannerHead* head)
      : station_(station), head_(head) {}
  bool Grab(ThermalImage* image, std::string* error) override {
    for (const ThermalImage& recorded : station_->images)
      if (std::abs(recorded.head_angle_rad - head_->Angle()) <= 1e-9) {
        *image = recorded;
        return true;
      }
    *error = "the recording has no image at head angle " + std::to_string(head_->Angle()) + " rad";
    return false;
  }

 private:
  const StationData* station_;
  const ScannerHead* head_;
};

class ReplayPoses final : public PoseSource {
 public:
  ReplayPoses(const Dataset* dataset) : dataset_(dataset) {}
  bool Odometry(int station, Eigen::Isometry3d* T_data_scanner, std::string* error) override {
    if (station < 0 || station >= static_cast<int>(dataset_->stations.size())) {
      *error = "the recording has no station " + std::to_string(station);
      return false;
    }
    *T_data_scanner = dataset_->stations[static_cast<std::size_t>(station)].T_data_scanner;
    return true;
  }

 private:
  const Dataset* dataset_;
};

}  // namespace

ReplayDevices::ReplayDevices(const Dataset& dataset, int station)
    : dataset_(&dataset), station_(station) {
  const StationData* data = &dataset.stations.at(static_cast<std::size_t>(station));
  scanner_ = std::make_unique<ReplayScanner>(data);
  auto head = std::make_unique<ExactHead>();
  camera_ = std::make_unique<ReplayCamera>(data, head.get());
  head_ = std::move(head);
  poses_ = std::make_unique<ReplayPoses>(&dataset);
}

std::vector<double> ReplayDevices::HeadAngles() const {
  std::vector<double> angles;
  for (const ThermalImage& image : dataset_->stations[static_cast<std::size_t>(station_)].images)
    angles.push_back(image.head_angle_rad);
  return angles;
}

bool ReplayDataset(const Dataset& recorded, Dataset* replayed, std::string* error) {
  Dataset result;
  result.name = recorded.name;
  result.seed = recorded.seed;
  result.scanner_model = recorded.scanner_model;
  result.camera_model = recorded.camera_model;
  result.calibration = recorded.calibration;
  for (std::size_t s = 0; s < recorded.stations.size(); ++s) {
    ReplayDevices devices(recorded, static_cast<int>(s));
    AcquisitionOptions options;
    options.head_angles_rad = devices.HeadAngles();
    AcquisitionResult acquired =
        AcquireStation(static_cast<int>(s), options, &devices.scanner(), &devices.head(),
                       &devices.camera(), &devices.poses());
    if (!acquired.ok) {
      *error = "replay: " + acquired.failure;
      return false;
    }
    result.stations.push_back(std::move(acquired.station));
  }
  *replayed = std::move(result);
  return true;
}

}  // namespace thermo::hw
