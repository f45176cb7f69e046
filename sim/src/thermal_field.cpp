// The room's true surface temperature field (docs/physics-families.md). Every element gets
// T = T_e + f·(T_i − T_e) with the temperature factor f = 1 − U·R_si lowered by
// geometric thermal bridges; open and tilted windows pull the sash, reveal, frame,
// the wall around the opening and the floor in front toward the temperature of
// their air stream (a smooth function of height and lateral distance: cold inflow
// falling below the sill, warm outflow at the head of an open casement); damaged
// windows add sharp-sided, rough cold fingers from their leak edges. That is the
// "fingers" family (the default); a room of the "flow" family takes its glass,
// leak and open/tilted laws from sim/src/thermal_flow.cpp instead. All spatial
// noise is hash-based (splitmix64 of the seed and lattice coordinates), so the
// field is a pure function of (surface, position, seed) with no state.
#include "thermo/sim/thermal_field.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "thermal_common.h"
#include "thermal_flow.h"

namespace thermo::sim {

using namespace internal;  // thermal_common.h: noise, wall coordinates, rectangles

namespace {

void ValidateFlowFamilyParams(const FlowFamilyParams& f) {
  auto require = [](bool ok, const char* name, const char* what) {
    if (!ok) {
      throw std::invalid_argument(std::string("ThermalFieldParams.flow.") + name + " must be " +
                                  what);
    }
  };
  require(f.leak_exponent >= 0.5 && f.leak_exponent <= 1, "leak_exponent", "in [0.5, 1]");
  for (auto [v, name] : {std::pair{f.leak_strength, "leak_strength"},
                         {f.leak_variation, "leak_variation"},
                         {f.plume_open, "plume_open"},
                         {f.plume_tilted, "plume_tilted"},
                         {f.plume_neutral_plane, "plume_neutral_plane"},
                         {f.plume_floor_share, "plume_floor_share"},
                         {f.psi_glass_share, "psi_glass_share"},
                         {f.plume_mixing, "plume_mixing"},
                         {f.plume_velocity_exponent, "plume_velocity_exponent"}}) {
    require(v >= 0 && v <= 1, name, "in [0, 1]");
  }
  for (auto [v, name] : {std::pair{f.air_density, "air_density"},
                         {f.wind_speed_m_s, "wind_speed_m_s"},
                         {f.wind_cp, "wind_cp"},
                         {f.stack_t_k, "stack_t_k"},
                         {f.leak_depth_m, "leak_depth_m"},
                         {f.leak_origin_m, "leak_origin_m"},
                         {f.leak_top_reach, "leak_top_reach"},
                         {f.leak_side_reach, "leak_side_reach"},
                         {f.leak_bottom_reach, "leak_bottom_reach"},
                         {f.leak_variation_m, "leak_variation_m"},
                         {f.plume_origin_m, "plume_origin_m"},
                         {f.plume_sigma0_m, "plume_sigma0_m"},
                         {f.plume_head_decay_m, "plume_head_decay_m"},
                         {f.plume_floor_m, "plume_floor_m"},
                         {f.edge_zone_m, "edge_zone_m"},
                         {f.cavity_m, "cavity_m"},
                         {f.gradient_shape, "gradient_shape"}}) {
    require(v > 0 && std::isfinite(v), name, "> 0 and finite");
  }
  for (auto [v, name] : {std::pair{f.stack_dt_k, "stack_dt_k"},
                         {f.plume_spread_rate, "plume_spread_rate"},
                         {f.spacer_psi, "spacer_psi"},
                         {f.gradient_gain, "gradient_gain"}}) {
    require(v >= 0 && std::isfinite(v), name, ">= 0 and finite");
  }
}

}  // namespace

void ValidateThermalFieldParams(const ThermalFieldParams& p) {
  auto require = [](bool ok, const char* name, const char* what) {
    if (!ok) {
      throw std::invalid_argument(std::string("ThermalFieldParams.") + name + " must be " + what);
    }
  };
  require(p.r_si > 0 && p.r_si < 1, "r_si", "in (0, 1) m²K/W");
  require(p.floor_u >= 0 && p.floor_u * p.r_si < 1, "floor_u", ">= 0 with floor_u·r_si < 1");
  require(p.ceiling_u >= 0 && p.ceiling_u * p.r_si < 1, "ceiling_u",
          ">= 0 with ceiling_u·r_si < 1");
  require(p.frame_u >= 0 && p.frame_u * p.r_si < 1, "frame_u", ">= 0 with frame_u·r_si < 1");
  for (auto [v, name] : {std::pair{p.corner_deficit, "corner_deficit"},
                         {p.edge_deficit, "edge_deficit"},
                         {p.window_wall_deficit, "window_wall_deficit"},
                         {p.reveal_deficit, "reveal_deficit"},
                         {p.window_corner_deficit, "window_corner_deficit"},
                         {p.glass_edge_deficit, "glass_edge_deficit"},
                         {p.frame_glass_continuity, "frame_glass_continuity"},
                         {p.glass_gradient, "glass_gradient"},
                         {p.cold_air_open, "cold_air_open"},
                         {p.cold_air_tilted, "cold_air_tilted"},
                         {p.leak_strength, "leak_strength"},
                         {p.leak_roughness, "leak_roughness"},
                         {p.cold_air_min_share, "cold_air_min_share"},
                         {p.open_neutral_plane, "open_neutral_plane"},
                         {p.open_outflow_f, "open_outflow_f"},
                         {p.leak_width_min, "leak_width_min"},
                         {p.leak_coverage_min, "leak_coverage_min"},
                         {p.leak_coverage_max, "leak_coverage_max"},
                         {p.leak_min_share, "leak_min_share"},
                         {p.leak_width_max, "leak_width_max"}}) {
    require(v >= 0 && v <= 1, name, "in [0, 1]");
  }
  for (auto [v, name] : {std::pair{p.corner_decay_m, "corner_decay_m"},
                         {p.window_wall_decay_m, "window_wall_decay_m"},
                         {p.glass_edge_decay_m, "glass_edge_decay_m"},
                         {p.surface_noise_scale_m, "surface_noise_scale_m"},
                         {p.cold_air_fall_m, "cold_air_fall_m"},
                         {p.cold_air_spread_m, "cold_air_spread_m"},
                         {p.cold_air_floor_m, "cold_air_floor_m"},
                         {p.leak_depth_m, "leak_depth_m"},
                         {p.leak_cell_m, "leak_cell_m"},
                         {p.leak_rough_cell_m, "leak_rough_cell_m"},
                         {p.plume_height_m, "plume_height_m"},
                         {p.open_neutral_width, "open_neutral_width"},
                         {p.tilted_fall_m, "tilted_fall_m"},
                         {p.plume_spread_m, "plume_spread_m"}}) {
    require(v > 0 && std::isfinite(v), name, "> 0 (metres)");
  }
  for (auto [v, name] : {std::pair{p.frame_width_m, "frame_width_m"},
                         {p.frame_depth_m, "frame_depth_m"},
                         {p.sash_swing_deg, "sash_swing_deg"},
                         {p.sash_tilt_deg, "sash_tilt_deg"},
                         {p.surface_noise_k, "surface_noise_k"},
                         {p.cold_air_fall_per_opening_m, "cold_air_fall_per_opening_m"},
                         {p.cold_air_spread_rate, "cold_air_spread_rate"},
                         {p.heater_gradient, "heater_gradient"},
                         {p.plume_gain, "plume_gain"},
                         {p.clutter_offset_k, "clutter_offset_k"},
                         {p.facade_f, "facade_f"},
                         {p.outside_noise_k, "outside_noise_k"},
                         {p.sky_depression_k, "sky_depression_k"}}) {
    require(v >= 0 && std::isfinite(v), name, ">= 0 and finite");
  }
  require(std::isfinite(p.ground_offset_k), "ground_offset_k", "finite");
  require(p.leak_width_min <= p.leak_width_max, "leak_width_min", "<= leak_width_max");
  require(p.leak_coverage_min <= p.leak_coverage_max, "leak_coverage_min", "<= leak_coverage_max");
  require(p.leak_sharpness >= 1 && p.leak_sharpness <= 16, "leak_sharpness", "in [1, 16]");
  ValidateFlowFamilyParams(p.flow);
}

struct ThermalField::Impl {
  RoomSpec spec;
  ThermalFieldParams params;
  std::uint64_t seed = 0;
  double t_i = 0, t_e = 0;
  bool flow = false;  // spec.thermal_family == kFlow: windows follow sim/src/thermal_flow.cpp

