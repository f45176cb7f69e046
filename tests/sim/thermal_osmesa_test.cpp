// Tests of sim/src/osmesa_renderer.cpp: the OpenGL (OSMesa) rasterization of a
// World against the Embree ray-cast camera with distortion off — same visible
// surfaces, same 3D points (so the projection matrix reproduces OpenCV's pixel
// convention, principal point included) and apparent temperatures within 0.2 K
// median away from depth edges.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "thermo/sim/osmesa_renderer.h"
#include "thermo/sim/thermal_camera.h"
#include "thermo/sim/world.h"

// Mesa's OSMesa keeps the framebuffers it creates in a global list it never frees
// (a bounded, per-size leak inside libOSMesa, not in this project); LeakSanitizer
// builds would otherwise fail on it.
extern "C" const char* __lsan_default_suppressions() { return "leak:libOSMesa.so\n"; }

namespace thermo::sim {
namespace {

RoomSpec Room() {
  RoomSpec spec;
  spec.name = "osmesa";
  spec.seed = 5;
  spec.size = {5.5, 4.2, 2.8};
  spec.yaw_deg = -31.0;
  WindowSpec w;
  w.id = "w1";
  w.wall = WallSide::kSouth;
  w.offset = 1.5;
  w.sill = 0.8;
  w.width = 1.6;
  w.height = 1.4;
  w.state = WindowState::kDamaged;
  w.leak_severity = 0.7;
  w.leak_edges = {LeakEdge::kTop, LeakEdge::kRight};
  spec.windows.push_back(w);
  w.id = "w2";
  w.wall = WallSide::kEast;
  w.offset = 1.0;
  w.state = WindowState::kOpen;
  w.opening = 0.4;
  spec.windows.push_back(w);
  ObjectSpec box;
  box.center = {1.0, 1.2, 0.4};
  box.size = {0.8, 0.6, 0.8};
  box.yaw_deg = 20.0;
  box.temp_c = 24.0;
  spec.objects.push_back(box);
  ObjectSpec heater;
  heater.kind = ObjectKind::kHeater;
  heater.wall = WallSide::kSouth;
  heater.offset = 3.6;
  heater.sill = 0.15;
  heater.width = 1.0;
  heater.height = 0.6;
  heater.temp_c = 50.0;
  spec.objects.push_back(heater);
  spec.stations.push_back({Eigen::Vector3d(2.7, 2.2, 1.2), 0.0});
  return spec;
}

// Camera at the station, turned by the head angle, as the scanner would carry it.
Eigen::Isometry3d CameraPose(const World& world, const CameraModel& camera, int k) {
  Eigen::Isometry3d T_station_head = Eigen::Isometry3d::Identity();
  T_station_head.linear() =
      Eigen::AngleAxisd(HeadAngle(camera, k), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return world.T_world_station(0) * T_station_head * camera.T_head_camera;
}

TEST(OsmesaRendererTest, AgreesWithTheRayCastCamera) {
  const World world(Room());
  CameraSpec spec;
  spec.lens = "48x37";
  CameraModel camera = MakeCameraModel(spec, 12);
  camera.distortion = {};
  camera.supersample = 1;
  camera.blur_sigma_px = 0.0;
  OsmesaRenderer renderer(camera.width, camera.height);
  int interior_total = 0;
  for (int k = 0; k < camera.images_per_turn; ++k) {
    const Eigen::Isometry3d T_world_camera = CameraPose(world, camera, k);
    const std::vector<double> embree = RenderApparent(world, T_world_camera, camera);
    const RasterFrame raster = renderer.Render(world, T_world_camera, camera);
    ASSERT_EQ(raster.celsius.size(), embree.size());
    const Eigen::Vector3f origin = T_world_camera.translation().cast<float>();
    std::vector<double> diffs;
    int same_surface = 0, close_point = 0, interior = 0;
    for (int v = 1; v + 1 < camera.height; ++v) {
      for (int u = 1; u + 1 < camera.width; ++u) {
        const std::size_t i = static_cast<std::size_t>(v * camera.width + u);
        // Away from depth edges: the 3×3 neighbourhood shows one surface.
        bool edge = false;
        for (int dv = -1; dv <= 1; ++dv) {
          for (int du = -1; du <= 1; ++du) {
            edge |= raster.surface[static_cast<std::size_t>((v + dv) * camera.width + u + du)] !=
                    raster.surface[i];
          }
        }
        if (edge || raster.surface[i] < 0) continue;
        ++interior;
        diffs.push_back(std::abs(raster.celsius[i] - embree[i]));
        const Eigen::Vector3f dir =
            (T_world_camera.linear() * PixelRay(camera, u, v)).normalized().cast<float>();
        const RayHit hit = world.Intersect(origin, dir, 1e-3f, 1e4f);
        same_surface += hit.hit && static_cast<std::int32_t>(hit.surface) == raster.surface[i];
        close_point += hit.hit && (origin + hit.distance * dir - raster.p_world[i]).norm() < 2e-3f;
      }
    }
    ASSERT_GT(interior, 10000) << "image " << k;
    interior_total += interior;
    std::nth_element(diffs.begin(), diffs.begin() + diffs.size() / 2, diffs.end());
    EXPECT_LT(diffs[diffs.size() / 2], 0.2) << "image " << k;
    std::printf(
        "image %d: %d interior pixels, median |dT| %.1e K, same surface %.2f %%, same point %.2f "
        "%%\n",
        k, interior, diffs[diffs.size() / 2], 100.0 * same_surface / interior,
        100.0 * close_point / interior);
    EXPECT_GT(same_surface, 0.99 * interior) << "image " << k;
    EXPECT_GT(close_point, 0.99 * interior) << "image " << k;
  }
  EXPECT_GT(interior_total, 9 * 10000);
}

TEST(OsmesaRendererTest, DepthIsTheCameraZOfTheVisiblePoint) {
  const World world(Room());
  CameraModel camera = MakeCameraModel(CameraSpec(), 3);
  camera.distortion = {};
  OsmesaRenderer renderer(camera.width, camera.height);
  const Eigen::Isometry3d T_world_camera = CameraPose(world, camera, 4);
  const RasterFrame raster = renderer.Render(world, T_world_camera, camera);
  const Eigen::Isometry3d T_camera_world = T_world_camera.inverse();
  int checked = 0;
  for (int v = 0; v < camera.height; v += 7) {
    for (int u = 0; u < camera.width; u += 7) {
      const std::size_t i = static_cast<std::size_t>(v * camera.width + u);
      if (raster.surface[i] < 0) continue;
      const Eigen::Vector3d p_camera = T_camera_world * raster.p_world[i].cast<double>();
      EXPECT_NEAR(raster.depth_m[i], p_camera.z(), 1e-4);
      // The visible point projects back into its own pixel.
      const Eigen::Vector2d uv = ProjectPoint(camera, p_camera);
      EXPECT_NEAR(uv.x(), u, 0.5);
      EXPECT_NEAR(uv.y(), v, 0.5);
      ++checked;
    }
  }
  EXPECT_GT(checked, 300);
}

TEST(OsmesaRendererTest, RejectsMismatchedSizes) {
  EXPECT_THROW(OsmesaRenderer(0, 10), std::invalid_argument);
  const World world(Room());
  OsmesaRenderer renderer(80, 60);
  const CameraModel camera = MakeCameraModel(CameraSpec(), 3);
  EXPECT_THROW(renderer.Render(world, Eigen::Isometry3d::Identity(), camera),
               std::invalid_argument);
}

}  // namespace
}  // namespace thermo::sim
