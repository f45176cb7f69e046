#include "thermo/hw/version.h"

namespace thermo::hw {
const char* SoftwareVersion() { return "thermo 0.1.0"; }
}  // namespace thermo::hw