  double Mixed(double f) const { return t_e + f * (t_i - t_e); }
  FlowContext Flow() const { return {spec, params, seed, t_i, t_e}; }

  // Thermal-bridge deficit of f at a wall point (corners, floor/ceiling edges, openings).
  double WallDeficit(WallSide side, const WallCoords& c) const {
    const auto& p = params;
    const double h = spec.size.z();
    double deficit =
        p.corner_deficit * (std::exp(-std::max(c.u, 0.0) / p.corner_decay_m) +
                            std::exp(-std::max(c.length - c.u, 0.0) / p.corner_decay_m));
    deficit += p.edge_deficit * (std::exp(-std::max(c.z, 0.0) / p.corner_decay_m) +
                                 std::exp(-std::max(h - c.z, 0.0) / p.corner_decay_m));
    for (const WindowSpec& w : spec.windows) {
      if (w.wall != side) continue;
      const double d = WindowRect(w).DistanceOutside(c.u, c.z);
      deficit += p.window_wall_deficit * std::exp(-d / p.window_wall_decay_m);
    }
    return deficit;
  }

  // Strength s of a window's air exchange (the coupling C at the opening): 0 unless
  // the window is open or tilted; grows linearly with the opening fraction.
  double ColdAirStrength(const WindowSpec& w) const {
    const double opening = std::clamp(w.opening, 0.0, 1.0);
    const double share = params.cold_air_min_share + (1.0 - params.cold_air_min_share) * opening;
    if (w.state == WindowState::kOpen) return params.cold_air_open * share;
    if (w.state == WindowState::kTilted) return params.cold_air_tilted * share;
    return 0.0;
  }

