// The sweep's numbers: Wilson and percentile-bootstrap intervals per cell,
// the 0.9 crossings, and the tidy table.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "scenario_internal.h"
#include "thermo/scenarios/generator.h"
#include "thermo/scenarios/sweep.h"

namespace thermo::scenarios {

namespace {

using nlohmann::json;

constexpr const char* kStates[] = {"closed", "open", "tilted", "damaged"};

// A proportion successes / n of the summary with its Wilson interval; none
// when n is 0 (not defined).
void AddProportion(int cell, const std::string& variant, const std::string& metric,
                   double successes, double n, std::vector<SweepRow>* rows) {
  if (!(n > 0)) return;
  const Interval ci = Wilson95(successes, n);
  rows->push_back({cell, variant, metric, "wilson", successes / n, ci.lo, ci.hi,
                   static_cast<long>(std::lround(n))});
}

double Count(const json& j, const char* a, const char* b) {
  if (!j.contains(a) || !j[a].contains(b) || !j[a][b].is_number()) return 0.0;
  return j[a][b].get<double>();
}

void ProportionRows(int cell, const std::string& variant, const json& s,
                    std::vector<SweepRow>* rows) {
  const double rooms = s.value("rooms", 0);
  AddProportion(cell, variant, "walls_success_rate",
                std::round(Count(s, "walls", "success_rate") * rooms), rooms, rows);
  const double matched = Count(s, "windows", "matched");
  AddProportion(cell, variant, "windows_precision", matched, Count(s, "windows", "detected"), rows);
  AddProportion(cell, variant, "windows_recall", matched, Count(s, "windows", "true"), rows);
  const double labelled = Count(s, "labels", "matched");
  AddProportion(cell, variant, "label_accuracy",
                std::round(Count(s, "labels", "accuracy") * labelled), labelled, rows);
  const json states = s.value("by_state", json::object());
  for (const char* state : kStates) {
    if (!states.contains(state)) continue;
    const json& st = states[state];
    const double windows = st.value("windows", 0.0), detected = st.value("detected", 0.0);
    AddProportion(cell, variant, std::string("recall_") + state, detected, windows, rows);
    AddProportion(cell, variant, std::string("label_accuracy_") + state,
                  std::round(st.value("label_accuracy", 0.0) * detected), detected, rows);
  }
}

// The bootstrapped metrics of a summary, in the order of kBootstrapMetrics.
constexpr const char* kBootstrapMetrics[] = {"windows_f1", "windows_mean_iou", "log_loss", "ece"};
std::vector<double> BootstrapValues(const json& s) {
  return {Count(s, "windows", "f1"), Count(s, "windows", "mean_iou"),
          Count(s, "labels", "log_loss"), Count(s, "labels", "ece")};
}

}  // namespace

double Percentile(std::vector<double> values, double q) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(values.begin(), values.end());
  const double h = (static_cast<double>(values.size()) - 1.0) * std::clamp(q, 0.0, 1.0);
  const std::size_t below = static_cast<std::size_t>(std::floor(h));
  const std::size_t above = std::min(below + 1, values.size() - 1);
  return values[below] + (h - static_cast<double>(below)) * (values[above] - values[below]);
}

std::vector<Interval> PercentileBootstrap(
    std::size_t n, int resamples, std::uint64_t seed,
    const std::function<std::vector<double>(const std::vector<std::size_t>&)>& statistic) {
  std::vector<std::vector<double>> draws;
  if (n == 0 || resamples <= 0) return {};
  PortableRng rng(seed);
  std::vector<std::size_t> sample(n);
  for (int b = 0; b < resamples; ++b) {
    for (std::size_t& i : sample) i = static_cast<std::size_t>(rng.Int(0, static_cast<int>(n) - 1));
    const std::vector<double> values = statistic(sample);
    if (draws.empty()) draws.resize(values.size());
    for (std::size_t k = 0; k < values.size() && k < draws.size(); ++k)
      draws[k].push_back(values[k]);
  }
  std::vector<Interval> intervals;
  for (const std::vector<double>& d : draws)
    intervals.push_back({Percentile(d, 0.025), Percentile(d, 0.975)});
  return intervals;
}

Crossing FindCrossing(const std::vector<double>& x, const std::vector<double>& y, double level) {
  std::vector<std::pair<double, double>> points;
  for (std::size_t i = 0; i < x.size() && i < y.size(); ++i)
    if (std::isfinite(y[i])) points.emplace_back(x[i], y[i]);
  Crossing c;
  std::size_t above = 0;
  for (const auto& p : points) above += p.second >= level ? 1 : 0;
  if (above == 0) return c;
  c.kind = Crossing::kAlwaysAbove;
  if (above == points.size()) return c;
  for (std::size_t i = 0; i + 1 < points.size(); ++i) {
    const auto [x0, y0] = points[i];
    const auto [x1, y1] = points[i + 1];
    if ((y0 >= level) == (y1 >= level)) continue;
    if (++c.crossings > 1) continue;
    c.kind = Crossing::kCrosses;
    c.falling = y0 >= level;
    c.x = x0 + (level - y0) * (x1 - x0) / (y1 - y0);
  }
  return c;
}

