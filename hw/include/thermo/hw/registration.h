// Registration of the stations' scans from their odometry poses: point-to-
// plane ICP (Chen & Medioni; the paper's pipeline registers with 3DTK's ICP,
// ref. [3] Besl & McKay) of each station against the stations registered
// before it, with nanoflann nearest neighbours and PCA normals. Station 0
// defines frame D and stays fixed.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "thermo/hw/dataset.h"

namespace thermo::hw {

struct RegistrationOptions {
  int max_iterations = 40;
  double initial_correspondence_m = 0.25;  // pairs farther apart are ignored (first iteration)
  double final_correspondence_m = 0.05;    // … shrinking geometrically to this
  double voxel_m = 0.04;                   // source and target are thinned to one point per voxel
  int normal_neighbors = 12;               // PCA normals of the target from this many neighbours
  double min_range_m = 0.5;                // ignore returns closer than this (the robot itself)
  double convergence_m = 1e-5;             // stop when an update moves points by less than this
  int threads = 0;                         // 0 = hardware concurrency; results never depend on it
};

struct StationRegistration {
  Eigen::Isometry3d T_data_scanner = Eigen::Isometry3d::Identity();  // registered pose
  int iterations = 0;
  bool converged = false;
  std::size_t correspondences = 0;  // in the last iteration
  double rms_m = 0.0;               // point-to-plane RMS in the last iteration
};

struct RegistrationResult {
  bool ok = false;
  std::string failure;
  std::vector<StationRegistration> stations;  // one per station; [0] is the identity
};

// Registers stations 1… of the dataset starting from their T_data_scanner.
// Deterministic and independent of options.threads.
RegistrationResult RegisterStations(const Dataset& dataset, const RegistrationOptions& options);

// A copy of the dataset whose T_data_scanner are the registered poses.
// Precondition: result.ok and result came from this dataset.
Dataset WithRegisteredPoses(const Dataset& dataset, const RegistrationResult& result);

}  // namespace thermo::hw
