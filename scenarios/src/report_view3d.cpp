// The report's interactive 3D view (see report_view3d.h): the payload the
// viewer script draws and the figure that carries it.
#include "thermo/scenarios/report_view3d.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <sstream>

#include "report_assets.h"
#include "thermo/hw/palette.h"
#include "thermo/scenarios/report_render.h"
#include "thermo/scenarios/scoring.h"

namespace thermo::scenarios {
using nlohmann::json;

namespace {

json Point(const Eigen::Vector3d& p) { return json::array({p.x(), p.y(), p.z()}); }

json Corners(const std::array<Eigen::Vector3d, 4>& corners) {
  json out = json::array();
  for (const Eigen::Vector3d& p : corners) out.push_back(Point(p));
  return out;
}

// The decimated cloud, quantized (positions to uint16 over their bounding box,
// temperatures to a palette index).
json CloudJson(const core::ThermalCloud& cloud, const std::vector<std::size_t>& indices,
               const std::array<double, 2>& range) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::max());
  Eigen::Vector3d hi = -lo;
  for (std::size_t i : indices) {
    lo = lo.cwiseMin(cloud.points_data[i].cast<double>());
    hi = hi.cwiseMax(cloud.points_data[i].cast<double>());
  }
  if (indices.empty()) lo = hi = Eigen::Vector3d::Zero();
  const Eigen::Vector3d step = ((hi - lo) / 65535.0).cwiseMax(Eigen::Vector3d::Constant(1e-9));
  std::vector<std::uint8_t> positions, colour;
  positions.reserve(6 * indices.size());
  colour.reserve(indices.size());
  const double width = range[1] - range[0];
  for (std::size_t i : indices) {
    const Eigen::Vector3d p = cloud.points_data[i].cast<double>();
    for (int a = 0; a < 3; ++a) {
      const double q = std::clamp(std::round((p[a] - lo[a]) / step[a]), 0.0, 65535.0);
      const auto v = static_cast<std::uint16_t>(q);
      positions.push_back(static_cast<std::uint8_t>(v & 0xff));  // little-endian
      positions.push_back(static_cast<std::uint8_t>(v >> 8));
    }
    const float t = cloud.temperature_c[i];
    colour.push_back(std::isfinite(t) ? static_cast<std::uint8_t>(std::clamp(
                                            std::round((t - range[0]) / width * 254.0), 0.0, 254.0))
                                      : std::uint8_t{255});
  }
  std::vector<std::uint8_t> palette;
  for (int k = 0; k < 256; ++k) {
    const Rgb c = k < 255
                      ? TemperatureColour(static_cast<float>(range[0] + width * k / 254.0), range)
                      : kUnseenColour;
    palette.insert(palette.end(), {c.r, c.g, c.b});
  }
  return {{"count", indices.size()},
          {"origin", Point(lo)},
          {"step", Point(step)},
          {"positions_u16", Base64(positions.data(), positions.size())},
          {"colour_index", Base64(colour.data(), colour.size())},
          {"palette_rgb", Base64(palette.data(), palette.size())}};
}

// The detected walls as vertical quads between their neighbours' intersections.
json WallQuads(const core::WallResult& walls, double z0, double z1) {
  json out = json::array();
  if (!walls.ok) return out;
  std::array<Eigen::Vector2d, 4> corner{};  // corner[k]: wall k meets wall k+1
  for (std::size_t k = 0; k < 4; ++k) {
    const core::WallLine& a = walls.walls[k];
    const core::WallLine& b = walls.walls[(k + 1) % 4];
    Eigen::Matrix2d m;
    m << a.normal.x(), a.normal.y(), b.normal.x(), b.normal.y();
    if (std::abs(m.determinant()) < 1e-6) return out;  // parallel neighbours: no quads
    corner[k] = m.inverse() * Eigen::Vector2d(a.offset, b.offset);
  }
  for (std::size_t k = 0; k < 4; ++k) {
    const Eigen::Vector2d s = corner[(k + 3) % 4], e = corner[k];
    out.push_back(
        {{"corners",
          Corners({Eigen::Vector3d(s.x(), s.y(), z0), Eigen::Vector3d(e.x(), e.y(), z0),
                   Eigen::Vector3d(e.x(), e.y(), z1), Eigen::Vector3d(s.x(), s.y(), z1)})},
         {"colour", CssColour(kView3dWallColour)},
         {"inferred", walls.walls[k].inferred}});
  }
  return out;
}