  // Within the opening's height range: C / s and T_air at height z.
  AirStream OpeningProfile(const WindowSpec& w, const Rect& r, double z) const {
    const auto& p = params;
    if (w.state == WindowState::kOpen) {
      const double width = std::max(p.open_neutral_width, 1e-6);
      const double x = (r.RelZ(z) - (p.open_neutral_plane - 0.5 * width)) / width;
      return {1.0, t_e + p.open_outflow_f * (t_i - t_e) * SmoothStep(std::clamp(x, 0.0, 1.0))};
    }
    // Tilted: the inflow over the sash top falls down its room side.
    return {std::exp(-std::clamp(r.z1 - z, 0.0, r.z1 - r.z0) / p.tilted_fall_m), t_e};
  }

  // C and T_air of window w's air exchange at (u, z) on its wall (for the sash and
  // its glass: their closed-position coordinates). Continuous everywhere: inside
  // the opening C = s·profile(z); below the sill the inflow falls along the wall;
  // beside the opening and above its head C fades laterally / upward.
  AirStream Air(const WindowSpec& w, double u, double z) const {
    if (flow) return FlowPlume(Flow(), w, u, z);
    const auto& p = params;
    AirStream air;
    air.t_air = t_i;
    const double s = ColdAirStrength(w);
    if (s <= 0) return air;
    const Rect r = WindowRect(w);
    double sigma = p.cold_air_spread_m;
    AirStream profile;
    if (z < r.z0) {
      const double fall = r.z0 - z;
      const double length =
          p.cold_air_fall_m + p.cold_air_fall_per_opening_m * std::clamp(w.opening, 0.0, 1.0);
      profile = OpeningProfile(w, r, r.z0);
      profile.weight *= std::exp(-fall / length);
      sigma += p.cold_air_spread_rate * fall;
    } else if (z > r.z1) {
      const double rise = z - r.z1;
      profile = OpeningProfile(w, r, r.z1);
      profile.weight *= std::exp(-0.5 * rise * rise / (sigma * sigma));
    } else {
      profile = OpeningProfile(w, r, z);
    }
    const double side = r.SideDistance(u);
    air.weight = s * profile.weight * std::exp(-0.5 * side * side / (sigma * sigma));
    air.t_air = profile.t_air;
    return air;
  }

