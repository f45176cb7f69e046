// Window rectangles from clusters (paper §III-B) and their octree subsamples.
#include "thermo/core/window_rect.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>

#include "geometry_util.h"
#include "thermo/core/octree.h"

namespace thermo::core {

bool WindowRectOptions::IsValid(std::string* error) const {
  if (!(quantile >= 0.0 && quantile < 0.25) || !(core_fraction >= 0.0 && core_fraction < 1.0) ||
      !(merge_gap_m >= 0.0) || !(max_wall_distance_m > 0.0) || samples_per_window < 1 ||
      !(min_opening_overlap > 0.0 && min_opening_overlap <= 1.0) ||
      !(orphan_min_contrast_k >= 0.0)) {
    if (error)
      *error =
          "window_rect: quantile must be in [0, 0.25), merge_gap_m >= 0, "
          "max_wall_distance_m > 0, samples_per_window >= 1, min_opening_overlap in (0, 1], "
          "orphan_min_contrast_k >= 0";
    return false;
  }
  return opening.IsValid(error);
}

double WallU(const WallLine& wall, const Eigen::Vector3f& point) {
  return -wall.normal.y() * point.x() + wall.normal.x() * point.y();
}

double MinWindowSize(const OpeningOptions& opening) {
  return 2.0 * opening.link_cells * opening.cell_m;
}

Eigen::Vector3d WallPoint(const WallLine& wall, double u, double z) {
  const Eigen::Vector2d right(-wall.normal.y(), wall.normal.x());
  const Eigen::Vector2d xy = wall.offset * wall.normal + u * right;
  return Eigen::Vector3d(xy.x(), xy.y(), z);
}

namespace {

struct Rect {
  int wall = -1;
  double u0 = 0, u1 = 0, z0 = 0, z1 = 0;
  std::vector<std::uint32_t> points;
  bool snapped = false;  // extents from an opening
  bool orphan = false;   // an opening no cold cluster claimed
  // Extents of the labeling pool: the temperature extents (cold air and all),
  // so labeling sees the same region whether or not the corners were snapped.
  double pu0 = 0, pu1 = 0, pz0 = 0, pz1 = 0;
};

// Area of the intersection of two (u, z) rectangles.
double OverlapArea(double au0, double au1, double az0, double az1, double bu0, double bu1,
                   double bz0, double bz1) {
  const double w = std::min(au1, bu1) - std::max(au0, bu0);
  const double h = std::min(az1, bz1) - std::max(az0, bz0);
  return w > 0.0 && h > 0.0 ? w * h : 0.0;
}

// The overlap of a rectangle with an opening grown by `g` on every side.
double GrownOverlap(const Rect& r, const Opening& o, double g) {
  return OverlapArea(r.u0, r.u1, r.z0, r.z1, o.u0 - g, o.u1 + g, o.z0 - g, o.z1 + g);
}

// Owner of each opening (-1: none): the rectangle it overlaps most, with the
// opening grown by merge_gap_m (a cold strip just beside a partly seen
// opening claims it too), at least min_opening_overlap of the smaller of the
// two areas (a thin cold strip, the side gap of a tilted sash, inside the
// opening owns it too).
std::vector<int> OpeningOwners(const std::vector<Rect>& rects, const std::vector<Opening>& openings,
                               const WindowRectOptions& options) {
  std::vector<int> owner(openings.size(), -1);
  for (std::size_t j = 0; j < openings.size(); ++j) {
    const Opening& o = openings[j];
    const double area = (o.u1 - o.u0) * (o.z1 - o.z0);
    double best = 0.0;
    for (std::size_t i = 0; i < rects.size(); ++i) {
      if (rects[i].wall != o.wall) continue;
      const double a = GrownOverlap(rects[i], o, options.merge_gap_m);
      const double rect_area = (rects[i].u1 - rects[i].u0) * (rects[i].z1 - rects[i].z0);
      if (a > best && a >= options.min_opening_overlap * std::min(area, rect_area)) {
        best = a;
        owner[j] = static_cast<int>(i);
      }
    }
  }
  return owner;
}

// An opening no rectangle overlaps enough goes to a rectangle that owns no
// opening and touches it (the opening grown by merge_gap_m). The cold air
// falling from an open window is colder than the wall but no hole: its
// rectangle starts where the opening ends and reaches down to the floor
// (measured: regression_gen_0000 w5, 0.6 × 1.4 m of cold wall below a
// 1.1 × 0.8 m opening it overlapped by 20 %). It is part of that window, not
// a second one; the window keeps the opening's extents.
void ClaimTouchingOpenings(const std::vector<Rect>& rects, const std::vector<Opening>& openings,
                           const WindowRectOptions& options, std::vector<int>* owner) {
  std::vector<char> owns(rects.size(), 0);
  for (const int i : *owner)
    if (i >= 0) owns[static_cast<std::size_t>(i)] = 1;
  for (std::size_t j = 0; j < openings.size(); ++j) {
    if ((*owner)[j] >= 0) continue;
    const Opening& o = openings[j];
    double best = 0.0;
    for (std::size_t i = 0; i < rects.size(); ++i) {
      if (owns[i] || rects[i].wall != o.wall) continue;
      const double a = GrownOverlap(rects[i], o, options.merge_gap_m);
      if (a > best) {
        best = a;
        (*owner)[j] = static_cast<int>(i);
      }
    }
  }
}

// The rectangle each rectangle without an opening joins (-1: none): the owner
// of the opening it overlaps most, any overlap with the opening grown by
// merge_gap_m counting (a cold piece next to the opening: an inward sash, the
// cold air beside it).
std::vector<int> JoinTargets(const std::vector<Rect>& rects, const std::vector<Opening>& openings,
                             const std::vector<int>& owner, const WindowRectOptions& options) {
  std::vector<int> target(rects.size(), -1);
  for (std::size_t i = 0; i < rects.size(); ++i) {
    if (std::find(owner.begin(), owner.end(), static_cast<int>(i)) != owner.end()) continue;
    double best = 0.0;
    for (std::size_t j = 0; j < openings.size(); ++j) {
      if (owner[j] < 0 || openings[j].wall != rects[i].wall) continue;
      const double a = GrownOverlap(rects[i], openings[j], options.merge_gap_m);
      if (a > best) {
        best = a;
        target[i] = owner[j];
      }
    }
  }
  return target;
}

// Merges the openings of `mine` that nearly touch (within `g`; one window
// seen in parts), in place; pairs are joined lowest index first.
void GroupTouchingOpenings(double g, std::vector<Opening>* mine) {
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t a = 0; a < mine->size() && !changed; ++a) {
      for (std::size_t b = a + 1; b < mine->size() && !changed; ++b) {
        const Opening& p = (*mine)[a];
        const Opening& q = (*mine)[b];
        if (p.u1 + g < q.u0 || q.u1 + g < p.u0 || p.z1 + g < q.z0 || q.z1 + g < p.z0) continue;
        (*mine)[a].u0 = std::min(p.u0, q.u0);
        (*mine)[a].u1 = std::max(p.u1, q.u1);
        (*mine)[a].z0 = std::min(p.z0, q.z0);
        (*mine)[a].z1 = std::max(p.z1, q.z1);
        (*mine)[a].crossings += q.crossings;
        mine->erase(mine->begin() + static_cast<long>(b));
        changed = true;
      }
    }
  }
}

