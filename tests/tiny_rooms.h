// Tiny scenario texts that tests in several folders share (simulated in
// seconds).
#pragma once

namespace thermo::tiny_rooms {

// One station, a scanner so coarse (5°, elevations ±5°) that the cloud has
// far fewer points than the pipeline's minimum: simulated in seconds, and its
// pipeline fails at stage "input".
inline const char* const kStarvedRoom = R"(schema: thermo-scenario/1
name: starved
seed: 3
room: {size: [5.0, 4.0, 2.7]}
climate: {indoor_c: 21.0, outdoor_c: 2.0}
windows:
  - {id: w1, wall: south, offset: 1.5, sill: 0.9, size: [1.4, 1.2], state: closed}
stations:
  - {position: [2.5, 2.0, 1.2], yaw_deg: 0}
scanner: {step_deg: 5.0, elevation_min_deg: -5.0, elevation_max_deg: 5.0}
)";

// scenarios/rooms/closed_single.yaml at a coarse scanner step: one closed
// window, detected and labelled in seconds.
inline const char* const kClosedSingleCoarseRoom = R"(schema: thermo-scenario/1
name: model_room
seed: 2
room: {size: [5.0, 4.0, 2.8]}
climate: {indoor_c: 21.0, outdoor_c: 2.0}
windows:
  - {id: w1, wall: north, offset: 1.8, sill: 0.9, size: [1.4, 1.3], state: closed, glazing_u: 1.1}
stations:
  - {position: [2.5, 1.8, 1.2], yaw_deg: 0}
scanner: {step_deg: 0.3}
)";

}  // namespace thermo::tiny_rooms
