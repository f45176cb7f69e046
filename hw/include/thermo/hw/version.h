// The software version written into every dataset.yaml and summary.json, and
// the identity of the running build.
#pragma once

namespace thermo::hw {
const char* SoftwareVersion();

// The GNU build ID of the running executable (the linker's hash of its
// contents, in hex): the same for the same build, different when any code
// linked into it changes. "unknown" when the executable carries none.
const char* BuildId();
}  // namespace thermo::hw