  // A temperature pulled toward the air streams of the open/tilted windows on `side`.
  double WallAir(WallSide side, const WallCoords& c, double t) const {
    for (const WindowSpec& w : spec.windows) {
      if (w.wall != side) continue;
      const AirStream air = Air(w, c.u, c.z);
      t += air.weight * (air.t_air - t);
    }
    return t;
  }

  // Warm plume of heaters on this wall, in K.
  double WallPlume(WallSide side, const WallCoords& c) const {
    double warm = 0.0;
    for (const ObjectSpec& o : spec.objects) {
      if (o.kind != ObjectKind::kHeater || o.wall != side) continue;
      const Rect r = HeaterRect(o);
      double vertical = 1.0;
      if (c.z > r.z1) vertical = std::exp(-(c.z - r.z1) / params.plume_height_m);
      if (c.z < r.z0) vertical = std::exp(-(r.z0 - c.z) / 0.1);
      const double side_d = r.SideDistance(c.u);
      const double sigma = params.plume_spread_m + 0.2 * std::max(c.z - r.z1, 0.0);
      warm += params.plume_gain * (o.temp_c - t_i) * vertical *
              std::exp(-0.5 * side_d * side_d / (sigma * sigma));
    }
    return warm;
  }

  double Wall(WallSide side, const Eigen::Vector3d& p_room) const {
    const WallCoords c = ToWall(side, spec.size, p_room);
    const double f = std::max(1.0 - spec.wall_u * params.r_si - WallDeficit(side, c), 0.2);
    const double base =
        Mixed(f) +
        params.surface_noise_k * ValueNoise(seed, kTagWall * 16 + static_cast<std::uint64_t>(side),
                                            c.u / params.surface_noise_scale_m,
                                            c.z / params.surface_noise_scale_m);
    return WallAir(side, c, base) + WallPlume(side, c);
  }

  // Floor (is_floor) or ceiling: U formula, colder along the walls, cold pool in
  // front of open windows (floor only).
  double Slab(bool is_floor, const Eigen::Vector3d& p_room) const {
    const auto& p = params;
    const double u = is_floor ? p.floor_u : p.ceiling_u;
    const double dx0 = std::max(p_room.x(), 0.0), dx1 = std::max(spec.size.x() - p_room.x(), 0.0);
    const double dy0 = std::max(p_room.y(), 0.0), dy1 = std::max(spec.size.y() - p_room.y(), 0.0);
    double deficit = 0.0;
    for (double d : {dx0, dx1, dy0, dy1})
      deficit += p.edge_deficit * std::exp(-d / p.corner_decay_m);
    const double f = std::max(1.0 - u * p.r_si - deficit, 0.2);
    const double base =
        Mixed(f) + p.surface_noise_k * ValueNoise(seed, is_floor ? kTagFloor : kTagCeiling,
                                                  p_room.x() / p.surface_noise_scale_m,
                                                  p_room.y() / p.surface_noise_scale_m);
    if (!is_floor) return base;
    double keep = 1.0;
    for (const WindowSpec& w : spec.windows) {
      const double s = ColdAirStrength(w);
      if (s <= 0) continue;
      const WallCoords c = ToWall(w.wall, spec.size, p_room);
      if (flow) {
        keep *= 1.0 - FlowFloorPool(Flow(), w, c);
        continue;
      }
      const Rect r = WindowRect(w);
      const double from_wall = std::max(-c.depth, 0.0);
      const double length =
          p.cold_air_fall_m + p.cold_air_fall_per_opening_m * std::clamp(w.opening, 0.0, 1.0);
      const double sigma = p.cold_air_spread_m + p.cold_air_spread_rate * r.z0 + 0.5 * from_wall;
      const double side_d = r.SideDistance(c.u);
      // The falling inflow reaches the floor (C at the sill decayed over the sill height).
      const double at_sill = OpeningProfile(w, r, r.z0).weight;
      keep *= 1.0 - 0.6 * s * at_sill * std::exp(-r.z0 / length) *
                        std::exp(-from_wall / p.cold_air_floor_m) *
                        std::exp(-0.5 * side_d * side_d / (sigma * sigma));
    }
    return base + (1.0 - keep) * (t_e - base);
  }

