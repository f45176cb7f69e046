// Tests of the flow thermal-physics family (sim/src/thermal_flow.cpp): the
// infiltration band of a damaged window is continuous along its leaking edge,
// colder there than the closed pane and stronger with severity; the cold plume
// below an open window widens with its fall; the glass edge zone has another
// width than the fingers family's; every pattern reverses in a cooling season;
// and the default family is the fingers one.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "thermo/sim/thermal_field.h"

namespace thermo::sim {
namespace {

// A 6 × 4.5 × 3 m room with one window on the south wall (x 2.0…3.4, z 0.9…2.2;
// glass x 2.06…3.34, z 0.96…2.14 on the plane y = −0.15), of the given family.
RoomSpec OneWindowRoom(WindowState state, ThermalFamily family, double severity = 0.6) {
  RoomSpec spec;
  spec.size = {6.0, 4.5, 3.0};
  spec.indoor_c = 21.0;
  spec.outdoor_c = 2.0;
  spec.wall_u = 0.24;
  spec.thermal_family = family;
  WindowSpec w;
  w.id = "w1";
  w.wall = WallSide::kSouth;
  w.offset = 2.0;
  w.sill = 0.9;
  w.width = 1.4;
  w.height = 1.3;
  w.state = state;
  w.glazing_u = 1.1;
  w.opening = 0.7;
  if (state == WindowState::kDamaged) {
    w.leak_severity = severity;
    w.leak_edges = {LeakEdge::kTop};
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

const Surface kGlass0 = Labelled(SurfaceLabel::kGlass, 0, 0);
const Surface kSouthWall = Labelled(SurfaceLabel::kWall, 0);
constexpr ThermalFamily kFlow = ThermalFamily::kFlow;
constexpr ThermalFamily kFingers = ThermalFamily::kFingers;

double GlassAt(const ThermalField& field, double x, double z) {
  return field.SurfaceTemperature(kGlass0, {x, -0.15, z});
}

// Mean |T(x + 2 cm) − T(x)| along the line `depth` below the top glass edge.
double AlongEdgeRoughness(const ThermalField& field, double depth) {
  const double z = 2.14 - depth;
  double sum = 0;
  int n = 0;
  for (double x = 2.12; x < 3.26; x += 0.02, ++n)
    sum += std::abs(GlassAt(field, x + 0.02, z) - GlassAt(field, x, z));
  return sum / n;
}

TEST(ThermalFlowTest, DefaultFamilyIsFingers) {
  EXPECT_EQ(RoomSpec().thermal_family, kFingers);
  RoomSpec spec = OneWindowRoom(WindowState::kDamaged, kFingers);
  spec.thermal_family = RoomSpec().thermal_family;
  const ThermalField by_default(spec, ThermalFieldParams(), 3);
  const ThermalField fingers(OneWindowRoom(WindowState::kDamaged, kFingers), ThermalFieldParams(),
                             3);
  const ThermalField flow(OneWindowRoom(WindowState::kDamaged, kFlow), ThermalFieldParams(), 3);
  double differ = 0;
  for (double x = 2.1; x < 3.3; x += 0.05) {
    EXPECT_EQ(GlassAt(by_default, x, 2.08), GlassAt(fingers, x, 2.08));
    differ = std::max(differ, std::abs(GlassAt(flow, x, 2.08) - GlassAt(fingers, x, 2.08)));
  }
  EXPECT_GT(differ, 1.0);
}

TEST(ThermalFlowTest, LeakBandIsContinuousAlongTheEdge) {
  // Fingers: a lattice of sharp streaks with 2 cm mottling; flow: one band whose
  // strength varies slowly along the edge.
  const ThermalField flow(OneWindowRoom(WindowState::kDamaged, kFlow), ThermalFieldParams(), 3);
  const ThermalField fingers(OneWindowRoom(WindowState::kDamaged, kFingers), ThermalFieldParams(),
                             3);
  for (double depth : {0.02, 0.05, 0.1}) {
    SCOPED_TRACE("depth " + std::to_string(depth));
    const double rough_flow = AlongEdgeRoughness(flow, depth);
    EXPECT_LT(rough_flow, 0.12);
    EXPECT_LT(rough_flow, 0.25 * AlongEdgeRoughness(fingers, depth));
  }
  // No gap in the band: every point 3 cm below the edge is clearly colder than the
  // closed pane there.
  const ThermalField closed(OneWindowRoom(WindowState::kClosed, kFlow), ThermalFieldParams(), 3);
  double weakest = 1e9;
  for (double x = 2.1; x < 3.3; x += 0.01)
    weakest = std::min(weakest, GlassAt(closed, x, 2.11) - GlassAt(flow, x, 2.11));
  EXPECT_GT(weakest, 2.0);
}

TEST(ThermalFlowTest, LeakingEdgeIsColderThanTheClosedPaneAndGrowsWithSeverity) {
  const ThermalField closed(OneWindowRoom(WindowState::kClosed, kFlow), ThermalFieldParams(), 3);
  auto cooling = [&](double severity, double z) {  // mean below the closed pane, along z
    const ThermalField field(OneWindowRoom(WindowState::kDamaged, kFlow, severity),
                             ThermalFieldParams(), 3);
    double sum = 0;
    int n = 0;
    for (double x = 2.1; x < 3.3; x += 0.01, ++n)
      sum += GlassAt(closed, x, z) - GlassAt(field, x, z);
    return sum / n;
  };
  double previous_edge = 0, previous_deep = 0;
  for (double severity : {0.2, 0.5, 0.9}) {
    SCOPED_TRACE("severity " + std::to_string(severity));
    const double edge = cooling(severity, 2.12);  // 2 cm below the leaking top edge
    const double deep = cooling(severity, 1.9);   // 24 cm below it
    EXPECT_GT(edge, 1.0);
    EXPECT_GT(edge, 3.0 * deep);
    EXPECT_NEAR(cooling(severity, 1.0), 0.0, 0.01);  // the bottom edge does not leak
    EXPECT_GT(edge, previous_edge + 0.5);            // stronger …
    EXPECT_GT(deep, previous_deep);                  // … and reaching further in
    previous_edge = edge;
    previous_deep = deep;
  }
}

// Across the wall at height z, the cooling of the open room below the closed one:
// its maximum (K), the width (m) where it exceeds a tenth of that, and the width
// of its left flank from a tenth to nine tenths of the maximum.
struct Profile {
  double peak = 0, width = 0, flank = 0;
};
Profile CoolingAcross(const ThermalField& open, const ThermalField& closed, double z) {
  std::vector<double> cool;
  constexpr double kStep = 0.002;
  for (double x = 0.6; x <= 4.8; x += kStep)
    cool.push_back(closed.SurfaceTemperature(kSouthWall, {x, 0.0, z}) -
                   open.SurfaceTemperature(kSouthWall, {x, 0.0, z}));
  Profile p;
  p.peak = *std::max_element(cool.begin(), cool.end());
  for (double c : cool) p.width += c > 0.1 * p.peak ? kStep : 0.0;
  const auto first = [&](double level) {
    return std::find_if(cool.begin(), cool.end(), [&](double c) { return c > level * p.peak; });
  };
  p.flank = static_cast<double>(first(0.9) - first(0.1)) * kStep;
  return p;
}

TEST(ThermalFlowTest, OpenWindowPlumeWidensAndWeakensWithItsFall) {
  for (WindowState state : {WindowState::kOpen, WindowState::kTilted}) {
    SCOPED_TRACE(ToString(state));
    const ThermalField open(OneWindowRoom(state, kFlow), ThermalFieldParams(), 7);
    const ThermalField closed(OneWindowRoom(WindowState::kClosed, kFlow), ThermalFieldParams(), 7);
    const Profile near = CoolingAcross(open, closed, 0.8);  // 10 cm below the sill
    const Profile mid = CoolingAcross(open, closed, 0.5);   // 40 cm
    const Profile far = CoolingAcross(open, closed, 0.2);   // 70 cm
    EXPECT_GT(near.peak, 1.5);
    EXPECT_GT(far.width, near.width + 0.1);
    EXPECT_LT(far.peak, 0.8 * near.peak);
    // The flank widens linearly with the fall (σ = σ₀ + rate·fall): equal steps of
    // fall, equal steps of width.
    EXPECT_GT(mid.flank, near.flank + 0.05);
    EXPECT_NEAR(far.flank - mid.flank, mid.flank - near.flank, 0.25 * (mid.flank - near.flank));
    // A plume: the cooling stays within a few σ of the opening's sides.
    EXPECT_LT(closed.SurfaceTemperature(kSouthWall, {1.3, 0.0, 0.8}) -
                  open.SurfaceTemperature(kSouthWall, {1.3, 0.0, 0.8}),
              0.05 * near.peak);
  }
}

// Depression of the closed pane below its centre value at distance d from the
// left glass edge (mid height), K.
double EdgeDepression(const ThermalField& field, double d) {
  return GlassAt(field, 2.7, 1.55) - GlassAt(field, 2.06 + d, 1.55);
}

TEST(ThermalFlowTest, GlassEdgeZoneDiffersFromTheFingersFamily) {
  const ThermalField flow(OneWindowRoom(WindowState::kClosed, kFlow), ThermalFieldParams(), 7);
  const ThermalField fingers(OneWindowRoom(WindowState::kClosed, kFingers), ThermalFieldParams(),
                             7);
  // Distance at which the depression falls below a tenth of its value at the edge.
  auto reach = [](const ThermalField& field) {
    const double edge = EdgeDepression(field, 0.0);
    double d = 0;
    while (d < 0.3 && EdgeDepression(field, d) > 0.1 * edge) d += 0.001;
    return d;
  };
  const double reach_flow = reach(flow), reach_fingers = reach(fingers);
  EXPECT_NEAR(reach_fingers, 0.04 * std::log(10.0), 0.005);         // exponential, 4 cm e-folding
  EXPECT_NEAR(reach_flow, 0.0635 * (1.0 - std::sqrt(0.1)), 0.005);  // quadratic, 63.5 mm zone
  // The spacer's edge zone ends at 63.5 mm; the fingers family's loss goes on.
  EXPECT_NEAR(EdgeDepression(flow, 0.07), 0.0, 1e-9);
  EXPECT_GT(EdgeDepression(fingers, 0.07), 0.1);
  // ψ = 0.06 W/(mK), 30 % through the glass: Δf = 3·R_si·0.3·ψ/L at the edge.
  EXPECT_NEAR(EdgeDepression(flow, 0.0), 3 * 0.13 * 0.3 * 0.06 / 0.0635 * 19.0, 0.05);
  // The vertical gradient is an S-curve: the middle half of the pane holds a smaller
  // share of the top-to-bottom difference than a linear gradient's half.
  auto middle_share = [](const ThermalField& field) {
    return (GlassAt(field, 2.7, 1.845) - GlassAt(field, 2.7, 1.255)) /
           (GlassAt(field, 2.7, 2.07) - GlassAt(field, 2.7, 1.03));
  };
  EXPECT_NEAR(middle_share(fingers), 0.59 / 1.04, 0.02);
  EXPECT_LT(middle_share(flow), 0.35);
  EXPECT_GT(GlassAt(flow, 2.7, 2.07), GlassAt(flow, 2.7, 1.03) + 0.3);
}

TEST(ThermalFlowTest, CoolingSeasonReversesEveryWindowPattern) {
  // Every weight of the family is independent of the temperatures, so the excess
  // over T_i is odd in (T_i − T_e): exact reversal on glass, frame and reveal.
  for (WindowState state :
       {WindowState::kClosed, WindowState::kOpen, WindowState::kTilted, WindowState::kDamaged}) {
    SCOPED_TRACE(ToString(state));
    RoomSpec heating = OneWindowRoom(state, kFlow), cooling = heating;
    cooling.outdoor_c = 40.0;  // T_i − T_e = −19 K
    const ThermalField hot(heating, ThermalFieldParams(), 5),
        cold(cooling, ThermalFieldParams(), 5);
    Surface frame = Labelled(SurfaceLabel::kFrame, 0, 0), reveal = frame;
    reveal.reveal = true;
    for (double z = 0.95; z < 2.2; z += 0.05) {
      for (double x = 2.08; x < 3.34; x += 0.1) {
        const Eigen::Vector3d p(x, -0.15, z);
        EXPECT_NEAR(hot.SurfaceTemperature(kGlass0, p) - 21.0,
                    -(cold.SurfaceTemperature(kGlass0, p) - 21.0), 1e-9);
      }
      const Eigen::Vector3d f(2.03, -0.12, z), r(3.4, -0.05, z);
      EXPECT_NEAR(hot.SurfaceTemperature(frame, f) - 21.0,
                  -(cold.SurfaceTemperature(frame, f) - 21.0), 1e-9);
      EXPECT_NEAR(hot.SurfaceTemperature(reveal, r) - 21.0,
                  -(cold.SurfaceTemperature(reveal, r) - 21.0), 1e-9);
    }
  }
  // In the cooling season the infiltration band is warmer than the closed pane.
  RoomSpec damaged = OneWindowRoom(WindowState::kDamaged, kFlow);
  RoomSpec closed = OneWindowRoom(WindowState::kClosed, kFlow);
  damaged.outdoor_c = closed.outdoor_c = 40.0;
  const ThermalField leak(damaged, ThermalFieldParams(), 5), pane(closed, ThermalFieldParams(), 5);
  EXPECT_GT(GlassAt(leak, 2.7, 2.11), GlassAt(pane, 2.7, 2.11) + 2.0);
}

TEST(ThermalFlowTest, DeterministicFromTheSeed) {
  const RoomSpec spec = OneWindowRoom(WindowState::kDamaged, kFlow);
  const ThermalField a(spec, ThermalFieldParams(), 11), b(spec, ThermalFieldParams(), 11);
  const ThermalField c(spec, ThermalFieldParams(), 12);
  double differ = 0;
  for (double x = 2.1; x < 3.3; x += 0.013) {
    EXPECT_EQ(GlassAt(a, x, 2.1), GlassAt(b, x, 2.1));
    differ = std::max(differ, std::abs(GlassAt(a, x, 2.1) - GlassAt(c, x, 2.1)));
  }
  EXPECT_GT(differ, 0.3);  // the crack's slow variation along the edge is seeded
}

TEST(ThermalFlowTest, RejectsBadParameters) {
  ThermalFieldParams params;
  params.flow.leak_exponent = 0.3;
  try {
    ThermalField field(OneWindowRoom(WindowState::kClosed, kFlow), params, 0);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("flow.leak_exponent"), std::string::npos) << e.what();
  }
  params = ThermalFieldParams();
  params.flow.edge_zone_m = 0.0;
  EXPECT_THROW(ThermalField(OneWindowRoom(WindowState::kClosed, kFlow), params, 0),
               std::invalid_argument);
}

}  // namespace
}  // namespace thermo::sim
