// The HTML report of a sweep folder (report.h, WriteSweepReport): the curves
// `thermo sweep` drew, the 0.9 crossings, the worst cells with the commands
// that rerun and render them, and every cell's headline metrics per variant.
// Everything comes from DIR/sweep.json and the cells' room records; nothing is
// recomputed, so the page shows the numbers of sweep.csv.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <sstream>

#include "report_internal.h"
#include "thermo/scenarios/report.h"
#include "thermo/scenarios/room_record.h"
#include "thermo/scenarios/suite_runner.h"
#include "thermo/scenarios/sweep.h"

namespace thermo::scenarios {

namespace {

namespace fs = std::filesystem;
using internal::HtmlEscape;
using nlohmann::json;

// The metrics of the tables, in column order, with their headings. The first
// three rank the worst cells (see WorstCells).
struct Column {
  const char* metric;
  const char* heading;
};
constexpr Column kColumns[] = {{"walls_success_rate", "walls ok"},
                               {"windows_f1", "windows F1"},
                               {"label_accuracy", "label accuracy"},
                               {"windows_recall", "windows recall"},
                               {"windows_precision", "windows precision"},
                               {"windows_mean_iou", "mean IoU"},
                               {"log_loss", "log loss"},
                               {"ece", "ECE"}};
constexpr std::size_t kRankingColumns = 3;
// Worst cells listed per variant.
constexpr std::size_t kWorstCells = 5;

std::string Fixed(double v, int digits = 3) {
  if (!std::isfinite(v)) return "—";
  char text[48];
  std::snprintf(text, sizeof text, "%.*f", digits, v);
  return text;
}

// One sweep.json row.
struct Row {
  double value = 0.0, lo = 0.0, hi = 0.0;
  long n = 0;
};

// The sweep.json content the page needs.
struct SweepResult {
  std::string name, role, file;
  int rooms_per_cell = 0;
  double level = 0.9;
  std::vector<std::string> variants;
  json parameters, cells, crossings;
  std::vector<std::string> metrics;  // in the rows' order
  std::map<std::pair<std::string, std::string>, std::map<std::string, Row>>
      rows;  // (cell, variant)
};

// Reads DIR/sweep.json (thermo-sweep-result/1); false with *error naming the
// file and what is wrong.
bool ReadSweepResult(const fs::path& dir, SweepResult* result, std::string* error) {
  const fs::path file = dir / "sweep.json";
  json j;
  if (!ReadJsonFile(file, &j, error)) return false;
  try {
    if (!j.is_object() || j.value("schema", "") != "thermo-sweep-result/1") {
      *error = file.string() +
               ": not a sweep result (schema is not thermo-sweep-result/1); rerun "
               "`thermo sweep SWEEP --out " +
               dir.string() + "`";
      return false;
    }
    result->name = j.at("sweep").get<std::string>();
    result->role = j.value("role", "");
    result->file = j.value("file", "");
    result->rooms_per_cell = j.value("rooms_per_cell", 0);
    result->level = j.value("crossing_level", 0.9);
    result->variants = j.at("variants").get<std::vector<std::string>>();
    result->parameters = j.at("parameters");
    result->cells = j.at("cells");
    result->crossings = j.value("crossings", json::array());
    for (const json& r : j.at("rows")) {
      const std::string metric = r.at("metric").get<std::string>();
      if (std::find(result->metrics.begin(), result->metrics.end(), metric) ==
          result->metrics.end())
        result->metrics.push_back(metric);
      result->rows[{r.at("cell").get<std::string>(), r.at("variant").get<std::string>()}][metric] =
          {r.at("value").get<double>(), r.at("lo").get<double>(), r.at("hi").get<double>(),
           r.at("n").get<long>()};
    }
    for (const json& c : result->cells) {
      c.at("name").get<std::string>();
      c.at("values").get<std::vector<double>>();
    }
    for (const json& p : result->parameters) p.at("key").get<std::string>();
  } catch (const json::exception& e) {
    *error = file.string() + ": malformed sweep result (" + e.what() + "); rerun `thermo sweep`";
    return false;
  }
  if (result->parameters.empty() || result->cells.empty()) {
    *error = file.string() + ": a sweep result without parameters or cells; rerun `thermo sweep`";
    return false;
  }
  return true;
}

const Row* FindRow(const SweepResult& r, const std::string& cell, const std::string& variant,
                   const std::string& metric) {
  const auto it = r.rows.find({cell, variant});
  if (it == r.rows.end()) return nullptr;
  const auto m = it->second.find(metric);
  return m == it->second.end() ? nullptr : &m->second;
}

// "0.912 [0.85, 0.95]" or "—".
std::string RowText(const Row* row) {
  if (row == nullptr) return "—";
  return Fixed(row->value) + " <span class=\"note\">[" + Fixed(row->lo, 2) + ", " +
         Fixed(row->hi, 2) + "]</span>";
}

// "delta_t_k 8 K" (or two parameters joined by ", ").
std::string CellValues(const SweepResult& r, const json& cell) {
  std::string text;
  const std::vector<double> values = cell["values"].get<std::vector<double>>();
  for (std::size_t k = 0; k < values.size() && k < r.parameters.size(); ++k) {
    const std::string unit = r.parameters[k].value("unit", "");
    text += (text.empty() ? "" : ", ") + r.parameters[k]["key"].get<std::string>() + " " +
            SweepNumber(values[k]) + (unit.empty() ? "" : " " + unit);
  }
  return text;
}

// The commands that rerun a cell's suite and render its worst rooms.
std::string CellCommands(const fs::path& dir, const std::string& cell, const std::string& variant) {
  const fs::path cell_dir = dir / "cells" / cell;
  return "<code>thermo suite " + HtmlEscape((cell_dir / "suite.yaml").string()) + " --out " +
         HtmlEscape((cell_dir / variant).string()) + " --variant " + HtmlEscape(variant) +
         " --force</code><br><code>thermo report " + HtmlEscape((cell_dir / variant).string()) +
         "</code>";
}

// The cell's worst room (lowest windows f1, then label accuracy) and its rerun
// command from the cell's room records; a note when the cell folder is absent.
std::string WorstRoom(const fs::path& dir, const std::string& cell, const std::string& variant) {
  const fs::path folder = dir / "cells" / cell / variant;
  std::vector<json> records;
  std::string error;
  std::error_code ec;
  if (!fs::is_directory(folder / "rooms", ec)) {
    return "<span class=\"note\">no room records in " + HtmlEscape(folder.string()) +
           " (the sweep's command re-creates them)</span>";
  }
  if (!internal::ReadRoomRecords(folder, &records, &error) || records.empty()) {
    return "<span class=\"warn\">" + HtmlEscape(error.empty() ? "no room record" : error) +
           "</span>";
  }
  const auto worst =
      std::min_element(records.begin(), records.end(), [](const json& a, const json& b) {
        return internal::RoomQuality(a) < internal::RoomQuality(b);
      });
  const auto [f1, accuracy] = internal::RoomQuality(*worst);
  return HtmlEscape(worst->value("room", "?")) + " (windows F1 " + Fixed(f1) + ", label accuracy " +
         Fixed(accuracy) + ")<br><code>" + HtmlEscape(worst->value("rerun", "")) + "</code>";
}

// The cells of `variant` ordered worst first: by the lowest point estimate of
// the ranking metrics (walls, windows F1, label accuracy), then cell order.
// Cells with none of them are left out.
std::vector<std::pair<double, std::size_t>> WorstCells(const SweepResult& r,
                                                       const std::string& variant) {
  std::vector<std::pair<double, std::size_t>> order;
  for (std::size_t i = 0; i < r.cells.size(); ++i) {
    double lowest = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < kRankingColumns; ++k) {
      const Row* row =
          FindRow(r, r.cells[i]["name"].get<std::string>(), variant, kColumns[k].metric);
      if (row != nullptr) lowest = std::min(lowest, row->value);
    }
    if (std::isfinite(lowest)) order.emplace_back(lowest, i);
  }
  std::stable_sort(order.begin(), order.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  if (order.size() > kWorstCells) order.resize(kWorstCells);
  return order;
}

void PageHead(std::ostringstream& html, const SweepResult& r) {
  html << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
       << "<title>thermo sweep report: " << HtmlEscape(r.name) << "</title>\n"
       << "<style>body{font-family:sans-serif;margin:2em;max-width:100em}"
       << "table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #bbb;"
       << "padding:2px 8px;text-align:left;vertical-align:top}th{background:#eee}"
       << ".figs{display:flex;flex-wrap:wrap;gap:1em}figure{margin:0;max-width:640px}"
       << "figure img{display:block;max-width:100%;height:auto;border:1px solid #999}"
       << ".note{color:#555}.warn{color:#b00}.low{background:#fde0dc}</style>\n"
       << internal::kImageCountScript << "</head><body>\n"
       << "<h1>Sweep " << HtmlEscape(r.name) << " — " << HtmlEscape(RoleHeadline(r.role))
       << "</h1>\n";
}

void Introduction(std::ostringstream& html, const fs::path& dir, const SweepResult& r) {
  html << "<p>";
  for (std::size_t k = 0; k < r.parameters.size(); ++k) {
    const json& p = r.parameters[k];
    std::string values;
    for (const json& v : p.value("values", json::array()))
      values += (values.empty() ? "" : ", ") + SweepNumber(v.get<double>());
    const std::string unit = p.value("unit", "");
    html << (k == 0 ? "Parameter " : "; second parameter ") << "<b>"
         << HtmlEscape(p["key"].get<std::string>()) << "</b>" << (unit.empty() ? "" : " (")
         << HtmlEscape(unit) << (unit.empty() ? "" : ")") << ": " << HtmlEscape(values);
  }
  std::string variants;
  for (const std::string& v : r.variants) variants += (variants.empty() ? "" : ", ") + v;
  html << ". " << r.cells.size() << " cells of " << r.rooms_per_cell
       << " generated rooms each, variants " << HtmlEscape(variants)
       << ". Intervals are 95 %: Wilson for proportions, a percentile bootstrap over the cell's "
          "rooms for F1, IoU, log loss and ECE. Every number is a row of <a href=\"sweep.csv\">"
          "sweep.csv</a> (also <a href=\"sweep.json\">sweep.json</a>, "
          "<a href=\"crossings.md\">crossings.md</a>).</p>\n<p>Rerun the whole sweep (rooms "
          "already scored in the folder are kept): <code>thermo sweep "
       << HtmlEscape(r.file.empty() ? "SWEEP.yaml" : r.file) << " --out "
       << HtmlEscape(dir.string()) << "</code></p>\n";
}

void Curves(std::ostringstream& html, const fs::path& dir, const SweepResult& r) {
  html << "<h2>Curves</h2>\n<div class=\"figs\">\n";
  for (const std::string& metric : r.metrics) {
    const fs::path png = dir / "plots" / (metric + ".png");
    std::error_code ec;
    if (!fs::exists(png, ec)) {
      html << "<p class=\"warn\">" << HtmlEscape(png.string()) << " is missing</p>\n";
      continue;
    }
    html << "<figure><img src=\"plots/" << HtmlEscape(metric) << ".png\" alt=\""
         << HtmlEscape(metric) << " against "
         << HtmlEscape(r.parameters[0]["key"].get<std::string>()) << "\"><figcaption>"
         << HtmlEscape(metric) << "</figcaption></figure>\n";
  }
  html << "</div>\n";
}

void CrossingTable(std::ostringstream& html, const SweepResult& r) {
  html << "<h2>Where each metric crosses " << SweepNumber(r.level) << "</h2>\n<p>Linear "
       << "interpolation between the two cells around the crossing, on the point estimate; "
          "the interval is where the pointwise lower and upper 95 % bounds cross, &lt; x or "
          "&gt; x where a bound does not cross inside the swept range.</p>\n"
       << "<table><tr><th>metric</th><th>curve</th><th>crossing</th><th>interval</th>"
          "<th>lower bound</th><th>upper bound</th></tr>\n";
  for (const json& c : r.crossings) {
    const std::string interval = c.value("interval_text", "—");
    html << "<tr><td>" << HtmlEscape(c.value("metric", "")) << "</td><td>"
         << HtmlEscape(c.value("curve", "")) << "</td><td>" << HtmlEscape(c.value("crossing", ""))
         << "</td><td>" << HtmlEscape(interval) << "</td><td>"
         << HtmlEscape(c.value("lower_bound_crossing", "")) << "</td><td>"
         << HtmlEscape(c.value("upper_bound_crossing", "")) << "</td></tr>\n";
  }
  html << "</table>\n";
}

void WorstCellsSection(std::ostringstream& html, const fs::path& dir, const SweepResult& r) {
  html << "<h2>Worst cells</h2>\n<p>Per variant, the " << kWorstCells
       << " cells with the lowest walls success, windows F1 or label accuracy (point "
          "estimates), each with its worst room and the commands that rerun the cell and "
          "render its worst rooms.</p>\n";
  for (const std::string& variant : r.variants) {
    html << "<h3>" << HtmlEscape(variant) << "</h3>\n<table><tr><th>cell</th><th>values</th>";
    for (std::size_t k = 0; k < kRankingColumns; ++k)
      html << "<th>" << kColumns[k].heading << "</th>";
    html << "<th>worst room</th><th>commands</th></tr>\n";
    for (const auto& [lowest, i] : WorstCells(r, variant)) {
      const std::string cell = r.cells[i]["name"].get<std::string>();
      html << "<tr><td>" << HtmlEscape(cell) << "</td><td>" << HtmlEscape(CellValues(r, r.cells[i]))
           << "</td>";
      for (std::size_t k = 0; k < kRankingColumns; ++k) {
        const Row* row = FindRow(r, cell, variant, kColumns[k].metric);
        html << "<td" << (row != nullptr && row->value == lowest ? " class=\"low\"" : "") << ">"
             << RowText(row) << "</td>";
      }
      html << "<td>" << WorstRoom(dir, cell, variant) << "</td><td>"
           << CellCommands(dir, cell, variant) << "</td></tr>\n";
    }
    html << "</table>\n";
  }
}

void CellTables(std::ostringstream& html, const SweepResult& r) {
  html << "<h2>Every cell</h2>\n<p>Point estimate [95 % interval]; the per-state recalls and "
          "label accuracies are in sweep.csv.</p>\n";
  for (const std::string& variant : r.variants) {
    html << "<h3>" << HtmlEscape(variant) << "</h3>\n<table><tr><th>cell</th><th>values</th>";
    for (const Column& c : kColumns) html << "<th>" << c.heading << "</th>";
    html << "</tr>\n";
    for (const json& cell : r.cells) {
      html << "<tr><td>" << HtmlEscape(cell["name"].get<std::string>()) << "</td><td>"
           << HtmlEscape(CellValues(r, cell)) << "</td>";
      for (const Column& c : kColumns)
        html << "<td>" << RowText(FindRow(r, cell["name"].get<std::string>(), variant, c.metric))
             << "</td>";
      html << "</tr>\n";
    }
    html << "</table>\n";
  }
}

}  // namespace

bool IsSweepFolder(const fs::path& dir) {
  std::error_code ec;
  return fs::exists(dir / "sweep.json", ec) && !fs::exists(dir / "summary.json", ec);
}

bool WriteSweepReport(const fs::path& dir, fs::path* page, std::string* error) {
  SweepResult result;
  if (!ReadSweepResult(dir, &result, error)) return false;
  std::ostringstream html;
  PageHead(html, result);
  Introduction(html, dir, result);
  CrossingTable(html, result);
  WorstCellsSection(html, dir, result);
  Curves(html, dir, result);
  CellTables(html, result);
  html << "</body></html>\n";
  *page = dir / "index.html";
  return WriteFileAtomic(*page, html.str(), error);
}

}  // namespace thermo::scenarios
