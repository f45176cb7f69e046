// The report's interactive 3D view of a rendered room (report.h): the data a
// page's <figure class="view3d"> carries for the viewer script (three.js,
// tools/report_assets/view3d.js, embedded at build time), and the figure's HTML.
//
// Payload (JSON, written into the page; all coordinates metres in frame D):
//   cloud: {count, origin[3], step[3], positions_u16, colour_index, palette_rgb}
//     count ≤ kView3dMaxPoints points of the static view (a) (ThermalViewPoints:
//     ceiling left out), picked by DecimateEvenly; positions_u16: base64 of
//     little-endian uint16 x, y, z per point, p = origin + step · q;
//     colour_index: base64 of one byte per point, 0..254 the temperature on
//     range_c (clamped) and 255 no thermal image; palette_rgb: base64 of 256 ×
//     RGB, entry i < 255 = TemperatureColour at range_c[0] + i/254 · width (the
//     Ironbow map of the static renders), entry 255 = kUnseenColour.
//   range_c[2]: the colour range (°C), the figure's legend.
//   walls: the detected walls (none when the wall stage failed), each
//     {corners[4][3], colour (kView3dWallColour), inferred}: a vertical quad between the corners
//     where wall k meets walls k−1 and k+1, from the lowest to the highest
//     of the cloud's points in the view.
//   true_windows: {id, state, colour, corners[4][3]} per true window, colour
//     = LabelColour of the true state (tilted counts as open).
//   detected_windows: {index, label, labeled, posterior[3] (closed, open,
//     damaged), p_error = 1 − max posterior, colour (LabelColour of the label),
//     corners[4][3], truth: {id, state} of the matched true window or null},
//     from the RECORDED result (DIR/rooms/<room>.json), as the tables.
//   camera: {eye[3], target[3]}: the initial view, from a room corner above
//     the ceiling towards the room's centre.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "thermo/core/pipeline.h"
#include "thermo/core/thermal_cloud.h"
#include "thermo/scenarios/ground_truth.h"
#include "thermo/scenarios/report.h"
#include "thermo/scenarios/report_canvas.h"

namespace thermo::scenarios {

// The detected walls' colour in the 3D view: cyan, apart from the label
// colours (the floor plan's orange would read as "open").
inline constexpr Rgb kView3dWallColour{0, 190, 200};

// At most `cap` of `indices`, spread evenly in their order: element
// floor(k · n / cap) for k = 0 … cap−1 when n > cap, else all. Deterministic.
std::vector<std::size_t> DecimateEvenly(const std::vector<std::size_t>& indices, std::size_t cap);

// RFC 4648 base64 with padding.
std::string Base64(const std::uint8_t* data, std::size_t size);

// The payload above. `shown` are the cloud indices of view (a), `range` its
// colour range; true_of_detected[k] is the truth index matched to detected
// window k or −1 (the recorded outcomes).
nlohmann::json View3dPayload(const core::ThermalCloud& cloud, const std::vector<std::size_t>& shown,
                             const std::array<double, 2>& range, const GroundTruth& truth,
                             const core::PipelineResult& recorded,
                             const std::vector<int>& true_of_detected,
                             std::size_t max_points = kView3dMaxPoints);

// The <figure class="view3d"> of one room: canvas (size × size), layer
// switches, the click panel, the payload as <script type="application/json">
// ("</" escaped) and the caption with the colour legend.
std::string View3dFigure(const std::string& room, const nlohmann::json& payload, int size);

// The page's viewer script element (the embedded bundle, once per page) with
// the begin and end marker comments the headless-browser test strips.
std::string View3dScriptElement();

}  // namespace thermo::scenarios
