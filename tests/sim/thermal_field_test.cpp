// Tests of sim/src/thermal_field.cpp: the U-value formula at pane centres and
// mid-walls (docs/physics-families.md examples), its reversal in the cooling season, thermal
// bridges, heater plumes, the smooth air stream of open windows (falling cold air
// below, continuous over sash, reveal and wall) and the sharp-sided, rough, seeded
// cold fingers of damaged windows.
#include "thermo/sim/thermal_field.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace thermo::sim {
namespace {

// A 6 × 4.5 × 3 m room with one window on the south wall (x 2.0…3.4, z 0.9…2.2).
RoomSpec OneWindowRoom(WindowState state, double glazing_u = 1.1) {
  RoomSpec spec;
  spec.size = {6.0, 4.5, 3.0};
  spec.indoor_c = 21.0;
  spec.outdoor_c = 2.0;
  spec.wall_u = 0.24;
  WindowSpec w;
  w.id = "w1";
  w.wall = WallSide::kSouth;
  w.offset = 2.0;
  w.sill = 0.9;
  w.width = 1.4;
  w.height = 1.3;
  w.state = state;
  w.glazing_u = glazing_u;
  w.opening = 0.5;
  if (state == WindowState::kDamaged) {
    w.leak_severity = 0.6;
    w.leak_edges = {LeakEdge::kTop, LeakEdge::kLeft};
  }
  spec.windows.push_back(w);
  return spec;
}

Surface Labelled(SurfaceLabel label, int wall, int window = -1) {
  Surface s;
  s.label = label;
  s.wall = wall;
  s.window = window;
  s.glass = label == SurfaceLabel::kGlass;
  return s;
}

const Surface kSouthWall = Labelled(SurfaceLabel::kWall, 0);
const Surface kGlass0 = Labelled(SurfaceLabel::kGlass, 0, 0);
// The pane centre of the window of OneWindowRoom, on the glass plane (mid wall depth).
const Eigen::Vector3d kPaneCentre(2.7, -0.15, 1.55);

double Formula(double t_i, double t_e, double u) { return t_i - u * 0.13 * (t_i - t_e); }

TEST(ThermalFieldTest, PaneCentreFollowsTheUValueFormula) {
  // docs/physics-families.md: U 1.1 → 18.3 °C, 2.8 → 14.1 °C, 5.6 → 7.2 °C at 21/2 °C.
  for (auto [u, expected] : {std::pair{1.1, 18.3}, {2.8, 14.1}, {5.6, 7.2}}) {
    const ThermalField field(OneWindowRoom(WindowState::kClosed, u), ThermalFieldParams(), 7);
    const double t = field.SurfaceTemperature(kGlass0, kPaneCentre);
    EXPECT_NEAR(t, Formula(21.0, 2.0, u), 0.1) << "U " << u;
    EXPECT_NEAR(t, expected, 0.1) << "U " << u;
  }
}

TEST(ThermalFieldTest, MidWallFollowsTheUValueFormula) {
  const ThermalField field(OneWindowRoom(WindowState::kClosed), ThermalFieldParams(), 7);
  const Surface north = Labelled(SurfaceLabel::kWall, 2);
  // Insulated wall U 0.24 → 20.4 °C, away from corners, edges and windows.
  EXPECT_NEAR(field.SurfaceTemperature(north, {3.0, 4.5, 1.5}), 20.4, 0.1);
  EXPECT_NEAR(field.SurfaceTemperature(kSouthWall, {5.0, 0.0, 1.5}), 20.4, 0.12);
}

TEST(ThermalFieldTest, CoolingSeasonReversesTheFormula) {
  RoomSpec spec = OneWindowRoom(WindowState::kClosed, 2.8);
  spec.indoor_c = 24.0;
  spec.outdoor_c = 35.0;
  const ThermalField field(spec, ThermalFieldParams(), 7);
  EXPECT_NEAR(field.SurfaceTemperature(kGlass0, kPaneCentre), Formula(24.0, 35.0, 2.8), 0.1);
  EXPECT_GT(field.SurfaceTemperature(kGlass0, kPaneCentre), 24.0);
  // Bottom of the pane warmer than its top, as the heating-season pane is colder at the bottom.
  const double bottom = field.SurfaceTemperature(kGlass0, {2.7, -0.15, 1.1});
  const double top = field.SurfaceTemperature(kGlass0, {2.7, -0.15, 2.0});
  EXPECT_GT(bottom, top + 0.3);
}

TEST(ThermalFieldTest, ClosedGlassIsColderAtTheBottomAndSmooth) {
  const ThermalField field(OneWindowRoom(WindowState::kClosed), ThermalFieldParams(), 7);
  const double bottom = field.SurfaceTemperature(kGlass0, {2.7, -0.15, 1.1});
  const double top = field.SurfaceTemperature(kGlass0, {2.7, -0.15, 2.0});
  EXPECT_LT(bottom, top - 0.3);
  // Low variance: neighbours 1 cm apart differ by far less than 0.05 K.
  double max_step = 0;
  for (double x = 2.2; x < 3.2; x += 0.01) {
    max_step =
        std::max(max_step, std::abs(field.SurfaceTemperature(kGlass0, {x + 0.01, -0.15, 1.5}) -
                                    field.SurfaceTemperature(kGlass0, {x, -0.15, 1.5})));
  }
  EXPECT_LT(max_step, 0.05);
}

TEST(ThermalFieldTest, ThermalBridgesAreColder) {
  const ThermalField field(OneWindowRoom(WindowState::kClosed), ThermalFieldParams(), 7);
  const double mid = field.SurfaceTemperature(kSouthWall, {5.0, 0.0, 1.5});
  // Vertical corner with the east wall, and the wall–floor edge.
  EXPECT_LT(field.SurfaceTemperature(kSouthWall, {5.99, 0.0, 1.5}), mid - 0.8);
  EXPECT_LT(field.SurfaceTemperature(kSouthWall, {5.0, 0.0, 0.01}), mid - 0.5);
  // Around the window, and its frame and reveal colder still than the pane centre.
  EXPECT_LT(field.SurfaceTemperature(kSouthWall, {1.98, 0.0, 1.5}), mid - 0.6);
  Surface frame = Labelled(SurfaceLabel::kFrame, 0, 0);
  const double frame_t = field.SurfaceTemperature(frame, {2.01, -0.12, 1.5});
  EXPECT_LT(frame_t, field.SurfaceTemperature(kGlass0, kPaneCentre));
  EXPECT_NEAR(frame_t, Formula(21, 2, 1.5) - 0.08 * 19 * std::exp(-0.01 / 0.06), 0.3);
  frame.reveal = true;
  const double reveal_inner = field.SurfaceTemperature(frame, {2.0, -0.01, 1.5});
  const double reveal_deep = field.SurfaceTemperature(frame, {2.0, -0.14, 1.5});
  EXPECT_LT(reveal_inner, mid);
  EXPECT_LT(reveal_deep, reveal_inner);
}

// The frame's interior face meets the glass at the gasket without a temperature
// step (ThermalFieldParams::frame_glass_continuity = 1), at the sill, mid height
// and head (where the pane's vertical gradient makes the glass edge warmest); with
// continuity 0 the step equals the analytic mismatch of the two formulas
// (f_glass_edge − f_frame_inner)·ΔT plus the pane gradient at that height. The
// frame's outer edge does not depend on the continuity.
TEST(ThermalFieldTest, FrameMeetsTheGlassWithoutAStep) {
  ThermalFieldParams old_params;
  old_params.frame_glass_continuity = 0.0;
  const ThermalField field(OneWindowRoom(WindowState::kClosed), ThermalFieldParams(), 7);
  const ThermalField old_field(OneWindowRoom(WindowState::kClosed), old_params, 7);
  const Surface frame = Labelled(SurfaceLabel::kFrame, 0, 0);
  // Left side: opening edge at x = 2.0, frame 0.06 m wide, glass from x = 2.06.
  for (double z : {1.0, 1.55, 2.1}) {
    SCOPED_TRACE("z " + std::to_string(z));
    const double glass_edge = field.SurfaceTemperature(kGlass0, {2.0601, -0.15, z});
    const double frame_inner = field.SurfaceTemperature(frame, {2.0599, -0.12, z});
    EXPECT_NEAR(frame_inner, glass_edge, 0.01);
    const double rel_z = (z - 0.9) / 1.3;
    // The frame's corner deficit near the sill and head (0.04·e^{−(du + dz)/0.1}).
    const double corner = 0.04 * std::exp(-(0.0599 + std::min(z - 0.9, 2.2 - z)) / 0.1);
    const double mismatch =
        ((1.0 - 1.1 * 0.13 - 0.05) - (1.0 - 1.5 * 0.13 - 0.08 * std::exp(-1.0) - corner)) * 19.0 +
        0.3 * 1.1 * 0.13 * 19.0 * (rel_z - 0.5);
    const double old_step = old_field.SurfaceTemperature(kGlass0, {2.0601, -0.15, z}) -
                            old_field.SurfaceTemperature(frame, {2.0599, -0.12, z});
    EXPECT_NEAR(old_step, mismatch, 0.01);
    EXPECT_GT(std::abs(old_step), 0.2);
    // The outer edge (against the reveal) keeps its value.
    EXPECT_NEAR(field.SurfaceTemperature(frame, {2.0001, -0.12, z}),
                old_field.SurfaceTemperature(frame, {2.0001, -0.12, z}), 1e-4);
  }
}

TEST(ThermalFieldTest, HeaterHasAGradientAndWarmsTheWallAbove) {
  RoomSpec spec = OneWindowRoom(WindowState::kClosed);
  ObjectSpec heater;
  heater.kind = ObjectKind::kHeater;
  heater.wall = WallSide::kNorth;
  heater.offset = 1.0;
  heater.sill = 0.15;
  heater.width = 1.2;
  heater.height = 0.6;
  heater.temp_c = 55.0;
  spec.objects.push_back(heater);
  const ThermalField field(spec, ThermalFieldParams(), 7);
  Surface s = Labelled(SurfaceLabel::kHeater, 2);
  s.object = 0;
  EXPECT_NEAR(field.SurfaceTemperature(s, {1.6, 4.42, 0.45}), 55.0, 1e-9);
  EXPECT_GT(field.SurfaceTemperature(s, {1.6, 4.42, 0.7}),
            field.SurfaceTemperature(s, {1.6, 4.42, 0.2}));
  const Surface north = Labelled(SurfaceLabel::kWall, 2);
  const double above = field.SurfaceTemperature(north, {1.6, 4.5, 1.1});
  const double beside = field.SurfaceTemperature(north, {4.0, 4.5, 1.1});
  EXPECT_GT(above, beside + 2.0);
}

TEST(ThermalFieldTest, OpenWindowCoolsTheWallBelowSmoothlyMoreWithOpening) {
  auto wall_spread = [](double opening, WindowState state) {
    RoomSpec spec = OneWindowRoom(state);
    spec.windows[0].opening = opening;
    const ThermalField field(spec, ThermalFieldParams(), 7);
    std::vector<double> t;
    double mean_step = 0;
    for (double x = 1.6; x <= 3.8; x += 0.02) {
      for (double z = 0.1; z < 0.9; z += 0.02) {
        t.push_back(field.SurfaceTemperature(kSouthWall, {x, 0.0, z}));
        mean_step += std::abs(field.SurfaceTemperature(kSouthWall, {x + 0.02, 0.0, z}) - t.back());
      }
    }
    double mean = 0, var = 0;
    for (double v : t) mean += v / t.size();
    for (double v : t) var += (v - mean) * (v - mean) / t.size();
    EXPECT_LT(mean_step / t.size(), 0.1) << "smooth: mean step over 2 cm";
    return std::sqrt(var);
  };
  const double closed = wall_spread(0.5, WindowState::kClosed);
  const double half = wall_spread(0.5, WindowState::kOpen);
  const double full = wall_spread(1.0, WindowState::kOpen);
  wall_spread(1.0, WindowState::kTilted);  // asserts the smoothness below a tilted window
  EXPECT_GT(half, 3.0 * closed + 0.5);
  EXPECT_GT(full, half);
  // Tilted: the inflow over the sash top warms as it falls down the sash, so the wall
  // below is cooled less than below an open casement, but clearly and smoothly
  // (wall_spread checks the smoothness; its spread is not a measure here, as the
  // cooled band merges with the floor-edge thermal bridge).
  {
    RoomSpec tilted_spec = OneWindowRoom(WindowState::kTilted);
    tilted_spec.windows[0].opening = 1.0;
    const ThermalField tilted_field(tilted_spec, ThermalFieldParams(), 7);
    const ThermalField closed_field(OneWindowRoom(WindowState::kClosed), ThermalFieldParams(), 7);
    EXPECT_LT(tilted_field.SurfaceTemperature(kSouthWall, {2.7, 0.0, 0.85}),
              closed_field.SurfaceTemperature(kSouthWall, {2.7, 0.0, 0.85}) - 1.5);
  }
  // Just below the sill the wall is much colder than far from the window.
  RoomSpec spec = OneWindowRoom(WindowState::kOpen);
  const ThermalField field(spec, ThermalFieldParams(), 7);
  EXPECT_LT(field.SurfaceTemperature(kSouthWall, {2.7, 0.0, 0.85}),
            field.SurfaceTemperature(kSouthWall, {5.0, 0.0, 0.85}) - 3.0);
  // The sash is cooled too (swung in by 45° about x = 2.0).
  Surface sash = Labelled(SurfaceLabel::kSash, 0, 0);
  const double c = std::cos(M_PI / 4), s = std::sin(M_PI / 4);
  const Eigen::Vector3d p_sash(2.0 + c * 0.7, -(0.115 - s * 0.7), 1.5);
  EXPECT_LT(field.SurfaceTemperature(sash, p_sash), Formula(21, 2, 1.5) - 2.0);
}

TEST(ThermalFieldTest, OpenWindowAirStreamIsLargeSmoothAndContinuous) {
  // Side-hung window fully open: cold inflow at the sill, warm outflow at the head
  // (neutral plane at mid height). Sash (in closed-position coordinates, i.e. its
  // glass plane), reveal and the wall beside all follow one smooth function of height.
  RoomSpec spec = OneWindowRoom(WindowState::kOpen);
  spec.windows[0].opening = 1.0;
  const ThermalField field(spec, ThermalFieldParams(), 7);
  Surface reveal = Labelled(SurfaceLabel::kFrame, 0, 0);
  reveal.reveal = true;
  double max_step = 0, previous = 0;
  for (double z = 0.905; z < 2.195; z += 0.01) {
    const double t = field.SurfaceTemperature(reveal, {3.4, -0.05, z});
    if (z > 0.91) max_step = std::max(max_step, std::abs(t - previous));
    previous = t;
    // The wall just beside the opening continues the reveal (no step at the corner).
    EXPECT_NEAR(field.SurfaceTemperature(kSouthWall, {3.401, 0.0, z}),
                field.SurfaceTemperature(reveal, {3.4, -0.001, z}), 0.3)
        << "z " << z;
  }
  EXPECT_LT(max_step, 0.25) << "1 cm steps up the reveal";
  const double sill = field.SurfaceTemperature(reveal, {3.4, -0.05, 0.92});
  const double head = field.SurfaceTemperature(reveal, {3.4, -0.05, 2.18});
  EXPECT_LT(sill, 2.0 + 0.35 * 19.0) << "the inflow cools the sill toward T_e";
  EXPECT_GT(head - sill, 8.0) << "large spread";
  // Less opening, less spread.
  spec.windows[0].opening = 0.2;
  const ThermalField ajar(spec, ThermalFieldParams(), 7);
  EXPECT_LT(ajar.SurfaceTemperature(reveal, {3.4, -0.05, 2.18}) -
                ajar.SurfaceTemperature(reveal, {3.4, -0.05, 0.92}),
            0.6 * (head - sill));
}

TEST(ThermalFieldTest, LeakStreaksHaveSharpSides) {
  // Along a line 4 cm inside the top leak edge, the temperature jumps at the sides
  // of the fingers: some 1 cm steps exceed 1 K while the closed pane has none > 0.05 K.
  RoomSpec spec = OneWindowRoom(WindowState::kDamaged);
  spec.windows[0].leak_severity = 0.6;
  const ThermalField field(spec, ThermalFieldParams(), 3);
  const double z = 2.2 - 0.06 - 0.04;
  int sharp = 0;
  for (double x = 2.07; x < 3.33; x += 0.01) {
    const double step = std::abs(field.SurfaceTemperature(kGlass0, {x + 0.01, -0.15, z}) -
                                 field.SurfaceTemperature(kGlass0, {x, -0.15, z}));
    if (step > 1.0) ++sharp;
  }
  EXPECT_GE(sharp, 4);
}

// Mean absolute difference of neighbours 1 cm apart over the pane, and mean cooling
// below the closed pane, for a damaged window of given severity and seed.
struct PaneStats {
  double roughness = 0, cooling = 0;
};
PaneStats DamagedPane(double severity, std::uint64_t seed) {
  RoomSpec damaged = OneWindowRoom(WindowState::kDamaged);
  damaged.windows[0].leak_severity = severity;
  const ThermalField field(damaged, ThermalFieldParams(), seed);
  const ThermalField closed(OneWindowRoom(WindowState::kClosed), ThermalFieldParams(), seed);
  PaneStats stats;
  int n = 0;
  for (double x = 2.07; x < 3.33; x += 0.01) {
    for (double z = 0.97; z < 2.13; z += 0.01) {
      const double t = field.SurfaceTemperature(kGlass0, {x, -0.15, z});
      stats.roughness += std::abs(field.SurfaceTemperature(kGlass0, {x + 0.01, -0.15, z}) - t);
      stats.cooling += closed.SurfaceTemperature(kGlass0, {x, -0.15, z}) - t;
      ++n;
    }
  }
  stats.roughness /= n;
  stats.cooling /= n;
  return stats;
}

TEST(ThermalFieldTest, DamagedWindowHasRoughColdFingersGrowingWithSeverity) {
  const PaneStats closed = DamagedPane(0.0, 3);
  const PaneStats mild = DamagedPane(0.3, 3);
  const PaneStats severe = DamagedPane(0.9, 3);
  EXPECT_NEAR(closed.cooling, 0.0, 1e-12);
  EXPECT_GT(mild.roughness, 5.0 * closed.roughness + 0.02);
  EXPECT_GT(severe.roughness, mild.roughness);
  EXPECT_GT(mild.cooling, 0.1);
  EXPECT_GT(severe.cooling, 2.0 * mild.cooling);
  // The fingers start at the leak edges: the top edge (left out of the bottom) is cold.
  RoomSpec spec = OneWindowRoom(WindowState::kDamaged);
  const ThermalField field(spec, ThermalFieldParams(), 3);
  double top = 0, bottom = 0;
  for (double x = 2.1; x < 3.3; x += 0.005) {
    top += field.SurfaceTemperature(kGlass0, {x, -0.15, 2.13});
    bottom += field.SurfaceTemperature(kGlass0, {x, -0.15, 0.97});
  }
  EXPECT_LT(top, bottom - 0.5 * 240);
}

// The default (fingers) family's field, bit for bit, at a point of each element
// and state: any change to its formulas, or a room of the default family taking
// another family's laws, shows here.
TEST(ThermalFieldTest, DefaultFamilyValuesAreFixed) {
  Surface reveal = Labelled(SurfaceLabel::kFrame, 0, 0);
  reveal.reveal = true;
  struct Case {
    WindowState state;
    Surface surface;
    Eigen::Vector3d p;
    double expected;
  };
  const Case cases[] = {
      {WindowState::kClosed, kGlass0, kPaneCentre, 0x1.24872a9de1d1ap+4},
      {WindowState::kClosed, kGlass0, {2.08, -0.15, 1.1}, 0x1.16cb5978a16c2p+4},
      {WindowState::kClosed,
       Labelled(SurfaceLabel::kFrame, 0, 0),
       {2.03, -0.12, 1.5},
       0x1.0a7c104b46815p+4},
      {WindowState::kOpen, reveal, {3.4, -0.05, 1.0}, 0x1.3db5e9c669455p+3},
      {WindowState::kOpen, kSouthWall, {2.7, 0.0, 0.5}, 0x1.bbdcff937faccp+3},
      {WindowState::kOpen,
       Labelled(SurfaceLabel::kFloor, -1),
       {2.7, 0.4, 0.0},
       0x1.2cb82da0e517p+4},
      {WindowState::kTilted, kSouthWall, {2.9, 0.0, 0.7}, 0x1.29a78befea664p+4},
      {WindowState::kDamaged, kGlass0, {2.5, -0.15, 2.09}, 0x1.1f863e2eaa25bp+4},
      {WindowState::kDamaged, kGlass0, {3.27, -0.15, 1.4}, 0x1.15bce8f2401f6p+4},
  };
  for (const Case& c : cases) {
    const ThermalField field(OneWindowRoom(c.state), ThermalFieldParams(), 7);
    EXPECT_EQ(field.SurfaceTemperature(c.surface, c.p), c.expected)
        << ToString(c.state) << " at " << c.p.transpose();
  }
}

TEST(ThermalFieldTest, DeterministicFromTheSeed) {
  const RoomSpec spec = OneWindowRoom(WindowState::kDamaged);
  const ThermalField a(spec, ThermalFieldParams(), 11), b(spec, ThermalFieldParams(), 11);
  const ThermalField c(spec, ThermalFieldParams(), 12);
  double differ = 0;
  for (double x = 2.1; x < 3.3; x += 0.013) {
    const Eigen::Vector3d p(x, -0.15, 2.05);
    EXPECT_EQ(a.SurfaceTemperature(kGlass0, p), b.SurfaceTemperature(kGlass0, p));
    differ = std::max(
        differ, std::abs(a.SurfaceTemperature(kGlass0, p) - c.SurfaceTemperature(kGlass0, p)));
  }
  EXPECT_GT(differ, 0.5);
}

TEST(ThermalFieldTest, OutsideAndSkyNearOutdoorTemperature) {
  const ThermalField field(OneWindowRoom(WindowState::kClosed), ThermalFieldParams(), 7);
  const Surface outside = Labelled(SurfaceLabel::kOutside, -1);
  EXPECT_NEAR(field.SurfaceTemperature(outside, {3.0, -12.0, 0.0}), 1.5, 0.35);   // ground
  EXPECT_NEAR(field.SurfaceTemperature(outside, {3.0, -12.3, 4.0}), 2.95, 0.35);  // facade
  EXPECT_DOUBLE_EQ(field.SkyTemperature(), -18.0);
}

TEST(ThermalFieldTest, RejectsBadParameters) {
  ThermalFieldParams params;
  params.r_si = -1.0;
  try {
    ThermalField field(OneWindowRoom(WindowState::kClosed), params, 0);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("r_si"), std::string::npos) << e.what();
  }
  params = ThermalFieldParams();
  params.leak_depth_m = 0.0;
  EXPECT_THROW(ThermalField(OneWindowRoom(WindowState::kClosed), params, 0), std::invalid_argument);
  RoomSpec spec = OneWindowRoom(WindowState::kClosed);
  spec.windows[0].glazing_u = 9.0;  // U·R_si > 1
  EXPECT_THROW(ThermalField(spec, ThermalFieldParams(), 0), std::invalid_argument);
}

}  // namespace
}  // namespace thermo::sim
