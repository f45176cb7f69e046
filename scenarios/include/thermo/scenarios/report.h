// `thermo report DIR`: a self-contained index.html (no network access needed,
// no external scripts, styles or fonts) over a sweep folder (WriteSweepReport,
// below) or over a suite output folder: the summary
// tables, the window-statistics plot, one row per room and, for the rooms
// chosen by ReportOptions::renders, three OpenGL (OSMesa) renders per room
// (report_render.h) as PNG files in DIR/report/ beside index.html.
//
// Where the pixels come from: the suite keeps no thermal cloud, so the report
// re-creates it for every rendered room by running the suite's own code path
// (SimulateRoom on DIR/scenarios/<room>.yaml, then RunPipeline with the
// record's variant, season and seed), which is deterministic. The figures
// draw the RECORDED detection and scoring (DIR/rooms/<room>.json, the numbers
// of the tables) over the re-created cloud; the re-run detection is compared
// with the record and the page says, per room, whether it reproduced and if
// not where it first differs (e.g. the pipeline changed since the suite ran).
//
// Each rendered room (the first kView3dMaxViews of them) also gets an
// interactive WebGL 3D view in the page (report_view3d.h): the cloud of view (a) decimated to at
// most kView3dMaxPoints points in the same false colour, the detected walls, the true windows
// (dashed) and the detected windows (solid), orbit controls, and per clicked detected window its
// recorded posteriors, label, P(error) and matched true window. Its script is three.js (npm
// `three`, the version tools/report_assets/package-lock.json pins) bundled with
// tools/report_assets/view3d.js at build time and embedded in the binary; the
// page inlines it once and DIR/report/three.LICENSE holds its licence. The page
// stays self-contained: it loads nothing but its own PNGs.
#pragma once

#include <cstddef>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace thermo::scenarios {

// The most points one room's 3D view carries (7 bytes per point before
// base64: about 1.9 MB of page per room at the cap).
inline constexpr std::size_t kView3dMaxPoints = 200000;
// The most rooms with a 3D view in one page (the first rendered ones; the
// others say why they have none): a browser keeps at most 16 WebGL contexts
// per page and drops the oldest beyond that.
inline constexpr std::size_t kView3dMaxViews = 12;

struct ReportOptions {
  // Which rooms get renders: "auto" (all when the suite has at most 12 rooms,
  // else the 8 worst by windows f1 then label accuracy, plus the 2 best),
  // "all", "none", a number N (the N worst plus the 2 best), or a
  // comma-separated list of room names.
  std::string renders = "auto";
  unsigned threads = 0;  // rooms re-created at once; 0 = all cores
  int image_size = 560;  // width and height of the view and floor-plan renders
  bool progress = true;  // one line per rendered room on stderr
};

// Reads DIR/summary.json and DIR/rooms/*.json, writes DIR/report/*.png and
// DIR/index.html (atomically, last). Returns false with *error naming what to
// fix (missing summary, malformed record, bad --renders value, unwritable
// folder). A room that cannot be re-created (missing scenario, simulator
// failure) is reported in the page, not an error.
bool WriteReport(const std::filesystem::path& dir, const ReportOptions& options,
                 std::filesystem::path* page, std::string* error);
// The same with the default options.
bool WriteReport(const std::filesystem::path& dir, std::filesystem::path* page, std::string* error);

// True when `dir` is a `thermo sweep` output folder: DIR/sweep.json and no
// DIR/summary.json. WriteReport renders such a folder with WriteSweepReport
// (its ReportOptions do not apply).
bool IsSweepFolder(const std::filesystem::path& dir);
// `thermo report` on a sweep folder: DIR/index.html over DIR/sweep.json with
// the curves (DIR/plots/<metric>.png), the table of where each metric crosses
// the sweep's level with its interval, per variant the worst cells (lowest
// walls success, windows F1 or label accuracy) with their worst room's rerun
// command and the commands that rerun the cell's suite and render its rooms,
// and per variant every cell's headline metrics with their intervals. Reads
// the cells' room records when DIR/cells/ is present; false with *error for a
// missing or malformed sweep.json or an unwritable page.
bool WriteSweepReport(const std::filesystem::path& dir, std::filesystem::path* page,
                      std::string* error);

// The indices of `records` (room records, sorted by room name) that get
// renders under `renders` (see ReportOptions). Returns false with *error for
// a malformed value or an unknown room name.
bool SelectRenderedRooms(const std::vector<nlohmann::json>& records, const std::string& renders,
                         std::vector<std::size_t>* chosen, std::string* error);

// The first difference between two JSON values as "path: a vs b" (numbers
// equal within a relative 1e-9), or "" when they agree. Object members named
// in `ignore` are skipped at every depth.
std::string JsonDifference(const nlohmann::json& a, const nlohmann::json& b,
                           const std::vector<std::string>& ignore, const std::string& path = "");

}  // namespace thermo::scenarios