// The rectangle of opening `o` owned by `rect` (one of `openings_owned`).
Rect SnappedRect(const Rect& rect, const Opening& o, std::size_t openings_owned,
                 const WindowRectOptions& options) {
  Rect snapped;
  snapped.wall = rect.wall;
  snapped.u0 = o.u0;
  snapped.u1 = o.u1;
  snapped.z0 = o.z0;
  snapped.z1 = o.z1;
  snapped.snapped = true;
  // Label pool: the temperature rectangle (limited to this opening's share
  // along the wall when the rectangle owns several), plus the opening.
  const double reach = openings_owned > 1 ? 0.5 * options.merge_gap_m + 0.25 : 1e9;
  snapped.pu0 = std::min(o.u0, std::max(rect.u0, o.u0 - reach));
  snapped.pu1 = std::max(o.u1, std::min(rect.u1, o.u1 + reach));
  snapped.pz0 = std::min(o.z0, rect.z0);
  snapped.pz1 = std::max(o.z1, rect.z1);
  // The cluster points over this opening (all of them when there is one).
  for (const std::uint32_t p : rect.points) snapped.points.push_back(p);
  return snapped;
}

// Replaces rectangles by the openings they own (see WindowRectOptions::
// use_openings). Deterministic: ties go to the lower index.
std::vector<Rect> SnapToOpenings(std::vector<Rect> rects, const std::vector<Opening>& openings,
                                 const WindowRectOptions& options, WindowRectResult* result,
                                 std::vector<char>* owned) {
  std::vector<int> owner = OpeningOwners(rects, openings, options);
  if (options.claim_touching_openings) ClaimTouchingOpenings(rects, openings, options, &owner);
  // Rectangles without openings that touch another's opening join it.
  const std::vector<int> target = JoinTargets(rects, openings, owner, options);
  for (std::size_t i = 0; i < rects.size(); ++i) {
    if (target[i] < 0) continue;
    auto& points = rects[static_cast<std::size_t>(target[i])].points;
    points.insert(points.end(), rects[i].points.begin(), rects[i].points.end());
    ++result->merged;
  }
  owned->assign(openings.size(), 0);
  for (std::size_t j = 0; j < openings.size(); ++j) (*owned)[j] = owner[j] >= 0;
  std::vector<Rect> out;
  for (std::size_t i = 0; i < rects.size(); ++i) {
    if (target[i] >= 0) continue;
    std::vector<Opening> mine;
    for (std::size_t j = 0; j < openings.size(); ++j)
      if (owner[j] == static_cast<int>(i)) mine.push_back(openings[j]);
    if (mine.empty()) {
      out.push_back(std::move(rects[i]));
      continue;
    }
    GroupTouchingOpenings(options.merge_gap_m, &mine);
    for (const Opening& o : mine) {
      out.push_back(SnappedRect(rects[i], o, mine.size(), options));
      ++result->snapped;
    }
  }
  return out;
}

