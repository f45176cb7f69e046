// Tests of the report's OpenGL (OSMesa) renders: the canvas draws what it is
// told where the projection says (a point's pixel and colour), the palette
// maps known temperatures to hw::Ironbow, a window outline lands green on the
// projected rectangle and nowhere else, the floor plan puts a wall line at the
// expected pixel row and drops floor points, histograms bin as counted by
// hand; and the room selection and JSON comparison of the report.
#include "thermo/scenarios/report_render.h"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "thermo/hw/palette.h"
#include "thermo/scenarios/report.h"
#include "thermo/scenarios/report_canvas.h"

// Mesa never frees OSMesa's framebuffer list (a bounded leak inside libOSMesa,
// see sim/README.md); sanitizer builds suppress only that.
extern "C" const char* __lsan_default_suppressions() { return "leak:libOSMesa.so\n"; }

namespace thermo::scenarios {
namespace {

using nlohmann::json;

Rgb FromIronbow(double s) {
  const auto c = hw::Ironbow(s);
  return Rgb{c[0], c[1], c[2]};
}

TEST(ReportPalette, MapsKnownTemperaturesToIronbow) {
  const std::array<double, 2> range{10.0, 20.0};
  EXPECT_EQ(TemperatureColour(10.0f, range), FromIronbow(0.0));
  EXPECT_EQ(TemperatureColour(15.0f, range), FromIronbow(0.5));
  EXPECT_EQ(TemperatureColour(20.0f, range), FromIronbow(1.0));
  EXPECT_EQ(TemperatureColour(35.0f, range), FromIronbow(1.0));  // clamped
  EXPECT_EQ(TemperatureColour(std::nanf(""), range), kUnseenColour);
  // Brighter is warmer: the ends differ, black-ish to near white.
  EXPECT_LT(int(FromIronbow(0.0).r) + FromIronbow(0.0).g, 60);
  EXPECT_GT(int(FromIronbow(1.0).g), 200);
  EXPECT_EQ(CssColour(Rgb{255, 16, 1}), "#ff1001");
}

TEST(ReportCanvas, PointLandsOnItsProjectedPixelWithItsColour) {
  GlCanvas canvas(200, 150);
  const Eigen::Matrix4d projection = PerspectiveMatrix(1.0, 200.0 / 150.0, 0.1, 50.0);
  const Eigen::Matrix4d modelview =
      LookAtMatrix({1, -4, 2}, {0.5, 0.5, 1.0}, Eigen::Vector3d::UnitZ());
  const Eigen::Vector3d p(0.9, 0.2, 1.4);
  Eigen::Vector2d pixel;
  ASSERT_TRUE(ProjectToPixel(projection, modelview, 200, 150, p, &pixel));
  ASSERT_GT(pixel.x(), 5);
  ASSERT_LT(pixel.x(), 195);
  ASSERT_GT(pixel.y(), 5);
  ASSERT_LT(pixel.y(), 145);
  canvas.Clear(Rgb{0, 0, 0});
  canvas.SetView(projection, modelview);
  const Rgb colour = TemperatureColour(13.7f, {10.0, 20.0});
  canvas.DrawPoints({p.cast<float>()}, {colour}, 5.0f, true);
  const int u = static_cast<int>(pixel.x()), v = static_cast<int>(pixel.y());
  EXPECT_EQ(canvas.Pixel(u, v), colour);
  // Three pixels off the 5-px square: background.
  EXPECT_EQ(canvas.Pixel(u + 4, v), (Rgb{0, 0, 0}));
  EXPECT_EQ(canvas.Pixel(u, v - 4), (Rgb{0, 0, 0}));
  // A point behind the eye does not project.
  EXPECT_FALSE(ProjectToPixel(projection, modelview, 200, 150, {1, -8, 2}, &pixel));
  EXPECT_THROW(canvas.DrawPoints({p.cast<float>()}, {}, 1.0f, true), std::invalid_argument);
  EXPECT_THROW(GlCanvas(0, 10), std::invalid_argument);
}

// Distance from (x, y) to the segment a–b in pixels.
double SegmentDistance(const Eigen::Vector2d& q, const Eigen::Vector2d& a,
                       const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double t = std::clamp((q - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (q - (a + t * ab)).norm();
}

TEST(ReportThermalView, OutlineIsGreenExactlyWhereTheRectangleProjects) {
  // A wall of warm points at y = 2 (x in [−2, 2], z in [0, 2.5]) and one
  // window rectangle on it, seen from inside the room.
  core::ThermalCloud cloud;
  for (int i = 0; i <= 160; ++i) {
    for (int k = 0; k <= 100; ++k) {
      cloud.points_data.emplace_back(-2.0f + 0.025f * i, 2.0f, 0.025f * k);
      cloud.temperature_c.push_back(20.0f);
      cloud.reflectance.push_back(0.5f);
    }
  }
  std::vector<std::size_t> all(cloud.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  Outline window;
  window.corners_data = {Eigen::Vector3d(-0.6, 1.99, 0.9), Eigen::Vector3d(0.6, 1.99, 0.9),
                         Eigen::Vector3d(0.6, 1.99, 2.0), Eigen::Vector3d(-0.6, 1.99, 2.0)};
  window.colour = kMatchedColour;
  const int width = 320, height = 240;
  ViewCamera camera;
  camera.projection = PerspectiveMatrix(1.2, double(width) / height, 0.1, 20.0);
  camera.modelview = LookAtMatrix({0.3, -2.0, 1.6}, {0.0, 2.0, 1.3}, Eigen::Vector3d::UnitZ());
  GlCanvas canvas(width, height);
  DrawThermalView(canvas, camera, cloud, all, {10.0, 30.0}, {window}, 2.0f);

  std::array<Eigen::Vector2d, 4> corners_px;
  for (int k = 0; k < 4; ++k) {
    ASSERT_TRUE(ProjectToPixel(camera.projection, camera.modelview, width, height,
                               window.corners_data[static_cast<std::size_t>(k)],
                               &corners_px[static_cast<std::size_t>(k)]));
  }
  int green = 0;
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      if (canvas.Pixel(u, v) != kMatchedColour) continue;
      ++green;
      const Eigen::Vector2d q(u + 0.5, v + 0.5);
      double nearest = 1e9;
      for (std::size_t k = 0; k < 4; ++k) {
        nearest = std::min(nearest, SegmentDistance(q, corners_px[k], corners_px[(k + 1) % 4]));
      }
      ASSERT_LE(nearest, 2.5) << "green pixel (" << u << ", " << v << ") off the outline";
    }
  }
  // Every edge's midpoint is drawn green (3-px lines).
  for (std::size_t k = 0; k < 4; ++k) {
    const Eigen::Vector2d mid = (corners_px[k] + corners_px[(k + 1) % 4]) / 2.0;
    bool found = false;
    for (int dv = -1; dv <= 1; ++dv) {
      for (int du = -1; du <= 1; ++du) {
        found = found || canvas.Pixel(int(mid.x()) + du, int(mid.y()) + dv) == kMatchedColour;
      }
    }
    EXPECT_TRUE(found) << "edge " << k;
  }
  EXPECT_GT(green, 300);
  // Inside the rectangle: the wall's false colour.
  const Eigen::Vector2d centre = (corners_px[0] + corners_px[2]) / 2.0;
  EXPECT_EQ(canvas.Pixel(int(centre.x()), int(centre.y())), TemperatureColour(20.0f, {10.0, 30.0}));
}

GroundTruth BoxTruth(double x, double y, double floor_z, double ceiling_z) {
  // Four walls of an x × y room with a corner at the origin of D.
  GroundTruth truth;
  truth.floor_z_data = floor_z;
  truth.ceiling_z_data = ceiling_z;
  truth.walls[0] = {sim::WallSide::kSouth, {0, 1}, 0.0, {0, 0}, {1, 0}, x};
  truth.walls[1] = {sim::WallSide::kEast, {-1, 0}, -x, {x, 0}, {0, 1}, y};
  truth.walls[2] = {sim::WallSide::kNorth, {0, -1}, -y, {0, y}, {1, 0}, x};
  truth.walls[3] = {sim::WallSide::kWest, {1, 0}, 0.0, {0, 0}, {0, 1}, y};
  return truth;
}

TEST(ReportThermalView, OverheadCameraSeesTheWholeRoomAndDropsTheCeiling) {
  const GroundTruth truth = BoxTruth(6.0, 4.0, -1.2, 1.5);
  const auto corners = RoomCorners(truth);
  const ViewCamera camera = OverheadCamera(truth, 400, 400);
  for (const Eigen::Vector2d& c : corners) {
    for (double z : {truth.floor_z_data, truth.ceiling_z_data}) {
      Eigen::Vector2d pixel;
      ASSERT_TRUE(
          ProjectToPixel(camera.projection, camera.modelview, 400, 400, {c.x(), c.y(), z}, &pixel));
      EXPECT_GT(pixel.x(), 0);
      EXPECT_LT(pixel.x(), 400);
      EXPECT_GT(pixel.y(), 0);
      EXPECT_LT(pixel.y(), 400);
    }
  }
  // D's +y is up in the image: the north wall's corner is above the south one.
  Eigen::Vector2d south, north;
  ASSERT_TRUE(ProjectToPixel(camera.projection, camera.modelview, 400, 400, {3, 0, 0}, &south));
  ASSERT_TRUE(ProjectToPixel(camera.projection, camera.modelview, 400, 400, {3, 4, 0}, &north));
  EXPECT_LT(north.y(), south.y());
  core::ThermalCloud cloud;
  cloud.points_data = {{3, 2, 0}, {3, 2, 1.45f}, {7.0f, 2, 0}, {6.5f, 2, 0}};
  cloud.temperature_c.assign(4, 20.0f);
  cloud.reflectance.assign(4, 0.5f);
  // The ceiling point and the one 1 m outside the east wall are left out.
  EXPECT_EQ(ThermalViewPoints(cloud, truth), (std::vector<std::size_t>{0, 3}));
}

TEST(ReportFloorPlan, WallLinesAtTheExpectedRowsAndFloorPointsLeftOut) {
  PlanExtent extent{0.0, 10.0, 0.0, 10.0};  // 10 px per metre on 100 × 100
  GlCanvas canvas(100, 100);
  core::WallLine true_wall, detected_wall;
  true_wall.normal = {0, 1};
  true_wall.offset = 2.5;  // y = 2.5 m → image row 100 − 25 = 75
  detected_wall.normal = {0, -1};
  detected_wall.offset = -7.0;                                          // y = 7 m → row 30
  const std::vector<Eigen::Vector3f> points = {{5.05f, 5.05f, 1.0f},    // pixel (50, 49)
                                               {2.05f, 8.95f, 0.05f}};  // floor: left out
  DrawFloorPlan(canvas, extent, points, 0.0, 3.0, {true_wall}, {detected_wall});
  EXPECT_EQ(canvas.Pixel(20, 75), kTrueWallColour);
  EXPECT_EQ(canvas.Pixel(20, 73), kTrueWallColour);  // 7 px wide
  EXPECT_EQ(canvas.Pixel(20, 70), kBackgroundColour);
  EXPECT_EQ(canvas.Pixel(20, 80), kBackgroundColour);
  EXPECT_EQ(canvas.Pixel(80, 30), kDetectedWallColour);
  EXPECT_EQ(canvas.Pixel(80, 27), kBackgroundColour);
  EXPECT_EQ(canvas.Pixel(50, 49), kPlanPointColour);
  EXPECT_EQ(canvas.Pixel(20, 10), kBackgroundColour);
  // The extent of a 6 × 4 room on a square canvas is square and holds the room.
  const PlanExtent e = PlanExtentOf(BoxTruth(6, 4, -1, 1.5), 300, 300, 0.5);
  EXPECT_NEAR(e.x1 - e.x0, e.y1 - e.y0, 1e-9);
  EXPECT_NEAR(e.x0, -0.5, 1e-9);
  EXPECT_NEAR(e.x1, 6.5, 1e-9);
  EXPECT_LT(e.y0, -0.5);
  EXPECT_GT(e.y1, 4.5);
}

TEST(ReportHistogram, BarsWhereTheValuesFall) {
  HistogramLayout layout;
  layout.panel_width = 100;
  layout.height = 80;
  layout.margin_x = 0;
  layout.margin_bottom = 10;
  layout.strip_height = 6;
  layout.gap_top = 4;
  layout.bins = 10;  // 10 px per bin, [10, 20] °C
  HistogramPanel a{{10.5f, 10.2f, 10.9f},
                   LabelColour(core::WindowLabel::kClosed),
                   LabelColour(core::WindowLabel::kClosed)};
  HistogramPanel b{
      {15.5f, 15.5f, 15.2f, 25.0f}, LabelColour(core::WindowLabel::kOpen), kFalseColour};
  GlCanvas canvas(200, 80);
  const std::vector<int> highest = DrawHistograms(canvas, {a, b}, 10.0, 20.0, layout);
  EXPECT_EQ(highest, (std::vector<int>{3, 3}));
  // Panel a: one full-height bar in bin 0 (x 0..9), nothing in bin 5.
  EXPECT_EQ(canvas.Pixel(4, 40), LabelColour(core::WindowLabel::kClosed));
  EXPECT_EQ(canvas.Pixel(55, 40), kBackgroundColour);
  // Panel b: bin 5 full height (three values), bin 9 a third (the clamped 25).
  EXPECT_EQ(canvas.Pixel(155, 30), LabelColour(core::WindowLabel::kOpen));
  EXPECT_EQ(canvas.Pixel(195, 60), LabelColour(core::WindowLabel::kOpen));
  EXPECT_EQ(canvas.Pixel(195, 30), kBackgroundColour);
  EXPECT_EQ(canvas.Pixel(125, 60), kBackgroundColour);
  EXPECT_EQ(canvas.Pixel(150, 2), kFalseColour);  // strip: false detection
  EXPECT_EQ(canvas.Pixel(50, 2), LabelColour(core::WindowLabel::kClosed));
  EXPECT_EQ(HistogramBin(9.0f, 10.0, 20.0, 10), 0);
  EXPECT_EQ(HistogramBin(12.5f, 10.0, 20.0, 10), 2);
  EXPECT_EQ(HistogramBin(20.0f, 10.0, 20.0, 10), 9);
  GlCanvas wrong(150, 80);
  EXPECT_THROW(DrawHistograms(wrong, {a, b}, 10.0, 20.0, layout), std::invalid_argument);
}

TEST(ReportHistogram, WindowPointsAreThoseOnTheRectangle) {
  core::ThermalCloud cloud;
  cloud.points_data = {{0.5f, 2.0f, 1.0f},  {0.5f, 2.2f, 1.0f}, {0.5f, 2.5f, 1.0f},
                       {-0.1f, 2.0f, 1.0f}, {0.5f, 2.0f, 2.1f}, {0.7f, 1.9f, 1.5f}};
  cloud.temperature_c = {10, 11, 12, 13, 14, std::nanf("")};
  cloud.reflectance.assign(6, 0.5f);
  const std::array<Eigen::Vector3d, 4> corners = {
      Eigen::Vector3d(0, 2, 0.5), Eigen::Vector3d(1, 2, 0.5), Eigen::Vector3d(1, 2, 2),
      Eigen::Vector3d(0, 2, 2)};
  // In the rectangle within 0.3 m of the plane: the first two (the NaN one is left out).
  EXPECT_EQ(WindowPointTemperatures(cloud, corners, 0.3), (std::vector<float>{10, 11}));
}

json Record(const std::string& room, double f1, double accuracy, int matched, int true_windows) {
  return {{"room", room},
          {"failed_stage", ""},
          {"windows", {{"f1", f1}, {"matched", matched}, {"true", true_windows}}},
          {"labels", {{"accuracy", accuracy}}}};
}

TEST(ReportSelection, WorstRoomsFirstThenTheBest) {
  std::vector<json> records;
  for (int i = 0; i < 20; ++i) {
    records.push_back(Record("r" + std::to_string(100 + i), 1.0, 1.0, 1, 1));
  }
  records[3] = Record("r103", 0.5, 1.0, 1, 2);
  records[7] = Record("r107", 1.0, 0.0, 1, 1);
  records[9] = Record("r109", 0.0, 0.0, 0, 3);
  records[12] = Record("r112", 1.0, 1.0, 4, 4);  // the best: most windows among perfect ones
  std::vector<std::size_t> chosen;
  std::string error;
  ASSERT_TRUE(SelectRenderedRooms(records, "auto", &chosen, &error)) << error;
  ASSERT_EQ(chosen.size(), 10u);
  EXPECT_EQ(chosen[0], 9u);
  EXPECT_EQ(chosen[1], 3u);
  EXPECT_EQ(chosen[2], 7u);
  EXPECT_EQ(chosen[3], 0u);   // then perfect rooms in name order
  EXPECT_EQ(chosen[8], 12u);  // the two best: most windows first
  EXPECT_EQ(chosen[9], 6u);
  ASSERT_TRUE(SelectRenderedRooms(records, "2", &chosen, &error));
  EXPECT_EQ(chosen, (std::vector<std::size_t>{9, 3, 12, 0}));
  ASSERT_TRUE(SelectRenderedRooms(records, "none", &chosen, &error));
  EXPECT_TRUE(chosen.empty());
  ASSERT_TRUE(SelectRenderedRooms(records, "all", &chosen, &error));
  EXPECT_EQ(chosen.size(), 20u);
  ASSERT_TRUE(SelectRenderedRooms(records, "r105,r101", &chosen, &error));
  EXPECT_EQ(chosen, (std::vector<std::size_t>{5, 1}));
  EXPECT_FALSE(SelectRenderedRooms(records, "r105,nope", &chosen, &error));
  EXPECT_NE(error.find("nope"), std::string::npos);
  // A small suite renders every room under auto.
  records.resize(5);
  ASSERT_TRUE(SelectRenderedRooms(records, "auto", &chosen, &error));
  EXPECT_EQ(chosen.size(), 5u);
}

TEST(ReportReplay, JsonDifferenceNamesTheFirstDifference) {
  const json a = {
      {"ok", true}, {"windows", {{{"p_error", 0.25}, {"label", "open"}}}}, {"timings", {1, 2}}};
  json b = a;
  b["timings"] = {3};
  EXPECT_EQ(JsonDifference(a, b, {"timings"}, "result"), "");
  b["windows"][0]["p_error"] = 0.25 * (1 + 1e-12);
  EXPECT_EQ(JsonDifference(a, b, {"timings"}, "result"), "");
  b["windows"][0]["p_error"] = 0.3;
  EXPECT_EQ(JsonDifference(a, b, {"timings"}, "result"), "result.windows[0].p_error: 0.25 vs 0.3");
  b = a;
  b["windows"].push_back(a["windows"][0]);
  EXPECT_EQ(JsonDifference(a, b, {"timings"}, "result"), "result.windows: 1 entries vs 2");
  EXPECT_EQ(JsonDifference(a, b, {"timings", "windows"}, "result"), "");
}

}  // namespace
}  // namespace thermo::scenarios
