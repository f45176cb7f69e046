// Scoring of a pipeline result against ground truth and the suite summary,
// with the metric names of docs/metrics.md (a contract): walls, windows (IoU on
// the wall plane, one-to-one matching), labels (confusion, log loss) and
// mapping (median absolute temperature error).
#include "thermo/scenarios/scoring.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>

namespace thermo::scenarios {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kWallOffsetTolerance = 0.10;  // m (docs/metrics.md)
constexpr double kWallAngleTolerance = 2.0;    // degrees
constexpr double kMatchIoU = 0.5;
constexpr double kMaxPlaneDistance = 0.5;  // m, detected centroid to the true wall plane
constexpr double kMinPosterior = 1e-12;
const char* const kLabelNames[3] = {"closed", "open", "damaged"};

double Median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  const std::size_t mid = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(mid), values.end());
  const double upper = values[mid];
  if (values.size() % 2 == 1) return upper;
  const double lower =
      *std::max_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(mid));
  return 0.5 * (lower + upper);
}

double Ratio(double a, double b, double if_empty) { return b > 0 ? a / b : if_empty; }

double F1(double precision, double recall) {
  return precision + recall > 0 ? 2 * precision * recall / (precision + recall) : 0.0;
}

// Angle between two normals in degrees (180 when one is degenerate).
double AngleDeg(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const double na = a.norm(), nb = b.norm();
  if (!(na > 0) || !(nb > 0) || !std::isfinite(na) || !std::isfinite(nb)) return 180.0;
  const double c = std::clamp(a.dot(b) / (na * nb), -1.0, 1.0);
  return std::acos(c) * 180.0 / kPi;
}

void ScoreWalls(const core::WallResult& walls, const GroundTruth& truth, RoomScore* score) {
  score->wall_confidence = walls.confidence;
  if (!walls.ok) return;
  score->walls_detected = true;
  std::array<int, 4> perm = {0, 1, 2, 3}, best = perm;
  double best_sum = 1e300;
  do {
    double sum = 0;
    for (int d = 0; d < 4; ++d)
      sum += AngleDeg(walls.walls[d].normal, truth.walls[perm[d]].normal_data);
    if (sum < best_sum) {
      best_sum = sum;
      best = perm;
    }
  } while (std::next_permutation(perm.begin(), perm.end()));
  // Every wall counts for success; the mean errors are over the walls the
  // pipeline saw, an inferred (unseen) wall's error is kept apart.
  bool success = true;
  double sum_offset = 0, sum_angle = 0;
  int seen = 0;
  nlohmann::json matches = nlohmann::json::array();
  for (int d = 0; d < 4; ++d) {
    const core::WallLine& line = walls.walls[d];
    const TruthWall& t = truth.walls[best[d]];
    const double norm = line.normal.norm();
    const double offset = norm > 0 ? line.offset / norm : line.offset;
    const double offset_error = std::isfinite(offset) ? std::abs(offset - t.offset) : 1e9;
    const double angle_error = AngleDeg(line.normal, t.normal_data);
    success = success && offset_error <= kWallOffsetTolerance && angle_error <= kWallAngleTolerance;
    if (line.inferred) {
      ++score->inferred_walls;
      score->inferred_wall_offset_error_m += offset_error;
    } else {
      ++seen;
      sum_offset += offset_error;
      sum_angle += angle_error;
    }
    matches.push_back({{"detected", d},
                       {"truth", sim::ToString(t.side)},
                       {"inferred", line.inferred},
                       {"offset_error_m", offset_error},
                       {"angle_error_deg", angle_error}});
  }
  score->walls_success = success;
  score->wall_offset_error_m = seen > 0 ? sum_offset / seen : 0.0;
  score->wall_angle_error_deg = seen > 0 ? sum_angle / seen : 0.0;
  score->detail["wall_matches"] = matches;
}