std::string CrossingText(const Crossing& c, double level) {
  const std::string l = SweepNumber(level);
  if (c.kind == Crossing::kNever) return "never reaches " + l;
  if (c.kind == Crossing::kAlwaysAbove) return "always at or above " + l;
  char text[96];
  std::snprintf(text, sizeof text, "%.4g (%s %s)", c.x, c.falling ? "falls below" : "rises to",
                l.c_str());
  std::string out = text;
  if (c.crossings > 1) out += ", first of " + std::to_string(c.crossings) + " crossings";
  return out;
}

std::string CrossingIntervalText(const Crossing& point, const Crossing& lower,
                                 const Crossing& upper, double x_min, double x_max) {
  bool falling = false;
  if (point.kind == Crossing::kCrosses) {
    falling = point.falling;
  } else if (lower.kind == Crossing::kCrosses) {
    falling = lower.falling;
  } else if (upper.kind == Crossing::kCrosses) {
    falling = upper.falling;
  } else {
    return "—";
  }
  // Where a bound puts its end: its crossing, or before (-1) / after (+1) the range.
  struct End {
    int side = 0;
    double x = 0.0;
  };
  // Falling: a bound above everywhere puts its end after the range, one below
  // everywhere before it. Rising: the reverse.
  const auto end_of = [&](const Crossing& bound) {
    if (bound.kind == Crossing::kCrosses) return End{0, bound.x};
    return End{(bound.kind == Crossing::kAlwaysAbove) == falling ? +1 : -1, 0.0};
  };
  End a = end_of(falling ? lower : upper), b = end_of(falling ? upper : lower);
  const auto position = [](const End& e) {
    return e.side == 0 ? e.x : e.side * std::numeric_limits<double>::infinity();
  };
  if (position(a) > position(b)) std::swap(a, b);
  const auto text = [&](const End& e) {
    char buf[48];
    if (e.side == 0) {
      std::snprintf(buf, sizeof buf, "%.4g", e.x);
    } else {
      std::snprintf(buf, sizeof buf, "%s %.4g", e.side < 0 ? "<" : ">", e.side < 0 ? x_min : x_max);
    }
    return std::string(buf);
  };
  if (a.side != 0 && a.side == b.side) return text(a);
  return "[" + text(a) + ", " + text(b) + "]";
}

std::vector<SweepRow> CellRows(int cell, const std::string& variant, const json& summary,
                               const std::vector<RoomScore>& rooms) {
  std::vector<SweepRow> rows;
  ProportionRows(cell, variant, summary, &rows);
  if (rooms.empty()) return rows;
  const std::vector<double> point = BootstrapValues(summary);
  const std::vector<Interval> ci = PercentileBootstrap(
      rooms.size(), kBootstrapResamples, kBootstrapSeed, [&](const std::vector<std::size_t>& s) {
        std::vector<RoomScore> sample;
        sample.reserve(s.size());
        for (const std::size_t i : s) sample.push_back(rooms[i]);
        return BootstrapValues(Summarize("bootstrap", variant, sample, 0.0));
      });
  for (std::size_t k = 0; k < point.size(); ++k) {
    const Interval iv = k < ci.size() ? ci[k] : Interval{point[k], point[k]};
    rows.push_back({cell, variant, kBootstrapMetrics[k], "bootstrap", point[k], iv.lo, iv.hi,
                    static_cast<long>(rooms.size())});
  }
  return rows;
}

std::string SweepCsv(const SweepSpec& sweep, const std::vector<SweepCell>& cells,
                     const std::vector<SweepRow>& rows) {
  std::string csv =
      "sweep,cell,param1,value1,param2,value2,variant,metric,value,n,lo,hi,interval\n";
  const auto num = [](double v) { return SweepNumber(v); };
  for (const SweepRow& r : rows) {
    const SweepCell& c = cells[static_cast<std::size_t>(r.cell)];
    const bool two = sweep.parameters.size() > 1;
    csv += sweep.name + "," + c.name + "," + sweep.parameters[0].key + "," + num(c.values[0]) +
           "," + (two ? sweep.parameters[1].key : "") + "," + (two ? num(c.values[1]) : "") + "," +
           r.variant + "," + r.metric + "," + num(r.value) + "," + std::to_string(r.n) + "," +
           num(r.lo) + "," + num(r.hi) + "," + r.interval + "\n";
  }
  return csv;
}

}  // namespace thermo::scenarios
