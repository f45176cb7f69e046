// The HTML report of a suite run: tables only, inline CSS, no external assets.
#include "thermo/scenarios/report.h"

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <vector>

#include "thermo/scenarios/plots.h"
#include "thermo/scenarios/suite_runner.h"

namespace thermo::scenarios {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string Escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '&':
        out += "&amp;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string Cell(const json& v) {
  if (v.is_number_float()) {
    std::ostringstream s;
    s.precision(4);
    s << v.get<double>();
    return s.str();
  }
  if (v.is_string()) return Escape(v.get<std::string>());
  return Escape(v.dump());
}

// A table of the scalar members of each object in `group` (e.g. walls, windows).
void GroupTable(std::ostringstream& html, const json& summary) {
  html << "<table><tr><th>group</th><th>metric</th><th>value</th></tr>\n";
  for (const auto& [group, value] : summary.items()) {
    if (!value.is_object()) continue;
    for (const auto& [metric, v] : value.items()) {
      if (v.is_object()) continue;
      html << "<tr><td>" << Escape(group) << "</td><td>" << Escape(metric) << "</td><td>" << Cell(v)
           << "</td></tr>\n";
    }
  }
  html << "</table>\n";
}

}  // namespace

bool WriteReport(const fs::path& dir, fs::path* page, std::string* error) {
  std::ifstream in(dir / "summary.json");
  if (!in) {
    *error = (dir / "summary.json").string() + ": not found (run `thermo suite ... --out " +
             dir.string() + "` first)";
    return false;
  }
  json summary;
  try {
    in >> summary;
  } catch (const json::exception& e) {
    *error = (dir / "summary.json").string() + ": not valid JSON: " + e.what();
    return false;
  }
  std::vector<json> rooms;
  std::error_code ec;
  if (fs::is_directory(dir / "rooms", ec)) {
    std::vector<fs::path> files;
    for (const auto& entry : fs::directory_iterator(dir / "rooms")) {
      if (entry.path().extension() == ".json") files.push_back(entry.path());
    }
    std::sort(files.begin(), files.end());
    for (const fs::path& f : files) {
      std::ifstream room_in(f);
      try {
        json j;
        room_in >> j;
        rooms.push_back(std::move(j));
      } catch (const json::exception& e) {
        *error = f.string() + ": not valid JSON: " + e.what();
        return false;
      }
    }
  }

  // Variance vs roughness of the true windows, per state (paper Eq. 5's features).
  std::vector<ScatterSeries> series = {{"closed", {}, {}, 40, 110, 220},
                                       {"open", {}, {}, 230, 130, 20},
                                       {"tilted", {}, {}, 150, 60, 200},
                                       {"damaged", {}, {}, 200, 30, 30}};
  for (const json& r : rooms) {
    for (const json& w : r.value("window_stats", json::array())) {
      if (w.value("points", 0) == 0) continue;
      for (ScatterSeries& s : series) {
        if (s.name == w.value("state", "")) {
          s.x.push_back(w.value("variance_k2", 0.0));
          s.y.push_back(w.value("roughness_k", 0.0));
        }
      }
    }
  }
  const fs::path plot = dir / "plots" / "window_stats.png";
  if (!WriteLogLogScatter(series, "True windows: variance vs roughness of mapped temperatures",
                          "variance (K^2)", "roughness d(x,K) (K)", plot, error)) {
    return false;
  }

  std::ostringstream html;
  html << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
       << "<title>thermo report: " << Escape(summary.value("suite", "")) << "</title>\n"
       << "<style>body{font-family:sans-serif;margin:2em;max-width:80em}"
       << "table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #bbb;"
       << "padding:2px 8px;text-align:left}th{background:#eee}pre{background:#f6f6f6;"
       << "padding:1em}</style></head><body>\n";
  html << "<h1>Suite " << Escape(summary.value("suite", "")) << " — variant "
       << Escape(summary.value("variant", "")) << "</h1>\n";
  html << "<pre>" << Escape(SummaryText(summary)) << "</pre>\n<h2>Metrics</h2>\n";
  GroupTable(html, summary);
  html << "<h2>Window temperature statistics</h2>\n<p>Each true window's mapped temperatures: "
          "variance and roughness (mean |t_j − t_k| over the 4 nearest neighbours), the two "
          "features the paper's energies (Eq. 5) rely on.</p>\n"
       << "<img src=\"plots/window_stats.png\" alt=\"variance vs roughness per state\">\n";
  html << "<h2>Rooms</h2>\n<table><tr><th>room</th><th>walls ok</th><th>windows (true / "
          "detected / matched)</th><th>failure</th><th>rerun</th></tr>\n";
  for (const json& r : rooms) {
    const json& walls = r.value("walls", json::object());
    const json& windows = r.value("windows", json::object());
    html << "<tr><td>" << Escape(r.value("room", "")) << "</td><td>"
         << Cell(walls.value("success", json(nullptr))) << "</td><td>"
         << Cell(windows.value("true", json(nullptr))) << " / "
         << Cell(windows.value("detected", json(nullptr))) << " / "
         << Cell(windows.value("matched", json(nullptr))) << "</td><td>"
         << Escape(r.value("failed_stage", "")) << "</td><td><code>" << Escape(r.value("rerun", ""))
         << "</code></td></tr>\n";
  }
  html << "</table>\n</body></html>\n";
  *page = dir / "index.html";
  return WriteFileAtomic(*page, html.str(), error);
}

}  // namespace thermo::scenarios