// Counts, per true window, the mapped points on it (see
// kObservedPlaneDistanceM): all of them and those with a finite temperature.
// One pass over the points, each tested against every window.
void CountObservedPoints(const GroundTruth& truth, const MappingTruth& mapping,
                         std::vector<WindowOutcome>* outcomes) {
  struct Box {
    Eigen::Vector2d start, direction, normal;
    double offset, u0, u1, z0, z1;
  };
  std::vector<Box> boxes;
  for (const TruthWindow& tw : truth.windows) {
    const TruthWall& wall = truth.walls[std::clamp(tw.wall, 0, 3)];
    Box b{wall.start_data, wall.direction_data, wall.normal_data, wall.offset, 1e300, -1e300, 1e300,
          -1e300};
    for (const Eigen::Vector3d& c : tw.corners_data) {
      const double u = (c.head<2>() - wall.start_data).dot(wall.direction_data);
      b.u0 = std::min(b.u0, u);
      b.u1 = std::max(b.u1, u);
      b.z0 = std::min(b.z0, c.z());
      b.z1 = std::max(b.z1, c.z());
    }
    boxes.push_back(b);
  }
  std::vector<long> observed(boxes.size(), 0), scanned(boxes.size(), 0);
  for (std::size_t i = 0; i < mapping.points_data.size(); ++i) {
    const Eigen::Vector3d p = mapping.points_data[i].cast<double>();
    if (!p.allFinite()) continue;
    for (std::size_t w = 0; w < boxes.size(); ++w) {
      const Box& b = boxes[w];
      if (p.z() < b.z0 || p.z() > b.z1 ||
          std::abs(b.normal.dot(p.head<2>()) - b.offset) > kObservedPlaneDistanceM)
        continue;
      const double u = (p.head<2>() - b.start).dot(b.direction);
      if (u < b.u0 || u > b.u1) continue;
      ++scanned[w];
      if (std::isfinite(mapping.mapped_c[i])) ++observed[w];
    }
  }
  for (std::size_t w = 0; w < boxes.size(); ++w) {
    (*outcomes)[w].observed_points = observed[w];
    (*outcomes)[w].scanned_points = scanned[w];
  }
}

}  // namespace

int TrueLabelIndex(sim::WindowState state) {
  switch (state) {
    case sim::WindowState::kClosed:
      return 0;
    case sim::WindowState::kOpen:
    case sim::WindowState::kTilted:
      return 1;
    case sim::WindowState::kDamaged:
      return 2;
  }
  return 0;
}

double WallPlaneIoU(const std::array<Eigen::Vector3d, 4>& detected_corners_data,
                    const TruthWindow& truth, const TruthWall& wall) {
  auto project = [&wall](const Eigen::Vector3d& p, double* u, double* z) {
    *u = (p.head<2>() - wall.start_data).dot(wall.direction_data);
    *z = p.z();
  };
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& c : detected_corners_data) centroid += c / 4.0;
  if (!centroid.allFinite() ||
      std::abs(wall.normal_data.dot(centroid.head<2>()) - wall.offset) > kMaxPlaneDistance)
    return 0.0;
  auto bounds = [&project](const std::array<Eigen::Vector3d, 4>& corners, double* b) {
    b[0] = b[2] = 1e300;
    b[1] = b[3] = -1e300;
    for (const Eigen::Vector3d& c : corners) {
      double u = 0, z = 0;
      project(c, &u, &z);
      b[0] = std::min(b[0], u);
      b[1] = std::max(b[1], u);
      b[2] = std::min(b[2], z);
      b[3] = std::max(b[3], z);
    }
  };
  double d[4], t[4];
  bounds(detected_corners_data, d);
  bounds(truth.corners_data, t);
  const double iu = std::max(0.0, std::min(d[1], t[1]) - std::max(d[0], t[0]));
  const double iz = std::max(0.0, std::min(d[3], t[3]) - std::max(d[2], t[2]));
  const double inter = iu * iz;
  const double uni = (d[1] - d[0]) * (d[3] - d[2]) + (t[1] - t[0]) * (t[3] - t[2]) - inter;
  return uni > 0 && std::isfinite(uni) ? inter / uni : 0.0;
}

