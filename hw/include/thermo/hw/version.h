// The software version written into every dataset.yaml and summary.json.
#pragma once

namespace thermo::hw {
const char* SoftwareVersion();
}  // namespace thermo::hw
