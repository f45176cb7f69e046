// Tests of RenderThermal / RenderApparent (sim/src/thermal_camera.cpp) in a real
// World: with noise, blur and reflections off and emissivity 1 every pixel is the
// field at the point its (distorted) ray hits; with glass emissivity 0.84 it is
// the radiometric mix predicted by an independent Planck integration; rays that
// leave through an open window see the sky; frames do not depend on threads.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "thermo/sim/thermal_camera.h"
#include "thermo/sim/world.h"

namespace thermo::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

// 6 × 4.5 × 3 m room turned by 17°, one single-glazed window on the south wall.
RoomSpec WindowRoom(WindowState state = WindowState::kClosed) {
  RoomSpec spec;
  spec.name = "render";
  spec.seed = 21;
  spec.size = {6.0, 4.5, 3.0};
  spec.yaw_deg = 17.0;
  spec.indoor_c = 21.0;
  spec.outdoor_c = 2.0;
  WindowSpec w;
  w.id = "w1";
  w.wall = WallSide::kSouth;
  w.offset = 2.0;
  w.sill = 0.9;
  w.width = 1.4;
  w.height = 1.3;
  w.state = state;
  w.glazing_u = 5.6;
  w.opening = 1.0;
  spec.windows.push_back(w);
  ObjectSpec box;
  box.center = {1.0, 1.5, 0.4};
  box.size = {0.8, 0.6, 0.8};
  box.temp_c = 23.0;
  spec.objects.push_back(box);
  spec.stations.push_back({Eigen::Vector3d(2.7, 2.5, 1.5), 0.0});
  return spec;
}

// A camera at p_room looking along room −y (at the south wall), pitched down by pitch_deg.
Eigen::Isometry3d LookSouth(const World& world, const Eigen::Vector3d& p_room, double pitch_deg) {
  Eigen::Matrix3d R_room_camera;
  R_room_camera.col(0) = Eigen::Vector3d(-1, 0, 0);
  R_room_camera.col(1) = Eigen::Vector3d(0, 0, -1);
  R_room_camera.col(2) = Eigen::Vector3d(0, -1, 0);
  const Eigen::Matrix3d pitch =
      Eigen::AngleAxisd(pitch_deg * kPi / 180.0, Eigen::Vector3d::UnitX()).toRotationMatrix();
  Eigen::Isometry3d T_room_camera = Eigen::Isometry3d::Identity();
  T_room_camera.linear() = pitch * R_room_camera;
  T_room_camera.translation() = p_room;
  return world.T_world_room() * T_room_camera;
}

CameraModel IdealCamera() {
  CameraSpec spec;
  CameraModel c = MakeCameraModel(spec, 4);
  c.supersample = 1;
  c.blur_sigma_px = 0.0;
  c.noise = false;
  c.offset_k = 0.0;
  c.reflections = false;
  c.emissivity_override = 1.0;
  return c;
}

