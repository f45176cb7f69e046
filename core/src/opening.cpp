// Window openings from ray crossings of the wall planes (see opening.h).
#include "thermo/core/opening.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "geometry_util.h"
#include "thermo/core/window_rect.h"

namespace thermo::core {

bool OpeningOptions::IsValid(std::string* error) const {
  if (!(beyond_m >= 0.0) || !(lateral_margin_m >= 0.0) || !(cell_m > 0.0) || link_cells < 1 ||
      link_cells > 8 || !(trim_quantile >= 0.0 && trim_quantile < 0.25) ||
      !(bridge_max_gap_m >= 0.0) || !(bridge_min_z_overlap > 0.0 && bridge_min_z_overlap <= 1.0) ||
      !(bridge_max_wall_fraction >= 0.0 && bridge_max_wall_fraction <= 1.0) ||
      !(bridge_wall_band_m > 0.0) || !(bridge_max_width_m > 0.0)) {
    if (error)
      *error =
          "opening: beyond_m and lateral_margin_m must be >= 0, cell_m > 0, link_cells in "
          "[1, 8], trim_quantile in [0, 0.25), bridge_max_gap_m >= 0, bridge_min_z_overlap "
          "in (0, 1], bridge_max_wall_fraction in [0, 1], bridge_wall_band_m and "
          "bridge_max_width_m > 0";
    return false;
  }
  return true;
}

std::vector<WallCrossing> ComputeWallCrossings(const ThermalCloud& cloud, const WallResult& walls,
                                               const OpeningOptions& options) {
  std::vector<WallCrossing> crossings;
  const bool has_stations = !cloud.station.empty() && cloud.station.size() == cloud.size();
  const auto signed_distance = [&walls](int k, const Eigen::Vector3d& p) {
    return walls.walls[k].normal.dot(p.head<2>()) - walls.walls[k].offset;
  };
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3d p = cloud.points_data[i].cast<double>();
    Eigen::Vector3d o = Eigen::Vector3d::Zero();
    if (has_stations && cloud.station[i] < cloud.station_origins_data.size())
      o = cloud.station_origins_data[cloud.station[i]].cast<double>();
    // The first wall plane the ray o → p crosses towards the outside.
    int best = -1;
    double best_t = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 4; ++k) {
      const double so = signed_distance(k, o), sp = signed_distance(k, p);
      if (!(so > 0.0) || !(sp < -options.beyond_m)) continue;
      const double t = so / (so - sp);
      if (t < best_t) {
        best_t = t;
        best = k;
      }
    }
    if (best < 0) continue;
    const Eigen::Vector3d c = o + best_t * (p - o);
    bool inside = true;
    for (int k = 0; k < 4 && inside; ++k)
      if (k != best && signed_distance(k, c) < -options.lateral_margin_m) inside = false;
    if (!inside) continue;
    WallCrossing crossing;
    crossing.wall = best;
    crossing.u = WallU(walls.walls[best], c.cast<float>());
    crossing.z = c.z();
    crossing.point = static_cast<std::uint32_t>(i);
    crossings.push_back(crossing);
  }
  return crossings;
}

namespace {

// Components of one wall's crossings (indices into crossings).
void WallOpenings(const std::vector<WallCrossing>& crossings, const std::vector<std::size_t>& mine,
                  int wall, const OpeningOptions& options, std::vector<Opening>* openings) {
  if (mine.size() < options.min_crossings || mine.empty()) return;
  double u_lo = std::numeric_limits<double>::infinity(), u_hi = -u_lo, z_lo = u_lo, z_hi = -u_lo;
  for (const std::size_t j : mine) {
    u_lo = std::min(u_lo, crossings[j].u);
    u_hi = std::max(u_hi, crossings[j].u);
    z_lo = std::min(z_lo, crossings[j].z);
    z_hi = std::max(z_hi, crossings[j].z);
  }
  double cell = options.cell_m;
  constexpr double kMaxCells = 4.0e6;
  while (((u_hi - u_lo) / cell + 1.0) * ((z_hi - z_lo) / cell + 1.0) > kMaxCells) cell *= 2.0;
  const long nu = static_cast<long>((u_hi - u_lo) / cell) + 1;
  const long nz = static_cast<long>((z_hi - z_lo) / cell) + 1;
  const auto cell_of = [&](const WallCrossing& c) {
    const long a = std::min(nu - 1, static_cast<long>((c.u - u_lo) / cell));
    const long b = std::min(nz - 1, static_cast<long>((c.z - z_lo) / cell));
    return b * nu + a;
  };
  std::vector<std::uint32_t> count(static_cast<std::size_t>(nu * nz), 0);
  for (const std::size_t j : mine) ++count[static_cast<std::size_t>(cell_of(crossings[j]))];
  // Label occupied cells by flood fill over the (2·link + 1)² neighbourhood.
  std::vector<int> label(count.size(), -1);
  int labels = 0;
  std::vector<long> stack;
  const long link = options.link_cells;
  for (long start = 0; start < nu * nz; ++start) {
    if (count[static_cast<std::size_t>(start)] == 0 || label[static_cast<std::size_t>(start)] >= 0)
      continue;
    label[static_cast<std::size_t>(start)] = labels;
    stack.assign(1, start);
    while (!stack.empty()) {
      const long c = stack.back();
      stack.pop_back();
      const long a = c % nu, b = c / nu;
      for (long db = -link; db <= link; ++db) {
        for (long da = -link; da <= link; ++da) {
          const long aa = a + da, bb = b + db;
          if (aa < 0 || bb < 0 || aa >= nu || bb >= nz) continue;
          const std::size_t n = static_cast<std::size_t>(bb * nu + aa);
          if (count[n] == 0 || label[n] >= 0) continue;
          label[n] = labels;
          stack.push_back(bb * nu + aa);
        }
      }
    }
    ++labels;
  }
  std::vector<std::vector<double>> us(static_cast<std::size_t>(labels)),
      zs(static_cast<std::size_t>(labels));
  for (const std::size_t j : mine) {
    const int l = label[static_cast<std::size_t>(cell_of(crossings[j]))];
    us[static_cast<std::size_t>(l)].push_back(crossings[j].u);
    zs[static_cast<std::size_t>(l)].push_back(crossings[j].z);
  }
  const double q = options.trim_quantile;
  for (int l = 0; l < labels; ++l) {
    auto& u = us[static_cast<std::size_t>(l)];
    auto& z = zs[static_cast<std::size_t>(l)];
    if (u.size() < options.min_crossings) continue;
    Opening opening;
    opening.wall = wall;
    opening.crossings = u.size();
    opening.u0 = internal::Quantile(&u, q);
    opening.u1 = internal::Quantile(&u, 1.0 - q);
    opening.z0 = internal::Quantile(&z, q);
    opening.z1 = internal::Quantile(&z, 1.0 - q);
    openings->push_back(opening);
  }
}

}  // namespace

