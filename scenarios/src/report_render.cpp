// The report's per-room figures (see report_render.h): overhead false-colour
// view with window outlines (paper Fig. 7), floor-plane projection with true
// and detected walls (paper Eq. 1 and Fig. 3), window temperature histograms
// (paper Fig. 5).
#include "thermo/scenarios/report_render.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "thermo/hw/palette.h"

namespace thermo::scenarios {

std::string CssColour(Rgb colour) {
  char text[8];
  std::snprintf(text, sizeof(text), "#%02x%02x%02x", colour.r, colour.g, colour.b);
  return text;
}

Rgb LabelColour(core::WindowLabel label) {
  switch (label) {
    case core::WindowLabel::kClosed:
      return Rgb{50, 110, 220};
    case core::WindowLabel::kOpen:
      return Rgb{245, 150, 20};
    case core::WindowLabel::kDamaged:
      return Rgb{150, 50, 190};
  }
  return Rgb{0, 0, 0};
}

Rgb TemperatureColour(float t_c, const std::array<double, 2>& range) {
  if (!std::isfinite(t_c)) return kUnseenColour;
  const auto rgb = hw::Ironbow((t_c - range[0]) / (range[1] - range[0]));
  return Rgb{rgb[0], rgb[1], rgb[2]};
}

std::array<Eigen::Vector2d, 4> RoomCorners(const GroundTruth& truth) {
  std::vector<Eigen::Vector2d> ends;
  for (const TruthWall& wall : truth.walls) {
    ends.push_back(wall.start_data);
    ends.push_back(wall.start_data + wall.length * wall.direction_data);
  }
  std::array<Eigen::Vector2d, 4> corners{};
  std::size_t count = 0;
  for (const Eigen::Vector2d& p : ends) {
    bool seen = false;
    for (std::size_t k = 0; k < count; ++k) seen = seen || (corners[k] - p).norm() < 1e-3;
    if (!seen && count < corners.size()) corners[count++] = p;
  }
  // A degenerate truth (fewer than four distinct ends) repeats the last corner.
  for (std::size_t k = count; k < corners.size(); ++k) {
    corners[k] = count ? corners[count - 1] : Eigen::Vector2d::Zero();
  }
  return corners;
}

namespace {

Eigen::Vector2d CentreOf(const std::array<Eigen::Vector2d, 4>& corners) {
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (const Eigen::Vector2d& p : corners) c += p / 4.0;
  return c;
}

}  // namespace

ViewCamera OverheadCamera(const GroundTruth& truth, int width, int height) {
  const auto corners = RoomCorners(truth);
  const Eigen::Vector2d centre = CentreOf(corners);
  double radius = 0.5;
  for (const Eigen::Vector2d& p : corners) radius = std::max(radius, (p - centre).norm());
  // One half-diagonal above the ceiling: the wall tops land at ~45° off the
  // axis and the floor edges at about half that radius, so each wall's inner
  // face is a band of the image.
  const double height_above = radius;
  ViewCamera camera;
  camera.eye_data = Eigen::Vector3d(centre.x(), centre.y(), truth.ceiling_z_data + height_above);
  const Eigen::Vector3d target(centre.x(), centre.y(), truth.floor_z_data);
  const double aspect = static_cast<double>(width) / height;
  // Fit the wall tops (distance `radius` off the axis, height_above below the
  // eye) with 12 % to spare in the narrower direction.
  const double half_tan = 1.12 * radius / height_above / std::min(1.0, aspect);
  camera.fovy_deg = 2.0 * std::atan(half_tan) * 180.0 / 3.14159265358979323846;
  const double room_height = truth.ceiling_z_data - truth.floor_z_data;
  camera.projection =
      PerspectiveMatrix(2.0 * std::atan(half_tan), aspect, 0.05, height_above + room_height + 20.0);
  camera.modelview = LookAtMatrix(camera.eye_data, target, Eigen::Vector3d::UnitY());
  return camera;
}

std::vector<std::size_t> ThermalViewPoints(const core::ThermalCloud& cloud,
                                           const GroundTruth& truth, double margin_m) {
  std::vector<std::size_t> indices;
  const double z_max = truth.ceiling_z_data - 0.12;
  for (std::size_t i = 0; i < cloud.points_data.size(); ++i) {
    const Eigen::Vector3f& p = cloud.points_data[i];
    if (!(p.z() < z_max)) continue;
    bool inside = true;
    for (const TruthWall& wall : truth.walls) {
      const double signed_distance =
          wall.normal_data.dot(Eigen::Vector2d(p.x(), p.y())) - wall.offset;
      inside = inside && signed_distance >= -margin_m;
    }
    if (inside) indices.push_back(i);
  }
  return indices;
}

void DrawThermalView(GlCanvas& canvas, const ViewCamera& camera, const core::ThermalCloud& cloud,
                     const std::vector<std::size_t>& indices, const std::array<double, 2>& range,
                     const std::vector<Outline>& outlines, float point_px) {
  canvas.Clear(Rgb{0, 0, 0});
  canvas.SetView(camera.projection, camera.modelview);
  std::vector<Eigen::Vector3f> points;
  std::vector<Rgb> colours;
  points.reserve(indices.size());
  colours.reserve(indices.size());
  for (std::size_t i : indices) {
    points.push_back(cloud.points_data[i]);
    colours.push_back(TemperatureColour(cloud.temperature_c[i], range));
  }
  canvas.DrawPoints(points, colours, point_px, true);
  for (const Outline& outline : outlines) {
    std::vector<Eigen::Vector3d> ends;
    for (std::size_t k = 0; k < 4; ++k) {
      ends.push_back(outline.corners_data[k]);
      ends.push_back(outline.corners_data[(k + 1) % 4]);
    }
    canvas.DrawLines(ends, outline.colour, 3.0f, false);
  }
}

PlanExtent PlanExtentOf(const GroundTruth& truth, int width, int height, double margin_m) {
  const auto corners = RoomCorners(truth);
  PlanExtent e{corners[0].x(), corners[0].x(), corners[0].y(), corners[0].y()};
  for (const Eigen::Vector2d& p : corners) {
    e.x0 = std::min(e.x0, p.x());
    e.x1 = std::max(e.x1, p.x());
    e.y0 = std::min(e.y0, p.y());
    e.y1 = std::max(e.y1, p.y());
  }
  e.x0 -= margin_m, e.x1 += margin_m, e.y0 -= margin_m, e.y1 += margin_m;
  const double aspect = static_cast<double>(width) / height;
  const double w = e.x1 - e.x0, h = e.y1 - e.y0;
  if (w / h < aspect) {
    const double grow = (h * aspect - w) / 2.0;
    e.x0 -= grow, e.x1 += grow;
  } else {
    const double grow = (w / aspect - h) / 2.0;
    e.y0 -= grow, e.y1 += grow;
  }
  return e;
}

namespace {

// A wall line n·p = offset as one segment reaching past the extent on both sides.
void AppendWallSegment(const core::WallLine& wall, const PlanExtent& extent,
                       std::vector<Eigen::Vector3d>* ends) {
  const Eigen::Vector2d centre((extent.x0 + extent.x1) / 2.0, (extent.y0 + extent.y1) / 2.0);
  const double reach = 2.0 * std::hypot(extent.x1 - extent.x0, extent.y1 - extent.y0);
  const Eigen::Vector2d n = wall.normal.normalized();
  const Eigen::Vector2d foot = centre - (n.dot(centre) - wall.offset) * n;
  const Eigen::Vector2d along(-n.y(), n.x());
  const Eigen::Vector2d a = foot - reach * along, b = foot + reach * along;
  ends->emplace_back(a.x(), a.y(), 0.0);
  ends->emplace_back(b.x(), b.y(), 0.0);
}

}  // namespace

void DrawFloorPlan(GlCanvas& canvas, const PlanExtent& extent,
                   const std::vector<Eigen::Vector3f>& points_data, double floor_z,
                   double ceiling_z, const std::vector<core::WallLine>& true_walls,
                   const std::vector<core::WallLine>& detected_walls, double band_m) {
  canvas.Clear(kBackgroundColour);
  canvas.SetView(OrthographicMatrix(extent.x0, extent.x1, extent.y0, extent.y1, -1.0, 1.0),
                 Eigen::Matrix4d::Identity());
  std::vector<Eigen::Vector3f> projected;
  for (const Eigen::Vector3f& p : points_data) {
    // Paper Eq. 1 with the floor normal n = z: p' = p − (n·p) n.
    if (p.z() > floor_z + band_m && p.z() < ceiling_z - band_m)
      projected.emplace_back(p.x(), p.y(), 0.0f);
  }
  std::vector<Eigen::Vector3d> true_ends, detected_ends;
  for (const core::WallLine& wall : true_walls) AppendWallSegment(wall, extent, &true_ends);
  for (const core::WallLine& wall : detected_walls) AppendWallSegment(wall, extent, &detected_ends);
  canvas.DrawLines(true_ends, kTrueWallColour, 7.0f, false);
  canvas.DrawLines(detected_ends, kDetectedWallColour, 3.0f, false);
  // Points last: wall points lie on the wall lines and must stay visible.
  canvas.DrawPoints(projected, std::vector<Rgb>(projected.size(), kPlanPointColour), 1.0f, false);
}

std::vector<float> WindowPointTemperatures(const core::ThermalCloud& cloud,
                                           const std::array<Eigen::Vector3d, 4>& corners_data,
                                           double depth_m) {
  const Eigen::Vector3d origin = corners_data[0];
  Eigen::Vector3d u_axis = corners_data[1] - corners_data[0];
  Eigen::Vector3d v_axis = corners_data[3] - corners_data[0];
  const double u_length = u_axis.norm(), v_length = v_axis.norm();
  std::vector<float> temperatures;
  if (!(u_length > 1e-6) || !(v_length > 1e-6)) return temperatures;
  u_axis /= u_length;
  v_axis /= v_length;
  const Eigen::Vector3d normal = u_axis.cross(v_axis).normalized();
  for (std::size_t i = 0; i < cloud.points_data.size(); ++i) {
    if (!std::isfinite(cloud.temperature_c[i])) continue;
    const Eigen::Vector3d d = cloud.points_data[i].cast<double>() - origin;
    const double u = d.dot(u_axis), v = d.dot(v_axis);
    if (u < 0.0 || u > u_length || v < 0.0 || v > v_length) continue;
    if (std::abs(d.dot(normal)) > depth_m) continue;
    temperatures.push_back(cloud.temperature_c[i]);
  }
  return temperatures;
}

int HistogramBin(float t_c, double t0, double t1, int bins) {
  const double s = (t_c - t0) / (t1 - t0) * bins;
  return std::clamp(static_cast<int>(std::floor(s)), 0, bins - 1);
}

std::vector<int> DrawHistograms(GlCanvas& canvas, const std::vector<HistogramPanel>& panels,
                                double t0, double t1, const HistogramLayout& layout) {
  const int expected_width = layout.panel_width * static_cast<int>(panels.size());
  if (canvas.width() != expected_width || canvas.height() != layout.height) {
    throw std::invalid_argument(
        "DrawHistograms: the canvas is " + std::to_string(canvas.width()) + "x" +
        std::to_string(canvas.height()) + " but " + std::to_string(panels.size()) +
        " panels need " + std::to_string(expected_width) + "x" + std::to_string(layout.height));
  }
  if (!(t1 > t0) || layout.bins < 1) {
    throw std::invalid_argument("DrawHistograms: need t0 < t1 and at least one bin");
  }
  canvas.Clear(kBackgroundColour);
  // Pixel coordinates, y up: x in [0, width], y in [0, height].
  canvas.SetView(OrthographicMatrix(0, canvas.width(), 0, canvas.height(), -1.0, 1.0),
                 Eigen::Matrix4d::Identity());
  const double plot_width = layout.panel_width - 2.0 * layout.margin_x;
  const double bin_width = plot_width / layout.bins;
  const double base_y = layout.margin_bottom;
  const double top_y = layout.height - layout.strip_height - layout.gap_top;
  std::vector<int> highest(panels.size(), 0);
  std::vector<Eigen::Vector4d> axes;
  for (std::size_t k = 0; k < panels.size(); ++k) {
    const double x0 = static_cast<double>(k) * layout.panel_width + layout.margin_x;
    std::vector<int> counts(static_cast<std::size_t>(layout.bins), 0);
    for (float t : panels[k].temperature_c) {
      if (std::isfinite(t))
        ++counts[static_cast<std::size_t>(HistogramBin(t, t0, t1, layout.bins))];
    }
    highest[k] = *std::max_element(counts.begin(), counts.end());
    std::vector<Eigen::Vector4d> bars;
    for (int b = 0; b < layout.bins; ++b) {
      const int c = counts[static_cast<std::size_t>(b)];
      if (c == 0) continue;
      const double h = (top_y - base_y) * c / highest[k];
      // One pixel between neighbouring bars.
      bars.emplace_back(x0 + b * bin_width, base_y, x0 + (b + 1) * bin_width - 1.0, base_y + h);
    }
    canvas.DrawRects(bars, panels[k].bar_colour);
    canvas.DrawRects(
        {Eigen::Vector4d(x0, layout.height - layout.strip_height, x0 + plot_width, layout.height)},
        panels[k].strip_colour);
    axes.emplace_back(x0, base_y - 2.0, x0 + plot_width, base_y);
  }
  canvas.DrawRects(axes, Rgb{0, 0, 0});
  return highest;
}

}  // namespace thermo::scenarios
