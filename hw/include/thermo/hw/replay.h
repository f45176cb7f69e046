// The replay back-end: devices that deliver a recorded dataset (read with
// ReadDataset) one station at a time, so a recording goes through the same
// acquisition code as the live or simulated devices.
#pragma once

#include <memory>
#include <string>

#include "thermo/hw/dataset.h"
#include "thermo/hw/devices.h"

namespace thermo::hw {

// Devices over one station of a dataset that outlives them. The camera returns
// the recorded image whose head angle equals the head's current angle (within
// 1e-9 rad) and fails when none does.
class ReplayDevices {
 public:
  ReplayDevices(const Dataset& dataset, int station);
  LaserScanner& scanner() { return *scanner_; }
  ScannerHead& head() { return *head_; }
  ThermalCamera& camera() { return *camera_; }
  PoseSource& poses() { return *poses_; }
  // The head angles of the recorded images, in recorded order.
  std::vector<double> HeadAngles() const;

 private:
  const Dataset* dataset_;
  int station_;
  std::unique_ptr<LaserScanner> scanner_;
  std::unique_ptr<ScannerHead> head_;
  std::unique_ptr<ThermalCamera> camera_;
  std::unique_ptr<PoseSource> poses_;
};

// Re-acquires every station of a recorded dataset through the replay devices;
// the result equals the input bit for bit (what the replay tests check).
bool ReplayDataset(const Dataset& recorded, Dataset* replayed, std::string* error);

}  // namespace thermo::hw