namespace {

// A true and a detected window with their wall-plane IoU.
struct WindowPair {
  double iou;
  int t, d;
};

// Every true/detected pair with IoU >= kMatchIoU, best IoU first (ties by
// true, then detected index).
std::vector<WindowPair> MatchCandidates(const core::PipelineResult& result,
                                        const GroundTruth& truth) {
  std::vector<WindowPair> pairs;
  for (int t = 0; t < static_cast<int>(truth.windows.size()); ++t) {
    const TruthWindow& tw = truth.windows[t];
    const TruthWall& wall = truth.walls[std::clamp(tw.wall, 0, 3)];
    for (int d = 0; d < static_cast<int>(result.windows.size()); ++d) {
      const double iou = WallPlaneIoU(result.windows[d].corners_data, tw, wall);
      if (iou >= kMatchIoU) pairs.push_back({iou, t, d});
    }
  }
  std::sort(pairs.begin(), pairs.end(), [](const WindowPair& a, const WindowPair& b) {
    if (a.iou != b.iou) return a.iou > b.iou;
    if (a.t != b.t) return a.t < b.t;
    return a.d < b.d;
  });
  return pairs;
}

// One outcome per true window with its truth, and the points observed on
// each when the mapping has positions (else detail observability_error says
// why not).
void InitOutcomes(const GroundTruth& truth, const MappingTruth& mapping, RoomScore* score) {
  score->window_outcomes.resize(truth.windows.size());
  for (std::size_t t = 0; t < truth.windows.size(); ++t) {
    score->window_outcomes[t].id = truth.windows[t].id;
    score->window_outcomes[t].state = truth.windows[t].state;
    score->window_outcomes[t].glazing_u = truth.windows[t].glazing_u;
    score->window_outcomes[t].opening = truth.windows[t].opening;
    score->window_outcomes[t].leak_severity = truth.windows[t].leak_severity;
  }
  if (!mapping.points_data.empty()) {
    if (mapping.points_data.size() == mapping.mapped_c.size())
      CountObservedPoints(truth, mapping, &score->window_outcomes);
    else
      score->detail["observability_error"] =
          "mapped positions and temperatures differ in length (" +
          std::to_string(mapping.points_data.size()) + " vs " +
          std::to_string(mapping.mapped_c.size()) + "); window observability not scored";
  }
}

// Records the match of `dw` (pair p) in *outcome and its label's counts in
// *score.
void ScoreMatch(const WindowPair& p, const core::DetectedWindow& dw, WindowOutcome* outcome,
                RoomScore* score) {
  outcome->detected = p.d;
  outcome->iou = p.iou;
  outcome->predicted = dw.label;
  const int true_label = TrueLabelIndex(outcome->state);
  const int predicted = std::clamp(static_cast<int>(dw.label), 0, 2);
  const double posterior = dw.posterior[true_label];
  outcome->log_loss =
      -std::log(std::max(std::isfinite(posterior) ? posterior : 0.0, kMinPosterior));
  outcome->labelled = dw.labeled;
  for (int l = 0; l < 3; ++l) {
    const double p_l = dw.posterior[l];
    outcome->posterior[static_cast<std::size_t>(l)] = std::isfinite(p_l) ? p_l : 0.0;
  }
  outcome->confidence = outcome->posterior[static_cast<std::size_t>(predicted)];
  ++score->matched_windows;
  score->sum_iou += p.iou;
  // A window labeling had no evidence for is no prediction: kept out of the
  // confusion matrix, an error in the accuracy (scenarios/README.md).
  if (dw.labeled) {
    ++score->confusion[true_label][predicted];
  } else {
    ++score->unlabelled[true_label];
  }
  score->sum_log_loss += outcome->log_loss;
}

// The mapping's figures: median absolute error off and on depth edges and
// on windows, and the occlusion error rate; detail mapping_error says what
// could not be scored.
void ScoreMapping(const MappingTruth& mapping, RoomScore* score) {
  if (mapping.mapped_c.size() != mapping.true_c.size()) {
    score->detail["mapping_error"] = "mapped and true temperature arrays differ in length (" +
                                     std::to_string(mapping.mapped_c.size()) + " vs " +
                                     std::to_string(mapping.true_c.size()) + ")";
    return;
  }
  std::vector<double> errors;
  errors.reserve(mapping.mapped_c.size());
  const bool edges = mapping.near_depth_edge.size() == mapping.mapped_c.size();
  const bool occlusion = mapping.occluded.size() == mapping.mapped_c.size();
  const bool window_flags = mapping.on_window.size() == mapping.mapped_c.size();
  std::vector<double> window_errors;
  if (!mapping.on_window.empty() && !window_flags)
    score->detail["mapping_error"] = "on_window flags differ in length; window error not scored";
  if (!mapping.near_depth_edge.empty() && !edges)
    score->detail["mapping_error"] = "near_depth_edge flags differ in length; not used";
  if (!mapping.occluded.empty() && !occlusion)
    score->detail["mapping_error"] = "occlusion flags differ in length; not scored";
  for (std::size_t i = 0; i < mapping.mapped_c.size(); ++i) {
    const float m = mapping.mapped_c[i], t = mapping.true_c[i];
    if (std::isfinite(m) && occlusion) {
      ++score->mapping_coloured_points;
      score->mapping_occluded_points += mapping.occluded[i] ? 1 : 0;
    }
    if (!std::isfinite(m) || !std::isfinite(t)) continue;
    if (window_flags && mapping.on_window[i])
      window_errors.push_back(std::abs(static_cast<double>(m) - t));
    if (edges && mapping.near_depth_edge[i]) {
      ++score->mapping_edge_points;
      continue;
    }
    errors.push_back(std::abs(static_cast<double>(m) - t));
  }
  score->mapping_points = errors.size();
  score->mapping_median_abs_error_k = Median(std::move(errors));
  score->mapping_window_points = window_errors.size();
  score->mapping_window_median_abs_error_k = Median(std::move(window_errors));
  score->mapping_occlusion_scored = occlusion;
  score->mapping_occlusion_error_rate =
      Ratio(static_cast<double>(score->mapping_occluded_points),
            static_cast<double>(score->mapping_coloured_points), 0.0);
}

}  // namespace