// The wall most of the cluster's points are nearest to (by |n·p − offset|).
int MajorityWall(const ThermalCloud& cloud, const std::vector<std::uint32_t>& cluster,
                 const WallResult& walls) {
  std::array<std::size_t, 4> votes{0, 0, 0, 0};
  for (const std::uint32_t i : cluster) {
    const Eigen::Vector2d p(cloud.points_data[i].x(), cloud.points_data[i].y());
    int best = 0;
    double best_distance = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 4; ++k) {
      const double d = std::abs(walls.walls[k].normal.dot(p) - walls.walls[k].offset);
      if (d < best_distance) {
        best_distance = d;
        best = k;
      }
    }
    ++votes[best];
  }
  return static_cast<int>(std::max_element(votes.begin(), votes.end()) - votes.begin());
}

// The cluster's core: points whose contrast to the wall's median temperature
// is at least core_fraction of the cluster's strong (95 %-quantile) contrast, so
// the mildly cooled wall below an open window (falling cold air) does not
// stretch the rectangle. The whole cluster when the core is tiny or the wall
// median is unknown.
std::vector<std::uint32_t> CorePoints(const ThermalCloud& cloud, const Rect& rect,
                                      double wall_median_c, double core_fraction) {
  if (!std::isfinite(wall_median_c) || core_fraction <= 0.0) return rect.points;
  std::vector<double> contrast;
  contrast.reserve(rect.points.size());
  for (const std::uint32_t i : rect.points) {
    const float t = cloud.temperature_c[i];
    if (std::isfinite(t)) contrast.push_back(std::abs(t - wall_median_c));
  }
  if (contrast.size() < 30) return rect.points;
  const double strong = internal::Quantile(&contrast, 0.95);
  std::vector<std::uint32_t> core;
  for (const std::uint32_t i : rect.points) {
    const float t = cloud.temperature_c[i];
    if (std::isfinite(t) && std::abs(t - wall_median_c) >= core_fraction * strong)
      core.push_back(i);
  }
  return core.size() >= 30 ? core : rect.points;
}

