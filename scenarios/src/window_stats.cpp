// Variance and roughness (paper Eq. 5 statistics) of every true window's
// temperatures in the mapped cloud, on the labeler's point set (see the header);
// also the full-density, detrended and true-field forms and the per-state
// medians of summary.json `window_statistics`.
#include "thermo/scenarios/window_stats.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "thermo/core/energy.h"
#include "thermo/core/octree.h"

namespace thermo::scenarios {

bool WindowStatsOptions::IsValid(std::string* error) const {
  if (!wall_filter.IsValid(error)) return false;
  if (samples_per_window < 2 || k_neighbours < 1 || k_neighbours >= samples_per_window) {
    if (error) {
      *error =
          "window stats: need samples_per_window >= 2 and 1 <= k_neighbours < "
          "samples_per_window";
    }
    return false;
  }
  return true;
}

namespace {

// Residual of t after the least-squares quadratic 1, a, b, a², ab, b² in the
// wall-plane coordinates (a, b) (a "low-order smooth fit": what is left is the
// field's structure finer than the window). Coordinates are centred and scaled
// to [-1, 1]-ish first so the normal equations stay well conditioned. With fewer
// than 12 points the mean alone is removed.
std::vector<double> QuadraticResidual(const std::vector<double>& a, const std::vector<double>& b,
                                      const std::vector<double>& t) {
  const int n = static_cast<int>(t.size());
  std::vector<double> residual(t);
  if (n == 0) return residual;
  if (n < 12) {
    double mean = 0.0;
    for (double x : t) mean += x / n;
    for (double& r : residual) r -= mean;
    return residual;
  }
  const auto [a_min, a_max] = std::minmax_element(a.begin(), a.end());
  const auto [b_min, b_max] = std::minmax_element(b.begin(), b.end());
  const double a_mid = 0.5 * (*a_min + *a_max), b_mid = 0.5 * (*b_min + *b_max);
  const double a_half = std::max(0.5 * (*a_max - *a_min), 1e-6);
  const double b_half = std::max(0.5 * (*b_max - *b_min), 1e-6);
  Eigen::MatrixXd design(n, 6);
  Eigen::VectorXd rhs(n);
  for (int j = 0; j < n; ++j) {
    const double x = (a[j] - a_mid) / a_half, y = (b[j] - b_mid) / b_half;
    design.row(j) << 1.0, x, y, x * x, x * y, y * y;
    rhs(j) = t[j];
  }
  const Eigen::VectorXd coefficients = design.colPivHouseholderQr().solve(rhs);
  const Eigen::VectorXd fitted = design * coefficients;
  for (int j = 0; j < n; ++j) residual[j] = t[j] - fitted(j);
  return residual;
}

// The cloud's points on the true walls: those off the true floor and ceiling
// slabs (as the pipeline's floor/ceiling stage leaves them), through the wall
// filter on the true walls (GroundTruth walls are in counter-clockwise order
// south, east, north, west with inward normals, as core::WallResult).
core::WallFilterResult TrueWallPoints(const core::ThermalCloud& cloud, const GroundTruth& truth,
                                      const WindowStatsOptions& options) {
  core::WallResult walls;
  walls.ok = true;
  for (int k = 0; k < 4; ++k) {
    walls.walls[k].normal = truth.walls[k].normal_data;
    walls.walls[k].offset = truth.walls[k].offset;
  }
  core::VerticalSpan span;
  span.has_floor = span.has_ceiling = true;
  span.floor_z = truth.floor_z_data;
  span.ceiling_z = truth.ceiling_z_data;
  constexpr double kSlabBand = 0.05;
  std::vector<std::uint32_t> candidates;
  candidates.reserve(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const float z = cloud.points_data[i].z();
    if (z > truth.floor_z_data + kSlabBand && z < truth.ceiling_z_data - kSlabBand)
      candidates.push_back(static_cast<std::uint32_t>(i));
  }
  return core::FilterWallPoints(cloud.points_data, candidates, walls, span, options.wall_filter);
}

// A true window's rectangle: its first corner, unit vectors along and up,
// and its width and height (m).
struct WindowFrame {
  Eigen::Vector3d origin, u, v;
  double width = 0.0, height = 0.0;

