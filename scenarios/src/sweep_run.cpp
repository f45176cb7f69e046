// `thermo sweep`: every cell and variant through RunSuite (one shared sim
// cache), then sweep.csv, sweep.json, crossings.md and the curve plots.
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>

#include "scenario_internal.h"
#include "thermo/scenarios/plots.h"
#include "thermo/scenarios/room_record.h"
#include "thermo/scenarios/suite_runner.h"
#include "thermo/scenarios/sweep.h"

namespace thermo::scenarios {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// Metrics without a 0.9 crossing: not rates where higher is better.
bool HasCrossing(const std::string& metric) { return metric != "log_loss" && metric != "ece"; }

// The rooms' scores of a finished cell run, in suite order (out/suite.json);
// rooms without a record (their simulation failed) are left out.
bool CellScores(const fs::path& out, std::vector<RoomScore>* scores, std::string* error) {
  json list;
  if (!ReadJsonFile(out / "suite.json", &list, error)) return false;
  for (const json& room : list.value("rooms", json::array())) {
    const fs::path file = out / "rooms" / (room.value("room", "") + ".json");
    std::error_code ec;
    if (!fs::exists(file, ec)) continue;
    json record;
    RoomScore score;
    if (!ReadJsonFile(file, &record, error)) return false;
    if (!RoomScoreFromRecord(record, &score, error)) {
      *error = file.string() + ": " + *error;
      return false;
    }
    scores->push_back(std::move(score));
  }
  return true;
}

// Runs one cell in one variant and appends its rows.
bool RunCell(const fs::path& suite_file, const fs::path& out, const std::string& variant,
             const SweepOptions& options, const fs::path& cache, int cell,
             std::vector<SweepRow>* rows, std::vector<std::string>* unrecorded, std::string* error,
             bool* bad_input) {
  SuiteOptions suite;
  suite.variant = *ParseVariant(variant);
  suite.threads = options.threads;
  suite.progress = options.progress;
  suite.sim_cache = cache;
  suite.shard = options.shard;
  json summary;
  if (!RunSuite(suite_file, out, suite, &summary, error, bad_input)) return false;
  if (options.shard) {
    // A shard's result is its manifest: its rooms, and those whose simulation threw.
    for (const json& f : summary.value("failed", json::array()))
      unrecorded->push_back(f.value("room", "?"));
    return true;
  }
  for (const json& f : summary.value("failures", json::array())) {
    if (f.value("stage", "") == "simulation") unrecorded->push_back(f.value("room", "?"));
  }
  std::vector<RoomScore> scores;
  if (!CellScores(out, &scores, error)) return false;
  const std::vector<SweepRow> cell_rows = CellRows(cell, variant, summary, scores);
  rows->insert(rows->end(), cell_rows.begin(), cell_rows.end());
  return true;
}

// One curve per (variant, value of the second parameter) of a metric.
struct Curve {
  std::string variant, label;
  std::vector<double> x, y, lo, hi;
};

std::vector<Curve> Curves(const SweepSpec& sweep, const std::vector<SweepCell>& cells,
                          const std::vector<std::string>& variants,
                          const std::vector<SweepRow>& rows, const std::string& metric) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::map<std::pair<int, std::string>, const SweepRow*> by_cell;
  for (const SweepRow& r : rows)
    if (r.metric == metric) by_cell[{r.cell, r.variant}] = &r;
  const std::size_t second = sweep.parameters.size() > 1 ? sweep.parameters[1].values.size() : 1;
  std::vector<Curve> curves;
  for (const std::string& variant : variants) {
    for (std::size_t j = 0; j < second; ++j) {
      Curve c;
      c.variant = c.label = variant;
      if (sweep.parameters.size() > 1) {
        c.label +=
            ", " + sweep.parameters[1].key + " " + SweepNumber(sweep.parameters[1].values[j]);
      }
      for (std::size_t i = j; i < cells.size(); i += second) {
        const auto it = by_cell.find({static_cast<int>(i), variant});
        c.x.push_back(cells[i].values[0]);
        c.y.push_back(it == by_cell.end() ? nan : it->second->value);
        c.lo.push_back(it == by_cell.end() ? nan : it->second->lo);
        c.hi.push_back(it == by_cell.end() ? nan : it->second->hi);
      }
      curves.push_back(std::move(c));
    }
  }
  return curves;
}

