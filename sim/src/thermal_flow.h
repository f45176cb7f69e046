// Internal: the "flow" thermal-physics family (RoomSpec::thermal_family =
// ThermalFamily::kFlow; docs/physics-families.md). Each function is one
// element's law, a pure function of the room, the parameters, the seed and the
// wall-local point; sim/src/thermal_field.cpp dispatches to them.
#pragma once

#include <cstdint>

#include "thermal_common.h"
#include "thermo/sim/room_spec.h"
#include "thermo/sim/thermal_field.h"

namespace thermo::sim::internal {

// What every law of the family reads: the room, the parameters, the field's seed
// and the indoor / outdoor temperatures.
struct FlowContext {
  const RoomSpec& spec;
  const ThermalFieldParams& params;
  std::uint64_t seed;
  double t_i, t_e;
};

// Closed-glazing temperature of window `w` at wall coordinates (u, z) (points
// outside the glass are taken at the nearest glass point): the pane-centre U-value
// formula, the spacer's edge zone and the cavity-convection vertical gradient.
double FlowGlass(const FlowContext& m, const WindowSpec& w, double u, double z);

// Infiltration weight C toward T_e of damaged window `index` at wall coordinates c.
double FlowLeak(const FlowContext& m, int index, const WindowSpec& w, const WallCoords& c);

// Coupling C and air temperature of the cold plume of an open or tilted window
// at (u, z) on its wall (C = 0 for other states).
AirStream FlowPlume(const FlowContext& m, const WindowSpec& w, double u, double z);

// Weight toward T_e of the cold pool that window w's plume leaves on the floor
// at wall coordinates c of w's wall (depth < 0: in the room).
double FlowFloorPool(const FlowContext& m, const WindowSpec& w, const WallCoords& c);

}  // namespace thermo::sim::internal
