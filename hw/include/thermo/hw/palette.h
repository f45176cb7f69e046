// False-colour palettes for people: the ironbow-like palette of thermal
// previews and of the r g b columns in mapped 3DTK files.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

namespace thermo::hw {

// Ironbow-like colour (R, G, B) of s in [0, 1] (clamped; NaN gives black):
// black → indigo → purple → red → orange → yellow → near white. Monotone in
// luminance, so brighter always means warmer.
std::array<std::uint8_t, 3> Ironbow(double s);

// Display range of a set of temperatures: the 1st and 99th percentiles of the
// finite values (min < max guaranteed; [0, 1] when nothing is finite).
std::array<double, 2> DisplayRange(const std::vector<float>& celsius);

}  // namespace thermo::hw