  // Cold-finger weight C of a damaged window at wall coordinates c (Rect r).
  double Leak(int window, const WindowSpec& w, const Rect& r, const WallCoords& c) const {
    const auto& p = params;
    const double severity = std::clamp(w.leak_severity, 0.0, 1.0);
    if (severity <= 0 || w.leak_edges.empty()) return 0.0;
    // Share of cells along an edge with a finger, and the severity scale of depth and strength.
    const double coverage =
        p.leak_coverage_min + (p.leak_coverage_max - p.leak_coverage_min) * severity;
    const double scale = p.leak_min_share + (1.0 - p.leak_min_share) * severity;
    double keep = 1.0;
    for (LeakEdge e : w.leak_edges) {
      double along = 0, inward = 0;
      const bool left_larger = LeftIsLargerU(w.wall);
      switch (e) {
        case LeakEdge::kTop:
          along = c.u - r.u0, inward = r.z1 - c.z;
          break;
        case LeakEdge::kBottom:
          along = c.u - r.u0, inward = c.z - r.z0;
          break;
        case LeakEdge::kLeft:
          along = c.z - r.z0, inward = left_larger ? r.u1 - c.u : c.u - r.u0;
          break;
        case LeakEdge::kRight:
          along = c.z - r.z0, inward = left_larger ? c.u - r.u0 : r.u1 - c.u;
          break;
      }
      // Measured from the glass edge (the gap between sash and frame); the frame is at 0.
      inward = std::max(inward - p.frame_width_m, 0.0);
      const double max_length = p.leak_depth_m * scale;
      if (inward > 12.0 * max_length) continue;  // C < 1e-5 this far from the edge
      const std::uint64_t tag =
          kTagLeak * 1024 + static_cast<std::uint64_t>(window) * 4 + static_cast<std::uint64_t>(e);
      // The gap itself: a thin cold strip all along the edge.
      double cw = 0.6 * std::exp(-inward / 0.02);
      // Fingers: one per lattice cell along the edge, present with probability `coverage`,
      // with seeded position, width and length.
      const double cell = along / p.leak_cell_m;
      const auto k0 = static_cast<std::int64_t>(std::floor(cell));
      for (std::int64_t k = k0 - 2; k <= k0 + 2; ++k) {
        const std::uint64_t h = Hash(seed, tag, k);
        if (Unit(h) >= coverage) continue;
        const double centre = static_cast<double>(k) + 0.2 + 0.6 * Unit(Mix(h ^ 1));
        const double width =  // half-width in cells
            p.leak_width_min + (p.leak_width_max - p.leak_width_min) * Unit(Mix(h ^ 2));
        const double length = max_length * (0.3 + 0.7 * Unit(Mix(h ^ 3)));
        // Fingers taper: narrower as they reach further in; the lateral profile is
        // super-Gaussian, so a streak has sharp sides (rough across it).
        const double taper = std::max(1.0 - inward / (1.5 * length), 0.15);
        const double across = std::abs(cell - centre) / (width * taper);
        const double exponent = std::pow(across, p.leak_sharpness) + inward / length;
        if (exponent < 12.0) cw = std::max(cw, std::exp(-exponent));
      }
      // Rough texture at high spatial frequency.
      const double rough =
          0.5 + 0.5 * ValueNoise(seed, tag + kTagRough * 65536, c.u / p.leak_rough_cell_m,
                                 c.z / p.leak_rough_cell_m);
      cw *= p.leak_strength * scale * (1.0 - p.leak_roughness + p.leak_roughness * rough);
      keep *= 1.0 - std::clamp(cw, 0.0, 0.95);
    }
    return 1.0 - keep;
  }

