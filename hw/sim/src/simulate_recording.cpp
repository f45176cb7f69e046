// SimulateRecording: every station of a simulated room acquired through the
// simulated devices and the shared acquisition code, with the per-point truth
// the simulator knows (sim_backend.h).
#include <stdexcept>

#include "thermo/hw/acquisition.h"
#include "thermo/hw/sim/sim_backend.h"
#include "thermo/sim/thermal_camera.h"

namespace thermo::hw::simbackend {

SimulatedRecording SimulateRecording(const sim::World& world, std::uint64_t seed, int threads) {
  const sim::RoomSpec& spec = world.spec();
  if (spec.stations.empty())
    throw std::invalid_argument("SimulateRecording: the room has no stations");
  SimulatedRecording recording;
  recording.spec = spec;
  recording.camera_true = sim::MakeCameraModel(spec.camera, seed);
  recording.T_data_world = world.T_world_station(0).inverse(Eigen::Isometry);
  Dataset& dataset = recording.dataset;
  dataset.name = spec.name;
  dataset.seed = seed;
  dataset.scanner_model = spec.scanner.model;
  dataset.camera_model = spec.camera.model;
  // Calibration session with the light-bulb board, then hw::CalibrateCamera
  // from the datasheet guess. On failure the datasheet guess itself
  // is used (never the simulator's truth) and calibration_result says why.
  dataset.board_views = SimulateBoardSession(recording.camera_true, spec.scanner,
                                             BoardSessionOptions(), DeriveSeed(seed, 5))
                            .views;
  CalibrationOptions calibration_options;
  calibration_options.initial = DatasheetCalibration(spec.camera);
  recording.calibration_result = CalibrateCamera(dataset.board_views, calibration_options);
  dataset.calibration = recording.calibration_result.ok ? recording.calibration_result.calibration
                                                        : calibration_options.initial;
  const std::vector<sim::Surface>& surfaces = world.surfaces();
  for (int s = 0; s < static_cast<int>(spec.stations.size()); ++s) {
    SimDevices devices(world, s, recording.camera_true, seed, threads);
    AcquisitionOptions options;
    options.scanner.step_deg = spec.scanner.step_deg;
    options.scanner.elevation_min_deg = spec.scanner.elevation_min_deg;
    options.scanner.elevation_max_deg = spec.scanner.elevation_max_deg;
    options.head_angles_rad = devices.HeadAngles();
    AcquisitionResult acquired = AcquireStation(s, options, &devices.scanner(), &devices.head(),
                                                &devices.camera(), &devices.poses());
    if (!acquired.ok) throw std::runtime_error("SimulateRecording: " + acquired.failure);
    const Eigen::Isometry3d T_world_scanner = world.T_world_station(s);
    recording.T_data_station_true.push_back(recording.T_data_world * T_world_scanner);
    const ScanFrame& scan = acquired.station.scan;
    const std::vector<std::uint32_t>& hit_surfaces = devices.LastScanSurfaces();
    std::vector<PointTruth> truth(scan.points_scanner.size());
    for (std::size_t i = 0; i < truth.size(); ++i) {
      const std::uint32_t surface = hit_surfaces[i];
      if (surface >= surfaces.size())
        throw std::runtime_error("SimulateRecording: scan point with surface index " +
                                 std::to_string(surface) + " beyond the world's " +
                                 std::to_string(surfaces.size()) + " surfaces");
      truth[i].label = static_cast<std::uint8_t>(surfaces[surface].label);
      truth[i].window = static_cast<std::int16_t>(surfaces[surface].window);
      truth[i].surface = surface;
      const Eigen::Vector3d p_world = T_world_scanner * scan.points_scanner[i].cast<double>();
      truth[i].temperature_c = static_cast<float>(world.TemperatureAt(surface, p_world));
    }
    recording.truth.push_back(std::move(truth));
    InjectSensorFaults(spec.faults, s, seed, &acquired.station);
    dataset.stations.push_back(std::move(acquired.station));
  }
  return recording;
}

}  // namespace thermo::hw::simbackend
