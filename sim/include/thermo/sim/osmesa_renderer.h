// A second, independent renderer of the simulated world: the World's triangles
// rasterized by OpenGL through OSMesa (off-screen Mesa, llvmpipe) with the
// camera's pinhole projection (fx, fy, cx, cy; no distortion). Each fragment
// stores its triangle index and perspective-correct barycentric coordinates in
// a 32-bit float colour buffer; the hit point is rebuilt from them and shaded
// with the same radiometry as the ray-cast camera (ApparentTemperatureOfHit).
// It cross-checks RenderThermal and is a fast path for noise-free frames.
// Thread safety: one renderer may be used by one thread at a time (an OpenGL
// context is current on one thread); separate renderers may run concurrently.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <vector>

#include "thermo/sim/thermal_camera.h"
#include "thermo/sim/world.h"

namespace thermo::sim {

// One rasterized frame, row-major, row 0 at the top (as ThermalFrame).
struct RasterFrame {
  int width = 0, height = 0;
  std::vector<double> celsius;           // apparent temperature, sky temperature where empty
  std::vector<std::int32_t> triangle;    // index into World::triangles(), −1 where empty
  std::vector<std::int32_t> surface;     // index into World::surfaces(), −1 where empty
  std::vector<float> depth_m;            // camera-frame z of the visible point, 0 where empty
  std::vector<Eigen::Vector3f> p_world;  // the visible point, zero where empty
};

struct OsmesaOptions {
  double near_m = 0.05;  // clip planes of the projection
  double far_m = 2000.0;
};

class OsmesaRenderer {
 public:
  // Creates an off-screen RGBA float context of width × height with a 24-bit depth
  // buffer. Throws std::invalid_argument for sizes outside 1..4096 and
  // std::runtime_error when OSMesa cannot create or bind the context.
  OsmesaRenderer(int width, int height, const OsmesaOptions& options = OsmesaOptions());
  ~OsmesaRenderer();
  OsmesaRenderer(const OsmesaRenderer&) = delete;
  OsmesaRenderer& operator=(const OsmesaRenderer&) = delete;

  // Rasterizes `world` seen from T_world_camera (OpenCV camera frame) with the
  // pinhole part of `camera` (its distortion is ignored) and shades every pixel
  // (camera's emissivity_override and reflections apply; supersample, blur and
  // noise do not). Precondition: camera.width/height equal the renderer's size
  // (throws std::invalid_argument otherwise).
  RasterFrame Render(const World& world, const Eigen::Isometry3d& T_world_camera,
                     const CameraModel& camera);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace thermo::sim