  // Wall coordinates of a point on window `w`'s frame or glass as if the sash were
  // closed: open sashes swing inward about the vertical hinge at u0, tilted ones
  // about the horizontal hinge at the sill, both at the frame's interior face
  // (the mesh's convention, sim/src/mesh_builder.h).
  WallCoords ClosedSashCoords(const WindowSpec& w, const Eigen::Vector3d& p_room) const {
    WallCoords c = ToWall(w.wall, spec.size, p_room);
    if (w.state != WindowState::kOpen && w.state != WindowState::kTilted) return c;
    const double t = spec.wall_thickness;
    const double w0 = 0.5 * (t - std::min(params.frame_depth_m, 0.8 * t));
    const double opening = std::clamp(w.opening, 0.0, 1.0);
    const bool open = w.state == WindowState::kOpen;
    const double angle =
        opening * (open ? params.sash_swing_deg : params.sash_tilt_deg) * kPi / 180.0;
    const double cs = std::cos(angle), sn = std::sin(angle);
    const double hinge = open ? w.offset : w.sill;
    const double da = (open ? c.u : c.z) - hinge, dw = c.depth - w0;
    const double a = hinge + cs * da - sn * dw;  // inverse rotation
    c.depth = w0 + sn * da + cs * dw;
    (open ? c.u : c.z) = a;
    return c;
  }

  // Glass of window `index` (closed formula with gradient and edge loss; then the
  // state's effects: air stream or plume for open/tilted, leaks for damaged).
  double Glass(int index, const Eigen::Vector3d& p_room) const {
    const WindowSpec& w = spec.windows[static_cast<std::size_t>(index)];
    const auto& p = params;
    const WallCoords c = ClosedSashCoords(w, p_room);
    const Rect r = WindowRect(w);
    if (flow) return WindowEffects(index, w, r, c, FlowGlass(Flow(), w, c.u, c.z));
    const double d_glass = std::max(r.DistanceInside(c.u, c.z) - p.frame_width_m, 0.0);
    const double f = 1.0 - w.glazing_u * p.r_si -
                     p.glass_edge_deficit * std::exp(-d_glass / p.glass_edge_decay_m);
    // Pane-centre formula T_si = T_i − U·R_si·(T_i − T_e) with a linear vertical gradient
    // that vanishes at mid height.
    const double base =
        Mixed(f) + p.glass_gradient * w.glazing_u * p.r_si * (t_i - t_e) * (r.RelZ(c.z) - 0.5);
    return WindowEffects(index, w, r, c, base);
  }

