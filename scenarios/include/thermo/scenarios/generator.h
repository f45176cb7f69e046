// The seeded random room generator of suite files (`generate:` in
// thermo-suite/1): documented ranges in, valid sim::RoomSpec out. Every draw
// comes from std::mt19937_64 seeded from (suite seed, room index, attempt)
// through a portable uniform mapping, so the same suite gives byte-identical
// scenario files on every platform and run. Keys and defaults: scenarios/README.md.
#pragma once

#include <array>
#include <cstdint>
#include <random>
#include <string>

#include "thermo/sim/room_spec.h"

namespace thermo::scenarios {

struct RangeD {
  double lo = 0.0, hi = 0.0;
};
struct RangeI {
  int lo = 0, hi = 0;
};

// The `ranges:` mapping of a suite's generator; every key optional.
struct GeneratorRanges {
  RangeD size_x{3.5, 9.0}, size_y{3.0, 7.0}, size_z{2.5, 3.4};  // m, interior
  RangeD yaw_deg{0.0, 360.0};
  RangeI windows_per_wall{0, 2};
  RangeI windows_total{1, 5};
  // Relative weights of the window states (state_mix: {closed, open, tilted, damaged}).
  double weight_closed = 0.4, weight_open = 0.2, weight_tilted = 0.15, weight_damaged = 0.25;
  RangeD window_width{0.6, 1.8}, window_height{0.8, 1.6}, sill{0.4, 1.1};  // m
  RangeD glazing_u{0.8, 3.0};                                              // W/(m²K)
  RangeD opening{0.3, 1.0};                                                // 0..1
  RangeD leak_severity{0.3, 1.0};                                          // 0..1
  RangeI leak_edges{1, 3};                  // edges per damaged window
  RangeI clutter{0, 6};                     // boxes
  RangeD clutter_size{0.3, 1.5};            // m, footprint sides
  RangeD clutter_height{0.4, 2.0};          // m
  RangeD clutter_temp_offset_k{-1.0, 3.0};  // box temp − indoor
  RangeI heaters{0, 2};
  RangeD heater_temp_c{40.0, 65.0};
  RangeD indoor_c{18.0, 24.0};
  RangeD delta_t_k{8.0, 25.0};    // |indoor − outdoor|
  double cooling_fraction = 0.0;  // probability that outdoor = indoor + ΔT
  RangeI stations{1, 2};
  RangeD pose_noise_translation_m{0.0, 0.05}, pose_noise_rotation_deg{0.0, 2.0};
  RangeD scanner_step_deg{0.2, 0.3};
  // Relative weights of the thermal-physics families per room (model_family_mix:
  // {fingers, flow}); drawn from a stream of its own, so the mix never changes the
  // rest of a room.
  double weight_fingers = 1.0, weight_flow = 0.0;
  int max_attempts = 50;  // whole-room redraws before giving up
  // Survey planning: every wall must be in view from some station over at
  // least this fraction of its length (WallViewFractions); 0 turns it off.
  double min_wall_view_fraction = 0.1;

  // Geometry and sensor ranges. Their draws come from a stream of their own
  // (MixSeed(attempt seed, kGeometryStream)), so the defaults leave every room
  // of the ranges above byte-identical.
  RangeD wall_thickness{0.3, 0.3};        // m, room.wall_thickness
  RangeD facade_distance{12.0, 12.0};     // m, outside.facade_distance; [0, 0] = no facade
  double station_wall_clearance_m = 0.8;  // stations at least this far from every wall
  double window_gap_m = 0.15;             // clear gap between windows on one wall, m
  double french_door_fraction = 0.0;      // probability a window is a French door (sill 0)
  RangeD french_door_height{2.0, 2.4};    // m, capped at the room height − 0.1
  RangeD camera_netd_k{0.08, 0.08};       // K, camera.netd_k
  // Distance from the first station to the nearest wall that carries a
  // window, m; [0, 0] = not set (the station stands where it was drawn). When
  // set, the wall of a window drawn from the geometry stream gets the station
  // at the drawn distance, and a room whose other window walls are nearer is
  // redrawn.
  RangeD station_window_wall_distance_m{0.0, 0.0};
};

// Salt of the geometry-and-sensor draws' own random stream (see above).
inline constexpr std::uint64_t kGeometryStream = 0x67656f6d65747279ULL;

// For each wall (index = sim::WallSide), the fraction of its length of which
// some station sees a strip at least `min_visible_height_m` tall: a floor-plan
// line-of-sight test from each station against the boxes' footprints, where a
// box hides the part of the wall below the ray that grazes its top edge
// (heaters are flat on the walls and hide nothing; the mirror's elevation
// limits apply; the minimum range does not, since near boxes still block).
// The generator uses it the way an operator places the robot: a room whose
// wall no station can see is redrawn.
std::array<double, 4> WallViewFractions(const sim::RoomSpec& spec,
                                        double min_visible_height_m = 0.3);

// Checks that every range is ordered and inside the scenario schema's limits.
bool ValidateRanges(const GeneratorRanges& ranges, std::string* error);

// Reads a `ranges:` mapping from YAML text (an empty text gives the defaults);
// unknown keys and bad values are errors naming `where` and the key.
bool ParseGeneratorRanges(const std::string& yaml_text, const std::string& where,
                          GeneratorRanges* ranges, std::string* error);

// Portable random numbers: std::mt19937_64's output sequence is fixed by the
// standard; the mappings to reals and integers here are ours (not std::
// distributions, whose results differ between library versions).
class PortableRng {
 public:
  explicit PortableRng(std::uint64_t seed) : engine_(seed) {}
  double Uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }  // [0, 1)
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  int Int(int lo, int hi);  // uniform in [lo, hi], precondition lo <= hi
  std::uint64_t Next() { return engine_(); }

 private:
  std::mt19937_64 engine_;
};

// SplitMix64 finaliser of a ⊕ mix(b): derives independent seeds.
std::uint64_t MixSeed(std::uint64_t a, std::uint64_t b);

// Draws room `index` of a suite with seed `seed`: a spec named `name` that
// passes ValidateRoom. Redraws invalid rooms up to ranges.max_attempts times
// (deterministically); fails with a message if none was valid.
bool GenerateRoom(const GeneratorRanges& ranges, std::uint64_t seed, int index,
                  const std::string& name, sim::RoomSpec* spec, std::string* error);

}  // namespace thermo::scenarios