  // Point i's coordinates (along, up) in the window's plane.
  Eigen::Vector2d Plane(const core::ThermalCloud& cloud, std::uint32_t i) const {
    const Eigen::Vector3d d = cloud.points_data[i].cast<double>() - origin;
    return Eigen::Vector2d(d.dot(u), d.dot(v));
  }
};

// The window's points: those of on_walls on its wall, with a finite
// temperature (and true temperature, with mapping_truth), inside its
// rectangle.
std::vector<std::uint32_t> WindowPool(const core::ThermalCloud& cloud,
                                      const core::WallFilterResult& on_walls, int wall,
                                      const WindowFrame& frame, const MappingTruth* mapping_truth) {
  std::vector<std::uint32_t> pool;
  for (std::size_t j = 0; j < on_walls.indices.size(); ++j) {
    if (on_walls.wall[j] != wall) continue;
    const std::uint32_t i = on_walls.indices[j];
    if (!std::isfinite(cloud.temperature_c[i])) continue;
    if (mapping_truth && !std::isfinite(mapping_truth->true_c[i])) continue;
    const Eigen::Vector2d ab = frame.Plane(cloud, i);
    if (ab.x() >= 0.0 && ab.x() <= frame.width && ab.y() >= 0.0 && ab.y() <= frame.height)
      pool.push_back(i);
  }
  return pool;
}

// The labeler's point set of a window: the octree subsample of its pool,
// with each point's position, temperature t and plane coordinates (a, b).
struct WindowSample {
  std::vector<std::uint32_t> indices;
  std::vector<Eigen::Vector3f> points;
  std::vector<double> t, a, b;
};

WindowSample SampleWindow(const core::ThermalCloud& cloud, const std::vector<std::uint32_t>& pool,
                          const WindowFrame& frame, const WindowStatsOptions& options,
                          std::size_t window_index) {
  core::OctreeSubsampleOptions octree;
  octree.target_points = options.samples_per_window;
  octree.seed = options.seed + window_index;
  WindowSample sample;
  sample.indices = core::OctreeSubsample(cloud.points_data, pool, octree).indices;
  for (const std::uint32_t i : sample.indices) {
    sample.points.push_back(cloud.points_data[i]);
    sample.t.push_back(cloud.temperature_c[i]);
    const Eigen::Vector2d ab = frame.Plane(cloud, i);
    sample.a.push_back(ab.x());
    sample.b.push_back(ab.y());
  }
  return sample;
}

// Points, mean, variance and roughness of the sample on its k-neighbour
// graph, and their detrended forms (the same graph on the residual of the
// quadratic fit).
void SampleStats(const core::NeighbourGraph& graph, const WindowSample& sample,
                 WindowStats* stats) {
  const std::vector<double>& t = sample.t;
  const core::EnergyTerms terms = core::ComputeEnergyTerms(graph, t.data());
  const double n = static_cast<double>(sample.points.size());
  double mean = 0.0;
  for (double x : t) mean += x;
  stats->points = static_cast<int>(sample.points.size());
  stats->mean_c = mean / n;
  stats->variance_k2 = terms.variance_sum / n;
  stats->roughness_k = terms.roughness_sum / n;
  const std::vector<double> residual = QuadraticResidual(sample.a, sample.b, t);
  const core::EnergyTerms detrended = core::ComputeEnergyTerms(graph, residual.data());
  stats->roughness_detrended_k = detrended.roughness_sum / n;
  double residual_mean = 0.0;
  for (double r : residual) residual_mean += r / n;
  for (double r : residual)
    stats->variance_detrended_k2 += (r - residual_mean) * (r - residual_mean) / n;
}

// The true-field forms on the sample's graph: variance and roughness of the
// true temperatures, the roughness with occluded points replaced by the true
// field plus the clean points' bias, of the error field alone, and of the
// true field at full density (full_graph over the pool's full_field).
void FieldStats(const core::NeighbourGraph& graph, const core::NeighbourGraph& full_graph,
                const WindowSample& sample, const std::vector<double>& full_field,
                const MappingTruth& mapping_truth, WindowStats* stats) {
  const std::vector<double>& t = sample.t;
  const double n = static_cast<double>(sample.points.size());
  const auto& occluded = mapping_truth.occluded;
  auto flagged = [&](std::uint32_t i) { return i < occluded.size() && occluded[i] != 0; };
  stats->has_field = true;
  std::vector<double> field, fixed(t);
  std::vector<char> is_flagged;
  double bias = 0.0, bias_all = 0.0;
  int clean = 0;
  for (std::size_t j = 0; j < sample.indices.size(); ++j) {
    const std::uint32_t i = sample.indices[j];
    field.push_back(mapping_truth.true_c[i]);
    is_flagged.push_back(flagged(i) ? 1 : 0);
    bias_all += (t[j] - field[j]) / n;
    if (!is_flagged[j]) {
      bias += t[j] - field[j];
      ++clean;
    }
  }
  bias = clean > 0 ? bias / clean : bias_all;
  for (std::size_t j = 0; j < fixed.size(); ++j) {
    if (is_flagged[j]) {
      fixed[j] = field[j] + bias;
      ++stats->occluded_points;
    }
  }
  const core::EnergyTerms field_terms = core::ComputeEnergyTerms(graph, field.data());
  stats->variance_field_k2 = field_terms.variance_sum / n;
  stats->roughness_field_k = field_terms.roughness_sum / n;
  stats->roughness_occlusion_fixed_k =
      core::ComputeEnergyTerms(graph, fixed.data()).roughness_sum / n;
  // The error field alone: |R(t) − R(field)| <= R(t − field) (triangle inequality).
  std::vector<double> error_c(t);
  for (std::size_t j = 0; j < error_c.size(); ++j) error_c[j] -= field[j];
  stats->roughness_error_k = core::ComputeEnergyTerms(graph, error_c.data()).roughness_sum / n;
  stats->roughness_full_field_k =
      core::ComputeEnergyTerms(full_graph, full_field.data()).roughness_sum /
      static_cast<double>(stats->full_points);
}

// The statistics of one true window (index w of the truth): none when its
// rectangle is degenerate or it has at most k sampled points.
WindowStats WindowStatsOf(const core::ThermalCloud& cloud, const TruthWindow& window, std::size_t w,
                          const core::WallFilterResult& on_walls, const WindowStatsOptions& options,
                          const MappingTruth* mapping_truth) {
  WindowStats stats;
  stats.id = window.id;
  stats.state = sim::ToString(window.state);
  WindowFrame frame;
  frame.origin = window.corners_data[0];
  const Eigen::Vector3d along = window.corners_data[1] - frame.origin;
  const Eigen::Vector3d up = window.corners_data[3] - frame.origin;
  frame.width = along.norm();
  frame.height = up.norm();
  if (frame.width <= 0.0 || frame.height <= 0.0) return stats;
  frame.u = along / frame.width;
  frame.v = up / frame.height;
  const std::vector<std::uint32_t> pool =
      WindowPool(cloud, on_walls, window.wall, frame, mapping_truth);
  const WindowSample sample = SampleWindow(cloud, pool, frame, options, w);
  const int k = options.k_neighbours;
  if (static_cast<int>(sample.points.size()) <= k) return stats;
  const core::NeighbourGraph graph = core::BuildNeighbourGraph(sample.points, k);
  SampleStats(graph, sample, &stats);
  // Full density: every band point in the rectangle.
  std::vector<Eigen::Vector3f> full_points;
  std::vector<double> full_t, full_field;
  full_points.reserve(pool.size());
  for (const std::uint32_t i : pool) {
    full_points.push_back(cloud.points_data[i]);
    full_t.push_back(cloud.temperature_c[i]);
    if (mapping_truth) full_field.push_back(mapping_truth->true_c[i]);
  }
  stats.full_points = static_cast<int>(full_points.size());
  const core::NeighbourGraph full_graph = core::BuildNeighbourGraph(full_points, k);
  stats.roughness_full_k = core::ComputeEnergyTerms(full_graph, full_t.data()).roughness_sum /
                           static_cast<double>(full_points.size());
  if (mapping_truth) FieldStats(graph, full_graph, sample, full_field, *mapping_truth, &stats);
  return stats;
}

std::vector<WindowStats> Compute(const core::ThermalCloud& cloud, const GroundTruth& truth,
                                 const WindowStatsOptions& options,
                                 const MappingTruth* mapping_truth) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument(error);
  if (mapping_truth && mapping_truth->true_c.size() != cloud.size()) {
    throw std::invalid_argument("window stats: mapping_truth.true_c has " +
                                std::to_string(mapping_truth->true_c.size()) +
                                " entries, the cloud " + std::to_string(cloud.size()) +
                                " points (pass MappingTruthOf the same simulated room)");
  }
  const core::WallFilterResult on_walls = TrueWallPoints(cloud, truth, options);
  std::vector<WindowStats> all;
  for (std::size_t w = 0; w < truth.windows.size(); ++w) {
    all.push_back(WindowStatsOf(cloud, truth.windows[w], w, on_walls, options, mapping_truth));
  }
  return all;
}

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

}  // namespace