std::vector<Opening> FindOpenings(const std::vector<WallCrossing>& crossings,
                                  const OpeningOptions& options) {
  std::array<std::vector<std::size_t>, 4> per_wall;
  for (std::size_t j = 0; j < crossings.size(); ++j)
    if (crossings[j].wall >= 0 && crossings[j].wall < 4 && std::isfinite(crossings[j].u) &&
        std::isfinite(crossings[j].z))
      per_wall[static_cast<std::size_t>(crossings[j].wall)].push_back(j);
  std::vector<Opening> openings;
  for (int k = 0; k < 4; ++k)
    WallOpenings(crossings, per_wall[static_cast<std::size_t>(k)], k, options, &openings);
  std::sort(openings.begin(), openings.end(), [](const Opening& a, const Opening& b) {
    return a.wall != b.wall ? a.wall < b.wall : a.u0 < b.u0;
  });
  return openings;
}

std::vector<Opening> BridgeOccludedGaps(const ThermalCloud& cloud, const WallResult& walls,
                                        std::vector<Opening> openings,
                                        const OpeningOptions& options) {
  if (!(options.bridge_max_gap_m > 0.0) || openings.size() < 2) return openings;
  // Candidate gaps: consecutive openings of one wall (ordered by u0).
  std::sort(openings.begin(), openings.end(), [](const Opening& a, const Opening& b) {
    return a.wall != b.wall ? a.wall < b.wall : a.u0 < b.u0;
  });
  struct Gap {
    std::size_t left;  // openings[left] and openings[left + 1]
    double u0, u1, z0, z1;
    std::size_t wall_rays = 0, other_rays = 0;
  };
  std::vector<Gap> gaps;
  for (std::size_t j = 0; j + 1 < openings.size(); ++j) {
    const Opening& a = openings[j];
    const Opening& b = openings[j + 1];
    if (a.wall != b.wall || b.u0 <= a.u1 || b.u0 - a.u1 > options.bridge_max_gap_m ||
        b.u1 - a.u0 > options.bridge_max_width_m)
      continue;
    const double z0 = std::max(a.z0, b.z0), z1 = std::min(a.z1, b.z1);
    if (z1 - z0 < options.bridge_min_z_overlap * std::min(a.z1 - a.z0, b.z1 - b.z0)) continue;
    gaps.push_back({j, a.u1, b.u0, z0, z1});
  }
  if (gaps.empty()) return openings;
  const bool has_stations = !cloud.station.empty() && cloud.station.size() == cloud.size();
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3d p = cloud.points_data[i].cast<double>();
    Eigen::Vector3d o = Eigen::Vector3d::Zero();
    if (has_stations && cloud.station[i] < cloud.station_origins_data.size())
      o = cloud.station_origins_data[cloud.station[i]].cast<double>();
    for (Gap& gap : gaps) {
      const WallLine& wall = walls.walls[openings[gap.left].wall];
      const double so = wall.normal.dot(o.head<2>()) - wall.offset;
      const double sp = wall.normal.dot(p.head<2>()) - wall.offset;
      // The ray (extended) meets the plane ahead of the origin.
      if (!(so > 0.0) || !(so - sp > 1e-9)) continue;
      const Eigen::Vector3d c = o + (so / (so - sp)) * (p - o);
      const double u = WallU(wall, c.cast<float>());
      if (u < gap.u0 || u > gap.u1 || c.z() < gap.z0 || c.z() > gap.z1) continue;
      if (std::abs(sp) <= options.bridge_wall_band_m)
        ++gap.wall_rays;
      else
        ++gap.other_rays;
    }
  }
  // Merge from the right so that the indices of earlier gaps stay valid.
  for (auto it = gaps.rbegin(); it != gaps.rend(); ++it) {
    const std::size_t rays = it->wall_rays + it->other_rays;
    if (rays < options.bridge_min_rays ||
        static_cast<double>(it->wall_rays) >=
            options.bridge_max_wall_fraction * static_cast<double>(rays))
      continue;
    Opening& a = openings[it->left];
    const Opening& b = openings[it->left + 1];
    a.u0 = std::min(a.u0, b.u0);
    a.u1 = std::max(a.u1, b.u1);
    a.z0 = std::min(a.z0, b.z0);
    a.z1 = std::max(a.z1, b.z1);
    a.crossings += b.crossings;
    openings.erase(openings.begin() + static_cast<long>(it->left + 1));
  }
  return openings;
}

}  // namespace thermo::core
