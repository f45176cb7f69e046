// The true temperature field over every surface of a room (DESIGN.md §7):
// walls, floor and ceiling at their interior surface temperature from U-values
// with thermal bridges, window glass from the glazing U-value, cold air below
// open windows, leak streaks on damaged windows, heaters and devices. A pure
// function of (surface, position in the room frame) and the seed.
// Thread safety: const methods may be called concurrently.
#pragma once

#include <cstdint>
#include <memory>

#include <Eigen/Core>

#include "thermo/sim/room_spec.h"
#include "thermo/sim/world.h"

namespace thermo::sim {

// Every named, documented, overridable parameter of the field models.
struct ThermalFieldParams {
  double r_si = 0.13;  // m²K/W, interior surface resistance (EN ISO 6946)
};

class ThermalField {
 public:
  ThermalField(const RoomSpec& spec, const ThermalFieldParams& params, std::uint64_t seed);
  ~ThermalField();
  ThermalField(ThermalField&&) noexcept;
  ThermalField& operator=(ThermalField&&) noexcept;

  // Temperature (°C) of `surface` at p_room (a point on it, room frame R).
  double SurfaceTemperature(const Surface& surface, const Eigen::Vector3d& p_room) const;
  // Apparent temperature of the sky seen through windows (°C).
  double SkyTemperature() const;
  const ThermalFieldParams& params() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace thermo::sim