std::vector<WindowStats> ComputeWindowStats(const core::ThermalCloud& cloud,
                                            const GroundTruth& truth,
                                            const WindowStatsOptions& options) {
  return Compute(cloud, truth, options, nullptr);
}

std::vector<WindowStats> ComputeWindowStats(const core::ThermalCloud& cloud,
                                            const GroundTruth& truth,
                                            const WindowStatsOptions& options,
                                            const MappingTruth& mapping_truth) {
  return Compute(cloud, truth, options, &mapping_truth);
}

nlohmann::json WindowStatisticsByState(const std::vector<std::vector<WindowStats>>& rooms) {
  nlohmann::json out = nlohmann::json::object();
  for (const char* state : {"closed", "open", "tilted", "damaged"}) {
    std::vector<double> variance, roughness, full, detrended, field_variance, field, full_field,
        fixed, error_r;
    for (const auto& room : rooms) {
      for (const WindowStats& w : room) {
        if (w.state != state || w.points == 0) continue;
        variance.push_back(w.variance_k2);
        roughness.push_back(w.roughness_k);
        full.push_back(w.roughness_full_k);
        detrended.push_back(w.roughness_detrended_k);
        if (w.has_field) {
          field_variance.push_back(w.variance_field_k2);
          field.push_back(w.roughness_field_k);
          full_field.push_back(w.roughness_full_field_k);
          fixed.push_back(w.roughness_occlusion_fixed_k);
          error_r.push_back(w.roughness_error_k);
        }
      }
    }
    nlohmann::json entry = {{"windows", variance.size()},
                            {"median_variance_k2", Median(variance)},
                            {"median_roughness_k", Median(roughness)},
                            {"median_roughness_full_k", Median(full)},
                            {"median_roughness_detrended_k", Median(detrended)}};
    if (!field.empty()) {
      entry["median_variance_field_k2"] = Median(field_variance);
      entry["median_roughness_field_k"] = Median(field);
      entry["median_roughness_full_field_k"] = Median(full_field);
      entry["median_roughness_occlusion_fixed_k"] = Median(fixed);
      entry["median_roughness_error_k"] = Median(error_r);
    }
    out[state] = entry;
  }
  return out;
}

nlohmann::json WindowStatsToJson(const std::vector<WindowStats>& stats) {
  nlohmann::json out = nlohmann::json::array();
  for (const WindowStats& s : stats) {
    out.push_back({{"id", s.id},
                   {"state", s.state},
                   {"points", s.points},
                   {"mean_c", s.mean_c},
                   {"variance_k2", s.variance_k2},
                   {"roughness_k", s.roughness_k},
                   {"full_points", s.full_points},
                   {"roughness_full_k", s.roughness_full_k},
                   {"roughness_detrended_k", s.roughness_detrended_k},
                   {"variance_detrended_k2", s.variance_detrended_k2}});
    if (s.has_field) {
      out.back()["variance_field_k2"] = s.variance_field_k2;
      out.back()["roughness_field_k"] = s.roughness_field_k;
      out.back()["roughness_full_field_k"] = s.roughness_full_field_k;
      out.back()["occluded_points"] = s.occluded_points;
      out.back()["roughness_occlusion_fixed_k"] = s.roughness_occlusion_fixed_k;
      out.back()["roughness_error_k"] = s.roughness_error_k;
    }
  }
  return out;
}

}  // namespace thermo::scenarios