// The slow, obvious radiometry: Planck radiance integrated over 7.5–13 µm by the
// trapezoid rule with 1000 steps, inverted by bisection.
double PlanckBand(double celsius) {
  const double t = celsius + 273.15, c1 = 1.191042972e8, c2 = 1.4387769e4;
  const int n = 1000;
  const double h = 5.5 / n;
  double sum = 0;
  for (int i = 0; i <= n; ++i) {
    const double l = 7.5 + i * h;
    sum += (i == 0 || i == n ? 0.5 : 1.0) * c1 / (std::pow(l, 5) * (std::exp(c2 / (l * t)) - 1.0));
  }
  return sum * h;
}
double PlanckInverse(double radiance) {
  double lo = -100, hi = 250;
  for (int i = 0; i < 40; ++i) {
    const double mid = 0.5 * (lo + hi);
    (PlanckBand(mid) < radiance ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

TEST(RadiometryTest, BandRadianceMatchesPlanckIntegral) {
  for (double t : {-30.0, -18.0, 0.0, 7.2, 21.0, 55.0, 100.0}) {
    EXPECT_NEAR(BandRadiance(t) / PlanckBand(t), 1.0, 1e-6) << t;
    EXPECT_NEAR(BandTemperature(PlanckBand(t)), t, 1e-3) << t;
  }
  // Mixing: ε = 1 is the surface, ε = 0 the reflection, and in between lies between.
  EXPECT_NEAR(ApparentTemperature(7.2, 1.0, 21.0), 7.2, 1e-6);
  EXPECT_NEAR(ApparentTemperature(7.2, 0.0, 21.0), 21.0, 1e-6);
  const double mixed = ApparentTemperature(7.2, 0.84, 21.0);
  EXPECT_NEAR(mixed, PlanckInverse(0.84 * PlanckBand(7.2) + 0.16 * PlanckBand(21.0)), 1e-3);
  // Radiance is convex in T, so the mix is warmer than the linear blend of temperatures.
  EXPECT_GT(mixed, 0.84 * 7.2 + 0.16 * 21.0);
}

TEST(ThermalRenderTest, IdealPixelsEqualTheFieldAtTheirRayHits) {
  const World world(WindowRoom());
  const CameraModel camera = IdealCamera();
  const Eigen::Isometry3d T_world_camera = LookSouth(world, {2.7, 2.5, 1.55}, 0.0);
  const ThermalFrame frame = RenderThermal(world, T_world_camera, camera, 1);
  ASSERT_EQ(frame.width, 160);
  ASSERT_EQ(frame.height, 120);
  const Eigen::Vector3f origin = T_world_camera.translation().cast<float>();
  int glass = 0;
  double worst = 0;
  for (int v = 0; v < 120; ++v) {
    for (int u = 0; u < 160; ++u) {
      const Eigen::Vector3f dir =
          (T_world_camera.linear() * PixelRay(camera, u, v)).normalized().cast<float>();
      const RayHit hit = world.Intersect(origin, dir, 1e-3f, 1e4f);
      ASSERT_TRUE(hit.hit);
      const double field =
          world.TemperatureAt(hit.surface, (origin + hit.distance * dir).cast<double>());
      const double got = frame.celsius[static_cast<std::size_t>(v * 160 + u)];
      worst = std::max(worst, std::abs(got - field));
      glass += world.surfaces()[hit.surface].glass;
    }
  }
  EXPECT_LE(worst, 0.05 + 1e-4);  // quantization to 0.1 °C only
  EXPECT_GT(glass, 5000);         // the window fills much of the view
  // The centre pixel sees the pane centre: single glazing, 7.2 °C (EN ISO 13788).
  EXPECT_NEAR(frame.celsius[60 * 160 + 80], 7.2, 0.15);
}

TEST(ThermalRenderTest, GlassMixesEmittedAndReflectedRadiance) {
  const World world(WindowRoom());
  CameraModel camera = IdealCamera();
  camera.emissivity_override = 0.0;  // the surfaces' own: glass 0.84
  camera.reflections = true;
  const Eigen::Isometry3d T_world_camera = LookSouth(world, {2.4, 2.5, 1.4}, 5.0);
  const std::vector<double> apparent = RenderApparent(world, T_world_camera, camera);
  const Eigen::Vector3f origin = T_world_camera.translation().cast<float>();
  int glass = 0;
  double shift = 0, worst = 0;
  for (int v = 0; v < 120; v += 3) {
    for (int u = 0; u < 160; u += 3) {
      const Eigen::Vector3f dir =
          (T_world_camera.linear() * PixelRay(camera, u, v)).normalized().cast<float>();
      const RayHit hit = world.Intersect(origin, dir, 1e-3f, 1e4f);
      ASSERT_TRUE(hit.hit);
      const Surface& s = world.surfaces()[hit.surface];
      const Eigen::Vector3f p = origin + hit.distance * dir;
      const double field = world.TemperatureAt(hit.surface, p.cast<double>());
      double reflected = s.label == SurfaceLabel::kOutside ? 2.0 : 21.0;
      if (s.glass) {
        const Eigen::Vector3f n = hit.normal_world;
        const Eigen::Vector3f r = (dir - 2.0f * dir.dot(n) * n).normalized();
        const RayHit h2 = world.Intersect(p + 1e-3f * n, r, 0.0f, 1e4f);
        reflected = h2.hit ? world.TemperatureAt(h2.surface, (p + h2.distance * r).cast<double>())
                           : world.SkyTemperature();
        ++glass;
        shift += apparent[static_cast<std::size_t>(v * 160 + u)] - field;
      }
      const double e = s.emissivity;
      // Compared in radiance, converted to kelvin by the local slope dB/dT.
      const double expected = e * PlanckBand(field) + (1 - e) * PlanckBand(reflected);
      const double got = apparent[static_cast<std::size_t>(v * 160 + u)];
      const double slope = (PlanckBand(got + 0.01) - PlanckBand(got - 0.01)) / 0.02;
      worst = std::max(worst, std::abs(PlanckBand(got) - expected) / slope);
    }
  }
  EXPECT_LT(worst, 0.01);
  ASSERT_GT(glass, 300);
  // The cold single pane reflects the warm room: ≈ 0.16·(21 − 7) K warmer than it is.
  EXPECT_GT(shift / glass, 1.5);
  EXPECT_LT(shift / glass, 3.0);
}

TEST(ThermalRenderTest, RaysThroughAnOpenWindowSeeTheSky) {
  RoomSpec spec = WindowRoom(WindowState::kOpen);
  spec.facade_distance = 0.0;
  spec.ground = false;
  const World world(spec);
  CameraModel camera = IdealCamera();
  const ThermalFrame frame =
      RenderThermal(world, LookSouth(world, {2.7, 0.9, 1.3}, -30.0), camera, 1);
  EXPECT_NEAR(frame.celsius[60 * 160 + 80], world.SkyTemperature(), 0.05 + 1e-4);
  EXPECT_NEAR(world.SkyTemperature(), -18.0, 1e-9);
}

TEST(ThermalRenderTest, DeterministicAndIndependentOfThreads) {
  const World world(WindowRoom(WindowState::kTilted));
  CameraSpec spec;
  CameraModel camera = MakeCameraModel(spec, 8);  // realistic: supersampling, blur, noise
  const Eigen::Isometry3d T_world_camera = LookSouth(world, {2.0, 2.0, 1.2}, -5.0);
  camera.threads = 1;
  const ThermalFrame one = RenderThermal(world, T_world_camera, camera, 99);
  camera.threads = 2;
  const ThermalFrame two = RenderThermal(world, T_world_camera, camera, 99);
  camera.threads = 5;
  const ThermalFrame five = RenderThermal(world, T_world_camera, camera, 99);
  EXPECT_EQ(one.raw, two.raw);
  EXPECT_EQ(one.raw, five.raw);
  const ThermalFrame other = RenderThermal(world, T_world_camera, camera, 100);
  EXPECT_NE(one.raw, other.raw);
  // Supersampling and blur only redistribute: the frame stays close to the ideal one
  // away from edges, within noise and offset.
  CameraModel ideal = camera;
  ideal.supersample = 1;
  ideal.blur_sigma_px = 0.0;
  const std::vector<double> sharp = RenderApparent(world, T_world_camera, ideal);
  std::vector<double> diffs;
  for (std::size_t i = 0; i < sharp.size(); ++i)
    diffs.push_back(std::abs(one.celsius[i] - camera.offset_k - sharp[i]));
  std::nth_element(diffs.begin(), diffs.begin() + diffs.size() / 2, diffs.end());
  EXPECT_LT(diffs[diffs.size() / 2], 0.15);
}

TEST(ThermalRenderTest, SupersampledPixelsAverageTheRadianceOfTheirSubRays) {
  const World world(WindowRoom(WindowState::kDamaged));
  CameraModel camera = IdealCamera();
  camera.supersample = 3;
  camera.emissivity_override = 0.0;
  camera.reflections = true;
  const Eigen::Isometry3d T_world_camera = LookSouth(world, {2.2, 2.0, 1.3}, -3.0);
  const std::vector<double> apparent = RenderApparent(world, T_world_camera, camera);
  // The slow path: every sub-ray cast alone and shaded by ApparentTemperatureOfHit
  // (single reflected rays instead of the batched ones).
  const Eigen::Vector3f origin = T_world_camera.translation().cast<float>();
  double worst = 0;
  for (int v = 0; v < 120; v += 5) {
    for (int u = 0; u < 160; u += 5) {
      double radiance = 0;
      for (int j = 0; j < 3; ++j) {
        for (int i = 0; i < 3; ++i) {
          const Eigen::Vector3f dir =
              (T_world_camera.linear() *
               PixelRay(camera, u + (i + 0.5) / 3 - 0.5, v + (j + 0.5) / 3 - 0.5))
                  .normalized()
                  .cast<float>();
          const RayHit hit = world.Intersect(origin, dir, 1e-3f, 1e4f);
          radiance += BandRadiance(ApparentTemperatureOfHit(world, origin, dir, hit, camera)) / 9;
        }
      }
      worst = std::max(worst, std::abs(BandTemperature(radiance) -
                                       apparent[static_cast<std::size_t>(v * 160 + u)]));
    }
  }
  EXPECT_LT(worst, 1e-3);
}

TEST(ThermalRenderTest, BlurIsAGaussianPsfInRadiance) {
  const World world(WindowRoom(WindowState::kOpen));
  CameraModel camera = IdealCamera();
  camera.emissivity_override = 0.0;
  const Eigen::Isometry3d T_world_camera = LookSouth(world, {2.7, 2.0, 1.4}, 0.0);
  const std::vector<double> sharp = RenderApparent(world, T_world_camera, camera);
  camera.blur_sigma_px = 0.8;
  const std::vector<double> blurred = RenderApparent(world, T_world_camera, camera);
  // Direct 2D convolution (radius 3σ rounded up, clamp-to-edge) of the sharp radiance.
  const int r = 3;
  double norm = 0;
  for (int dy = -r; dy <= r; ++dy) {
    for (int dx = -r; dx <= r; ++dx) norm += std::exp(-0.5 * (dx * dx + dy * dy) / 0.64);
  }
  double worst = 0, changed = 0;
  for (int v = 0; v < 120; v += 3) {
    for (int u = 0; u < 160; u += 3) {
      double sum = 0;
      for (int dy = -r; dy <= r; ++dy) {
        for (int dx = -r; dx <= r; ++dx) {
          const int x = std::clamp(u + dx, 0, 159), y = std::clamp(v + dy, 0, 119);
          sum += std::exp(-0.5 * (dx * dx + dy * dy) / 0.64) *
                 BandRadiance(sharp[static_cast<std::size_t>(y * 160 + x)]);
        }
      }
      const std::size_t i = static_cast<std::size_t>(v * 160 + u);
      worst = std::max(worst, std::abs(BandTemperature(sum / norm) - blurred[i]));
      changed = std::max(changed, std::abs(blurred[i] - sharp[i]));
    }
  }
  EXPECT_LT(worst, 1e-3);
  EXPECT_GT(changed, 0.5);  // the open window's edges do get blurred
}

TEST(ThermalRenderTest, RejectsBadCameras) {
  const World world(WindowRoom());
  CameraModel camera = IdealCamera();
  camera.supersample = 0;
  EXPECT_THROW(RenderThermal(world, Eigen::Isometry3d::Identity(), camera, 0),
               std::invalid_argument);
  camera = IdealCamera();
  camera.fx = 0;
  EXPECT_THROW(RenderThermal(world, Eigen::Isometry3d::Identity(), camera, 0),
               std::invalid_argument);
}

}  // namespace
}  // namespace thermo::sim