json DetectedWindows(const GroundTruth& truth, const core::PipelineResult& recorded,
                     const std::vector<int>& true_of_detected) {
  json out = json::array();
  for (std::size_t k = 0; k < recorded.windows.size(); ++k) {
    const core::DetectedWindow& w = recorded.windows[k];
    const int t = k < true_of_detected.size() ? true_of_detected[k] : -1;
    json matched = nullptr;
    if (t >= 0 && static_cast<std::size_t>(t) < truth.windows.size()) {
      const TruthWindow& tw = truth.windows[static_cast<std::size_t>(t)];
      matched = {{"id", tw.id}, {"state", sim::ToString(tw.state)}};
    }
    const double p_max = *std::max_element(w.posterior.begin(), w.posterior.end());
    out.push_back({{"index", k},
                   {"label", core::ToString(w.label)},
                   {"labeled", w.labeled},
                   {"posterior", w.posterior},
                   {"p_error", 1.0 - p_max},
                   {"colour", CssColour(LabelColour(w.label))},
                   {"corners", Corners(w.corners_data)},
                   {"truth", matched}});
  }
  return out;
}

}  // namespace

std::vector<std::size_t> DecimateEvenly(const std::vector<std::size_t>& indices, std::size_t cap) {
  const std::size_t n = indices.size();
  if (n <= cap) return indices;
  std::vector<std::size_t> out;
  out.reserve(cap);
  for (std::size_t k = 0; k < cap; ++k) {
    // k · n / cap without overflow for any realistic n (n < 2^40, cap < 2^24).
    out.push_back(indices[static_cast<std::size_t>(static_cast<unsigned long long>(k) * n / cap)]);
  }
  return out;
}

std::string Base64(const std::uint8_t* data, std::size_t size) {
  static const char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((size + 2) / 3 * 4);
  for (std::size_t i = 0; i < size; i += 3) {
    const std::uint32_t b0 = data[i], b1 = i + 1 < size ? data[i + 1] : 0,
                        b2 = i + 2 < size ? data[i + 2] : 0;
    const std::uint32_t v = (b0 << 16) | (b1 << 8) | b2;
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += i + 1 < size ? kAlphabet[(v >> 6) & 63] : '=';
    out += i + 2 < size ? kAlphabet[v & 63] : '=';
  }
  return out;
}

json View3dPayload(const core::ThermalCloud& cloud, const std::vector<std::size_t>& shown,
                   const std::array<double, 2>& range, const GroundTruth& truth,
                   const core::PipelineResult& recorded, const std::vector<int>& true_of_detected,
                   std::size_t max_points) {
  const std::vector<std::size_t> kept = DecimateEvenly(shown, max_points);
  // Wall height: the vertical extent of the points shown.
  double z0 = truth.floor_z_data, z1 = truth.ceiling_z_data;
  if (!kept.empty()) {
    z0 = z1 = cloud.points_data[kept[0]].z();
    for (std::size_t i : kept) {
      z0 = std::min<double>(z0, cloud.points_data[i].z());
      z1 = std::max<double>(z1, cloud.points_data[i].z());
    }
  }
  json true_windows = json::array();
  for (const TruthWindow& w : truth.windows) {
    const auto label = static_cast<core::WindowLabel>(TrueLabelIndex(w.state));
    true_windows.push_back({{"id", w.id},
                            {"state", sim::ToString(w.state)},
                            {"colour", CssColour(LabelColour(label))},
                            {"corners", Corners(w.corners_data)}});
  }
  // Initial camera: above the ceiling, off towards the first room corner.
  const auto corners = RoomCorners(truth);
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  for (const Eigen::Vector2d& c : corners) centre += c / 4.0;
  const double radius = std::max(0.5, (corners[0] - centre).norm());
  const Eigen::Vector2d side = centre + 1.8 * (corners[0] - centre);
  const double mid_z = (truth.floor_z_data + truth.ceiling_z_data) / 2.0;
  return {
      {"cloud", CloudJson(cloud, kept, range)},
      {"range_c", range},
      {"walls", WallQuads(recorded.walls, z0, z1)},
      {"true_windows", true_windows},
      {"detected_windows", DetectedWindows(truth, recorded, true_of_detected)},
      {"camera",
       {{"eye", Point(Eigen::Vector3d(side.x(), side.y(), truth.ceiling_z_data + 1.7 * radius))},
        {"target", Point(Eigen::Vector3d(centre.x(), centre.y(), mid_z))}}}};
}