std::vector<std::string> Metrics(const std::vector<SweepRow>& rows) {
  std::vector<std::string> metrics;
  for (const SweepRow& r : rows)
    if (std::find(metrics.begin(), metrics.end(), r.metric) == metrics.end())
      metrics.push_back(r.metric);
  return metrics;
}

// The crossing of a curve and the interval of the crossing from its bounds.
json CrossingJson(const Curve& c) {
  const Crossing point = FindCrossing(c.x, c.y, kCrossingLevel);
  const Crossing lo = FindCrossing(c.x, c.lo, kCrossingLevel);
  const Crossing hi = FindCrossing(c.x, c.hi, kCrossingLevel);
  json j = {{"curve", c.label},
            {"variant", c.variant},
            {"crossing", CrossingText(point, kCrossingLevel)},
            {"lower_bound_crossing", CrossingText(lo, kCrossingLevel)},
            {"upper_bound_crossing", CrossingText(hi, kCrossingLevel)}};
  j["x"] = point.kind == Crossing::kCrosses ? json(point.x) : json(nullptr);
  j["direction"] = point.kind != Crossing::kCrosses ? "none" : point.falling ? "falling" : "rising";
  if (lo.kind == Crossing::kCrosses && hi.kind == Crossing::kCrosses) {
    j["interval"] = {std::min(lo.x, hi.x), std::max(lo.x, hi.x)};
  } else {
    j["interval"] = nullptr;
  }
  j["interval_text"] =
      c.x.empty() ? std::string("—") : CrossingIntervalText(point, lo, hi, c.x.front(), c.x.back());
  return j;
}

std::string CrossingsMarkdown(const SweepSpec& sweep, const json& crossings) {
  const std::string& key = sweep.parameters[0].key;
  const std::string unit = ParameterUnit(key);
  std::string md =
      "# Sweep " + sweep.name + ": where each metric crosses " + SweepNumber(kCrossingLevel) +
      "\n\n" + RoleHeadline(ToString(sweep.role)) + ". Parameter: " + key +
      (unit.empty() ? "" : " (" + unit + ")") +
      ". Crossing: linear interpolation between the two cells around it, on the "
      "point estimate; interval: where the pointwise lower and upper 95 % bounds cross, "
      "\"< x\" or \"> x\" where a bound does not cross inside the swept range.\n\n";
  md += "| metric | curve | crossing | interval | lower bound | upper bound |\n";
  md += "|---|---|---|---|---|---|\n";
  for (const json& c : crossings) {
    const std::string interval = c["interval_text"].get<std::string>();
    md += "| " + c["metric"].get<std::string>() + " | " + c["curve"].get<std::string>() + " | " +
          c["crossing"].get<std::string>() + " | " + interval + " | " +
          c["lower_bound_crossing"].get<std::string>() + " | " +
          c["upper_bound_crossing"].get<std::string>() + " |\n";
  }
  return md;
}

bool WritePlots(const SweepSpec& sweep, const std::vector<SweepCell>& cells,
                const std::vector<std::string>& variants, const std::vector<SweepRow>& rows,
                const fs::path& dir, std::string* error) {
  static const unsigned char palette[][3] = {{31, 119, 180},  {214, 39, 40},  {44, 160, 44},
                                             {148, 103, 189}, {255, 127, 14}, {140, 86, 75},
                                             {227, 119, 194}, {127, 127, 127}};
  const std::string& key = sweep.parameters[0].key;
  const std::string unit = ParameterUnit(key);
  for (const std::string& metric : Metrics(rows)) {
    std::vector<CurveSeries> series;
    const std::vector<Curve> curves = Curves(sweep, cells, variants, rows, metric);
    for (std::size_t k = 0; k < curves.size(); ++k) {
      const Curve& c = curves[k];
      const unsigned char* rgb = palette[k % 8];
      series.push_back(
          {c.label, c.x, c.y, c.lo, c.hi, rgb[0], rgb[1], rgb[2], c.variant != "robust"});
    }
    const bool rate = metric != "log_loss";
    if (!WriteCurvePlot(series, sweep.name + ": " + metric + " (95 % interval)",
                        key + (unit.empty() ? "" : " [" + unit + "]"), metric, rate,
                        HasCrossing(metric) ? kCrossingLevel : std::nan(""),
                        dir / (metric + ".png"), error))
      return false;
  }
  return true;
}

