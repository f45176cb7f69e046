// Shared fixture of the scenarios tests (scoring_test, training_test): the
// ground truth of a 6 × 4 × 3 m room turned by 23° with one closed (a, south),
// one tilted (b, north) and one damaged (c, east, top-edge leak) window, so
// hand-made pipeline results can be scored or matched against known answers.
#pragma once

#include <Eigen/Core>
#include <string>

#include "thermo/scenarios/ground_truth.h"

namespace thermo::scenarios::fixtures {

// The truth of that room, named `name`.
inline GroundTruth ThreeWindowTruth(const std::string& name) {
  sim::RoomSpec spec;
  spec.name = name;
  spec.size = Eigen::Vector3d(6.0, 4.0, 3.0);
  spec.yaw_deg = 23.0;
  spec.stations.push_back({Eigen::Vector3d(2.5, 2.0, 1.2), 0.0});
  sim::WindowSpec w;
  w.id = "a";
  w.wall = sim::WallSide::kSouth;
  w.offset = 1.0;
  w.width = 1.5;
  w.height = 1.2;
  w.state = sim::WindowState::kClosed;
  spec.windows.push_back(w);
  w.id = "b";
  w.wall = sim::WallSide::kNorth;
  w.state = sim::WindowState::kTilted;
  w.opening = 0.4;
  spec.windows.push_back(w);
  w.id = "c";
  w.wall = sim::WallSide::kEast;
  w.state = sim::WindowState::kDamaged;
  w.leak_severity = 0.5;
  w.leak_edges = {sim::LeakEdge::kTop};
  spec.windows.push_back(w);
  return ComputeGroundTruth(spec);
}

}  // namespace thermo::scenarios::fixtures
