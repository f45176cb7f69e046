// Names of the room description's enums, as they appear in scenario files.
#include "thermo/sim/room_spec.h"

namespace thermo::sim {

const char* ToString(WallSide side) {
  switch (side) {
    case WallSide::kSouth:
      return "south";
    case WallSide::kEast:
      return "east";
    case WallSide::kNorth:
      return "north";
    case WallSide::kWest:
      return "west";
  }
  return "?";
}

const char* ToString(WindowState state) {
  switch (state) {
    case WindowState::kClosed:
      return "closed";
    case WindowState::kOpen:
      return "open";
    case WindowState::kTilted:
      return "tilted";
    case WindowState::kDamaged:
      return "damaged";
  }
  return "?";
}

const char* ToString(LeakEdge edge) {
  switch (edge) {
    case LeakEdge::kTop:
      return "top";
    case LeakEdge::kBottom:
      return "bottom";
    case LeakEdge::kLeft:
      return "left";
    case LeakEdge::kRight:
      return "right";
  }
  return "?";
}

const char* ToString(ThermalFamily family) {
  switch (family) {
    case ThermalFamily::kFingers:
      return "fingers";
    case ThermalFamily::kFlow:
      return "flow";
  }
  return "?";
}

}  // namespace thermo::sim