json SweepJson(const SweepSpec& sweep, const std::vector<SweepCell>& cells,
               const std::vector<std::string>& variants, const std::vector<SweepRow>& rows,
               const json& crossings) {
  json j = {{"schema", "thermo-sweep-result/1"},
            {"sweep", sweep.name},
            {"file", sweep.file.string()},
            {"seed", sweep.seed},
            {"role", ToString(sweep.role)},
            {"rooms_per_cell", sweep.rooms_per_cell},
            {"variants", variants},
            {"crossing_level", kCrossingLevel},
            {"parameters", json::array()},
            {"cells", json::array()},
            {"rows", json::array()},
            {"crossings", crossings}};
  for (const SweepParameter& p : sweep.parameters)
    j["parameters"].push_back(
        {{"key", p.key}, {"unit", ParameterUnit(p.key)}, {"values", p.values}});
  for (const SweepCell& c : cells)
    j["cells"].push_back(
        {{"index", c.index}, {"name", c.name}, {"seed", c.seed}, {"values", c.values}});
  for (const SweepRow& r : rows) {
    j["rows"].push_back({{"cell", cells[static_cast<std::size_t>(r.cell)].name},
                         {"variant", r.variant},
                         {"metric", r.metric},
                         {"value", r.value},
                         {"n", r.n},
                         {"lo", r.lo},
                         {"hi", r.hi},
                         {"interval", r.interval}});
  }
  return j;
}

bool WriteOutputs(const SweepSpec& sweep, const std::vector<SweepCell>& cells,
                  const std::vector<std::string>& variants, const std::vector<SweepRow>& rows,
                  const fs::path& out, std::string* error) {
  json crossings = json::array();
  for (const std::string& metric : Metrics(rows)) {
    if (!HasCrossing(metric)) continue;
    for (const Curve& c : Curves(sweep, cells, variants, rows, metric)) {
      json j = CrossingJson(c);
      j["metric"] = metric;
      crossings.push_back(std::move(j));
    }
  }
  return WriteFileAtomic(out / "sweep.csv", SweepCsv(sweep, cells, rows), error) &&
         WriteFileAtomic(out / "sweep.json",
                         SweepJson(sweep, cells, variants, rows, crossings).dump(2) + "\n",
                         error) &&
         WriteFileAtomic(out / "crossings.md", CrossingsMarkdown(sweep, crossings), error) &&
         WritePlots(sweep, cells, variants, rows, out / "plots", error);
}

}  // namespace

bool RunSweep(const fs::path& sweep_file, const fs::path& out, const SweepOptions& options,
              std::vector<std::string>* unrecorded, std::string* error, bool* bad_input) {
  *bad_input = true;
  SweepSpec sweep;
  if (!LoadSweep(sweep_file, &sweep, error)) return false;
  const std::vector<std::string> variants =
      options.variants.empty() ? sweep.variants : options.variants;
  for (const std::string& v : variants) {
    if (!ParseVariant(v)) {
      *error = "--variant: '" + v + "' (allowed: paper, paper-literal, robust)";
      return false;
    }
  }
  *bad_input = false;
  const std::vector<SweepCell> cells = SweepCells(sweep);
  const fs::path cache = options.sim_cache.empty() ? out / "sim-cache" : options.sim_cache;
  std::vector<SweepRow> rows;
  for (const SweepCell& cell : cells) {
    const fs::path dir = out / "cells" / cell.name;
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (!WriteFileAtomic(dir / "suite.yaml", CellSuiteYaml(sweep, cell), error)) return false;
    for (const std::string& variant : variants) {
      std::fprintf(stderr, "sweep %s%s: cell %d/%zu %s, %s\n", sweep.name.c_str(),
                   options.shard ? (", shard " + ToString(*options.shard)).c_str() : "",
                   cell.index + 1, cells.size(), cell.name.c_str(), variant.c_str());
      if (!RunCell(dir / "suite.yaml", dir / variant, variant, options, cache, cell.index, &rows,
                   unrecorded, error, bad_input))
        return false;
    }
  }
  if (options.shard) return true;  // the tables need every shard's rooms
  return WriteOutputs(sweep, cells, variants, rows, out, error);
}

}  // namespace thermo::scenarios
