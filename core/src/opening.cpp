// Window openings from ray crossings of the wall planes (see opening.h).
#include "thermo/core/opening.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>

#include "geometry_util.h"
#include "thermo/core/window_rect.h"

namespace thermo::core {

bool OpeningOptions::IsValid(std::string* error) const {
  if (!(beyond_m >= 0.0) || !(lateral_margin_m >= 0.0) || !(cell_m > 0.0) || link_cells < 1 ||
      link_cells > 8 || !(trim_quantile >= 0.0 && trim_quantile < 0.25) ||
      !(bridge_min_z_overlap > 0.0 && bridge_min_z_overlap <= 1.0) ||
      bridge_z_tolerance_cells < 0 ||
      !(bridge_max_wall_fraction >= 0.0 && bridge_max_wall_fraction <= 1.0) ||
      !(bridge_wall_band_m > 0.0) || !(shadow_min_extent_m >= 0.0) ||
      !(shadow_void_fraction > 0.0 && shadow_void_fraction <= 1.0) ||
      !(shadow_min_range_margin_m >= 0.0)) {
    if (error)
      *error =
          "opening: beyond_m and lateral_margin_m must be >= 0, cell_m > 0, link_cells in "
          "[1, 8], trim_quantile in [0, 0.25), bridge_min_z_overlap in (0, 1], "
          "bridge_z_tolerance_cells >= 0, "
          "bridge_max_wall_fraction in [0, 1], bridge_wall_band_m > 0, shadow_min_extent_m "
          ">= 0, shadow_void_fraction in (0, 1], shadow_min_range_margin_m >= 0";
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

namespace {

// The gap between openings[left] and openings[left + 1] of one wall and the
// rays aimed at it (their extended ray meets the wall plane inside it).
struct Gap {
  std::size_t left;
  double u0, u1, z0, z1;
  std::size_t wall_rays = 0, other_rays = 0;  // ending within ± band of the plane / elsewhere
};

void CountGapRays(const ThermalCloud& cloud, const WallResult& walls,
                  const std::vector<Opening>& openings, double band_m, std::vector<Gap>* gaps) {
  const bool has_stations = !cloud.station.empty() && cloud.station.size() == cloud.size();
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3d p = cloud.points_data[i].cast<double>();
    Eigen::Vector3d o = Eigen::Vector3d::Zero();
    if (has_stations && cloud.station[i] < cloud.station_origins_data.size())
      o = cloud.station_origins_data[cloud.station[i]].cast<double>();
    for (Gap& gap : *gaps) {
      const WallLine& wall = walls.walls[openings[gap.left].wall];
      const double so = wall.normal.dot(o.head<2>()) - wall.offset;
      const double sp = wall.normal.dot(p.head<2>()) - wall.offset;
      // The ray (extended) meets the plane ahead of the origin.
      if (!(so > 0.0) || !(so - sp > 1e-9)) continue;
      const Eigen::Vector3d c = o + (so / (so - sp)) * (p - o);
      const double u = WallU(wall, c.cast<float>());
      if (u < gap.u0 || u > gap.u1 || c.z() < gap.z0 || c.z() > gap.z1) continue;
      if (std::abs(sp) <= band_m)
        ++gap.wall_rays;
      else
        ++gap.other_rays;
    }
  }
}

}  // namespace

std::vector<Opening> BridgeOccludedGaps(const ThermalCloud& cloud, const WallResult& walls,
                                        std::vector<Opening> openings,
                                        const OpeningOptions& options) {
  if (!options.bridge_gaps || openings.size() < 2) return openings;
  // Candidate gaps: consecutive openings of one wall (ordered by u0).
  std::sort(openings.begin(), openings.end(), [](const Opening& a, const Opening& b) {
    return a.wall != b.wall ? a.wall < b.wall : a.u0 < b.u0;
  });
  std::vector<Gap> gaps;
  for (std::size_t j = 0; j + 1 < openings.size(); ++j) {
    const Opening& a = openings[j];
    const Opening& b = openings[j + 1];
    // The gap no wider than the wider part, the parts overlapping in z and
    // sharing the sill and the head (an occluder hides a vertical strip of one
    // window; two windows side by side differ in sill or head).
    const double z_tolerance = options.bridge_z_tolerance_cells * options.cell_m;
    const double z_overlap = std::min(a.z1, b.z1) - std::max(a.z0, b.z0);
    if (a.wall != b.wall || b.u0 <= a.u1 || b.u0 - a.u1 > std::max(a.u1 - a.u0, b.u1 - b.u0) ||
        z_overlap < options.bridge_min_z_overlap * std::min(a.z1 - a.z0, b.z1 - b.z0) ||
        std::abs(a.z0 - b.z0) > z_tolerance || std::abs(a.z1 - b.z1) > z_tolerance)
      continue;
    gaps.push_back({j, a.u1, b.u0, std::max(a.z0, b.z0), std::min(a.z1, b.z1)});
  }
  if (gaps.empty()) return openings;
  CountGapRays(cloud, walls, openings, options.bridge_wall_band_m, &gaps);
  // Merge from the right so that the indices of earlier gaps stay valid.
  for (auto it = gaps.rbegin(); it != gaps.rend(); ++it) {
    const std::size_t rays = it->wall_rays + it->other_rays;
    // A gap nothing returned from, not even the wall, carries no evidence of a
    // wall strip between the openings (the beam went on through glass to the
    // sky or beyond its range, or an object shadows the strip).
    const bool void_gap =
        options.bridge_void_gaps && rays < options.bridge_min_rays && it->wall_rays == 0;
    if (!void_gap && (rays < options.bridge_min_rays ||
                      static_cast<double>(it->wall_rays) >=
                          options.bridge_max_wall_fraction * static_cast<double>(rays)))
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

namespace {

// Which cells of one wall's (u, z) grid some ray reached (a wall point or a
// crossing).
class SeenGrid {
 public:
  SeenGrid(double u_lo, double u_hi, double z_lo, double z_hi, double cell)
      : u_lo_(u_lo), z_lo_(z_lo), cell_(cell) {
    constexpr double kMaxCells = 4.0e6;
    while (((u_hi - u_lo) / cell_ + 1.0) * ((z_hi - z_lo) / cell_ + 1.0) > kMaxCells) cell_ *= 2.0;
    nu_ = static_cast<long>((u_hi - u_lo) / cell_) + 1;
    nz_ = static_cast<long>((z_hi - z_lo) / cell_) + 1;
    seen_.assign(static_cast<std::size_t>(nu_ * nz_), 0);
  }
  double cell() const { return cell_; }
  long nu() const { return nu_; }
  long nz() const { return nz_; }
  long U(double u) const { return static_cast<long>(std::floor((u - u_lo_) / cell_)); }
  long Z(double z) const { return static_cast<long>(std::floor((z - z_lo_) / cell_)); }
  double UEdge(long a) const { return u_lo_ + static_cast<double>(a) * cell_; }
  double ZEdge(long b) const { return z_lo_ + static_cast<double>(b) * cell_; }
  void Mark(double u, double z) {
    const long a = U(u), b = Z(z);
    if (a >= 0 && b >= 0 && a < nu_ && b < nz_) seen_[static_cast<std::size_t>(b * nu_ + a)] = 1;
  }
  // Fraction of the cells of column `fixed` over rows from..to (row `fixed`
  // over columns from..to when column is false) that are unseen and for which
  // far(u, z) holds (at the cell centre); -1 when the strip leaves the grid.
  template <typename Far>
  double VoidFraction(bool column, long fixed, long from, long to, const Far& far) const {
    const long n_fixed = column ? nu_ : nz_, n_run = column ? nz_ : nu_;
    if (fixed < 0 || fixed >= n_fixed) return -1.0;
    long cells = 0, empty = 0;
    for (long r = std::max(0L, from); r <= std::min(n_run - 1, to); ++r) {
      ++cells;
      const long a = column ? fixed : r, b = column ? r : fixed;
      if (!seen_[static_cast<std::size_t>(b * nu_ + a)] &&
          far(UEdge(a) + 0.5 * cell_, ZEdge(b) + 0.5 * cell_))
        ++empty;
    }
    return cells > 0 ? static_cast<double>(empty) / static_cast<double>(cells) : -1.0;
  }

 private:
  double u_lo_, z_lo_, cell_;
  long nu_ = 0, nz_ = 0;
  std::vector<char> seen_;
};

// Where the stations could have seen a wall: a point of the wall counts as
// reachable when some station is farther from it than the scanner's minimum
// range (a low quantile of the point ranges) plus a margin. Wall nearer than
// that to every station returns nothing without any occluder.
class StationReach {
 public:
  StationReach(const ThermalCloud& cloud, double margin_m) {
    for (const Eigen::Vector3f& o : cloud.station_origins_data)
      origins_.push_back(o.cast<double>());
    if (origins_.empty()) origins_.push_back(Eigen::Vector3d::Zero());
    const bool has_stations = !cloud.station.empty() && cloud.station.size() == cloud.size();
    std::vector<double> ranges;
    const std::size_t stride = std::max<std::size_t>(1, cloud.size() / 1000000);
    for (std::size_t i = 0; i < cloud.size(); i += stride) {
      const std::size_t s =
          has_stations && cloud.station[i] < origins_.size() ? cloud.station[i] : 0;
      ranges.push_back((cloud.points_data[i].cast<double>() - origins_[s]).norm());
    }
    far_range_ = (ranges.empty() ? 0.0 : internal::Quantile(&ranges, 0.001)) + margin_m;
  }
  bool Far(const Eigen::Vector3d& p) const {
    for (const Eigen::Vector3d& o : origins_)
      if ((p - o).norm() > far_range_) return true;
    return false;
  }

 private:
  std::vector<Eigen::Vector3d> origins_;
  double far_range_ = 0.0;
};

// The seen grid of each wall that holds an opening (its wall points and
// crossings marked; empty when the wall has no seen extent).
std::array<std::optional<SeenGrid>, 4> SeenGrids(const ThermalCloud& cloud, const WallResult& walls,
                                                 const std::vector<std::uint32_t>& wall_indices,
                                                 const std::vector<int>& wall_of,
                                                 const std::vector<WallCrossing>& crossings,
                                                 const std::vector<Opening>& openings,
                                                 double cell_m) {
  std::array<bool, 4> has_opening{};
  for (const Opening& o : openings)
    if (o.wall >= 0 && o.wall < 4) has_opening[static_cast<std::size_t>(o.wall)] = true;
  std::array<std::vector<Eigen::Vector2d>, 4> wall_uz;
  for (std::size_t j = 0; j < wall_indices.size(); ++j) {
    const int k = wall_of[j];
    if (k < 0 || k > 3 || !has_opening[static_cast<std::size_t>(k)] ||
        wall_indices[j] >= cloud.size())
      continue;
    const Eigen::Vector3f& p = cloud.points_data[wall_indices[j]];
    wall_uz[static_cast<std::size_t>(k)].emplace_back(WallU(walls.walls[k], p),
                                                      static_cast<double>(p.z()));
  }
  std::array<std::optional<SeenGrid>, 4> grids;
  for (std::size_t k = 0; k < 4; ++k) {
    double u_lo = std::numeric_limits<double>::infinity(), u_hi = -u_lo, z_lo = u_lo, z_hi = -u_lo;
    for (const Eigen::Vector2d& q : wall_uz[k]) {
      u_lo = std::min(u_lo, q.x());
      u_hi = std::max(u_hi, q.x());
      z_lo = std::min(z_lo, q.y());
      z_hi = std::max(z_hi, q.y());
    }
    if (!(u_hi > u_lo) || !(z_hi > z_lo)) continue;
    grids[k].emplace(u_lo, u_hi, z_lo, z_hi, cell_m);
    for (const Eigen::Vector2d& q : wall_uz[k]) grids[k]->Mark(q.x(), q.y());
    for (const WallCrossing& c : crossings)
      if (c.wall == static_cast<int>(k)) grids[k]->Mark(c.u, c.z);
  }
  return grids;
}

// Grows one opening of a wall into the shadow beyond its sides (see
// FillShadowedOpenings): along u while narrower than cap_u, then along z over
// the grown columns while lower than cap_z. cap = infinity: the shadow's end
// bounds it. others: the wall's other openings, which the result must not
// reach.
template <typename Far>
Opening GrowIntoShadow(const SeenGrid& grid, Opening o, const std::vector<Opening>& others,
                       double cap_u, double cap_z, double min_void, const Far& far) {
  long a0 = grid.U(o.u0), a1 = grid.U(o.u1), b0 = grid.Z(o.z0), b1 = grid.Z(o.z1);
  const auto clear = [&](long na0, long na1, long nb0, long nb1) {
    const double u0 = grid.UEdge(na0), u1 = grid.UEdge(na1 + 1);
    const double z0 = grid.ZEdge(nb0), z1 = grid.ZEdge(nb1 + 1);
    for (const Opening& q : others)
      if (q.u0 < u1 && q.u1 > u0 && q.z0 < z1 && q.z1 > z0) return false;
    return true;
  };
  // Two void strips ahead of side `sign` along u (column) or z (row).
  const auto can_grow = [&](bool column, long edge, long sign, long from, long to) {
    return grid.VoidFraction(column, edge + sign, from, to, far) >= min_void &&
           grid.VoidFraction(column, edge + 2 * sign, from, to, far) >= min_void;
  };
  // Grows [lo, hi] one cell per side and round while both strips ahead are
  // void, the result stays clear of the other openings and below the cap.
  const auto grow = [&](bool column, double cap, long* lo, long* hi, bool* grew_lo, bool* grew_hi) {
    const long other_lo = column ? b0 : a0, other_hi = column ? b1 : a1;
    const auto clear_with = [&](long l, long h) {
      return column ? clear(l, h, b0, b1) : clear(a0, a1, l, h);
    };
    const auto below_cap = [&] { return static_cast<double>(*hi - *lo + 1) * grid.cell() < cap; };
    while (below_cap()) {
      bool grew = false;
      if (can_grow(column, *lo, -1, other_lo, other_hi) && clear_with(*lo - 1, *hi)) {
        --*lo;
        grew = *grew_lo = true;
      }
      if (below_cap() && can_grow(column, *hi, 1, other_lo, other_hi) && clear_with(*lo, *hi + 1)) {
        ++*hi;
        grew = *grew_hi = true;
      }
      if (!grew) break;
    }
  };
  bool grew_u0 = false, grew_u1 = false, grew_z0 = false, grew_z1 = false;
  grow(true, cap_u, &a0, &a1, &grew_u0, &grew_u1);   // along u first …
  grow(false, cap_z, &b0, &b1, &grew_z0, &grew_z1);  // … then along z over the grown columns
  if (grew_u0) o.u0 = std::min(o.u0, grid.UEdge(a0));
  if (grew_u1) o.u1 = std::max(o.u1, grid.UEdge(a1 + 1));
  if (grew_z0) o.z0 = std::min(o.z0, grid.ZEdge(b0));
  if (grew_z1) o.z1 = std::max(o.z1, grid.ZEdge(b1 + 1));
  return o;
}

}  // namespace

std::vector<Opening> FillShadowedOpenings(const ThermalCloud& cloud, const WallResult& walls,
                                          const std::vector<std::uint32_t>& wall_indices,
                                          const std::vector<int>& wall_of,
                                          const std::vector<WallCrossing>& crossings,
                                          std::vector<Opening> openings,
                                          const OpeningOptions& options) {
  if (!options.fill_shadows || openings.empty() || wall_indices.size() != wall_of.size())
    return openings;
  const StationReach reach(cloud, options.shadow_min_range_margin_m);
  const std::array<std::optional<SeenGrid>, 4> grids =
      SeenGrids(cloud, walls, wall_indices, wall_of, crossings, openings, options.cell_m);
  const auto grid_of = [&](const Opening& o) -> const SeenGrid* {
    return o.wall >= 0 && o.wall < 4 && grids[static_cast<std::size_t>(o.wall)]
               ? &*grids[static_cast<std::size_t>(o.wall)]
               : nullptr;
  };
  const auto others_of = [&](std::size_t j) {
    std::vector<Opening> others;
    for (std::size_t i = 0; i < openings.size(); ++i)
      if (i != j && openings[i].wall == openings[j].wall) others.push_back(openings[i]);
    return others;
  };
  const auto far_of = [&](const Opening& o) {
    return [&reach, &wall = walls.walls[o.wall]](double u, double z) {
      return reach.Far(WallPoint(wall, u, z));
    };
  };
  // Grown one after the other: a grown opening bounds the later ones. The cap
  // along each axis is the opening's own seen extent along the other one.
  for (std::size_t j = 0; j < openings.size(); ++j) {
    const Opening& o = openings[j];
    const SeenGrid* grid = grid_of(o);
    if (grid == nullptr || o.u1 - o.u0 < options.shadow_min_extent_m ||
        o.z1 - o.z0 < options.shadow_min_extent_m)
      continue;
    openings[j] = GrowIntoShadow(*grid, o, others_of(j), o.z1 - o.z0, o.u1 - o.u0,
                                 options.shadow_void_fraction, far_of(o));
  }
  return openings;
}

SeasonVote SeasonFromOpenings(const ThermalCloud& cloud, const WallResult& walls,
                              const std::vector<std::uint32_t>& wall_indices,
                              const std::vector<int>& wall_of, const std::vector<Opening>& openings,
                              double min_contrast_k, std::size_t min_points) {
  SeasonVote vote;
  if (openings.empty() || wall_indices.size() != wall_of.size()) return vote;
  std::vector<std::vector<double>> inside(openings.size());
  std::array<std::vector<double>, 4> outside;
  std::array<std::vector<std::size_t>, 4> of_wall;  // each wall's openings
  for (std::size_t o = 0; o < openings.size(); ++o)
    if (openings[o].wall >= 0 && openings[o].wall < 4)
      of_wall[static_cast<std::size_t>(openings[o].wall)].push_back(o);
  for (std::size_t j = 0; j < wall_indices.size(); ++j) {
    const int k = wall_of[j];
    const std::uint32_t i = wall_indices[j];
    if (k < 0 || k > 3 || i >= cloud.size() || !std::isfinite(cloud.temperature_c[i])) continue;
    const Eigen::Vector3f& p = cloud.points_data[i];
    const double u = WallU(walls.walls[k], p);
    bool in_opening = false;
    for (const std::size_t o : of_wall[static_cast<std::size_t>(k)]) {
      const Opening& opening = openings[o];
      if (u < opening.u0 || u > opening.u1 || p.z() < opening.z0 || p.z() > opening.z1) continue;
      inside[o].push_back(cloud.temperature_c[i]);
      in_opening = true;
    }
    if (!in_opening) outside[static_cast<std::size_t>(k)].push_back(cloud.temperature_c[i]);
  }
  std::array<double, 4> wall_median;
  for (std::size_t k = 0; k < 4; ++k)
    wall_median[k] = outside[k].size() >= min_points ? internal::Quantile(&outside[k], 0.5)
                                                     : std::numeric_limits<double>::quiet_NaN();
  for (std::size_t o = 0; o < openings.size(); ++o) {
    const int k = openings[o].wall;
    if (k < 0 || k > 3 || inside[o].size() < min_points ||
        !std::isfinite(wall_median[static_cast<std::size_t>(k)]))
      continue;
    const double contrast =
        internal::Quantile(&inside[o], 0.5) - wall_median[static_cast<std::size_t>(k)];
    if (contrast <= -min_contrast_k) ++vote.heating;
    if (contrast >= min_contrast_k) ++vote.cooling;
  }
  if (vote.heating > vote.cooling) vote.season = Season::kHeating;
  if (vote.cooling > vote.heating) vote.season = Season::kCooling;
  return vote;
}

}  // namespace thermo::core