std::string View3dFigure(const std::string& room, const json& payload, int size) {
  std::string data = payload.dump();
  // "</" cannot occur in a <script> element's text; JSON allows "<\/" for it.
  for (std::size_t at = data.find("</"); at != std::string::npos; at = data.find("</", at + 3)) {
    data.replace(at, 2, "<\\/");
  }
  std::string ramp;
  for (int k = 0; k <= 8; ++k) {
    const auto c = hw::Ironbow(k / 8.0);
    ramp += (k ? "," : "") + CssColour(Rgb{c[0], c[1], c[2]});
  }
  std::ostringstream s;
  s.precision(3);
  const json& range = payload.at("range_c");
  std::string id;
  for (char c : room) id += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  s << "<figure class=\"view3d wide\" id=\"view3d-" << id << "\"><div class=\"v3\"><canvas width=\""
    << size << "\" height=\"" << size << "\"></canvas><div class=\"v3-side\">"
    << "<div class=\"v3-layers\">show: <label><input type=\"checkbox\" data-layer=\"points\" "
       "checked> points</label> <label><input type=\"checkbox\" data-layer=\"walls\" checked> "
       "detected walls</label> <label><input type=\"checkbox\" data-layer=\"true\" checked> true "
       "windows</label> <label><input type=\"checkbox\" data-layer=\"detected\" checked> "
       "detected windows</label></div>"
    << "<div class=\"v3-info\">Click a detected window (solid outline) for its posteriors.</div>"
    << "</div></div>\n<script type=\"application/json\">" << data << "</script>\n"
    << "<figcaption><b>Interactive 3D view</b> (WebGL, three.js " << ThreeVersion()
    << "): drag to rotate, wheel to zoom, right-drag or shift-drag to pan. "
    << payload.at("cloud").at("count").get<std::size_t>() << " points of (a) (at most "
    << kView3dMaxPoints << ", evenly decimated), Ironbow "
    << "<span class=\"ramp\" style=\"background:linear-gradient(to right," << ramp << ")\"></span> "
    << range[0].get<double>() << " … " << range[1].get<double>() << " °C; grey: no thermal image. "
    << "Translucent <span class=\"sw\" style=\"background:" << CssColour(kView3dWallColour)
    << "\"></span> detected walls; windows in the colour of their state "
    << "<span class=\"sw\" style=\"background:"
    << CssColour(LabelColour(core::WindowLabel::kClosed))
    << "\"></span> closed <span class=\"sw\" style=\"background:"
    << CssColour(LabelColour(core::WindowLabel::kOpen)) << "\"></span> open (tilted too) "
    << "<span class=\"sw\" style=\"background:"
    << CssColour(LabelColour(core::WindowLabel::kDamaged))
    << "\"></span> damaged: true windows dashed (true state), detected windows solid over a "
       "translucent fill (predicted label, from the record).</figcaption></figure>\n";
  return s.str();
}

std::string View3dScriptElement() {
  return "<!-- view3d-script begin: three.js " + ThreeVersion() +
         " (MIT licence: report/three.LICENSE) bundled with the report's viewer -->\n"
         "<script id=\"view3d-script\">\n" +
         View3dScript() + "\n</script>\n<!-- view3d-script end -->\n";
}

}  // namespace thermo::scenarios
