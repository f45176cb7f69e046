// One room simulated in memory: the world, the recording (scans, thermal
// images, odometry), registration of several stations, the thermal mapping and
// the ground truth; and the mapping truth that scores it. Every source this
// file and its callees depend on feeds the simulation id (sim_cache.h), so a
// change here invalidates the cached simulations.
#include "thermo/hw/registration.h"
#include "thermo/scenarios/suite_runner.h"
#include "thermo/sim/world.h"

namespace thermo::scenarios {

SimulatedRoom SimulateRoom(const sim::RoomSpec& spec, int threads) {
  SimulatedRoom room;
  const sim::World world(spec);
  room.recording = hw::simbackend::SimulateRecording(world, spec.seed, threads);
  // Several stations: register them (ICP from the odometry poses) before mapping,
  // as a real robot would; a failed registration keeps the odometry poses.
  const hw::Dataset* mapped_from = &room.recording.dataset;
  hw::Dataset registered;
  if (room.recording.dataset.stations.size() > 1) {
    hw::RegistrationOptions registration_options;
    registration_options.threads = threads;
    const hw::RegistrationResult registration =
        hw::RegisterStations(room.recording.dataset, registration_options);
    if (registration.ok) {
      registered = hw::WithRegisteredPoses(room.recording.dataset, registration);
      mapped_from = &registered;
    }
  }
  hw::MappingOptions mapping_options;
  mapping_options.threads = threads;
  room.mapping = hw::MapThermal(*mapped_from, mapping_options);
  room.truth =
      ComputeGroundTruth(spec, room.recording.T_data_world, room.recording.T_data_station_true);
  return room;
}

MappingTruth MappingTruthOf(const SimulatedRoom& room) {
  MappingTruth truth;
  truth.mapped_c = room.mapping.cloud.temperature_c;
  truth.points_data = room.mapping.cloud.points_data;  // which true windows it observes
  for (const auto& station : room.recording.truth) {
    for (const auto& point : station) {
      truth.true_c.push_back(point.temperature_c);
      truth.on_window.push_back(point.window >= 0 ? 1 : 0);
    }
  }
  // Occlusion errors need the world again (ray casts from the true cameras);
  // depth edges come from the raw scans. Both only score, never feed the pipeline.
  truth.near_depth_edge = hw::simbackend::NearDepthEdges(room.recording.dataset);
  if (!room.recording.spec.stations.empty()) {
    const sim::World world(room.recording.spec);
    truth.occluded = hw::simbackend::OcclusionErrors(world, room.recording, room.mapping, 0.03, 1);
  }
  return truth;
}

}  // namespace thermo::scenarios
