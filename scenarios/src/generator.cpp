// The seeded random room generator: draws rooms from documented ranges with a
// portable RNG, redrawing (deterministically, capped) until ValidateRoom
// accepts. Values are rounded (lengths to 1 cm, angles to 0.1°, temperatures
// to 0.1 °C, fractions to 0.01) so the written scenario files stay readable.
#include "thermo/scenarios/generator.h"

#include <algorithm>
#include <cmath>

#include "scenario_internal.h"
#include "thermo/scenarios/scenario.h"

namespace thermo::scenarios {

namespace {

// The multiple of `step` (a power of ten below one) nearest to `value`, as the
// double nearest to that decimal, so files print it without binary noise.
double Clean(double value, double step) {
  const double inverse = std::round(1.0 / step);
  return std::round(value * inverse) / inverse;
}

struct WallRect {
  int wall;
  double u0, u1, z0, z1;
};

bool Overlaps(const std::vector<WallRect>& rects, const WallRect& r, double gap) {
  for (const WallRect& q : rects) {
    if (q.wall != r.wall) continue;
    if (r.u0 < q.u1 + gap && q.u0 < r.u1 + gap && r.z0 < q.z1 + gap && q.z0 < r.z1 + gap)
      return true;
  }
  return false;
}

sim::WindowState DrawState(const GeneratorRanges& g, PortableRng* rng) {
  const double weights[4] = {g.weight_closed, g.weight_open, g.weight_tilted, g.weight_damaged};
  const double total = weights[0] + weights[1] + weights[2] + weights[3];
  double x = rng->Uniform() * total;
  for (int i = 0; i < 4; ++i) {
    if (x < weights[i]) return static_cast<sim::WindowState>(i);
    x -= weights[i];
  }
  for (int i = 3; i >= 0; --i) {
    if (weights[i] > 0) return static_cast<sim::WindowState>(i);
  }
  return sim::WindowState::kClosed;
}

// The thermal family of room `room_seed` (MixSeed(suite seed, index)): one draw of
// its own stream, independent of the attempt, so a room's geometry and states are
// the same under every model_family_mix. An all-fingers mix draws nothing.
sim::ThermalFamily DrawFamily(const GeneratorRanges& g, std::uint64_t room_seed) {
  if (!(g.weight_flow > 0)) return sim::ThermalFamily::kFingers;
  if (!(g.weight_fingers > 0)) return sim::ThermalFamily::kFlow;
  constexpr std::uint64_t kFamilyStream = 0x66616d696c79ULL;  // "family"
  PortableRng rng(MixSeed(room_seed, kFamilyStream));
  return rng.Uniform() * (g.weight_fingers + g.weight_flow) < g.weight_fingers
             ? sim::ThermalFamily::kFingers
             : sim::ThermalFamily::kFlow;
}

// Distance from the point p (room frame, floor plan) to a wall's interior face.
double WallDistance(const sim::RoomSpec& s, sim::WallSide side, const Eigen::Vector3d& p) {
  switch (side) {
    case sim::WallSide::kSouth:
      return p.y();
    case sim::WallSide::kEast:
      return s.size.x() - p.x();
    case sim::WallSide::kNorth:
      return s.size.y() - p.y();
    case sim::WallSide::kWest:
      break;
  }
  return p.x();
}

// station_window_wall_distance_m: moves station 0 perpendicular to the wall of
// a window (drawn from `geo`) so that it stands the drawn distance from that
// wall. False when the distance does not fit the room (≥ 0.3 m from the
// opposite wall) or another window wall is nearer. Draws nothing when unset.
bool PlaceFirstStation(const GeneratorRanges& g, PortableRng* geo, sim::RoomSpec* spec) {
  const RangeD r = g.station_window_wall_distance_m;
  if (r.lo == 0.0 && r.hi == 0.0) return true;
  if (spec->windows.empty() || spec->stations.empty()) return false;
  const double d = Clean(geo->Uniform(r.lo, r.hi), 0.01);
  const int pick = geo->Int(0, static_cast<int>(spec->windows.size()) - 1);
  const sim::WallSide side = spec->windows[static_cast<std::size_t>(pick)].wall;
  Eigen::Vector3d& p = spec->stations[0].position;
  const bool along_y = side == sim::WallSide::kSouth || side == sim::WallSide::kNorth;
  const double span = along_y ? spec->size.y() : spec->size.x();
  if (d > span - 0.3) return false;
  const bool far_side = side == sim::WallSide::kEast || side == sim::WallSide::kNorth;
  (along_y ? p.y() : p.x()) = Clean(far_side ? span - d : d, 0.01);
  for (const sim::WindowSpec& w : spec->windows) {
    if (WallDistance(*spec, w.wall, p) < d - 1e-9) return false;
  }
  return true;
}

// Size, yaw and temperatures from `rng`, the wall, facade and camera noise
// from `geo`, in this order.
void DrawShellAndClimate(const GeneratorRanges& g, PortableRng* rng, PortableRng* geo,
                         sim::RoomSpec* spec) {
  sim::RoomSpec& s = *spec;
  s.size = Eigen::Vector3d(Clean(rng->Uniform(g.size_x.lo, g.size_x.hi), 0.01),
                           Clean(rng->Uniform(g.size_y.lo, g.size_y.hi), 0.01),
                           Clean(rng->Uniform(g.size_z.lo, g.size_z.hi), 0.01));
  s.yaw_deg = Clean(rng->Uniform(g.yaw_deg.lo, g.yaw_deg.hi), 0.1);
  s.indoor_c = Clean(rng->Uniform(g.indoor_c.lo, g.indoor_c.hi), 0.1);
  const double dt = Clean(rng->Uniform(g.delta_t_k.lo, g.delta_t_k.hi), 0.1);
  const bool cooling = rng->Uniform() < g.cooling_fraction;
  s.outdoor_c = Clean(cooling ? s.indoor_c + dt : s.indoor_c - dt, 0.1);
  s.wall_thickness = Clean(geo->Uniform(g.wall_thickness.lo, g.wall_thickness.hi), 0.01);
  s.facade_distance = Clean(geo->Uniform(g.facade_distance.lo, g.facade_distance.hi), 0.01);
  s.camera.netd_k = Clean(geo->Uniform(g.camera_netd_k.lo, g.camera_netd_k.hi), 0.001);
}

// A window's state and, by state, its opening or its leak severity and
// edges, from `rng`.
void DrawWindowState(const GeneratorRanges& g, PortableRng* rng, sim::WindowSpec* window) {
  sim::WindowSpec& w = *window;
  w.state = DrawState(g, rng);
  w.glazing_u = Clean(rng->Uniform(g.glazing_u.lo, g.glazing_u.hi), 0.01);
  if (w.state == sim::WindowState::kOpen || w.state == sim::WindowState::kTilted) {
    w.opening = std::max(0.01, Clean(rng->Uniform(g.opening.lo, g.opening.hi), 0.01));
  }
  if (w.state == sim::WindowState::kDamaged) {
    w.leak_severity =
        std::max(0.01, Clean(rng->Uniform(g.leak_severity.lo, g.leak_severity.hi), 0.01));
    std::vector<sim::LeakEdge> edges = {sim::LeakEdge::kTop, sim::LeakEdge::kBottom,
                                        sim::LeakEdge::kLeft, sim::LeakEdge::kRight};
    // Partial Fisher–Yates with our own integer draws.
    const int n_edges = rng->Int(g.leak_edges.lo, g.leak_edges.hi);
    for (int e = 0; e < n_edges; ++e) std::swap(edges[e], edges[rng->Int(e, 3)]);
    edges.resize(static_cast<std::size_t>(n_edges));
    std::sort(edges.begin(), edges.end());
    w.leak_edges = edges;
  }
}

// One placement try of a window on `wall` (of the given length): its
// rectangle from `rng`, a French door from `geo`; when it fits (large enough,
// clear of `rects`) its state too, and true.
bool TryDrawWindow(const GeneratorRanges& g, PortableRng* rng, PortableRng* geo,
                   const sim::RoomSpec& s, int wall, double length,
                   const std::vector<WallRect>& rects, sim::WindowSpec* window, WallRect* placed) {
  sim::WindowSpec& w = *window;
  w.wall = static_cast<sim::WallSide>(wall);
  w.width = Clean(std::min(rng->Uniform(g.window_width.lo, g.window_width.hi), length - 0.4), 0.01);
  w.height =
      Clean(std::min(rng->Uniform(g.window_height.lo, g.window_height.hi), s.size.z() - 0.4), 0.01);
  w.sill = Clean(std::min(rng->Uniform(g.sill.lo, g.sill.hi), s.size.z() - w.height - 0.15), 0.01);
  w.offset = Clean(rng->Uniform(0.2, std::max(0.2, length - w.width - 0.2)), 0.01);
  if (geo->Uniform() < g.french_door_fraction) {  // a French door: from the floor, tall
    w.sill = 0.0;
    w.height = Clean(
        std::min(geo->Uniform(g.french_door_height.lo, g.french_door_height.hi), s.size.z() - 0.1),
        0.01);
  }
  const WallRect rect{wall, w.offset, w.offset + w.width, w.sill, w.sill + w.height};
  if (w.width < 0.2 || w.height < 0.2 || w.sill < 0 || Overlaps(rects, rect, g.window_gap_m))
    return false;
  DrawWindowState(g, rng, &w);
  *placed = rect;
  return true;
}

// Windows, wall by wall, each with a few placement tries, cut to
// windows_total.hi and named w1, w2, ...; their rectangles go to *rects.
// False with *why when fewer than windows_total.lo fit.
bool DrawWindows(const GeneratorRanges& g, PortableRng* rng, PortableRng* geo, sim::RoomSpec* spec,
                 std::vector<WallRect>* rects, std::string* why) {
  sim::RoomSpec& s = *spec;
  for (int wall = 0; wall < 4; ++wall) {
    const double length = internal::WallLength(s, static_cast<sim::WallSide>(wall));
    const int count = rng->Int(g.windows_per_wall.lo, g.windows_per_wall.hi);
    for (int k = 0; k < count; ++k) {
      for (int attempt = 0; attempt < 20; ++attempt) {
        sim::WindowSpec w;
        WallRect rect{};
        if (!TryDrawWindow(g, rng, geo, s, wall, length, *rects, &w, &rect)) continue;
        rects->push_back(rect);
        s.windows.push_back(w);
        break;
      }
    }
  }
  if (static_cast<int>(s.windows.size()) > g.windows_total.hi) {
    s.windows.resize(static_cast<std::size_t>(g.windows_total.hi));
    rects->resize(s.windows.size());
  }
  if (static_cast<int>(s.windows.size()) < g.windows_total.lo) {
    *why = "fewer windows than ranges.windows_total.lo fit on the walls";
    return false;
  }
  for (std::size_t i = 0; i < s.windows.size(); ++i) s.windows[i].id = "w" + std::to_string(i + 1);
  return true;
}

// Heaters from `rng`: under a window when one has room below it, else
// anywhere free of *rects (each placed heater's rectangle is added).
void DrawHeaters(const GeneratorRanges& g, PortableRng* rng, sim::RoomSpec* spec,
                 std::vector<WallRect>* rects) {
  sim::RoomSpec& s = *spec;
  const int heaters = rng->Int(g.heaters.lo, g.heaters.hi);
  for (int h = 0; h < heaters; ++h) {
    for (int attempt = 0; attempt < 20; ++attempt) {
      sim::ObjectSpec o;
      o.kind = sim::ObjectKind::kHeater;
      o.sill = Clean(rng->Uniform(0.1, 0.2), 0.01);
      o.height = Clean(rng->Uniform(0.4, 0.6), 0.01);
      o.temp_c = Clean(rng->Uniform(g.heater_temp_c.lo, g.heater_temp_c.hi), 0.1);
      const bool under_window = !s.windows.empty() && rng->Uniform() < 0.6;
      if (under_window) {
        const sim::WindowSpec& w = s.windows[static_cast<std::size_t>(
            rng->Int(0, static_cast<int>(s.windows.size()) - 1))];
        o.wall = w.wall;
        o.width = Clean(std::max(0.3, w.width - 0.2), 0.01);
        o.offset = Clean(w.offset + 0.5 * (w.width - o.width), 0.01);
      } else {
        o.wall = static_cast<sim::WallSide>(rng->Int(0, 3));
        const double length = internal::WallLength(s, o.wall);
        o.width = Clean(std::min(rng->Uniform(0.6, 1.4), length - 0.4), 0.01);
        o.offset = Clean(rng->Uniform(0.2, std::max(0.2, length - o.width - 0.2)), 0.01);
      }
      const WallRect rect{static_cast<int>(o.wall), o.offset, o.offset + o.width, o.sill,
                          o.sill + o.height};
      if (o.width < 0.1 || Overlaps(*rects, rect, 0.05)) continue;
      rects->push_back(rect);
      s.objects.push_back(o);
      break;
    }
  }
}

// Scanner stations from `rng`, station_wall_clearance_m away from the walls.
void DrawStations(const GeneratorRanges& g, PortableRng* rng, sim::RoomSpec* spec) {
  sim::RoomSpec& s = *spec;
  const int stations = rng->Int(g.stations.lo, g.stations.hi);
  for (int i = 0; i < stations; ++i) {
    sim::StationSpec st;
    const double mx = std::min(g.station_wall_clearance_m, 0.5 * s.size.x() - 0.05),
                 my = std::min(g.station_wall_clearance_m, 0.5 * s.size.y() - 0.05);
    st.position = Eigen::Vector3d(Clean(rng->Uniform(mx, s.size.x() - mx), 0.01),
                                  Clean(rng->Uniform(my, s.size.y() - my), 0.01),
                                  Clean(rng->Uniform(1.0, std::min(1.6, s.size.z() - 0.3)), 0.01));
    st.yaw_deg = Clean(rng->Uniform(0.0, 360.0), 0.1);
    s.stations.push_back(st);
  }
}

// One placement try of a clutter box from `rng`: true with *box when it fits
// the room and keeps clear of every station.
bool TryDrawBox(const GeneratorRanges& g, PortableRng* rng, const sim::RoomSpec& s,
                sim::ObjectSpec* box) {
  sim::ObjectSpec& o = *box;
  o.kind = sim::ObjectKind::kBox;
  o.size = Eigen::Vector3d(
      Clean(std::min(rng->Uniform(g.clutter_size.lo, g.clutter_size.hi), 0.5 * s.size.x()), 0.01),
      Clean(std::min(rng->Uniform(g.clutter_size.lo, g.clutter_size.hi), 0.5 * s.size.y()), 0.01),
      Clean(std::min(rng->Uniform(g.clutter_height.lo, g.clutter_height.hi), s.size.z() - 0.1),
            0.01));
  o.yaw_deg = rng->Uniform() < 0.7 ? 0.0 : Clean(rng->Uniform(0.0, 90.0), 0.1);
  const double yaw = o.yaw_deg * 3.14159265358979323846 / 180.0;
  const double c = std::abs(std::cos(yaw)), sn = std::abs(std::sin(yaw));
  const double hx = 0.5 * (c * o.size.x() + sn * o.size.y()) + 0.06;
  const double hy = 0.5 * (sn * o.size.x() + c * o.size.y()) + 0.06;
  if (2 * hx >= s.size.x() || 2 * hy >= s.size.y()) return false;
  o.center = Eigen::Vector3d(Clean(rng->Uniform(hx, s.size.x() - hx), 0.01),
                             Clean(rng->Uniform(hy, s.size.y() - hy), 0.01), 0.5 * o.size.z());
  o.temp_c =
      Clean(s.indoor_c + rng->Uniform(g.clutter_temp_offset_k.lo, g.clutter_temp_offset_k.hi), 0.1);
  bool clear = true;
  for (const sim::StationSpec& st : s.stations) {
    if (std::abs(st.position.x() - o.center.x()) < hx + 0.4 &&
        std::abs(st.position.y() - o.center.y()) < hy + 0.4)
      clear = false;
  }
  return clear;
}

// Clutter boxes from `rng`, each with a few placement tries (TryDrawBox).
void DrawClutter(const GeneratorRanges& g, PortableRng* rng, sim::RoomSpec* spec) {
  const int boxes = rng->Int(g.clutter.lo, g.clutter.hi);
  for (int b = 0; b < boxes; ++b) {
    for (int attempt = 0; attempt < 20; ++attempt) {
      sim::ObjectSpec o;
      if (!TryDrawBox(g, rng, *spec, &o)) continue;
      spec->objects.push_back(o);
      break;
    }
  }
}

// One attempt: a room drawn from the ranges; may be invalid (the caller checks).
// `geo` is the geometry-and-sensor stream: every draw of the keys that follow
// min_wall_view_fraction in GeneratorRanges comes from it, none from `rng`.
bool DrawRoom(const GeneratorRanges& g, PortableRng* rng, PortableRng* geo, sim::RoomSpec* spec,
              std::string* why) {
  sim::RoomSpec& s = *spec;
  DrawShellAndClimate(g, rng, geo, &s);
  std::vector<WallRect> rects;
  if (!DrawWindows(g, rng, geo, &s, &rects, why)) return false;
  DrawHeaters(g, rng, &s, &rects);
  // Stations, away from the walls, then clutter that keeps clear of them.
  DrawStations(g, rng, &s);
  if (!PlaceFirstStation(g, geo, &s)) {
    *why =
        "ranges.station_window_wall_distance_m: the drawn distance does not fit the room, or "
        "another window wall is nearer";
    return false;
  }
  DrawClutter(g, rng, &s);
  if (s.stations.size() > 1) {
    s.pose_noise_translation_m =
        Clean(rng->Uniform(g.pose_noise_translation_m.lo, g.pose_noise_translation_m.hi), 0.001);
    s.pose_noise_rotation_deg =
        Clean(rng->Uniform(g.pose_noise_rotation_deg.lo, g.pose_noise_rotation_deg.hi), 0.01);
  }
  s.scanner.step_deg = Clean(rng->Uniform(g.scanner_step_deg.lo, g.scanner_step_deg.hi), 0.01);
  return true;
}

bool CheckRange(const std::string& key, RangeD r, double lo, double hi, std::string* error) {
  if (std::isfinite(r.lo) && std::isfinite(r.hi) && r.lo <= r.hi && r.lo >= lo && r.hi <= hi)
    return true;
  *error = "key 'ranges." + key + "': must be [lo, hi] with " + internal::FormatDouble(lo) +
           " <= lo <= hi <= " + internal::FormatDouble(hi) + " (got [" +
           internal::FormatDouble(r.lo) + ", " + internal::FormatDouble(r.hi) + "])";
  return false;
}

bool CheckRange(const std::string& key, RangeI r, int lo, int hi, std::string* error) {
  if (r.lo <= r.hi && r.lo >= lo && r.hi <= hi) return true;
  *error = "key 'ranges." + key + "': must be [lo, hi] whole numbers with " + std::to_string(lo) +
           " <= lo <= hi <= " + std::to_string(hi) + " (got [" + std::to_string(r.lo) + ", " +
           std::to_string(r.hi) + "])";
  return false;
}

// The parameters (t_in, t_out) ⊂ [0, 1] of the part of segment a→b inside the
// box's floor footprint, or false when the segment misses it.
bool SegmentThroughFootprint(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                             const sim::ObjectSpec& box, double* t_in, double* t_out) {
  const double yaw = box.yaw_deg * 3.14159265358979323846 / 180.0;
  const double c = std::cos(yaw), sn = std::sin(yaw);
  // Into the box frame: rotate by −yaw about its centre.
  auto local = [&](const Eigen::Vector2d& p) {
    const Eigen::Vector2d d = p - box.center.head<2>();
    return Eigen::Vector2d(c * d.x() + sn * d.y(), -sn * d.x() + c * d.y());
  };
  const Eigen::Vector2d p0 = local(a), dir = local(b) - p0;
  double lo = 0.0, hi = 1.0;
  for (int k = 0; k < 2; ++k) {
    const double half = 0.5 * box.size[k];
    if (std::abs(dir[k]) < 1e-12) {
      if (std::abs(p0[k]) > half) return false;
      continue;
    }
    double t0 = (-half - p0[k]) / dir[k], t1 = (half - p0[k]) / dir[k];
    if (t0 > t1) std::swap(t0, t1);
    lo = std::max(lo, t0);
    hi = std::min(hi, t1);
    if (lo > hi) return false;
  }
  *t_in = lo;
  *t_out = hi;
  return true;
}

}  // namespace

std::array<double, 4> WallViewFractions(const sim::RoomSpec& spec, double min_visible_height_m) {
  constexpr int kSamples = 64;
  const double deg = 3.14159265358979323846 / 180.0;
  const double tan_up = std::tan(spec.scanner.elevation_max_deg * deg);
  const double tan_down = std::tan(spec.scanner.elevation_min_deg * deg);
  const double height = spec.size.z();
  std::array<double, 4> fractions{};
  for (int wall = 0; wall < 4; ++wall) {
    const sim::WallSide side = static_cast<sim::WallSide>(wall);
    const double length = internal::WallLength(spec, side);
    int seen = 0;
    for (int i = 0; i < kSamples; ++i) {
      const double u = (i + 0.5) / kSamples * length;
      // The sample on the wall's interior face; u runs along +x (south,
      // north) or +y (east, west) as the scenario's offsets do.
      Eigen::Vector2d p;
      switch (side) {
        case sim::WallSide::kSouth:
          p = {u, 0.0};
          break;
        case sim::WallSide::kEast:
          p = {spec.size.x(), u};
          break;
        case sim::WallSide::kNorth:
          p = {u, spec.size.y()};
          break;
        case sim::WallSide::kWest:
          p = {0.0, u};
          break;
      }
      bool visible = false;
      for (const sim::StationSpec& st : spec.stations) {
        const Eigen::Vector2d s2 = st.position.head<2>();
        const double z = st.position.z();
        const double distance = (p - s2).norm();
        if (distance < 1e-9) continue;
        // Visible heights on the wall at p: within the mirror's sweep and
        // the room, above every box's grazing ray.
        double lo = std::max(0.0, z + distance * tan_down);
        const double hi = std::min(height, z + distance * tan_up);
        for (const sim::ObjectSpec& o : spec.objects) {
          if (o.kind != sim::ObjectKind::kBox) continue;
          double t_in = 0.0, t_out = 0.0;
          if (!SegmentThroughFootprint(s2, p, o, &t_in, &t_out)) continue;
          const double top = o.center.z() + 0.5 * o.size.z();
          // A box taller than the scanner binds at its near edge, a lower one
          // at its far edge (the ray must clear the whole top face).
          const double d = std::max(1e-9, (top >= z ? t_in : t_out) * distance);
          lo = std::max(lo, z + (top - z) * distance / d);
        }
        if (hi - lo >= min_visible_height_m) {
          visible = true;
          break;
        }
      }
      seen += visible ? 1 : 0;
    }
    fractions[static_cast<std::size_t>(wall)] = static_cast<double>(seen) / kSamples;
  }
  return fractions;
}

int PortableRng::Int(int lo, int hi) {
  const std::uint64_t span = static_cast<std::uint64_t>(static_cast<std::int64_t>(hi) - lo) + 1;
  const int value =
      lo + static_cast<int>(static_cast<std::uint64_t>(Uniform() * static_cast<double>(span)));
  return std::min(value, hi);
}

std::uint64_t MixSeed(std::uint64_t a, std::uint64_t b) {
  auto splitmix = [](std::uint64_t z) {
    z += 0x9e3779b97f4a7c15ULL;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  };
  return splitmix(a ^ splitmix(b));
}

bool ValidateRanges(const GeneratorRanges& g, std::string* error) {
  std::string local;
  if (error == nullptr) error = &local;
  const double weights[4] = {g.weight_closed, g.weight_open, g.weight_tilted, g.weight_damaged};
  for (double w : weights) {
    if (!std::isfinite(w) || w < 0) {
      *error = "key 'ranges.state_mix': weights must be finite and >= 0";
      return false;
    }
  }
  if (!(weights[0] + weights[1] + weights[2] + weights[3] > 0)) {
    *error = "key 'ranges.state_mix': at least one weight must be > 0";
    return false;
  }
  if (!std::isfinite(g.weight_fingers) || !std::isfinite(g.weight_flow) || g.weight_fingers < 0 ||
      g.weight_flow < 0 || !(g.weight_fingers + g.weight_flow > 0)) {
    *error =
        "key 'ranges.model_family_mix': weights of fingers and flow must be finite and >= 0, "
        "at least one > 0";
    return false;
  }
  if (!(g.cooling_fraction >= 0 && g.cooling_fraction <= 1)) {
    *error = "key 'ranges.cooling_fraction': must be in [0, 1] (got " +
             internal::FormatDouble(g.cooling_fraction) + ")";
    return false;
  }
  if (!(g.min_wall_view_fraction >= 0 && g.min_wall_view_fraction <= 1)) {
    *error = "key 'ranges.min_wall_view_fraction': must be in [0, 1] (got " +
             internal::FormatDouble(g.min_wall_view_fraction) + ")";
    return false;
  }
  if (!(g.station_wall_clearance_m >= 0.3 && g.station_wall_clearance_m <= 5)) {
    *error = "key 'ranges.station_wall_clearance_m': must be in [0.3, 5] m (got " +
             internal::FormatDouble(g.station_wall_clearance_m) + ")";
    return false;
  }
  if (!(g.window_gap_m >= 0 && g.window_gap_m <= 5)) {
    *error = "key 'ranges.window_gap_m': must be in [0, 5] m (got " +
             internal::FormatDouble(g.window_gap_m) + ")";
    return false;
  }
  if (!(g.french_door_fraction >= 0 && g.french_door_fraction <= 1)) {
    *error = "key 'ranges.french_door_fraction': must be in [0, 1] (got " +
             internal::FormatDouble(g.french_door_fraction) + ")";
    return false;
  }
  const bool no_facade = g.facade_distance.lo == 0.0 && g.facade_distance.hi == 0.0;
  if (!no_facade && !CheckRange("facade_distance", g.facade_distance, 1.0, 1000.0, error)) {
    *error += "; or [0, 0] for no facade";
    return false;
  }
  const RangeD sd = g.station_window_wall_distance_m;
  if (!(sd.lo == 0.0 && sd.hi == 0.0) &&
      !CheckRange("station_window_wall_distance_m", sd, 0.3, 50.0, error)) {
    *error += "; or [0, 0] for not set";
    return false;
  }
  if (g.windows_total.lo > 4 * g.windows_per_wall.hi) {
    *error = "key 'ranges.windows_total': lo " + std::to_string(g.windows_total.lo) +
             " cannot be reached with at most " + std::to_string(g.windows_per_wall.hi) +
             " windows per wall";
    return false;
  }
  return CheckRange("size_x", g.size_x, 2.0, 100.0, error) &&
         CheckRange("size_y", g.size_y, 2.0, 100.0, error) &&
         CheckRange("size_z", g.size_z, 2.0, 20.0, error) &&
         CheckRange("yaw_deg", g.yaw_deg, -360.0, 360.0, error) &&
         CheckRange("windows_per_wall", g.windows_per_wall, 0, 8, error) &&
         CheckRange("windows_total", g.windows_total, 0, 32, error) &&
         CheckRange("window_width", g.window_width, 0.2, 10.0, error) &&
         CheckRange("window_height", g.window_height, 0.2, 10.0, error) &&
         CheckRange("sill", g.sill, 0.0, 10.0, error) &&
         CheckRange("glazing_u", g.glazing_u, 0.1, 7.0, error) &&
         CheckRange("opening", g.opening, 0.01, 1.0, error) &&
         CheckRange("leak_severity", g.leak_severity, 0.01, 1.0, error) &&
         CheckRange("leak_edges", g.leak_edges, 1, 4, error) &&
         CheckRange("clutter", g.clutter, 0, 100, error) &&
         CheckRange("clutter_size", g.clutter_size, 0.05, 10.0, error) &&
         CheckRange("clutter_height", g.clutter_height, 0.05, 10.0, error) &&
         CheckRange("clutter_temp_offset_k", g.clutter_temp_offset_k, -50.0, 50.0, error) &&
         CheckRange("heaters", g.heaters, 0, 8, error) &&
         CheckRange("heater_temp_c", g.heater_temp_c, -30.0, 150.0, error) &&
         CheckRange("indoor_c", g.indoor_c, -30.0, 50.0, error) &&
         CheckRange("delta_t_k", g.delta_t_k, 0.0, 40.0, error) &&
         CheckRange("stations", g.stations, 1, 16, error) &&
         CheckRange("pose_noise_translation_m", g.pose_noise_translation_m, 0.0, 1.0, error) &&
         CheckRange("pose_noise_rotation_deg", g.pose_noise_rotation_deg, 0.0, 30.0, error) &&
         CheckRange("scanner_step_deg", g.scanner_step_deg, 0.01, 5.0, error) &&
         CheckRange("wall_thickness", g.wall_thickness, 0.05, 1.0, error) &&
         CheckRange("french_door_height", g.french_door_height, 0.2, 10.0, error) &&
         CheckRange("camera_netd_k", g.camera_netd_k, 0.0, 5.0, error) &&
         CheckRange("max_attempts", RangeI{g.max_attempts, g.max_attempts}, 1, 10000, error);
}

namespace internal {

namespace {

// The keys of `ranges` bound to their fields of *g: [lo, hi] pairs of
// decimals and of whole numbers, and single numbers.
struct RangeFields {
  std::vector<std::pair<std::string, RangeD*>> reals;
  std::vector<std::pair<std::string, RangeI*>> ints;
  std::vector<std::pair<std::string, double*>> scalars;
};

RangeFields RangeFieldsOf(GeneratorRanges* g) {
  RangeFields f;
  f.reals = {{"size_x", &g->size_x},
             {"size_y", &g->size_y},
             {"size_z", &g->size_z},
             {"yaw_deg", &g->yaw_deg},
             {"window_width", &g->window_width},
             {"window_height", &g->window_height},
             {"sill", &g->sill},
             {"glazing_u", &g->glazing_u},
             {"opening", &g->opening},
             {"leak_severity", &g->leak_severity},
             {"clutter_size", &g->clutter_size},
             {"clutter_height", &g->clutter_height},
             {"clutter_temp_offset_k", &g->clutter_temp_offset_k},
             {"heater_temp_c", &g->heater_temp_c},
             {"indoor_c", &g->indoor_c},
             {"delta_t_k", &g->delta_t_k},
             {"pose_noise_translation_m", &g->pose_noise_translation_m},
             {"pose_noise_rotation_deg", &g->pose_noise_rotation_deg},
             {"scanner_step_deg", &g->scanner_step_deg},
             {"wall_thickness", &g->wall_thickness},
             {"facade_distance", &g->facade_distance},
             {"french_door_height", &g->french_door_height},
             {"camera_netd_k", &g->camera_netd_k},
             {"station_window_wall_distance_m", &g->station_window_wall_distance_m}};
  f.ints = {{"windows_per_wall", &g->windows_per_wall},
            {"windows_total", &g->windows_total},
            {"leak_edges", &g->leak_edges},
            {"clutter", &g->clutter},
            {"heaters", &g->heaters},
            {"stations", &g->stations}};
  f.scalars = {{"cooling_fraction", &g->cooling_fraction},
               {"min_wall_view_fraction", &g->min_wall_view_fraction},
               {"station_wall_clearance_m", &g->station_wall_clearance_m},
               {"window_gap_m", &g->window_gap_m},
               {"french_door_fraction", &g->french_door_fraction}};
  return f;
}

// The [lo, hi] pairs present in node, decimals then whole numbers.
bool ReadRangePairs(Reader* r, const YAML::Node& node, const std::string& path,
                    const RangeFields& fields) {
  for (const auto& [key, out] : fields.reals) {
    if (!node[key]) continue;
    double v[2];
    if (!r->Numbers(node[key], path + "." + key, 2, "[lo, hi], two numbers", v)) return false;
    *out = {v[0], v[1]};
  }
  for (const auto& [key, out] : fields.ints) {
    if (!node[key]) continue;
    const YAML::Node seq = node[key];
    const std::string k = path + "." + key;
    if (!seq.IsSequence() || seq.size() != 2) {
      return r->Fail(seq, k, "must be [lo, hi], two whole numbers (got " + Describe(seq) + ")");
    }
    if (!r->Int(seq[0], k, &out->lo) || !r->Int(seq[1], k, &out->hi)) return false;
  }
  return true;
}

// state_mix and model_family_mix when present: the listed weights replace
// the default mix, unlisted ones get weight 0.
bool ReadMixes(Reader* r, const YAML::Node& node, const std::string& path, GeneratorRanges* g) {
  if (node["state_mix"]) {
    const YAML::Node mix = node["state_mix"];
    const std::string k = path + ".state_mix";
    if (!r->Keys(mix, k, {"closed", "open", "tilted", "damaged"})) return false;
    double* weights[4] = {&g->weight_closed, &g->weight_open, &g->weight_tilted,
                          &g->weight_damaged};
    const char* names[4] = {"closed", "open", "tilted", "damaged"};
    for (int i = 0; i < 4; ++i) {
      *weights[i] = 0.0;
      if (mix[names[i]] && !r->Number(mix[names[i]], k + "." + names[i], weights[i])) return false;
    }
  }
  if (node["model_family_mix"]) {
    const YAML::Node mix = node["model_family_mix"];
    const std::string k = path + ".model_family_mix";
    if (!r->Keys(mix, k, {"fingers", "flow"})) return false;
    g->weight_fingers = 0.0;
    g->weight_flow = 0.0;
    if (mix["fingers"] && !r->Number(mix["fingers"], k + ".fingers", &g->weight_fingers))
      return false;
    if (mix["flow"] && !r->Number(mix["flow"], k + ".flow", &g->weight_flow)) return false;
  }
  return true;
}

// Fails with ValidateRanges' message, pointing at the offending key under
// `path` when the message names one.
bool FailRanges(Reader* r, const std::string& path, const std::string& message) {
  const std::size_t a = message.find("'ranges.");
  std::string key = path;
  if (a != std::string::npos) {
    const std::size_t b = message.find('\'', a + 1);
    key = path + message.substr(a + 7, b - a - 7);
  }
  const std::size_t colon = message.find("': ");
  return r->FailAt(key, colon != std::string::npos ? message.substr(colon + 3) : message);
}

}  // namespace

bool ReadRanges(Reader* r, const YAML::Node& node, const std::string& path, GeneratorRanges* g) {
  if (node.IsNull()) return true;
  const RangeFields fields = RangeFieldsOf(g);
  std::vector<std::string> allowed = {"state_mix", "model_family_mix", "max_attempts"};
  for (const auto& item : fields.scalars) allowed.push_back(item.first);
  for (const auto& item : fields.reals) allowed.push_back(item.first);
  for (const auto& item : fields.ints) allowed.push_back(item.first);
  if (!r->Keys(node, path, allowed)) return false;
  if (!ReadRangePairs(r, node, path, fields) || !ReadMixes(r, node, path, g)) return false;
  for (const auto& [key, out] : fields.scalars) {
    if (node[key] && !r->Number(node[key], path + "." + key, out)) return false;
  }
  if (node["max_attempts"] &&
      !r->Int(node["max_attempts"], path + ".max_attempts", &g->max_attempts))
    return false;
  std::string message;
  if (!ValidateRanges(*g, &message)) return FailRanges(r, path, message);
  return true;
}

}  // namespace internal

bool ParseGeneratorRanges(const std::string& yaml_text, const std::string& where,
                          GeneratorRanges* ranges, std::string* error) {
  std::string local;
  if (error == nullptr) error = &local;
  GeneratorRanges parsed;
  if (!yaml_text.empty()) {
    YAML::Node node;
    if (!internal::LoadYaml(yaml_text, where, &node, error)) return false;
    internal::MarkTable marks;
    marks.filename = where;
    internal::Reader reader(&marks);
    try {
      if (node.IsDefined() && !node.IsNull() &&
          !internal::ReadRanges(&reader, node, "ranges", &parsed)) {
        *error = reader.error();
        return false;
      }
    } catch (const std::exception& e) {
      *error = where + ": cannot read ranges: " + e.what();
      return false;
    }
  }
  if (!ValidateRanges(parsed, error)) {
    *error = where + ": " + *error;
    return false;
  }
  *ranges = parsed;
  return true;
}

bool GenerateRoom(const GeneratorRanges& ranges, std::uint64_t seed, int index,
                  const std::string& name, sim::RoomSpec* spec, std::string* error) {
  std::string local;
  if (error == nullptr) error = &local;
  if (!ValidateRanges(ranges, error)) return false;
  std::string last_error = "no attempt made";
  const std::uint64_t room_seed = MixSeed(seed, static_cast<std::uint64_t>(index));
  for (int attempt = 0; attempt < ranges.max_attempts; ++attempt) {
    const std::uint64_t attempt_seed = MixSeed(room_seed, static_cast<std::uint64_t>(attempt));
    PortableRng rng(attempt_seed);
    PortableRng geo(MixSeed(attempt_seed, kGeometryStream));
    sim::RoomSpec draw;
    draw.name = name;
    draw.seed = rng.Next();
    if (!DrawRoom(ranges, &rng, &geo, &draw, &last_error)) continue;
    if (ranges.min_wall_view_fraction > 0) {
      const std::array<double, 4> view = WallViewFractions(draw);
      const auto worst = std::min_element(view.begin(), view.end());
      if (*worst < ranges.min_wall_view_fraction) {
        last_error = std::string("the ") +
                     sim::ToString(static_cast<sim::WallSide>(worst - view.begin())) +
                     " wall is in view over only " + internal::FormatDouble(*worst) +
                     " of its length (ranges.min_wall_view_fraction " +
                     internal::FormatDouble(ranges.min_wall_view_fraction) + ")";
        continue;
      }
    }
    if (ValidateRoom(draw, &last_error)) {
      draw.thermal_family = DrawFamily(ranges, room_seed);
      *spec = std::move(draw);
      return true;
    }
  }
  *error = "generated room " + std::to_string(index) + " ('" + name + "'): no valid room in " +
           std::to_string(ranges.max_attempts) + " draws; last problem: " + last_error;
  return false;
}

}  // namespace thermo::scenarios