  // Frame (or sash profile) and reveal of window `index`.
  double Frame(int index, bool reveal, const Eigen::Vector3d& p_room) const {
    const WindowSpec& w = spec.windows[static_cast<std::size_t>(index)];
    const auto& p = params;
    const WallCoords c = reveal ? ToWall(w.wall, spec.size, p_room) : ClosedSashCoords(w, p_room);
    const Rect r = WindowRect(w);
    const double d_in = r.DistanceInside(c.u, c.z);
    const double du = std::min(std::abs(c.u - r.u0), std::abs(c.u - r.u1));
    const double dz = std::min(std::abs(c.z - r.z0), std::abs(c.z - r.z1));
    const double corner = p.window_corner_deficit * std::exp(-(du + dz) / 0.1);
    // The frame is coldest at its outer edge, where it meets the reveal (thermal bridge).
    const double f_frame =
        1.0 - p.frame_u * p.r_si - p.reveal_deficit * std::exp(-d_in / p.frame_width_m) - corner;
    double f = f_frame;
    if (!reveal) {
      // The frame's interior face and the glass meet at the glazing gasket, and the
      // surface temperature is continuous across that contact (heat flows through
      // the spacer and gasket into both; thermograms show one cold line at the
      // junction, not a step). The frame's inner edge (f = 1 − U_f·R_si −
      // reveal_deficit·e⁻¹) and the glass edge (its family's edge formula plus the
      // pane's vertical gradient) differ by ≈ 0.03·(T_i − T_e); that mismatch is
      // blended in across the frame width (smoothstep from the outer edge, unchanged,
      // to the inner edge, equal to the glass edge there).
      const double fw = p.frame_width_m;
      const double f_inner = 1.0 - p.frame_u * p.r_si - p.reveal_deficit * std::exp(-1.0) - corner;
      const double t_glass_edge =
          flow ? FlowGlass(Flow(), w, c.u, c.z)
               : Mixed(1.0 - w.glazing_u * p.r_si - p.glass_edge_deficit) +
                     p.glass_gradient * w.glazing_u * p.r_si * (t_i - t_e) * (r.RelZ(c.z) - 0.5);
      const double blend = p.frame_glass_continuity * SmoothStep(std::clamp(d_in / fw, 0.0, 1.0));
      const double t_frame = Mixed(std::max(f, 0.0)) + blend * (t_glass_edge - Mixed(f_inner));
      return WindowEffects(index, w, r, c, t_frame);
    }
    if (reveal) {
      // Interior part: from the wall at the opening edge (depth 0) to the frame at half
      // the wall depth; exterior part: on to the facade at the outer face.
      const double t = std::max(spec.wall_thickness, 1e-3);
      const double f_wall = 1.0 - spec.wall_u * p.r_si - p.window_wall_deficit - corner;
      const double s = std::clamp(c.depth / (0.5 * t), 0.0, 2.0);
      f = s <= 1.0 ? f_wall + SmoothStep(s) * (f_frame - f_wall)
                   : f_frame + SmoothStep(s - 1.0) * (p.facade_f - f_frame);
    }
    return WindowEffects(index, w, r, c, Mixed(std::max(f, 0.0)));
  }

  // State-dependent effects on glass/frame/sash/reveal: the air stream (open,
  // tilted; the same C and T_air as the wall around the opening, so the elements
  // differ only by their base temperatures scaled by 1 − C) or the leaks (damaged:
  // cold fingers, or the flow family's infiltration bands) applied to a base
  // temperature.
  double WindowEffects(int index, const WindowSpec& w, const Rect& r, const WallCoords& c,
                       double base) const {
    if (w.state == WindowState::kOpen || w.state == WindowState::kTilted) {
      const AirStream air = Air(w, c.u, c.z);
      return base + air.weight * (air.t_air - base);
    }
    if (w.state == WindowState::kDamaged) {
      const double leak = flow ? FlowLeak(Flow(), index, w, c) : Leak(index, w, r, c);
      return base + leak * (t_e - base);
    }
    return base;
  }

  double Heater(const ObjectSpec& o, const Eigen::Vector3d& p_room) const {
    const WallCoords c = ToWall(o.wall, spec.size, p_room);
    const Rect r = HeaterRect(o);
    return o.temp_c + params.heater_gradient * (o.temp_c - t_i) * (r.RelZ(c.z) - 0.5);
  }

  double Clutter(int index, const ObjectSpec& o, const Eigen::Vector3d& p_room) const {
    const std::uint64_t tag = kTagClutter * 65536 + static_cast<std::uint64_t>(index);
    const double offset = params.clutter_offset_k * (2.0 * Unit(Hash(seed, tag)) - 1.0);
    const double texture =
        0.05 * ValueNoise(seed, tag, p_room.x() / 0.2, p_room.y() / 0.2 + p_room.z() / 0.2);
    return o.temp_c + offset + texture;
  }