// Robust extents of a cluster on its wall (quantiles widened to the full
// extent of a uniform distribution), from its core points.
void RobustExtents(const ThermalCloud& cloud, const WallResult& walls, double q,
                   const std::array<double, 4>& wall_median_c, double core_fraction, Rect* rect) {
  const WallLine& wall = walls.walls[rect->wall];
  const std::vector<std::uint32_t> core =
      CorePoints(cloud, *rect, wall_median_c[rect->wall], core_fraction);
  std::vector<double> us, zs;
  us.reserve(core.size());
  zs.reserve(core.size());
  for (const std::uint32_t i : core) {
    us.push_back(WallU(wall, cloud.points_data[i]));
    zs.push_back(cloud.points_data[i].z());
  }
  const auto extent = [q](std::vector<double>* values, double* lo, double* hi) {
    const double a = internal::Quantile(values, q), b = internal::Quantile(values, 1.0 - q);
    const double centre = 0.5 * (a + b), half = 0.5 * (b - a) / (1.0 - 2.0 * q);
    *lo = centre - half;
    *hi = centre + half;
  };
  extent(&us, &rect->u0, &rect->u1);
  extent(&zs, &rect->z0, &rect->z1);
}

std::vector<float> FiniteTemperatures(const ThermalCloud& cloud,
                                      const std::vector<std::uint32_t>& indices) {
  std::vector<float> t;
  t.reserve(indices.size());
  for (const std::uint32_t i : indices) t.push_back(cloud.temperature_c[i]);
  return t;
}

void FillSamples(const ThermalCloud& cloud, const std::vector<std::uint32_t>& pool,
                 const WindowRectOptions& options, std::uint64_t seed, DetectedWindow* window) {
  std::vector<std::uint32_t> finite;
  finite.reserve(pool.size());
  for (const std::uint32_t i : pool)
    if (std::isfinite(cloud.temperature_c[i])) finite.push_back(i);
  OctreeSubsampleOptions octree;
  octree.target_points = options.samples_per_window;
  octree.seed = seed;
  const OctreeSubsampleResult sub = OctreeSubsample(cloud.points_data, finite, octree);
  window->sample_points.clear();
  for (const std::uint32_t i : sub.indices) window->sample_points.push_back(cloud.points_data[i]);
  window->sample_temperature_c = FiniteTemperatures(cloud, sub.indices);
}

WindowRectResult PaperRectangles(const ThermalCloud& cloud, const ClusteringResult& clusters,
                                 const WallResult& walls, const WindowRectOptions& options) {
  WindowRectResult result;
  std::uint64_t counter = 0;
  for (const auto& cluster : clusters.clusters) {
    if (cluster.empty()) continue;
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const std::uint32_t i : cluster) mean += cloud.points_data[i].cast<double>();
    mean /= static_cast<double>(cluster.size());
    Eigen::Vector3d variance = Eigen::Vector3d::Zero();
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = Eigen::Vector3d::Constant(-1e300);
    for (const std::uint32_t i : cluster) {
      const Eigen::Vector3d p = cloud.points_data[i].cast<double>();
      variance += (p - mean).cwiseAbs2();
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    int dropped_axis = 0;
    variance.minCoeff(&dropped_axis);
    const int a = (dropped_axis + 1) % 3, b = (dropped_axis + 2) % 3;
    std::array<Eigen::Vector3d, 4> corners;
    const double av[2] = {lo(a), hi(a)}, bv[2] = {lo(b), hi(b)};
    for (int j = 0; j < 4; ++j) {
      corners[j](dropped_axis) = mean(dropped_axis);
      corners[j](a) = av[j & 1];
      corners[j](b) = bv[j >> 1];
    }
    DetectedWindow window;
    window.wall = MajorityWall(cloud, cluster, walls);
    const WallLine& wall = walls.walls[window.wall];
    // Order as bottom-left, bottom-right, top-right, top-left seen from inside.
    std::sort(corners.begin(), corners.end(),
              [](const Eigen::Vector3d& p, const Eigen::Vector3d& q) { return p.z() < q.z(); });
    const auto u = [&wall](const Eigen::Vector3d& p) { return WallU(wall, p.cast<float>()); };
    if (u(corners[0]) > u(corners[1])) std::swap(corners[0], corners[1]);
    if (u(corners[2]) < u(corners[3])) std::swap(corners[2], corners[3]);
    window.corners_data = corners;
    window.cluster_points = cluster.size();
    FillSamples(cloud, cluster, options, options.seed + counter++, &window);
    result.windows.push_back(std::move(window));
  }
  return result;
}

