// The "flow" thermal-physics family: the same elements as the default
// "fingers" family (sim/src/thermal_field.cpp), each from another formulation.
//   Leaks: a continuous infiltration band along each leaking edge from the
//     crack-flow law Q = C·L·Δp^n with Δp from wind and stack pressure, feeding a
//     plane wall jet whose reach and strength grow with the local flow.
//   Open / tilted: a negatively buoyant line plume falling from the opening,
//     widening linearly with the fall, its excess decaying as a power law; a
//     two-layer exchange flow inside an open casement.
//   Closed glass: a spacer edge zone sized from the linear thermal transmittance
//     ψ (ISO 10077), a vertical S-shaped gradient scaled by the cavity's
//     convective share (EN 673 conditions, ISO 15099 Nusselt correlation).
// Every weight is independent of the temperatures, so the field stays linear in
// (T_i − T_e) and a cooling season reverses every pattern exactly. The only seeded
// element (the crack's slow variation) is hash-based value noise: no state.
#include "thermal_flow.h"

#include <algorithm>
#include <cmath>

namespace thermo::sim::internal {
namespace {

constexpr double kGravity = 9.81;  // m/s²

// The glass of window w: the opening inset by the frame width.
Rect GlassRect(const FlowContext& m, const WindowSpec& w) {
  const Rect r = WindowRect(w);
  const double fw = m.params.frame_width_m;
  return {r.u0 + fw, std::max(r.u1 - fw, r.u0 + fw), r.z0 + fw, std::max(r.z1 - fw, r.z0 + fw)};
}

// Nusselt number of a vertical air cavity of width s and height h at the declared
// conditions of EN 673 (ΔT across the cavity 15 K, mean temperature 283 K), from
// the correlation of ISO 15099:2003 §5.3.3.2 (Wright 1996): Nu = max(Nu1, Nu2),
//   Nu1 = 1 + 1.7596678e−10·Ra^2.2984755        (Ra ≤ 1e4)
//       = 0.028154·Ra^0.4134                     (1e4 < Ra ≤ 5e4)
//       = 0.0673838·Ra^(1/3)                     (Ra > 5e4)
//   Nu2 = 0.242·(Ra / A)^0.272,  A = h / s,
// with Ra = ρ²s³g·c_p·ΔT / (μ·k·T_m) and the air properties of ISO 15099 Annex B.
// The conditions are the standard's, not the room's, so the gradient it scales
// stays linear in (T_i − T_e).
double CavityNusselt(double s, double h) {
  const double t_m = 283.0, dt = 15.0;
  const double mu = 3.723e-6 + 4.94e-8 * t_m;             // Pa·s
  const double k = 2.873e-3 + 7.76e-5 * t_m;              // W/(mK)
  const double cp = 1002.737 + 1.2324e-2 * t_m;           // J/(kgK)
  const double rho = 101325.0 * 28.97 / (8314.51 * t_m);  // kg/m³, ideal gas
  const double ra = rho * rho * s * s * s * kGravity * cp * dt / (mu * k * t_m);
  double nu1 = 0.0;
  if (ra > 5e4) {
    nu1 = 0.0673838 * std::cbrt(ra);
  } else if (ra > 1e4) {
    nu1 = 0.028154 * std::pow(ra, 0.4134);
  } else {
    nu1 = 1.0 + 1.7596678e-10 * std::pow(ra, 2.2984755);
  }
  const double nu2 = 0.242 * std::pow(ra * s / std::max(h, s), 0.272);
  return std::max({nu1, nu2, 1.0});
}

// Lateral profile of a plume from a line source spanning [u0, u1] whose sides
// have spread to a Gaussian σ: the source's top hat convolved with the Gaussian,
// ½·[erf((u − u0)/(√2σ)) − erf((u − u1)/(√2σ))]; 1 in the middle of a wide
// source, ½ at its ends.
double PlumeLateral(const Rect& r, double u, double sigma) {
  const double k = 1.0 / (std::sqrt(2.0) * sigma);
  return 0.5 * (std::erf((u - r.u0) * k) - std::erf((u - r.u1) * k));
}

// Coupling at the source of window w's plume (0 unless open or tilted). The
// exchange flow of a single-sided opening scales with its free area,
// Q = (C_d/3)·A·√(g·H·ΔT/T) (BS 5925:1991; CIBSE AM10), and the convective
// coupling of a surface to the stream grows sub-linearly with the flow: √opening.
double PlumeStrength(const FlowContext& m, const WindowSpec& w) {
  const auto& f = m.params.flow;
  const double opening = std::clamp(w.opening, 0.0, 1.0);
  if (w.state == WindowState::kOpen) return f.plume_open * std::sqrt(opening);
  if (w.state == WindowState::kTilted) return f.plume_tilted * std::sqrt(opening);
  return 0.0;
}

// Centre-line excess of the falling plume (1 at the source) after a fall x:
// a line plume's excess buoyancy decays as 1/x and a point plume's as x^(−5/3)
// (Morton, Taylor & Turner 1956; Lee & Emmons 1961; Turner, "Buoyancy effects in
// fluids", 1973, ch. 6). A source of width W behaves as a line plume for x ≪ W and
// as a point plume for x ≫ W: θ = x₀/(x₀ + x) · (1 + x/W)^(−2/3). The virtual
// origin x₀ is the forced-plume length of the inflow, longer for a wider opening.
double PlumeExcess(const FlowContext& m, const WindowSpec& w, double x) {
  const auto& f = m.params.flow;
  const double x0 = f.plume_origin_m * (0.5 + std::clamp(w.opening, 0.0, 1.0));
  return x0 / (x0 + x) * std::pow(1.0 + x / std::max(w.width, 0.05), -2.0 / 3.0);
}

// The plume below its source after a fall: C and T_e, σ growing linearly with the
// fall (entrainment: the plume's width grows as dσ/dx = plume_spread_rate).
AirStream PlumeFall(const FlowContext& m, const WindowSpec& w, double u, double fall) {
  const auto& f = m.params.flow;
  const double sigma = f.plume_sigma0_m + f.plume_spread_rate * fall;
  return {PlumeStrength(m, w) * PlumeExcess(m, w, fall) * PlumeLateral(WindowRect(w), u, sigma),
          m.t_e};
}

}  // namespace

double FlowGlass(const FlowContext& m, const WindowSpec& w, double u, double z) {
  const auto& p = m.params;
  const auto& f = p.flow;
  const Rect g = GlassRect(m, w);
  u = std::clamp(u, g.u0, g.u1);
  z = std::clamp(z, g.z0, g.z1);
  // Edge zone: the spacer's 2-D heat loss ψ·ΔT per metre of edge (ISO 10077-1:2017
  // Annex G, ψ of the glazing–frame junction; ISO 10077-2 for its computation),
  // of which the share psi_glass_share leaves through the glass surface, depresses
  // the surface temperature over the edge-of-glass zone (63.5 mm, ASHRAE Handbook —
  // Fundamentals, ch. 15) with a quadratic recovery Δf·(1 − d/L)². The amplitude
  // follows from ∫ΔT_s dd = R_si·share·ψ·ΔT: Δf = 3·R_si·share·ψ / L. The edges
  // add, so the corners are colder still (the 2-D corner effect).
  const double zone = f.edge_zone_m;
  const double amplitude = 3.0 * p.r_si * f.psi_glass_share * f.spacer_psi / zone;
  double deficit = 0.0;
  for (double d : {u - g.u0, g.u1 - u, z - g.z0, g.z1 - z}) {
    const double s = std::max(1.0 - std::max(d, 0.0) / zone, 0.0);
    deficit += amplitude * s * s;
  }
  // Vertical gradient: the cavity's convective cell sinks along the cold pane and
  // rises along the warm one, so the room-side pane is coldest at its foot and
  // warmest at its head, with steep ends and a flat middle (an S-curve
  // ½·sinh((ζ − ½)/δ)/sinh(1/(2δ)) of the relative height ζ, zero at mid height).
  // Its top-to-bottom difference, as a fraction of (T_i − T_si), is
  // gradient_gain·(1 − 1/Nu): the convective share of the cavity's heat transfer.
  const double nu = CavityNusselt(f.cavity_m, g.z1 - g.z0);
  const double delta = f.gradient_shape;
  const double curve = 0.5 * std::sinh((g.RelZ(z) - 0.5) / delta) / std::sinh(0.5 / delta);
  const double drop = w.glazing_u * p.r_si * (m.t_i - m.t_e);  // T_i − T_si at the centre
  const double f_glass = 1.0 - w.glazing_u * p.r_si - deficit;
  return m.t_e + f_glass * (m.t_i - m.t_e) + f.gradient_gain * (1.0 - 1.0 / nu) * drop * curve;
}

double FlowLeak(const FlowContext& m, int index, const WindowSpec& w, const WallCoords& c) {
  const auto& p = m.params;
  const auto& f = p.flow;
  const double severity = std::clamp(w.leak_severity, 0.0, 1.0);
  if (severity <= 0 || w.leak_edges.empty()) return 0.0;
  const Rect r = WindowRect(w);
  // Pressure across the crack (ASHRAE Handbook — Fundamentals 2021, ch. 16):
  // wind Δp_w = ½·ρ·C_p·v² plus stack Δp_s = ρ·g·(z_n − z)·ΔT/T with the neutral
  // plane z_n at mid room height. The wind term keeps Δp > 0 on every edge (every
  // leaking edge infiltrates); the stack term is taken at the design difference
  // stack_dt_k, so the weights do not depend on the room's temperatures.
  const double dp_wind = 0.5 * f.air_density * f.wind_cp * f.wind_speed_m_s * f.wind_speed_m_s;
  const double z_n = 0.5 * m.spec.size.z();
  double keep = 1.0;
  for (LeakEdge e : w.leak_edges) {
    const bool left_larger = LeftIsLargerU(w.wall);
    const bool vertical = e == LeakEdge::kLeft || e == LeakEdge::kRight;
    double along = c.u - r.u0, inward = 0, crack_z = e == LeakEdge::kTop ? r.z1 : r.z0, reach = 1;
    switch (e) {
      case LeakEdge::kTop:
        inward = r.z1 - c.z, reach = f.leak_top_reach;  // the cold jet falls down the pane
        break;
      case LeakEdge::kBottom:
        inward = c.z - r.z0, reach = f.leak_bottom_reach;  // it sinks away from the pane
        break;
      case LeakEdge::kLeft:
        inward = left_larger ? r.u1 - c.u : c.u - r.u0, reach = f.leak_side_reach;
        break;
      case LeakEdge::kRight:
        inward = left_larger ? c.u - r.u0 : r.u1 - c.u, reach = f.leak_side_reach;
        break;
    }
    if (vertical) along = c.z - r.z0, crack_z = std::clamp(c.z, r.z0, r.z1);
    inward = std::max(inward - p.frame_width_m, 0.0);  // from the sash–frame gap
    const double dp_stack = f.air_density * kGravity * (z_n - crack_z) * f.stack_dt_k / f.stack_t_k;
    const double dp = std::max(dp_wind + dp_stack, 0.05 * dp_wind);
    // Flow per metre of crack relative to a severity-1 crack at the wind pressure:
    // Q/L = C·Δp^n (C ∝ severity), with a slow seeded variation of the crack's
    // width along the edge (value noise on a leak_variation_m lattice).
    const std::uint64_t tag =
        kTagFlowLeak * 1024 + static_cast<std::uint64_t>(index) * 4 + static_cast<std::uint64_t>(e);
    const double variation =
        1.0 + f.leak_variation * ValueNoise(m.seed, tag, along / f.leak_variation_m, 0.5);
    const double q = severity * std::pow(dp / dp_wind, f.leak_exponent) * variation;
    // The infiltrating air attaches to the pane as a plane wall jet: its excess decays
    // as (1 + x/x₀)^(−1/2) (maximum velocity and excess of a plane wall jet, Glauert
    // 1956; Launder & Rodi 1983) and it ends at its penetration depth D ∝ Q/L (the
    // throw, Gaussian cut-off); the excess at the gap grows as √(Q/L).
    const double depth = std::max(f.leak_depth_m * reach * q, 1e-3);
    const double strength = std::min(f.leak_strength * std::sqrt(q), 0.95);
    const double x = inward / depth;
    if (x > 6.0) continue;  // exp(−36): nothing left
    const double cw = strength / std::sqrt(1.0 + inward / f.leak_origin_m) * std::exp(-x * x);
    keep *= 1.0 - std::clamp(cw, 0.0, 0.95);
  }
  return 1.0 - keep;
}

AirStream FlowPlume(const FlowContext& m, const WindowSpec& w, double u, double z) {
  const auto& f = m.params.flow;
  AirStream air{0.0, m.t_i};
  const double s = PlumeStrength(m, w);
  if (s <= 0) return air;
  const Rect r = WindowRect(w);
  const double at_source = s * PlumeLateral(r, u, f.plume_sigma0_m);
  if (w.state == WindowState::kOpen) {
    // Two-layer exchange through the casement: outdoor air flows in below the
    // neutral plane z_n, room air out above it, with the orifice velocity
    // v ∝ √|z − z_n| (Bernoulli on the hydrostatic pressure difference; BS 5925)
    // and a forced-convection coupling ∝ v^0.8, i.e. ∝ |z − z_n|^0.4. The layers meet
    // in a shear layer of thickness δ (plume_mixing × the opening's height): the
    // coupling is ∝ ((z − z_n)² + δ²)^0.2 and T_air passes from T_e to T_i as a tanh.
    const double h = r.z1 - r.z0;
    const double z_n = r.z0 + f.plume_neutral_plane * h;
    const double delta = std::max(f.plume_mixing * h, 1e-3);
    if (z > r.z1) return {at_source * std::exp(-(z - r.z1) / f.plume_head_decay_m), m.t_i};
    if (z >= r.z0) {
      const double span = z < z_n ? z_n - r.z0 : r.z1 - z_n;
      const double e = 0.5 * f.plume_velocity_exponent;
      const double coupling =
          std::pow(((z - z_n) * (z - z_n) + delta * delta) / (span * span + delta * delta), e);
      // The tanh rescaled to 0 at the sill and 1 at the head (continuous with the
      // plume below and the outflow above).
      auto layer = [&](double y) { return std::tanh((y - z_n) / delta); };
      const double share = (layer(z) - layer(r.z0)) / (layer(r.z1) - layer(r.z0));
      return {at_source * coupling, m.t_e + share * (m.t_i - m.t_e)};
    }
    return PlumeFall(m, w, u, r.z0 - z);  // the inflow spills over the sill and falls
  }
  // Tilted: the inflow enters over the sash top and falls as a plume down the
  // sash's room side and on down the wall below.
  if (z > r.z1) return {at_source * std::exp(-(z - r.z1) / f.plume_head_decay_m), m.t_e};
  return PlumeFall(m, w, u, r.z1 - z);
}

double FlowFloorPool(const FlowContext& m, const WindowSpec& w, const WallCoords& c) {
  const auto& f = m.params.flow;
  const double s = PlumeStrength(m, w);
  if (s <= 0) return 0.0;
  // The plume lands at the foot of the wall and spreads into the room as a
  // gravity current whose excess falls as 1/(1 + r/r₀) with the distance r from
  // the wall, while the plume's lateral spread continues along its path.
  const Rect r = WindowRect(w);
  const double fall = w.state == WindowState::kOpen ? r.z0 : r.z1;
  const double from_wall = std::max(-c.depth, 0.0);
  const double sigma = f.plume_sigma0_m + f.plume_spread_rate * (fall + from_wall);
  return f.plume_floor_share * s * PlumeExcess(m, w, fall) * PlumeLateral(r, c.u, sigma) /
         (1.0 + from_wall / f.plume_floor_m);
}

}  // namespace thermo::sim::internal
