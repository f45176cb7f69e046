// Simulated rooms shared between suite runs (`thermo suite --sim-cache DIR`).
//
// A suite room's result depends on two things: what was simulated (the
// mapped cloud, the ground truth and the mapping truth) and the pipeline run
// on it. Runs of the same rooms with other variants, stages, seasons or label
// models differ only in the second, so they can read the first from a cache
// instead of simulating again (simulation is most of a room's time at the
// scan steps of the committed suites).
//
// An entry is the folder DIR/<room>-<16 hex of the key>/ holding
//   cloud.ply           the mapped cloud (hw::WriteMappedCloud's layout)
//   ground_truth.json   the ground truth (thermo-truth/1)
//   mapping_truth.bin   the rest of the mapping truth (layout in sim_cache.cpp)
//   key                 the full key, written last
// The key hashes the room's effective scenario, the software version and the
// simulation id (SimulationId below), so an entry is used by any build whose
// simulation code is the same as the writer's, for the same scenario; anything
// else is simulated again and the entry replaced. An entry is written into a temporary sibling
// folder (suite_shards.h TemporaryPath; a killed writer's is removed by the next writer of the
// entry on its host) and renamed into place, so concurrent runs and killed runs never leave a
// partial entry behind a valid key. Writing a room's entry removes the room's entries under other
// keys, so the cache holds one entry per room name (about 20 MB per 0.2° room); removing DIR
// reclaims the space.
#pragma once

#include <filesystem>
#include <string>

#include "thermo/core/thermal_cloud.h"
#include "thermo/scenarios/ground_truth.h"
#include "thermo/scenarios/scoring.h"
#include "thermo/sim/room_spec.h"

namespace thermo::scenarios {

// What a suite room needs of its simulation: the mapped cloud (the pipeline's
// input), the ground truth and the mapping truth (scoring and window
// statistics). mapping_truth.mapped_c and .points_data equal the cloud's.
struct CachedRoom {
  core::ThermalCloud cloud;
  std::vector<std::uint8_t> seen;  // hw::MappingResult::seen
  GroundTruth truth;
  MappingTruth mapping_truth;
};

// The build's simulation id: a SHA-256 (hex) computed at build time over every
// source a simulated room depends on (sim/, hw/, base/, the mapped-cloud type
// core/thermal_cloud.h, and scenarios' simulate_room.cpp, ground_truth.cpp,
// scenario.cpp and this cache's sim_cache.cpp), the compiler, its flags and
// the versions of Embree, OpenCV, Eigen and Ceres (scenarios/CMakeLists.txt).
// Two builds with the same id simulate every room identically; a change to
// the pipeline, scoring or reports keeps it.
const char* SimulationId();

// The key of a room's entry (hex): its effective scenario (ScenarioToYaml),
// hw::SoftwareVersion() and SimulationId().
std::string SimCacheKey(const sim::RoomSpec& spec);

// DIR/<spec.name>-<first 16 hex digits of key>.
std::filesystem::path SimCacheEntry(const std::filesystem::path& dir, const sim::RoomSpec& spec,
                                    const std::string& key);

// Reads the entry when it is complete and holds `key`. Returns false with
// *why empty when there is no entry, or with *why saying what is wrong with
// it (another key, a file that does not read, sizes that disagree).
bool ReadCachedRoom(const std::filesystem::path& entry, const std::string& key, CachedRoom* room,
                    std::string* why);

// Writes the entry atomically (see above), replacing what is there (another
// key, or an entry of this key that did not read). False with *error naming the file that could not
// be written; no temporary folder is left behind then.
bool WriteCachedRoom(const std::filesystem::path& entry, const std::string& key,
                     const CachedRoom& room, std::string* error);

}  // namespace thermo::scenarios