RoomScore ScoreRoom(const std::string& room, const core::PipelineResult& result,
                    const GroundTruth& truth, const MappingTruth& mapping) {
  RoomScore score;
  score.room = room;
  score.features = truth.features;
  score.failed_stage = result.failed_stage;
  score.failure = result.failure;
  score.detail = nlohmann::json::object();
  score.delta_t_k = truth.indoor_c - truth.outdoor_c;
  score.wall_thickness_m = truth.wall_thickness_m;
  ScoreWalls(result.walls, truth, &score);

  // Windows: every pair's IoU, then greedy one-to-one by best IoU (ties by index).
  score.true_windows = static_cast<int>(truth.windows.size());
  score.detected_windows = static_cast<int>(result.windows.size());
  const std::vector<WindowPair> pairs = MatchCandidates(result, truth);
  InitOutcomes(truth, mapping, &score);
  std::vector<bool> detected_used(result.windows.size(), false);
  for (const WindowPair& p : pairs) {
    WindowOutcome& outcome = score.window_outcomes[p.t];
    if (outcome.detected >= 0 || detected_used[p.d]) continue;
    detected_used[p.d] = true;
    ScoreMatch(p, result.windows[p.d], &outcome, &score);
  }

  ScoreMapping(mapping, &score);
  nlohmann::json timings = nlohmann::json::object();
  for (const core::StageTiming& timing : result.timings) {
    score.runtime_s += timing.seconds;
    timings[timing.stage] = timing.seconds;
  }
  score.detail["timings_s"] = timings;
  score.detail["input_points"] = result.input_points;
  score.detail["wall_points"] = result.wall_points;
  score.detail["candidate_points"] = result.candidate_points;
  return score;
}

namespace {

// Observable true windows and the matched ones among them, over the rooms whose
// observability is known (every outcome of a room is known or none is).
struct ObservableTally {
  bool known = false;
  int windows = 0, matched = 0;
  void Add(const RoomScore& s) {
    for (const WindowOutcome& o : s.window_outcomes) {
      if (!o.ObservabilityKnown()) continue;
      known = true;
      if (!o.Observable()) continue;
      ++windows;
      matched += o.detected >= 0 ? 1 : 0;
    }
  }
  // matched / observable; 1 when nothing observable; null when not known.
  nlohmann::json RecallJson() const {
    return known ? nlohmann::json(Ratio(matched, windows, 1.0)) : nlohmann::json(nullptr);
  }
};

ObservableTally CountObservable(const RoomScore& s) {
  ObservableTally t;
  t.Add(s);
  return t;
}

}  // namespace