// Median temperature of each wall's points outside the clusters (subsampled
// to at most ~200 000); a given reference (the threshold's one-sided wall
// temperature) wins.
std::array<double, 4> WallTemperatures(const ThermalCloud& cloud, const ClusteringResult& clusters,
                                       const WallFilterResult& wall_points,
                                       const WindowRectOptions& options) {
  std::array<double, 4> wall_median_c;
  wall_median_c.fill(std::numeric_limits<double>::quiet_NaN());
  // Clustered (window) points do not count towards the wall's temperature.
  std::vector<char> clustered(cloud.size(), 0);
  for (const auto& cluster : clusters.clusters)
    for (const std::uint32_t i : cluster) clustered[i] = 1;
  std::array<std::vector<double>, 4> temps;
  const std::size_t stride = std::max<std::size_t>(1, wall_points.indices.size() / 200000);
  for (std::size_t j = 0; j < wall_points.indices.size(); j += stride) {
    if (clustered[wall_points.indices[j]]) continue;
    const float t = cloud.temperature_c[wall_points.indices[j]];
    const int k = wall_points.wall[j];
    if (std::isfinite(t) && k >= 0 && k < 4) temps[k].push_back(t);
  }
  for (int k = 0; k < 4; ++k)
    if (!temps[k].empty()) wall_median_c[k] = internal::Quantile(&temps[k], 0.5);
  for (int k = 0; k < 4; ++k)
    if (std::isfinite(options.wall_reference_c[k])) wall_median_c[k] = options.wall_reference_c[k];
  return wall_median_c;
}

// One rectangle per cluster, those on the same wall that overlap or nearly
// touch (merge_gap_m) merged; the label pool starts as the rectangle.
std::vector<Rect> ClusterRectangles(const ThermalCloud& cloud, const ClusteringResult& clusters,
                                    const WallResult& walls, const WindowRectOptions& options,
                                    const std::array<double, 4>& wall_median_c,
                                    WindowRectResult* result) {
  std::vector<Rect> rects;
  for (const auto& cluster : clusters.clusters) {
    if (cluster.empty()) continue;
    Rect rect;
    rect.wall = MajorityWall(cloud, cluster, walls);
    rect.points = cluster;
    RobustExtents(cloud, walls, options.quantile, wall_median_c, options.core_fraction, &rect);
    rects.push_back(std::move(rect));
  }
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t i = 0; i < rects.size() && !changed; ++i) {
      for (std::size_t j = i + 1; j < rects.size() && !changed; ++j) {
        const Rect& a = rects[i];
        const Rect& b = rects[j];
        const double g = options.merge_gap_m;
        if (a.wall != b.wall || a.u1 + g < b.u0 || b.u1 + g < a.u0 || a.z1 + g < b.z0 ||
            b.z1 + g < a.z0)
          continue;
        Rect merged;
        merged.wall = a.wall;
        merged.points = a.points;
        merged.points.insert(merged.points.end(), b.points.begin(), b.points.end());
        std::sort(merged.points.begin(), merged.points.end());
        RobustExtents(cloud, walls, options.quantile, wall_median_c, options.core_fraction,
                      &merged);
        // The union's rectangle must cover both pieces (quantiles may shrink it).
        merged.u0 = std::min({merged.u0, a.u0, b.u0});
        merged.u1 = std::max({merged.u1, a.u1, b.u1});
        merged.z0 = std::min({merged.z0, a.z0, b.z0});
        merged.z1 = std::max({merged.z1, a.z1, b.z1});
        rects[i] = std::move(merged);
        rects.erase(rects.begin() + static_cast<long>(j));
        ++result->merged;
        changed = true;
      }
    }
  }
  for (Rect& rect : rects) {
    rect.pu0 = rect.u0;
    rect.pu1 = rect.u1;
    rect.pz0 = rect.z0;
    rect.pz1 = rect.z1;
  }
  return rects;
}

