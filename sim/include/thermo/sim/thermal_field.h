// The true temperature field over every surface of a room (docs/physics-families.md):
// walls, floor and ceiling at their interior surface temperature from U-values
// with thermal bridges, window glass from the glazing U-value, cold air below
// open windows, leaks on damaged windows, heaters and devices. The windows'
// physics follows the room's RoomSpec::thermal_family. A pure function of
// (surface, position in the room frame) and the seed.
// Thread safety: const methods may be called concurrently.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>

#include "thermo/sim/room_spec.h"
#include "thermo/sim/world.h"

namespace thermo::sim {

// Parameters of the "flow" family (ThermalFamily::kFlow; sources in
// sim/src/thermal_flow.cpp and docs/physics-families.md). Walls, frames,
// reveals, heaters, clutter and the outside use ThermalFieldParams' common values.
struct FlowFamilyParams {
  // Leaks: crack flow Q/L = C·Δp^n with Δp = ½·ρ·C_p·v² (wind) + ρ·g·(z_n − z)·ΔT/T
  // (stack, at the design difference stack_dt_k; neutral plane at mid room height).
  double leak_exponent = 0.65;  // n: 0.5 turbulent orifice … 1 laminar; 0.65 typical
  double air_density = 1.2;     // kg/m³
  double wind_speed_m_s = 4.0;  // m/s
  double wind_cp = 0.5;         // effective pressure-coefficient difference
  double stack_dt_k = 20.0;     // K, design indoor–outdoor difference
  double stack_t_k = 278.0;     // K, absolute mean temperature
  // The infiltrating wall jet: C at the gap = leak_strength·√q, penetration depth
  // leak_depth_m·reach·q (q = flow per metre relative to a severity-1 crack at the
  // wind pressure), decay (1 + x/leak_origin_m)^(−1/2) inside it.
  double leak_strength = 0.75;
  double leak_depth_m = 0.35;
  double leak_origin_m = 0.02;
  double leak_top_reach = 1.4;  // the cold jet from the head falls down the pane
  double leak_side_reach = 1.0;
  double leak_bottom_reach = 0.5;  // the jet from the sill sinks away from it
  double leak_variation = 0.25;    // share of the slow along-edge variation of the crack
  double leak_variation_m = 0.3;   // its length scale along the edge
  // Open / tilted: coupling at the source plume_* · √opening; line plume with virtual
  // origin plume_origin_m·(0.5 + opening), Gaussian side spread σ = plume_sigma0_m +
  // plume_spread_rate·fall; an open casement's two-layer exchange with the coupling
  // ∝ |z − z_n|^plume_velocity_exponent about its neutral plane, the layers meeting
  // in a shear layer of plume_mixing × the opening's height.
  double plume_open = 0.8;
  double plume_tilted = 0.8;
  double plume_origin_m = 0.4;
  double plume_sigma0_m = 0.03;
  double plume_spread_rate = 0.12;
  double plume_neutral_plane = 0.5;  // relative height in the opening
  double plume_velocity_exponent = 0.4;
  double plume_mixing = 0.1;        // shear-layer thickness, share of the opening's height
  double plume_head_decay_m = 0.1;  // e-folding of the coupling above the head
  double plume_floor_share = 0.6;   // the cold pool on the floor, share of the landing plume
  double plume_floor_m = 0.4;       // r₀ of its 1/(1 + r/r₀) decay into the room
  // Glass: spacer ψ (W/(mK)), the share of its heat loss through the glass surface,
  // the edge-of-glass zone; the cavity width and the gain and shape δ of the gradient.
  double spacer_psi = 0.06;
  double psi_glass_share = 0.3;
  double edge_zone_m = 0.0635;
  double cavity_m = 0.016;
  double gradient_gain = 2.5;
  double gradient_shape = 0.18;
};

// Every named, documented, overridable parameter of the field models.
// Temperatures follow T = T_e + f·(T_i − T_e) with the temperature factor
// f = 1 − U·R_si (docs/physics-families.md) lowered by thermal bridges ("deficits" below are
// losses of f, dimensionless); every model is linear in (T_i − T_e), so a
// cooling season (T_e > T_i) reverses the patterns by itself.
struct ThermalFieldParams {
  double r_si = 0.13;  // m²K/W, interior surface resistance (EN ISO 6946)
  // Opaque elements (the wall's U comes from RoomSpec::wall_u).
  double floor_u = 0.35;    // W/(m²K), floor slab (over ground / unheated space)
  double ceiling_u = 0.25;  // W/(m²K), ceiling (roof or unheated attic)
  double frame_u = 1.5;     // W/(m²K), window frame profile
  // Geometric thermal bridges.
  double corner_deficit = 0.06;       // at a vertical corner between two walls
  double edge_deficit = 0.04;         // at wall–floor and wall–ceiling edges
  double corner_decay_m = 0.25;       // e-folding distance of both
  double window_wall_deficit = 0.05;  // on the wall at the edge of a window opening
  double window_wall_decay_m = 0.12;
  double reveal_deficit = 0.08;         // reveal/frame where they meet (frame outer edge)
  double window_corner_deficit = 0.04;  // extra at the four corners of an opening
  // Window geometry, matching the mesh (sim/src/mesh_builder.h MeshParams): frame width
  // (the glass starts this far inside the opening), frame depth, and the sash angles of
  // an open (swing about the vertical hinge) and a tilted window at opening 1.
  double frame_width_m = 0.06;
  double frame_depth_m = 0.07;
  double sash_swing_deg = 90.0;
  double sash_tilt_deg = 15.0;
  double glass_edge_deficit = 0.05;  // warm-edge spacer loss at the glass edge
  double glass_edge_decay_m = 0.04;
  // Share of the mismatch between the frame's inner edge and the glass edge that is
  // blended into the frame (smoothstep across the frame width): 1 makes the surface
  // temperature continuous at the glazing gasket; 0 leaves the ≈ 0.03·(T_i − T_e)
  // step between the two formulas at the junction.
  double frame_glass_continuity = 1.0;
  // Closed glazing: top-to-bottom difference as a fraction of (T_i − T_si) (colder at the
  // bottom in the heating season); the pane centre stays at the U-value formula.
  double glass_gradient = 0.3;
  // Smooth seeded variation of walls, floor and ceiling (amplitude K, length scale m).
  double surface_noise_k = 0.08;
  double surface_noise_scale_m = 0.6;
  // Open and tilted windows: an air-exchange model. Every surface of the opening
  // (reveal at all depths, frame, sash, sash glass; the sash in its closed-position
  // coordinates) and of the wall around it is pulled toward the temperature of the
  // local air stream T_air with a coupling weight C: T = T_base + C·(T_air − T_base).
  // C and T_air are smooth functions of the height and of the lateral distance from
  // the opening only, so the region has a large but smooth spread (docs/physics-families.md,
  // paper §III-C: open windows have a high variance and a smooth distribution).
  // Coupling at the opening: s = max·(cold_air_min_share + (1 − share)·opening).
  double cold_air_open = 0.8;       // max C of a fully open window
  double cold_air_tilted = 0.8;     // max C of a fully tilted window
  double cold_air_min_share = 0.3;  // share of the max coupling at opening → 0
  // Open (side-hung, single-sided ventilation): cold outdoor air flows in below
  // the neutral plane, warm room air flows out above it. T_air rises from T_e at
  // the sill to T_e + open_outflow_f·(T_i − T_e) at the head, as a smoothstep
  // centred on the neutral plane (relative height in the opening) of this width.
  double open_neutral_plane = 0.5;
  double open_neutral_width = 1.0;
  double open_outflow_f = 0.85;
  // Tilted (bottom-hung, top tilted in): cold air enters over the top of the sash
  // and falls down its room side (T_air = T_e), C decaying downward from the head
  // with this e-folding length.
  double tilted_fall_m = 0.8;
  // Below the sill the inflow falls along the wall: C decays with the fall by
  // cold_air_fall_m + cold_air_fall_per_opening_m·opening, spreading laterally
  // (Gaussian σ = cold_air_spread_m + cold_air_spread_rate·fall beyond the
  // window's sides; the same σ at the sill level governs the spill onto the wall
  // beside the opening). Above the head, C fades with Gaussian σ cold_air_spread_m.
  double cold_air_fall_m = 0.5;
  double cold_air_fall_per_opening_m = 1.0;
  double cold_air_spread_m = 0.3;
  double cold_air_spread_rate = 0.35;
  double cold_air_floor_m = 0.6;  // reach of the cold pool on the floor from the wall
  // Damaged windows: cold fingers (streaks) from the leak edges, as weights C toward
  // T_e. Fingers sit on a lattice along each leak edge, present with probability
  // leak_coverage_min + (max − min)·severity, each with a seeded position, width and
  // length, a sharp (super-Gaussian, exponent leak_sharpness) lateral profile and a
  // tapering tip; their longest reach and their strength scale with
  // leak_min_share + (1 − leak_min_share)·severity.
  double leak_strength = 0.8;  // C at a gap, severity 1
  double leak_depth_m = 0.5;   // longest finger at severity 1
  double leak_coverage_min = 0.4;
  double leak_coverage_max = 0.9;
  double leak_min_share = 0.4;
  double leak_cell_m = 0.08;        // finger spacing along an edge
  double leak_width_min = 0.15;     // finger half-width, fraction of a cell (min …
  double leak_width_max = 0.4;      // … and max)
  double leak_sharpness = 4.0;      // exponent of the lateral profile (2 = Gaussian)
  double leak_rough_cell_m = 0.02;  // roughness texture cell (turbulent mottling)
  double leak_roughness = 0.5;      // 0..1, share of C modulated by the texture
  // Heaters: temp_c at mid height, top-to-bottom difference as a fraction of
  // (temp_c − T_i); warm plume on the wall above.
  double heater_gradient = 0.15;
  double plume_gain = 0.12;      // wall warming at the heater top, fraction of (temp_c − T_i)
  double plume_height_m = 0.8;   // e-folding height of the plume
  double plume_spread_m = 0.25;  // lateral σ beyond the heater's sides
  // Clutter: temp_c plus a seeded per-object offset within ±this (K).
  double clutter_offset_k = 0.3;
  // Outside: facade at T_e + facade_f·(T_i − T_e) (heat leaking out), ground at
  // T_e + ground_offset_k (night-sky cooling), sky at T_e − sky_depression_k.
  double facade_f = 0.05;
  double ground_offset_k = -0.5;
  double outside_noise_k = 0.3;
  double sky_depression_k = 20.0;
  // Window physics of rooms whose RoomSpec::thermal_family is kFlow.
  FlowFamilyParams flow;
};

// Throws std::invalid_argument naming the first parameter out of range.
void ValidateThermalFieldParams(const ThermalFieldParams& params);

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
