// Builds the triangle mesh of a room (see mesh_builder.h). Walls are slabs
// whose faces are triangulated as the grid of rectangles left around their
// openings, so neighbouring cells share exact vertices (no T-junctions on a
// face); floor, ceiling and the inner wall faces overlap at the room's seams,
// so even without Embree's robust mode no ray can slip out between them.
#include "mesh_builder.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <sstream>
#include <stdexcept>
#include <string>

#include "splitmix.h"

namespace thermo::sim::internal {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Material constants (near-infrared reflectance of the scanner laser, LWIR
// emissivity; docs/physics-families.md for walls 0.93 and glass 0.84).
constexpr float kWallReflectance = 0.7f, kWallEmissivity = 0.93f;
constexpr float kFloorReflectance = 0.4f, kFloorEmissivity = 0.93f;
constexpr float kCeilingReflectance = 0.8f, kCeilingEmissivity = 0.93f;
constexpr float kGlassReflectance = 0.1f, kGlassEmissivity = 0.84f;
constexpr float kFrameReflectance = 0.6f, kFrameEmissivity = 0.90f;
constexpr float kHeaterReflectance = 0.6f, kHeaterEmissivity = 0.93f;
constexpr float kClutterReflectanceMin = 0.2f, kClutterReflectanceMax = 0.8f;
constexpr float kClutterEmissivity = 0.92f;
constexpr float kOutsideReflectance = 0.3f, kOutsideEmissivity = 0.92f;

struct Rect {
  double u0, u1, v0, v1;
};

// Maps wall-local (u, v, w) of one wall (possibly moved, for sashes) to R.
using LocalMap = std::function<Eigen::Vector3d(double u, double v, double w)>;

class MeshWriter {
 public:
  explicit MeshWriter(Mesh* mesh) : mesh_(mesh) {}

  std::uint32_t AddSurface(const Surface& surface) {
    mesh_->surfaces.push_back(surface);
    return static_cast<std::uint32_t>(mesh_->surfaces.size() - 1);
  }

  // Adds the planar quad a-b-c-d (in order around it) as two triangles.
  void AddQuad(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
               const Eigen::Vector3d& d, std::uint32_t surface) {
    const int base = static_cast<int>(mesh_->vertices.size());
    mesh_->vertices.push_back(a);
    mesh_->vertices.push_back(b);
    mesh_->vertices.push_back(c);
    mesh_->vertices.push_back(d);
    mesh_->triangles.emplace_back(base, base + 1, base + 2);
    mesh_->triangles.emplace_back(base, base + 2, base + 3);
    mesh_->triangle_surfaces.push_back(surface);
    mesh_->triangle_surfaces.push_back(surface);
  }

 private:
  Mesh* mesh_;
};

// Sorted, de-duplicated breakpoints of `outer` along one axis with the hole
// edges that fall inside it.
std::vector<double> Breakpoints(double lo, double hi, const std::vector<double>& cuts) {
  std::vector<double> points = {lo, hi};
  for (double cut : cuts) {
    if (cut > lo && cut < hi) points.push_back(cut);
  }
  std::sort(points.begin(), points.end());
  points.erase(std::unique(points.begin(), points.end(),
                           [](double a, double b) { return std::abs(a - b) < 1e-9; }),
               points.end());
  return points;
}

// The face w = const over `outer` minus `holes`, as a grid of rectangles.
void AddGridFace(MeshWriter* writer, const LocalMap& map, double w, const Rect& outer,
                 const std::vector<Rect>& holes, std::uint32_t surface) {
  std::vector<double> u_cuts, v_cuts;
  for (const Rect& hole : holes) {
    u_cuts.insert(u_cuts.end(), {hole.u0, hole.u1});
    v_cuts.insert(v_cuts.end(), {hole.v0, hole.v1});
  }
  const std::vector<double> us = Breakpoints(outer.u0, outer.u1, u_cuts);
  const std::vector<double> vs = Breakpoints(outer.v0, outer.v1, v_cuts);
  for (std::size_t i = 0; i + 1 < us.size(); ++i) {
    for (std::size_t j = 0; j + 1 < vs.size(); ++j) {
      const double um = 0.5 * (us[i] + us[i + 1]), vm = 0.5 * (vs[j] + vs[j + 1]);
      const bool in_hole = std::any_of(holes.begin(), holes.end(), [&](const Rect& h) {
        return um > h.u0 && um < h.u1 && vm > h.v0 && vm < h.v1;
      });
      if (in_hole) continue;
      writer->AddQuad(map(us[i], vs[j], w), map(us[i + 1], vs[j], w), map(us[i + 1], vs[j + 1], w),
                      map(us[i], vs[j + 1], w), surface);
    }
  }
}

// The four faces lining `rect` through the depth [w0, w1] (reveals, frame
// edges), split at the given breakpoints along u and v so they share the
// vertices of the faces they meet.
void AddLining(MeshWriter* writer, const LocalMap& map, const Rect& rect, double w0, double w1,
               const std::vector<double>& u_cuts, const std::vector<double>& v_cuts,
               std::uint32_t surface) {
  const std::vector<double> us = Breakpoints(rect.u0, rect.u1, u_cuts);
  const std::vector<double> vs = Breakpoints(rect.v0, rect.v1, v_cuts);
  for (std::size_t i = 0; i + 1 < us.size(); ++i) {
    for (double v : {rect.v0, rect.v1}) {
      writer->AddQuad(map(us[i], v, w0), map(us[i + 1], v, w0), map(us[i + 1], v, w1),
                      map(us[i], v, w1), surface);
    }
  }
  for (std::size_t j = 0; j + 1 < vs.size(); ++j) {
    for (double u : {rect.u0, rect.u1}) {
      writer->AddQuad(map(u, vs[j], w0), map(u, vs[j + 1], w0), map(u, vs[j + 1], w1),
                      map(u, vs[j], w1), surface);
    }
  }
}

// The six faces of the axis-aligned box [lo, hi] in R rotated by yaw about
// its centre.
void AddBox(MeshWriter* writer, const Eigen::Vector3d& center, const Eigen::Vector3d& size,
            double yaw_rad, std::uint32_t surface) {
  const Eigen::Matrix3d R_room_box =
      Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  auto corner = [&](int sx, int sy, int sz) {
    const Eigen::Vector3d half(0.5 * sx * size.x(), 0.5 * sy * size.y(), 0.5 * sz * size.z());
    return Eigen::Vector3d(center + R_room_box * half);
  };
  writer->AddQuad(corner(-1, -1, -1), corner(1, -1, -1), corner(1, 1, -1), corner(-1, 1, -1),
                  surface);  // bottom
  writer->AddQuad(corner(-1, -1, 1), corner(1, -1, 1), corner(1, 1, 1), corner(-1, 1, 1),
                  surface);  // top
  writer->AddQuad(corner(-1, -1, -1), corner(1, -1, -1), corner(1, -1, 1), corner(-1, -1, 1),
                  surface);  // -y
  writer->AddQuad(corner(-1, 1, -1), corner(1, 1, -1), corner(1, 1, 1), corner(-1, 1, 1),
                  surface);  // +y
  writer->AddQuad(corner(-1, -1, -1), corner(-1, 1, -1), corner(-1, 1, 1), corner(-1, -1, 1),
                  surface);  // -x
  writer->AddQuad(corner(1, -1, -1), corner(1, 1, -1), corner(1, 1, 1), corner(1, -1, 1),
                  surface);  // +x
}

// A window frame (or sash) with its glass in `opening`, from depth w0 to
// w0 + depth, mapped by `map`: two ring faces, the inner edge faces, the
// outer edge faces when `outer_edges` (visible only on a moved sash) and the
// pane at mid-depth.
void AddWindowAssembly(MeshWriter* writer, const LocalMap& map, const Rect& opening, double w0,
                       double depth, double frame_width, bool outer_edges,
                       std::uint32_t frame_surface, std::uint32_t glass_surface) {
  const Rect inner{opening.u0 + frame_width, opening.u1 - frame_width, opening.v0 + frame_width,
                   opening.v1 - frame_width};
  for (double w : {w0, w0 + depth}) {
    AddGridFace(writer, map, w, opening, {inner}, frame_surface);
  }
  AddLining(writer, map, inner, w0, w0 + depth, {}, {}, frame_surface);
  if (outer_edges) AddLining(writer, map, opening, w0, w0 + depth, {}, {}, frame_surface);
  const double w_glass = w0 + 0.5 * depth;
  writer->AddQuad(map(inner.u0, inner.v0, w_glass), map(inner.u1, inner.v0, w_glass),
                  map(inner.u1, inner.v1, w_glass), map(inner.u0, inner.v1, w_glass),
                  glass_surface);
}

std::string WindowName(const RoomSpec& spec, std::size_t i) {
  std::ostringstream out;
  out << "windows[" << i << "] ('" << spec.windows[i].id << "')";
  return out.str();
}

void Require(bool ok, const std::string& message) {
  if (!ok) throw std::invalid_argument("room geometry: " + message);
}

void ValidateSpec(const RoomSpec& spec) {
  auto str = [](double x) {
    std::ostringstream out;
    out << x;
    return out.str();
  };
  Require(spec.size.allFinite() && spec.size.minCoeff() > 0.0,
          "room.size must be positive in x, y and z, got [" + str(spec.size.x()) + ", " +
              str(spec.size.y()) + ", " + str(spec.size.z()) + "]");
  Require(std::isfinite(spec.wall_thickness) && spec.wall_thickness > 0.0,
          "room.wall_thickness must be > 0, got " + str(spec.wall_thickness));
  Require(std::isfinite(spec.facade_distance) && spec.facade_distance >= 0.0,
          "outside.facade_distance must be >= 0, got " + str(spec.facade_distance));
  for (std::size_t i = 0; i < spec.windows.size(); ++i) {
    const WindowSpec& window = spec.windows[i];
    const std::string name = WindowName(spec, i);
    const double length = WallLength(spec, window.wall);
    Require(window.width > 0.0 && window.height > 0.0, name + ": size must be positive, got [" +
                                                           str(window.width) + ", " +
                                                           str(window.height) + "]");
    Require(window.offset >= 0.0 && window.offset + window.width <= length,
            name + ": offset " + str(window.offset) + " + width " + str(window.width) +
                " must lie within the " + ToString(window.wall) + " wall's length " + str(length));
    Require(window.sill >= 0.0 && window.sill + window.height <= spec.size.z(),
            name + ": sill " + str(window.sill) + " + height " + str(window.height) +
                " must lie within the room height " + str(spec.size.z()));
    Require(window.opening >= 0.0 && window.opening <= 1.0,
            name + ": opening must be in [0, 1], got " + str(window.opening));
    for (std::size_t j = 0; j < i; ++j) {
      const WindowSpec& other = spec.windows[j];
      if (other.wall != window.wall) continue;
      const bool apart = window.offset >= other.offset + other.width ||
                         other.offset >= window.offset + window.width ||
                         window.sill >= other.sill + other.height ||
                         other.sill >= window.sill + window.height;
      Require(apart, name + " and " + WindowName(spec, j) + " overlap on the " +
                         ToString(window.wall) + " wall");
    }
  }
  for (std::size_t i = 0; i < spec.objects.size(); ++i) {
    const ObjectSpec& object = spec.objects[i];
    const std::string name = "objects[" + std::to_string(i) + "]";
    if (object.kind == ObjectKind::kBox) {
      Require(object.size.allFinite() && object.size.minCoeff() > 0.0,
              name + ": box size must be positive");
      Require(object.center.allFinite(), name + ": box center must be finite");
    } else {
      const double length = WallLength(spec, object.wall);
      Require(object.width > 0.0 && object.height > 0.0, name + ": heater size must be positive");
      Require(object.offset >= 0.0 && object.offset + object.width <= length,
              name + ": heater offset + width must lie within the " + ToString(object.wall) +
                  " wall's length " + str(length));
      Require(
          object.sill >= 0.0 && object.sill + object.height <= spec.size.z(),
          name + ": heater sill + height must lie within the room height " + str(spec.size.z()));
    }
  }
}

}  // namespace

double WallLength(const RoomSpec& spec, WallSide side) {
  return (side == WallSide::kSouth || side == WallSide::kNorth) ? spec.size.x() : spec.size.y();
}

Eigen::Vector3d WallToRoom(const RoomSpec& spec, WallSide side, double u, double v, double w) {
  switch (side) {
    case WallSide::kSouth:
      return {u, -w, v};
    case WallSide::kEast:
      return {spec.size.x() + w, u, v};
    case WallSide::kNorth:
      return {u, spec.size.y() + w, v};
    case WallSide::kWest:
      return {-w, u, v};
  }
  return {u, -w, v};
}

namespace {

// A surface of the given label and materials, belonging to no wall, window or object.
Surface MakeSurface(SurfaceLabel label, float reflectance, float emissivity) {
  Surface surface;
  surface.label = label;
  surface.reflectance = reflectance;
  surface.emissivity = emissivity;
  return surface;
}

// Floor, ceiling and roof: quads over the whole footprint, under and over the walls.
void AddFloorAndCeiling(const RoomSpec& spec, MeshWriter* writer) {
  const double t = spec.wall_thickness;
  const double sx = spec.size.x(), sy = spec.size.y(), sz = spec.size.z();
  const std::uint32_t floor_surface =
      writer->AddSurface(MakeSurface(SurfaceLabel::kFloor, kFloorReflectance, kFloorEmissivity));
  const std::uint32_t ceiling_surface = writer->AddSurface(
      MakeSurface(SurfaceLabel::kCeiling, kCeilingReflectance, kCeilingEmissivity));
  const std::uint32_t roof_surface = writer->AddSurface(
      MakeSurface(SurfaceLabel::kOutside, kOutsideReflectance, kOutsideEmissivity));
  auto horizontal = [&](double z, std::uint32_t surface) {
    writer->AddQuad({-t, -t, z}, {sx + t, -t, z}, {sx + t, sy + t, z}, {-t, sy + t, z}, surface);
  };
  horizontal(0.0, floor_surface);
  horizontal(sz, ceiling_surface);
  horizontal(sz + t, roof_surface);
}

// The map of a window's sash: the wall's own when closed, swung inward about
// the vertical hinge (open) or tilted inward about the bottom hinge (tilted),
// both at the frame's interior face w = frame_w0.
LocalMap SashMap(const WindowSpec& window, const MeshParams& params, const LocalMap& wall_map,
                 const Rect& opening, double frame_w0) {
  if (window.state == WindowState::kOpen) {
    // Swung inward (towards −w) about the vertical hinge at the frame's
    // interior face on the opening's u0 side.
    const double angle = window.opening * params.open_swing_deg * kPi / 180.0;
    const double c = std::cos(angle), s = std::sin(angle), u_hinge = opening.u0;
    return [wall_map, c, s, u_hinge, frame_w0](double u, double v, double w) {
      const double du = u - u_hinge, dw = w - frame_w0;
      return wall_map(u_hinge + c * du + s * dw, v, frame_w0 - s * du + c * dw);
    };
  }
  if (window.state == WindowState::kTilted) {
    // Tilted inward about the horizontal hinge along the bottom edge.
    const double angle = window.opening * params.tilt_deg * kPi / 180.0;
    const double c = std::cos(angle), s = std::sin(angle), v_hinge = opening.v0;
    return [wall_map, c, s, v_hinge, frame_w0](double u, double v, double w) {
      const double dv = v - v_hinge, dw = w - frame_w0;
      return wall_map(u, v_hinge + c * dv + s * dw, frame_w0 - s * dv + c * dw);
    };
  }
  return wall_map;
}

// Window window_index in its wall's opening: the reveal lining the opening
// through the wall (cut at u_cuts, v_cuts), then frame (sash when it moves)
// and glass.
void AddWindow(const RoomSpec& spec, const MeshParams& params, std::size_t window_index,
               const LocalMap& wall_map, const Rect& opening, const std::vector<double>& u_cuts,
               const std::vector<double>& v_cuts, MeshWriter* writer) {
  const WindowSpec& window = spec.windows[window_index];
  const int side_index = static_cast<int>(window.wall);
  const double t = spec.wall_thickness;
  const double frame_depth = std::min(params.frame_depth, 0.8 * t);
  const double frame_w0 = 0.5 * (t - frame_depth);  // frame's interior face, wall-local w
  Surface reveal = MakeSurface(SurfaceLabel::kFrame, kWallReflectance, kWallEmissivity);
  reveal.window = static_cast<int>(window_index);
  reveal.wall = side_index;
  reveal.reveal = true;
  AddLining(writer, wall_map, opening, 0.0, t, u_cuts, v_cuts, writer->AddSurface(reveal));

  const bool moving = window.state == WindowState::kOpen || window.state == WindowState::kTilted;
  Surface frame = MakeSurface(moving ? SurfaceLabel::kSash : SurfaceLabel::kFrame,
                              kFrameReflectance, kFrameEmissivity);
  frame.window = static_cast<int>(window_index);
  frame.wall = side_index;
  Surface glass = MakeSurface(SurfaceLabel::kGlass, kGlassReflectance, kGlassEmissivity);
  glass.window = static_cast<int>(window_index);
  glass.wall = side_index;
  glass.glass = true;
  const std::uint32_t frame_surface = writer->AddSurface(frame);
  const std::uint32_t glass_surface = writer->AddSurface(glass);
  const double frame_width = std::max(
      0.0, std::min(params.frame_width, 0.5 * std::min(window.width, window.height) - 0.01));
  AddWindowAssembly(writer, SashMap(window, params, wall_map, opening, frame_w0), opening, frame_w0,
                    frame_depth, frame_width, moving, frame_surface, glass_surface);
}

// One wall slab: inner and outer faces around its window openings, the
// windows, and the facade opposite when the wall has windows and
// facade_distance > 0.
void AddWall(const RoomSpec& spec, const MeshParams& params, int side_index, MeshWriter* writer) {
  const double t = spec.wall_thickness;
  const double sz = spec.size.z();
  const WallSide side = static_cast<WallSide>(side_index);
  const double length = WallLength(spec, side);
  const LocalMap wall_map = [&spec, side](double u, double v, double w) {
    return WallToRoom(spec, side, u, v, w);
  };
  Surface inner = MakeSurface(SurfaceLabel::kWall, kWallReflectance, kWallEmissivity);
  inner.wall = side_index;
  Surface outer = MakeSurface(SurfaceLabel::kOutside, kOutsideReflectance, kOutsideEmissivity);
  outer.wall = side_index;
  const std::uint32_t inner_surface = writer->AddSurface(inner);
  const std::uint32_t outer_surface = writer->AddSurface(outer);

  std::vector<Rect> holes;
  std::vector<std::size_t> window_indices;
  for (std::size_t i = 0; i < spec.windows.size(); ++i) {
    const WindowSpec& window = spec.windows[i];
    if (window.wall != side) continue;
    holes.push_back(
        {window.offset, window.offset + window.width, window.sill, window.sill + window.height});
    window_indices.push_back(i);
  }
  // Inner faces reach past the corners by the wall thickness, into the
  // neighbouring slabs, so the corner seams are covered.
  AddGridFace(writer, wall_map, 0.0, {-t, length + t, 0.0, sz}, holes, inner_surface);
  AddGridFace(writer, wall_map, t, {-t, length + t, 0.0, sz + t}, holes, outer_surface);
  std::vector<double> u_cuts, v_cuts;
  for (const Rect& hole : holes) {
    u_cuts.insert(u_cuts.end(), {hole.u0, hole.u1});
    v_cuts.insert(v_cuts.end(), {hole.v0, hole.v1});
  }
  for (std::size_t k = 0; k < holes.size(); ++k)
    AddWindow(spec, params, window_indices[k], wall_map, holes[k], u_cuts, v_cuts, writer);

  if (!holes.empty() && spec.facade_distance > 0.0) {
    const Surface facade =
        MakeSurface(SurfaceLabel::kOutside, kOutsideReflectance, kOutsideEmissivity);
    const double m = spec.facade_distance + params.facade_margin;
    AddGridFace(writer, wall_map, t + spec.facade_distance,
                {-m, length + m, 0.0, params.facade_height}, {}, writer->AddSurface(facade));
  }
}

// Object i: a clutter box (reflectance drawn from the room seed) or a heater
// panel heater_depth in front of its wall.
void AddObject(const RoomSpec& spec, const MeshParams& params, std::size_t i, MeshWriter* writer) {
  const ObjectSpec& object = spec.objects[i];
  if (object.kind == ObjectKind::kBox) {
    const std::uint64_t h = SplitMix64(spec.seed ^ SplitMix64(0xC1u + i));
    const float unit = static_cast<float>(static_cast<double>(h >> 11) * 0x1.0p-53);
    Surface clutter = MakeSurface(
        SurfaceLabel::kClutter,
        kClutterReflectanceMin + unit * (kClutterReflectanceMax - kClutterReflectanceMin),
        kClutterEmissivity);
    clutter.object = static_cast<int>(i);
    AddBox(writer, object.center, object.size, object.yaw_deg * kPi / 180.0,
           writer->AddSurface(clutter));
    return;
  }
  Surface heater = MakeSurface(SurfaceLabel::kHeater, kHeaterReflectance, kHeaterEmissivity);
  heater.object = static_cast<int>(i);
  heater.wall = static_cast<int>(object.wall);
  const std::uint32_t heater_surface = writer->AddSurface(heater);
  const WallSide side = object.wall;
  const LocalMap wall_map = [&spec, side](double u, double v, double w) {
    return WallToRoom(spec, side, u, v, w);
  };
  const Rect panel{object.offset, object.offset + object.width, object.sill,
                   object.sill + object.height};
  const double d = params.heater_depth;
  AddGridFace(writer, wall_map, -d, panel, {}, heater_surface);
  AddLining(writer, wall_map, panel, -d, 0.0, {}, {}, heater_surface);
}

// The ground around the house out to ground_extent, four quads around the footprint.
void AddGround(const RoomSpec& spec, const MeshParams& params, MeshWriter* writer) {
  const double t = spec.wall_thickness;
  const double sx = spec.size.x(), sy = spec.size.y();
  const std::uint32_t ground_surface = writer->AddSurface(
      MakeSurface(SurfaceLabel::kOutside, kOutsideReflectance, kOutsideEmissivity));
  const double g = params.ground_extent;
  auto ground = [&](double x0, double y0, double x1, double y1) {
    writer->AddQuad({x0, y0, 0.0}, {x1, y0, 0.0}, {x1, y1, 0.0}, {x0, y1, 0.0}, ground_surface);
  };
  ground(-g, -g, sx + g, -t);          // south of the house
  ground(-g, sy + t, sx + g, sy + g);  // north
  ground(-g, -t, -t, sy + t);          // west
  ground(sx + t, -t, sx + g, sy + t);  // east
}

}  // namespace

Mesh BuildRoomMesh(const RoomSpec& spec, const MeshParams& params) {
  ValidateSpec(spec);
  Mesh mesh;
  MeshWriter writer(&mesh);
  AddFloorAndCeiling(spec, &writer);
  for (int side_index = 0; side_index < 4; ++side_index) AddWall(spec, params, side_index, &writer);
  for (std::size_t i = 0; i < spec.objects.size(); ++i) AddObject(spec, params, i, &writer);
  if (spec.ground) AddGround(spec, params, &writer);
  return mesh;
}

}  // namespace thermo::sim::internal