  double Outside(const Eigen::Vector3d& p_room) const {
    const double noise =
        params.outside_noise_k *
        ValueNoise(seed, kTagOutside, p_room.x() / 1.5 + p_room.z() / 1.5, p_room.y() / 1.5);
    // The ground is the only outside surface at (or below) floor level.
    if (p_room.z() < 0.05) return t_e + params.ground_offset_k + noise;
    return t_e + params.facade_f * (t_i - t_e) + noise;
  }
};

ThermalField::ThermalField(const RoomSpec& spec, const ThermalFieldParams& params,
                           std::uint64_t seed)
    : impl_(std::make_unique<Impl>()) {
  ValidateThermalFieldParams(params);
  if (!std::isfinite(spec.indoor_c) || !std::isfinite(spec.outdoor_c)) {
    throw std::invalid_argument(
        "ThermalField: climate.indoor_c and climate.outdoor_c must be finite");
  }
  if (!(spec.wall_u >= 0) || spec.wall_u * params.r_si >= 1) {
    throw std::invalid_argument("ThermalField: climate.wall_u must be >= 0 with wall_u·r_si < 1");
  }
  for (std::size_t i = 0; i < spec.windows.size(); ++i) {
    const WindowSpec& w = spec.windows[i];
    if (!(w.glazing_u >= 0) || w.glazing_u * params.r_si >= 1 || !(w.width > 0) ||
        !(w.height > 0)) {
      std::ostringstream msg;
      msg << "ThermalField: window " << i << " ('" << w.id
          << "') needs width > 0, height > 0 and 0 <= glazing_u < 1/r_si";
      throw std::invalid_argument(msg.str());
    }
  }
  impl_->spec = spec;
  impl_->params = params;
  impl_->seed = Mix(seed ^ 0x7468657266696c64ULL);  // "therfild"
  impl_->t_i = spec.indoor_c;
  impl_->t_e = spec.outdoor_c;
  impl_->flow = spec.thermal_family == ThermalFamily::kFlow;
}

ThermalField::~ThermalField() = default;
ThermalField::ThermalField(ThermalField&&) noexcept = default;
ThermalField& ThermalField::operator=(ThermalField&&) noexcept = default;

double ThermalField::SurfaceTemperature(const Surface& surface,
                                        const Eigen::Vector3d& p_room) const {
  const Impl& m = *impl_;
  const int n_windows = static_cast<int>(m.spec.windows.size());
  const int n_objects = static_cast<int>(m.spec.objects.size());
  const bool has_window = surface.window >= 0 && surface.window < n_windows;
  const bool has_object = surface.object >= 0 && surface.object < n_objects;
  const bool has_wall = surface.wall >= 0 && surface.wall <= 3;
  switch (surface.label) {
    case SurfaceLabel::kWall:
      if (has_wall) return m.Wall(static_cast<WallSide>(surface.wall), p_room);
      break;
    case SurfaceLabel::kFloor:
      return m.Slab(true, p_room);
    case SurfaceLabel::kCeiling:
      return m.Slab(false, p_room);
    case SurfaceLabel::kGlass:
    case SurfaceLabel::kSash:
      if (has_window) {
        // A sash is glazing in a profile: its glass (kGlass, or kSash with glass set) follows
        // the glazing model, the rest the frame model.
        return surface.label == SurfaceLabel::kGlass || surface.glass
                   ? m.Glass(surface.window, p_room)
                   : m.Frame(surface.window, false, p_room);
      }
      break;
    case SurfaceLabel::kFrame:
      if (has_window) {
        return surface.glass ? m.Glass(surface.window, p_room)
                             : m.Frame(surface.window, surface.reveal, p_room);
      }
      break;
    case SurfaceLabel::kHeater:
      if (has_object)
        return m.Heater(m.spec.objects[static_cast<std::size_t>(surface.object)], p_room);
      break;
    case SurfaceLabel::kClutter:
      if (has_object) {
        const ObjectSpec& o = m.spec.objects[static_cast<std::size_t>(surface.object)];
        if (o.kind == ObjectKind::kHeater) return m.Heater(o, p_room);
        return m.Clutter(surface.object, o, p_room);
      }
      break;
    case SurfaceLabel::kOutside:
      return m.Outside(p_room);
    case SurfaceLabel::kNone:
      break;
  }
  // A surface without the element it names: the indoor air temperature.
  return m.t_i;
}

double ThermalField::SkyTemperature() const { return impl_->t_e - impl_->params.sky_depression_k; }

const ThermalFieldParams& ThermalField::params() const { return impl_->params; }

}  // namespace thermo::sim
