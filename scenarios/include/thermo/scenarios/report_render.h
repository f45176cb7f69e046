// The report's three per-room figures, drawn with OpenGL on a GlCanvas:
//   (a) the thermal point cloud in false colour (hw::Ironbow, the palette of
//       the dataset previews) seen from above the room with the ceiling left
//       out, detected windows outlined green when matched to a true window,
//       false detections red and missed true windows magenta (paper Fig. 7);
//   (b) the 2D projection of the wall points onto the floor plane (paper
//       Eq. 1 with n = z) with the true walls and the detected walls as lines
//       (paper Fig. 3);
//   (c) the temperature histogram of each detected window's points, bars
//       coloured by the predicted label (paper Fig. 5).
// Everything here is deterministic: the same inputs give the same pixels.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "thermo/core/pipeline.h"
#include "thermo/core/thermal_cloud.h"
#include "thermo/scenarios/ground_truth.h"
#include "thermo/scenarios/report_canvas.h"

namespace thermo::scenarios {

// Colours of the renders; the HTML legends use the same values (CssColour).
inline constexpr Rgb kMatchedColour{30, 220, 60};       // detected and matched: green
inline constexpr Rgb kFalseColour{240, 30, 30};         // detected, no true window: red
inline constexpr Rgb kMissedColour{230, 40, 230};       // true window not detected: magenta
inline constexpr Rgb kTrueWallColour{40, 100, 240};     // true walls: blue
inline constexpr Rgb kDetectedWallColour{255, 150, 0};  // detected walls: orange
inline constexpr Rgb kUnseenColour{110, 110, 110};      // points no image saw (NaN): grey
inline constexpr Rgb kPlanPointColour{70, 70, 70};      // floor-plan points: dark grey
inline constexpr Rgb kBackgroundColour{255, 255, 255};  // white

// "#rrggbb".
std::string CssColour(Rgb colour);
// Colour of a predicted label in the histograms: closed blue, open orange, damaged purple.
Rgb LabelColour(core::WindowLabel label);
// Ironbow colour (hw::Ironbow) of t_c on the display range [range[0], range[1]]
// (clamped); kUnseenColour for NaN. Precondition: range[0] < range[1].
Rgb TemperatureColour(float t_c, const std::array<double, 2>& range);

// A closed quadrilateral outline in frame D.
struct Outline {
  std::array<Eigen::Vector3d, 4> corners_data{};
  Rgb colour;
};

// A camera for figure (a).
struct ViewCamera {
  Eigen::Matrix4d projection = Eigen::Matrix4d::Identity();
  Eigen::Matrix4d modelview = Eigen::Matrix4d::Identity();
  Eigen::Vector3d eye_data = Eigen::Vector3d::Zero();
  double fovy_deg = 90.0;
};

// The four floor corners of the true room in D's floor plane (wall k meets
// wall k+1), from the truth walls' start points and directions.
std::array<Eigen::Vector2d, 4> RoomCorners(const GroundTruth& truth);

// A camera above the room's centre looking straight down, D's +y up in the
// image, high enough (one room half-diagonal above the ceiling) that every
// wall's inner face is seen and the field of view holds the whole room.
ViewCamera OverheadCamera(const GroundTruth& truth, int width, int height);

// The points figure (a) shows: inside the true room or at most margin_m
// outside a wall (window reveals and openings), below ceiling − 0.12 m.
std::vector<std::size_t> ThermalViewPoints(const core::ThermalCloud& cloud,
                                           const GroundTruth& truth, double margin_m = 0.6);

// Figure (a): clears the canvas, draws cloud.points_data[indices] in false
// colour over `range` (depth-tested, point_px pixels) and the outlines on top
// (3 px, not depth-tested, so a window is never hidden by points).
void DrawThermalView(GlCanvas& canvas, const ViewCamera& camera, const core::ThermalCloud& cloud,
                     const std::vector<std::size_t>& indices, const std::array<double, 2>& range,
                     const std::vector<Outline>& outlines, float point_px);

// The part of D's floor plane that figure (b) shows: x right, y up.
struct PlanExtent {
  double x0 = 0, x1 = 1, y0 = 0, y1 = 1;
};

// The true room's corners with a margin on every side, widened along one axis
// so that the extent has the canvas's aspect ratio (metres are square).
PlanExtent PlanExtentOf(const GroundTruth& truth, int width, int height, double margin_m = 0.6);

// Figure (b): clears the canvas, draws every point with floor_z + band_m < z <
// ceiling_z − band_m projected onto the floor plane (paper Eq. 1, n = z) as
// 1-px dark points on top of the true walls (7 px) and the detected walls
// (3 px, over the true ones) drawn as lines n·p = offset across the extent.
void DrawFloorPlan(GlCanvas& canvas, const PlanExtent& extent,
                   const std::vector<Eigen::Vector3f>& points_data, double floor_z,
                   double ceiling_z, const std::vector<core::WallLine>& true_walls,
                   const std::vector<core::WallLine>& detected_walls, double band_m = 0.15);

// The temperatures of the cloud's points that lie on a window rectangle:
// in-plane coordinates within the rectangle (corners BL, BR, TR, TL) and at
// most depth_m off its plane on either side; NaN temperatures left out.
std::vector<float> WindowPointTemperatures(const core::ThermalCloud& cloud,
                                           const std::array<Eigen::Vector3d, 4>& corners_data,
                                           double depth_m = 0.3);

// One histogram panel of figure (c).
struct HistogramPanel {
  std::vector<float> temperature_c;
  Rgb bar_colour;    // the predicted label's colour
  Rgb strip_colour;  // a strip above the bars: the true state's colour, or kFalseColour
};

// Pixel layout of figure (c): panels side by side, each panel_width wide.
struct HistogramLayout {
  int panel_width = 200, height = 150;
  int margin_x = 8, margin_bottom = 10, strip_height = 8, gap_top = 6;
  int bins = 24;
};

// Bin of t_c on [t0, t1] with `bins` bins (values outside go to the end bins).
int HistogramBin(float t_c, double t0, double t1, int bins);

// Figure (c): clears the canvas and draws each panel's histogram over the
// common range [t0, t1] (bars scaled to that panel's highest bin), a black
// baseline and the strip. Returns each panel's highest bin count. The canvas
// must be layout.panel_width · panels wide and layout.height high (throws
// std::invalid_argument otherwise).
std::vector<int> DrawHistograms(GlCanvas& canvas, const std::vector<HistogramPanel>& panels,
                                double t0, double t1, const HistogramLayout& layout);

}  // namespace thermo::scenarios