// An opening no cold cluster claimed (a closed window with little contrast)
// as a window rectangle, or nothing when orphan_min_contrast_k > 0 and its
// wall points differ from the wall's temperature by less.
std::optional<Rect> OrphanWindow(const ThermalCloud& cloud, const WallResult& walls,
                                 const WallFilterResult& wall_points, const Opening& o,
                                 double wall_median_c, const WindowRectOptions& options) {
  const WallLine& wall = walls.walls[o.wall];
  Rect orphan;
  std::vector<double> temps;
  for (std::size_t k = 0; k < wall_points.indices.size(); ++k) {
    if (wall_points.wall[k] != o.wall) continue;
    const std::uint32_t i = wall_points.indices[k];
    const Eigen::Vector3f& p = cloud.points_data[i];
    const double u = WallU(wall, p);
    if (u < o.u0 || u > o.u1 || p.z() < o.z0 || p.z() > o.z1) continue;
    orphan.points.push_back(i);
    if (std::isfinite(cloud.temperature_c[i])) temps.push_back(cloud.temperature_c[i]);
  }
  // Without a contrast test the hole alone decides: a window within the
  // scanner's minimum range leaves no point on its glass, only the rays
  // through it (it is then labelled from whatever wall points it holds).
  if (options.orphan_min_contrast_k > 0.0 &&
      (temps.size() < 20 ||
       std::abs(internal::Quantile(&temps, 0.5) - wall_median_c) < options.orphan_min_contrast_k))
    return std::nullopt;
  orphan.wall = o.wall;
  orphan.u0 = orphan.pu0 = o.u0;
  orphan.u1 = orphan.pu1 = o.u1;
  orphan.z0 = orphan.pz0 = o.z0;
  orphan.z1 = orphan.pz1 = o.z1;
  orphan.snapped = true;
  orphan.orphan = true;
  return orphan;
}

// Snaps the rectangles to the walls' openings and adds the orphan openings.
void UseOpenings(const ThermalCloud& cloud, const WallResult& walls,
                 const WallFilterResult& wall_points, const WindowRectOptions& options,
                 const std::array<double, 4>& wall_median_c,
                 const std::vector<WallCrossing>* given_crossings, std::vector<Rect>* rects,
                 WindowRectResult* result) {
  const OpeningOptions opening = CrossingOptions(options, wall_points);
  std::vector<WallCrossing> computed;
  if (given_crossings == nullptr) computed = ComputeWallCrossings(cloud, walls, opening);
  const std::vector<WallCrossing>& crossings =
      given_crossings != nullptr ? *given_crossings : computed;
  const std::vector<Opening> openings = FillShadowedOpenings(
      cloud, walls, wall_points.indices, wall_points.wall, crossings,
      BridgeOccludedGaps(cloud, walls, FindOpenings(crossings, opening), opening), opening);
  result->openings = openings.size();
  std::vector<char> owned;
  *rects = SnapToOpenings(std::move(*rects), openings, options, result, &owned);
  const double min_size = MinWindowSize(options.opening);
  for (std::size_t j = 0; j < openings.size(); ++j) {
    const Opening& o = openings[j];
    if (owned[j] || o.u1 - o.u0 < min_size || o.z1 - o.z0 < min_size ||
        !std::isfinite(wall_median_c[o.wall]))
      continue;
    std::optional<Rect> orphan =
        OrphanWindow(cloud, walls, wall_points, o, wall_median_c[o.wall], options);
    if (!orphan) continue;
    rects->push_back(std::move(*orphan));
    ++result->snapped;
  }
}

// The smallest width and height of a rectangle with one kind of evidence
// only (temperature extents without an opening, or an opening no cold cluster
// claimed): half those of the room's smallest window with both, min_size
// without one. A closed pane that returns the laser has no opening, yet
// resembles the room's other windows; a cold strip much narrower than every
// window with an opening is a thermal bridge at a corner, a heater's shadow or
// a sash gap, a small lone hole a fragment of a partly seen opening. Half, not
// the full size: rooms mix small and large windows (a 1.2 m pane beside a
// 2.2 m see-through one).
std::array<double, 2> TemperatureOnlyMinimum(const std::vector<Rect>& rects, double min_size) {
  double width = std::numeric_limits<double>::infinity(), height = width;
  for (const Rect& rect : rects) {
    if (!rect.snapped || rect.orphan || rect.u1 - rect.u0 < min_size ||
        rect.z1 - rect.z0 < min_size)
      continue;
    width = std::min(width, rect.u1 - rect.u0);
    height = std::min(height, rect.z1 - rect.z0);
  }
  if (!std::isfinite(width)) return {min_size, min_size};
  return {std::max(0.5 * width, min_size), std::max(0.5 * height, min_size)};
}

