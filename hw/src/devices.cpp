// The device helpers shared by the back-ends (devices.h).
#include "thermo/hw/devices.h"

#include <cmath>

namespace thermo::hw {

bool ExactHead::TurnTo(double angle_rad, std::string* error) {
  if (!std::isfinite(angle_rad)) {
    *error = "head angle is not finite";
    return false;
  }
  angle_ = angle_rad;
  return true;
}

}  // namespace thermo::hw