namespace {

nlohmann::json FiniteOrNull(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

// Heating when indoor ≥ outdoor (ΔT = indoor − outdoor ≥ 0), "unknown" for NaN.
std::string SeasonName(double delta_t_k) {
  if (!std::isfinite(delta_t_k)) return "unknown";
  return delta_t_k >= 0 ? "heating" : "cooling";
}

nlohmann::json IntervalJson(double successes, double n) {
  const Interval ci = Wilson95(successes, n);
  return nlohmann::json::array({ci.lo, ci.hi});
}

}  // namespace

Interval Wilson95(double successes, double n) {
  if (!(n > 0)) return {};
  constexpr double z = 1.959963984540054;
  const double p = std::clamp(successes / n, 0.0, 1.0);
  const double z2n = z * z / n;
  const double centre = (p + 0.5 * z2n) / (1.0 + z2n);
  const double half = z * std::sqrt(p * (1.0 - p) / n + 0.25 * z2n / n) / (1.0 + z2n);
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

double ExpectedCalibrationError(const std::vector<double>& confidence,
                                const std::vector<bool>& correct,
                                std::vector<ReliabilityBin>* bins) {
  std::vector<ReliabilityBin> out(kCalibrationBins);
  std::vector<double> sum_conf(kCalibrationBins, 0.0), sum_correct(kCalibrationBins, 0.0);
  for (int b = 0; b < kCalibrationBins; ++b) {
    out[b].lo = static_cast<double>(b) / kCalibrationBins;
    out[b].hi = static_cast<double>(b + 1) / kCalibrationBins;
  }
  const std::size_t n = std::min(confidence.size(), correct.size());
  for (std::size_t i = 0; i < n; ++i) {
    const double c = std::clamp(std::isfinite(confidence[i]) ? confidence[i] : 0.0, 0.0, 1.0);
    const int b = std::min(kCalibrationBins - 1, static_cast<int>(c * kCalibrationBins));
    ++out[b].count;
    sum_conf[b] += c;
    sum_correct[b] += correct[i] ? 1.0 : 0.0;
  }
  double ece = 0.0;
  for (int b = 0; b < kCalibrationBins; ++b) {
    if (out[b].count == 0) continue;
    out[b].mean_confidence = sum_conf[b] / out[b].count;
    out[b].accuracy = sum_correct[b] / out[b].count;
    ece += static_cast<double>(out[b].count) / static_cast<double>(n) *
           std::abs(out[b].accuracy - out[b].mean_confidence);
  }
  if (bins != nullptr) *bins = std::move(out);
  return ece;
}

std::string ConditionBin(double value, const double* edges, std::size_t count) {
  auto text = [](double v) {
    std::string t = std::to_string(v);
    t.erase(t.find_last_not_of('0') + 1);
    if (!t.empty() && t.back() == '.') t.pop_back();
    return t;
  };
  if (!std::isfinite(value)) return "unknown";
  if (count == 0) return "all";
  if (value < edges[0]) return "<" + text(edges[0]);
  for (std::size_t i = 1; i < count; ++i) {
    if (value < edges[i]) return text(edges[i - 1]) + "-" + text(edges[i]);
  }
  return ">=" + text(edges[count - 1]);
}

nlohmann::json RoomScoreToJson(const RoomScore& s) {
  const double precision = Ratio(s.matched_windows, s.detected_windows, 1.0);
  const double recall = Ratio(s.matched_windows, s.true_windows, 1.0);
  int correct = 0, unlabelled = 0;
  nlohmann::json confusion = nlohmann::json::object();
  for (int t = 0; t < 3; ++t) {
    correct += s.confusion[t][t];
    unlabelled += s.unlabelled[t];
    for (int p = 0; p < 3; ++p) confusion[kLabelNames[t]][kLabelNames[p]] = s.confusion[t][p];
  }
  nlohmann::json outcomes = nlohmann::json::array();
  for (const WindowOutcome& o : s.window_outcomes) {
    nlohmann::json j = {
        {"id", o.id}, {"state", sim::ToString(o.state)}, {"matched", o.detected >= 0}};
    j["glazing_u"] = o.glazing_u;
    j["opening"] = o.opening;
    j["leak_severity"] = o.leak_severity;
    if (o.ObservabilityKnown()) {
      j["observable"] = o.Observable();
      j["observed_points"] = o.observed_points;
      j["scanned_points"] = o.scanned_points;
    }
    if (o.detected >= 0) {
      j["detected"] = o.detected;
      j["iou"] = o.iou;
      j["predicted"] = core::ToString(o.predicted);
      j["labelled"] = o.labelled;
      j["log_loss"] = o.log_loss;
      j["confidence"] = o.confidence;
      j["posterior"] = o.posterior;
    }
    outcomes.push_back(j);
  }
  const ObservableTally observable = CountObservable(s);
  return {{"room", s.room},
          {"features", s.features},
          {"failed_stage", s.failed_stage},
          {"failure", s.failure},
          {"walls",
           {{"success", s.walls_success},
            {"detected", s.walls_detected},
            {"offset_error_m", s.wall_offset_error_m},
            {"angle_error_deg", s.wall_angle_error_deg},
            {"inferred_walls", s.inferred_walls},
            {"inferred_offset_error_m", s.inferred_wall_offset_error_m},
            {"confidence", s.wall_confidence}}},
          {"windows",
           {{"true", s.true_windows},
            {"detected", s.detected_windows},
            {"matched", s.matched_windows},
            {"precision", precision},
            {"recall", recall},
            {"f1", F1(precision, recall)},
            {"mean_iou", Ratio(s.sum_iou, s.matched_windows, 0.0)},
            {"observable",
             observable.known ? nlohmann::json(observable.windows) : nlohmann::json(nullptr)},
            {"recall_observable", observable.RecallJson()},
            {"outcomes", outcomes}}},
          {"labels",
           {{"accuracy", Ratio(correct, s.matched_windows, 0.0)},
            {"confusion", confusion},
            {"unlabelled", unlabelled},
            {"log_loss", Ratio(s.sum_log_loss, s.matched_windows, 0.0)}}},
          {"mapping",
           {{"median_abs_error_k", s.mapping_median_abs_error_k},
            {"points", s.mapping_points},
            {"edge_points", s.mapping_edge_points},
            {"occlusion_error_rate", s.mapping_occlusion_scored
                                         ? nlohmann::json(s.mapping_occlusion_error_rate)
                                         : nlohmann::json(nullptr)},
            {"coloured_points", s.mapping_coloured_points},
            {"occluded_points", s.mapping_occluded_points},
            {"window_median_abs_error_k", s.mapping_window_median_abs_error_k},
            {"window_points", s.mapping_window_points}}},
          {"runtime_s", {{"total", s.runtime_s}}},
          {"conditions",
           {{"delta_t_k", FiniteOrNull(s.delta_t_k)},
            {"season", SeasonName(s.delta_t_k)},
            {"wall_thickness_m", FiniteOrNull(s.wall_thickness_m)}}},
          {"detail", s.detail}};
}

namespace {

// Sums over a group of rooms, turned into the summary's metrics.
struct Tally {
  int rooms = 0, walls_detected = 0, walls_success = 0, true_windows = 0, detected = 0, matched = 0;
  double sum_offset = 0, sum_angle = 0, sum_confidence = 0, sum_iou = 0, sum_log_loss = 0;
  int inferred_walls = 0;
  double sum_inferred_offset = 0;
  int confusion[3][3] = {{0}};
  int unlabelled[3] = {0};
  void Add(const RoomScore& s) {
    ++rooms;
    sum_confidence += s.wall_confidence;
    if (s.walls_detected) {
      ++walls_detected;
      sum_offset += s.wall_offset_error_m;
      sum_angle += s.wall_angle_error_deg;
    }
    inferred_walls += s.inferred_walls;
    sum_inferred_offset += s.inferred_wall_offset_error_m;
    walls_success += s.walls_success ? 1 : 0;
    true_windows += s.true_windows;
    detected += s.detected_windows;
    matched += s.matched_windows;
    sum_iou += s.sum_iou;
    sum_log_loss += s.sum_log_loss;
    for (int t = 0; t < 3; ++t) {
      unlabelled[t] += s.unlabelled[t];
      for (int p = 0; p < 3; ++p) confusion[t][p] += s.confusion[t][p];
    }
  }
  int Correct() const { return confusion[0][0] + confusion[1][1] + confusion[2][2]; }
  double Precision() const { return Ratio(matched, detected, 1.0); }
  double Recall() const { return Ratio(matched, true_windows, 1.0); }
};

}  // namespace

namespace {

// Per true window state: windows, detected, labelled right, summed IoU.
struct StateTally {
  int windows = 0, detected = 0, correct = 0;
  double sum_iou = 0;
};

// by_condition: per axis and bin, windows, matched, correct (labelled and right).
struct ConditionTally {
  int windows = 0, matched = 0, correct = 0;
};
using ConditionTallies = std::map<std::string, std::map<std::string, ConditionTally>>;

// summary["labels"]: accuracy, calibration (ECE and reliability bins over the
// matched, labelled windows' confidences), confusion, log loss, unlabelled.
nlohmann::json LabelsJson(const Tally& all, const std::vector<double>& confidences,
                          const std::vector<bool>& correct_labels) {
  nlohmann::json confusion = nlohmann::json::object();
  for (int t = 0; t < 3; ++t)
    for (int p = 0; p < 3; ++p) confusion[kLabelNames[t]][kLabelNames[p]] = all.confusion[t][p];
  std::vector<ReliabilityBin> reliability;
  const double ece = ExpectedCalibrationError(confidences, correct_labels, &reliability);
  nlohmann::json reliability_json = nlohmann::json::array();
  for (const ReliabilityBin& b : reliability) {
    reliability_json.push_back({{"lo", b.lo},
                                {"hi", b.hi},
                                {"count", b.count},
                                {"mean_confidence", b.mean_confidence},
                                {"accuracy", b.accuracy}});
  }
  return {{"accuracy", Ratio(all.Correct(), all.matched, 0.0)},
          {"accuracy_ci95", IntervalJson(all.Correct(), all.matched)},
          {"ece", ece},
          {"calibration_windows", static_cast<int>(confidences.size())},
          {"reliability", reliability_json},
          {"confusion", confusion},
          {"log_loss", Ratio(all.sum_log_loss, all.matched, 0.0)},
          {"matched", all.matched},
          {"unlabelled", all.unlabelled[0] + all.unlabelled[1] + all.unlabelled[2]},
          {"unlabelled_by_true",
           {{kLabelNames[0], all.unlabelled[0]},
            {kLabelNames[1], all.unlabelled[1]},
            {kLabelNames[2], all.unlabelled[2]}}}};
}

// summary["by_state"]: recall, IoU and label accuracy per true state.
nlohmann::json ByStateJson(const std::array<StateTally, 4>& by_state) {
  nlohmann::json states = nlohmann::json::object();
  for (int s = 0; s < 4; ++s) {
    const StateTally& st = by_state[s];
    states[sim::ToString(static_cast<sim::WindowState>(s))] = {
        {"windows", st.windows},
        {"detected", st.detected},
        {"recall", Ratio(st.detected, st.windows, 0.0)},
        {"recall_ci95", IntervalJson(st.detected, st.windows)},
        {"mean_iou", Ratio(st.sum_iou, st.detected, 0.0)},
        {"label_accuracy", Ratio(st.correct, st.detected, 0.0)},
        {"label_accuracy_ci95", IntervalJson(st.correct, st.detected)}};
  }
  return states;
}

// summary["by_feature"]: walls, windows and labels per room feature.
nlohmann::json ByFeatureJson(const std::map<std::string, Tally>& by_feature) {
  nlohmann::json features = nlohmann::json::object();
  for (const auto& [name, t] : by_feature) {
    features[name] = {{"rooms", t.rooms},
                      {"walls_success_rate", Ratio(t.walls_success, t.rooms, 0.0)},
                      {"walls_success_rate_ci95", IntervalJson(t.walls_success, t.rooms)},
                      {"windows_f1", F1(t.Precision(), t.Recall())},
                      {"labels_accuracy", Ratio(t.Correct(), t.matched, 0.0)},
                      {"labels_accuracy_ci95", IntervalJson(t.Correct(), t.matched)}};
  }
  return features;
}

// summary["by_condition"]: recall and label accuracy per condition bin.
nlohmann::json ByConditionJson(const ConditionTallies& conditions) {
  nlohmann::json by_condition = nlohmann::json::object();
  for (const auto& [axis, bins] : conditions) {
    nlohmann::json axis_json = nlohmann::json::object();
    for (const auto& [bin, c] : bins) {
      axis_json[bin] = {{"windows", c.windows},
                        {"matched", c.matched},
                        {"recall", Ratio(c.matched, c.windows, 0.0)},
                        {"recall_ci95", IntervalJson(c.matched, c.windows)},
                        {"label_accuracy", Ratio(c.correct, c.matched, 0.0)},
                        {"label_accuracy_ci95", IntervalJson(c.correct, c.matched)}};
    }
    by_condition[axis] = axis_json;
  }
  return by_condition;
}

// Everything Summarize accumulates over a suite's rooms.
struct SuiteTallies {
  Tally all;
  std::vector<double> mapping_medians, window_medians;
  std::size_t coloured = 0, occluded = 0, edge_points = 0;
  int occlusion_rooms = 0;
  double max_room_occlusion = 0.0;
  nlohmann::json failures = nlohmann::json::array();
  std::map<std::string, Tally> by_feature;
  std::array<StateTally, 4> by_state{};
  ObservableTally observable;
  std::vector<double> confidences;  // matched, labelled windows
  std::vector<bool> correct_labels;
  ConditionTallies conditions;
};

// Adds a room's true windows to the calibration, per-condition and
// per-state tallies.
void TallyWindows(const RoomScore& s, SuiteTallies* tallies) {
  const std::string room_dt =
      ConditionBin(std::abs(s.delta_t_k), kDeltaTEdges.data(), kDeltaTEdges.size());
  const std::string room_season = SeasonName(s.delta_t_k);
  const std::string room_wall =
      ConditionBin(s.wall_thickness_m, kWallThicknessEdges.data(), kWallThicknessEdges.size());
  for (const WindowOutcome& o : s.window_outcomes) {
    const bool right =
        o.detected >= 0 && o.labelled && static_cast<int>(o.predicted) == TrueLabelIndex(o.state);
    if (o.detected >= 0 && o.labelled) {
      tallies->confidences.push_back(o.confidence);
      tallies->correct_labels.push_back(right);
    }
    auto add = [&](const std::string& axis, const std::string& bin) {
      ConditionTally& c = tallies->conditions[axis][bin];
      ++c.windows;
      c.matched += o.detected >= 0 ? 1 : 0;
      c.correct += right ? 1 : 0;
    };
    add("glazing_u", o.glazing_u > 0
                         ? ConditionBin(o.glazing_u, kGlazingUEdges.data(), kGlazingUEdges.size())
                         : "unknown");
    add("delta_t", room_dt);
    add("season", room_season);
    add("state", sim::ToString(o.state));
    add("wall_thickness", room_wall);
    if (o.state == sim::WindowState::kDamaged)
      add("leak_severity",
          ConditionBin(o.leak_severity, kLeakSeverityEdges.data(), kLeakSeverityEdges.size()));
    if (o.state == sim::WindowState::kOpen || o.state == sim::WindowState::kTilted)
      add("opening", ConditionBin(o.opening, kOpeningEdges.data(), kOpeningEdges.size()));
    StateTally& st = tallies->by_state[static_cast<int>(o.state) & 3];
    ++st.windows;
    if (o.detected >= 0) {
      ++st.detected;
      st.sum_iou += o.iou;
      st.correct += o.labelled && static_cast<int>(o.predicted) == TrueLabelIndex(o.state) ? 1 : 0;
    }
  }
}

// Adds one room to every tally.
void TallyRoom(const RoomScore& s, SuiteTallies* tallies) {
  tallies->all.Add(s);
  tallies->observable.Add(s);
  if (s.mapping_points > 0) tallies->mapping_medians.push_back(s.mapping_median_abs_error_k);
  if (s.mapping_window_points > 0)
    tallies->window_medians.push_back(s.mapping_window_median_abs_error_k);
  tallies->edge_points += s.mapping_edge_points;
  if (s.mapping_occlusion_scored) {
    ++tallies->occlusion_rooms;
    tallies->coloured += s.mapping_coloured_points;
    tallies->occluded += s.mapping_occluded_points;
    tallies->max_room_occlusion =
        std::max(tallies->max_room_occlusion, s.mapping_occlusion_error_rate);
  }
  if (!s.failed_stage.empty()) {
    tallies->failures.push_back(
        {{"room", s.room}, {"stage", s.failed_stage}, {"failure", s.failure}});
  }
  for (const std::string& f : s.features) tallies->by_feature[f].Add(s);
  TallyWindows(s, tallies);
}

// summary.json `walls`.
nlohmann::json WallsJson(const Tally& all) {
  return {
      {"success_rate", Ratio(all.walls_success, all.rooms, 0.0)},
      {"success_rate_ci95", IntervalJson(all.walls_success, all.rooms)},
      {"mean_offset_error_m", Ratio(all.sum_offset, all.walls_detected, 0.0)},
      {"mean_angle_error_deg", Ratio(all.sum_angle, all.walls_detected, 0.0)},
      {"confidence", Ratio(all.sum_confidence, all.rooms, 0.0)},
      {"rooms_detected", all.walls_detected},
      {"inferred_walls", all.inferred_walls},
      {"mean_inferred_offset_error_m", Ratio(all.sum_inferred_offset, all.inferred_walls, 0.0)}};
}

// summary.json `windows`.
nlohmann::json WindowsJson(const Tally& all, const ObservableTally& observable) {
  return {{"precision", all.Precision()},
          {"precision_ci95", IntervalJson(all.matched, all.detected)},
          {"recall", all.Recall()},
          {"recall_ci95", IntervalJson(all.matched, all.true_windows)},
          {"f1", F1(all.Precision(), all.Recall())},
          {"mean_iou", Ratio(all.sum_iou, all.matched, 0.0)},
          {"true", all.true_windows},
          {"detected", all.detected},
          {"matched", all.matched},
          {"observable",
           observable.known ? nlohmann::json(observable.windows) : nlohmann::json(nullptr)},
          {"matched_observable",
           observable.known ? nlohmann::json(observable.matched) : nlohmann::json(nullptr)},
          {"recall_observable", observable.RecallJson()}};
}

// summary.json `mapping`.
nlohmann::json MappingJson(const SuiteTallies& t) {
  return {{"median_abs_error_k", Median(t.mapping_medians)},
          {"rooms", static_cast<int>(t.mapping_medians.size())},
          {"edge_points", t.edge_points},
          {"occlusion_error_rate",
           t.occlusion_rooms ? nlohmann::json(t.coloured ? static_cast<double>(t.occluded) /
                                                               static_cast<double>(t.coloured)
                                                         : 0.0)
                             : nlohmann::json(nullptr)},
          {"max_room_occlusion_error_rate", t.max_room_occlusion},
          {"occlusion_rooms", t.occlusion_rooms},
          {"window_median_abs_error_k", t.window_medians.empty()
                                            ? nlohmann::json(nullptr)
                                            : nlohmann::json(Median(t.window_medians))},
          {"window_rooms", static_cast<int>(t.window_medians.size())}};
}

}  // namespace

nlohmann::json Summarize(const std::string& suite, const std::string& variant,
                         const std::vector<RoomScore>& rooms, double total_runtime_s) {
  SuiteTallies tallies;
  for (const RoomScore& s : rooms) TallyRoom(s, &tallies);
  nlohmann::json j;
  j["suite"] = suite;
  j["rooms"] = static_cast<int>(rooms.size());
  j["variant"] = variant;
  j["walls"] = WallsJson(tallies.all);
  j["windows"] = WindowsJson(tallies.all, tallies.observable);
  j["labels"] = LabelsJson(tallies.all, tallies.confidences, tallies.correct_labels);
  j["mapping"] = MappingJson(tallies);
  j["runtime_s"] = {{"total", total_runtime_s}};
  j["failures"] = tallies.failures;
  j["by_state"] = ByStateJson(tallies.by_state);
  j["by_feature"] = ByFeatureJson(tallies.by_feature);
  j["by_condition"] = ByConditionJson(tallies.conditions);
  return j;
}

}  // namespace thermo::scenarios