// given_crossings: the walls' ray crossings when the caller has them
// (CrossingOptions); nullptr computes them here.
WindowRectResult RobustRectangles(const ThermalCloud& cloud, const ClusteringResult& clusters,
                                  const WallResult& walls, const WallFilterResult& wall_points,
                                  const WindowRectOptions& options,
                                  const std::vector<WallCrossing>* given_crossings) {
  WindowRectResult result;
  const double min_size = MinWindowSize(options.opening);
  const std::array<double, 4> wall_median_c =
      WallTemperatures(cloud, clusters, wall_points, options);
  std::vector<Rect> rects =
      ClusterRectangles(cloud, clusters, walls, options, wall_median_c, &result);
  if (options.use_openings)
    UseOpenings(cloud, walls, wall_points, options, wall_median_c, given_crossings, &rects,
                &result);
  std::sort(rects.begin(), rects.end(), [](const Rect& a, const Rect& b) {
    return a.wall != b.wall ? a.wall < b.wall : a.u0 < b.u0;
  });
  const std::array<double, 2> plain_min = TemperatureOnlyMinimum(rects, min_size);
  std::uint64_t counter = 0;
  for (const Rect& rect : rects) {
    const WallLine& wall = walls.walls[rect.wall];
    double distance = 0.0;
    for (const std::uint32_t i : rect.points) {
      const Eigen::Vector2d p(cloud.points_data[i].x(), cloud.points_data[i].y());
      distance += wall.normal.dot(p) - wall.offset;
    }
    if (!rect.points.empty())
      distance = std::abs(distance / static_cast<double>(rect.points.size()));
    if (rect.u1 - rect.u0 < min_size || rect.z1 - rect.z0 < min_size ||
        ((!rect.snapped || rect.orphan) &&
         (rect.u1 - rect.u0 < plain_min[0] || rect.z1 - rect.z0 < plain_min[1])) ||
        (!rect.snapped && distance > options.max_wall_distance_m)) {
      ++result.dropped;
      continue;
    }
    DetectedWindow window;
    window.wall = rect.wall;
    window.corners_data = {WallPoint(wall, rect.u0, rect.z0), WallPoint(wall, rect.u1, rect.z0),
                           WallPoint(wall, rect.u1, rect.z1), WallPoint(wall, rect.u0, rect.z1)};
    window.cluster_points = rect.points.size();
    // Every wall point inside the pool rectangle, so the whole window is labeled.
    std::vector<std::uint32_t> pool;
    for (std::size_t j = 0; j < wall_points.indices.size(); ++j) {
      if (wall_points.wall[j] != rect.wall) continue;
      const Eigen::Vector3f& p = cloud.points_data[wall_points.indices[j]];
      const double u = WallU(wall, p);
      if (u >= rect.pu0 && u <= rect.pu1 && p.z() >= rect.pz0 && p.z() <= rect.pz1)
        pool.push_back(wall_points.indices[j]);
    }
    FillSamples(cloud, pool, options, options.seed + counter++, &window);
    result.windows.push_back(std::move(window));
  }
  return result;
}

}  // namespace

OpeningOptions CrossingOptions(const WindowRectOptions& options,
                               const WallFilterResult& wall_points) {
  OpeningOptions opening = options.opening;
  opening.beyond_m = std::max(opening.beyond_m, wall_points.inside_distance_m);
  return opening;
}

WindowRectResult FitWindowRectangles(const ThermalCloud& cloud, const ClusteringResult& clusters,
                                     const WallResult& walls, const WallFilterResult& wall_points,
                                     const WindowRectOptions& options) {
  return options.variant == Variant::kPaper
             ? PaperRectangles(cloud, clusters, walls, options)
             : RobustRectangles(cloud, clusters, walls, wall_points, options, nullptr);
}

WindowRectResult FitWindowRectangles(const ThermalCloud& cloud, const ClusteringResult& clusters,
                                     const WallResult& walls, const WallFilterResult& wall_points,
                                     const WindowRectOptions& options,
                                     const std::vector<WallCrossing>& crossings) {
  return options.variant == Variant::kPaper
             ? PaperRectangles(cloud, clusters, walls, options)
             : RobustRectangles(cloud, clusters, walls, wall_points, options, &crossings);
}

}  // namespace thermo::core
