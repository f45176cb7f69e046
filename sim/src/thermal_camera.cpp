// The Optris PI160-like thermal camera (sim/README.md): lens presets, OpenCV
// distortion and its Newton inverse, the seeded mount on the scanner head,
// in-band Planck radiometry (7.5–13 µm) with emitted plus reflected radiance
// (docs/physics-families.md), the supersampled Embree render, the Gaussian PSF, and the
// sensor stage (NETD noise, offset, 0.1 °C quantization, clipping, Optris raw
// encoding). Rendering runs over fixed row chunks (base::ParallelFor); every random
// draw comes from a per-row seed, so frames do not depend on the thread count.
#include "thermo/sim/thermal_camera.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <random>
#include <sstream>
#include <stdexcept>

#include "thermo/base/parallel.h"

namespace thermo::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kKelvin = 273.15;
constexpr double kMinCelsius = -20.0;  // Optris PI160 default range
constexpr double kMaxCelsius = 100.0;
constexpr double kRayNear = 1e-3;        // m
constexpr double kRayFar = 1e4;          // m
constexpr double kReflectOffset = 1e-3;  // m, start of the specular ray off the glass

std::uint64_t Mix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

struct LensPreset {
  const char* name;
  double hfov_deg, vfov_deg;
  double k1, k2;  // nominal radial distortion; narrow lenses almost none, wide ones more
};

// Optris PI160 lenses (f = 35.5, 10, 5.7, 3.3 mm).
constexpr LensPreset kLenses[] = {
    {"23x17", 23.0, 17.0, -0.02, 0.005},
    {"6x5", 6.0, 5.0, -0.002, 0.0},
    {"48x37", 48.0, 37.0, -0.08, 0.02},
    {"72x52", 72.0, 52.0, -0.18, 0.05},
};

// In-band radiance table: Planck's spectral radiance integrated over 7.5–13 µm
// (Simpson's rule, 120 intervals) every 0.05 K from −100 to 250 °C.
class RadianceTable {
 public:
  static constexpr double kLow = -100.0, kHigh = 250.0, kStep = 0.05;

  RadianceTable() {
    const int n = static_cast<int>(std::lround((kHigh - kLow) / kStep)) + 1;
    values_.resize(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) values_[static_cast<std::size_t>(i)] = Integrate(kLow + i * kStep);
  }

  // Planck band integral in W/(m²·sr) at celsius.
  static double Integrate(double celsius) {
    constexpr double kC1 = 1.191042972e8;  // 2hc², W·µm⁴/(m²·sr)
    constexpr double kC2 = 1.4387769e4;    // hc/k, µm·K
    constexpr double kLambda0 = 7.5, kLambda1 = 13.0;
    constexpr int kIntervals = 120;
    const double t = celsius + kKelvin;
    const double h = (kLambda1 - kLambda0) / kIntervals;
    double sum = 0.0;
    for (int i = 0; i <= kIntervals; ++i) {
      const double lambda = kLambda0 + i * h;
      const double l = kC1 / (std::pow(lambda, 5) * std::expm1(kC2 / (lambda * t)));
      const double w = (i == 0 || i == kIntervals) ? 1.0 : (i % 2 ? 4.0 : 2.0);
      sum += w * l;
    }
    return sum * h / 3.0;
  }

  double Radiance(double celsius) const {
    const double x = (std::clamp(celsius, kLow, kHigh) - kLow) / kStep;
    const auto i = std::min(static_cast<std::size_t>(x), values_.size() - 2);
    const double f = x - static_cast<double>(i);
    return values_[i] + f * (values_[i + 1] - values_[i]);
  }

  double Temperature(double radiance) const {
    if (!(radiance > values_.front())) return kLow;
    if (radiance >= values_.back()) return kHigh;
    const auto it = std::upper_bound(values_.begin(), values_.end(), radiance);
    const auto i = static_cast<std::size_t>(it - values_.begin()) - 1;
    const double f = (radiance - values_[i]) / (values_[i + 1] - values_[i]);
    return kLow + (static_cast<double>(i) + f) * kStep;
  }

 private:
  std::vector<double> values_;
};

const RadianceTable& Table() {
  static const RadianceTable table;  // immutable after (thread-safe) construction
  return table;
}

// OpenCV distortion of normalized coordinates (x, y) and its Jacobian.
Eigen::Vector2d Distort(const std::array<double, 5>& d, double x, double y,
                        Eigen::Matrix2d* jacobian) {
  const double k1 = d[0], k2 = d[1], p1 = d[2], p2 = d[3], k3 = d[4];
  const double r2 = x * x + y * y;
  const double radial = 1.0 + r2 * (k1 + r2 * (k2 + r2 * k3));
  const Eigen::Vector2d out(x * radial + 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x),
                            y * radial + p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y);
  if (jacobian) {
    const double dradial_dr2 = k1 + r2 * (2.0 * k2 + 3.0 * r2 * k3);
    (*jacobian)(0, 0) = radial + 2.0 * x * x * dradial_dr2 + 2.0 * p1 * y + 6.0 * p2 * x;
    (*jacobian)(0, 1) = 2.0 * x * y * dradial_dr2 + 2.0 * p1 * x + 2.0 * p2 * y;
    (*jacobian)(1, 0) = 2.0 * x * y * dradial_dr2 + 2.0 * p1 * x + 2.0 * p2 * y;
    (*jacobian)(1, 1) = radial + 2.0 * y * y * dradial_dr2 + 6.0 * p1 * y + 2.0 * p2 * x;
  }
  return out;
}

void ValidateCamera(const CameraModel& c) {
  std::ostringstream msg;
  if (c.width <= 0 || c.height <= 0 || c.width > 16384 || c.height > 16384) {
    msg << "CameraModel: width and height must be in 1..16384, got " << c.width << "x" << c.height;
  } else if (!(c.fx > 0) || !(c.fy > 0) || !std::isfinite(c.fx) || !std::isfinite(c.fy)) {
    msg << "CameraModel: fx and fy must be finite and > 0 (build it with MakeCameraModel)";
  } else if (!std::isfinite(c.cx) || !std::isfinite(c.cy)) {
    msg << "CameraModel: cx and cy must be finite";
  } else if (c.supersample < 1 || c.supersample > 16) {
    msg << "CameraModel: supersample must be in 1..16, got " << c.supersample;
  } else if (!(c.blur_sigma_px >= 0) || c.blur_sigma_px > 10) {
    msg << "CameraModel: blur_sigma_px must be in [0, 10], got " << c.blur_sigma_px;
  } else if (!(c.netd_k >= 0) || !std::isfinite(c.netd_k)) {
    msg << "CameraModel: netd_k must be finite and >= 0";
  } else if (!std::isfinite(c.offset_k)) {
    msg << "CameraModel: offset_k must be finite";
  } else if (!(c.emissivity_override >= 0) || c.emissivity_override > 1) {
    msg << "CameraModel: emissivity_override must be in [0, 1] (0 = per surface)";
  } else if (c.threads < 0) {
    msg << "CameraModel: threads must be >= 0 (0 = hardware concurrency)";
  } else {
    for (double d : c.distortion) {
      if (!std::isfinite(d)) msg << "CameraModel: distortion coefficients must be finite";
    }
  }
  if (!msg.str().empty()) throw std::invalid_argument(msg.str());
}

int ThreadCount(const CameraModel& camera) { return base::ResolveThreads(camera.threads); }

// Runs body(row) for every row in [0, rows) over fixed chunks of 4 rows
// (base::ParallelFor); each row's output must depend on the row only.
template <typename Body>
void ParallelRows(int rows, int threads, const Body& body) {
  base::ParallelFor(static_cast<std::size_t>(std::max(rows, 0)), 4, threads,
                    [&](std::size_t begin, std::size_t end) {
                      for (std::size_t r = begin; r < end; ++r) body(static_cast<int>(r));
                    });
}

// Separable Gaussian blur with clamp-to-edge borders, in place.
void GaussianBlur(int width, int height, double sigma, std::vector<double>* image) {
  if (sigma <= 0) return;
  const int radius = std::max(1, static_cast<int>(std::ceil(3.0 * sigma)));
  std::vector<double> kernel(static_cast<std::size_t>(2 * radius + 1));
  double sum = 0;
  for (int i = -radius; i <= radius; ++i) {
    sum += kernel[static_cast<std::size_t>(i + radius)] = std::exp(-0.5 * i * i / (sigma * sigma));
  }
  for (double& k : kernel) k /= sum;
  std::vector<double> tmp(image->size());
  auto at = [&](const std::vector<double>& img, int x, int y) {
    return img[static_cast<std::size_t>(std::clamp(y, 0, height - 1)) *
                   static_cast<std::size_t>(width) +
               static_cast<std::size_t>(std::clamp(x, 0, width - 1))];
  };
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      double acc = 0;
      for (int i = -radius; i <= radius; ++i)
        acc += kernel[static_cast<std::size_t>(i + radius)] * at(*image, x + i, y);
      tmp[static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
          static_cast<std::size_t>(x)] = acc;
    }
  }
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      double acc = 0;
      for (int i = -radius; i <= radius; ++i)
        acc += kernel[static_cast<std::size_t>(i + radius)] * at(tmp, x, y + i);
      (*image)[static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
               static_cast<std::size_t>(x)] = acc;
    }
  }
}

}  // namespace

std::vector<std::string> LensPresets() {
  std::vector<std::string> names;
  for (const LensPreset& lens : kLenses) names.emplace_back(lens.name);
  return names;
}

CameraModel MakeCameraModel(const CameraSpec& spec, std::uint64_t seed) {
  const LensPreset* lens = nullptr;
  for (const LensPreset& l : kLenses) {
    if (spec.lens == l.name) lens = &l;
  }
  if (!lens) {
    std::string names;
    for (const std::string& n : LensPresets()) names += (names.empty() ? "" : ", ") + n;
    throw std::invalid_argument("camera.lens '" + spec.lens + "' is unknown; use one of: " + names);
  }
  if (spec.images_per_turn < 1 || spec.images_per_turn > 360) {
    throw std::invalid_argument("camera.images_per_turn must be in 1..360, got " +
                                std::to_string(spec.images_per_turn));
  }
  if (!(spec.netd_k >= 0) || spec.netd_k > 10) {
    throw std::invalid_argument("camera.netd_k must be in [0, 10] K");
  }
  std::mt19937_64 rng(Mix(seed ^ 0x63616d6572614d64ULL));  // "cameraMd"
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  CameraModel c;
  c.width = 160;
  c.height = 120;
  // fx = (w/2)/tan(hfov/2), with a ±1 % manufacturing tolerance on the focal length.
  const double focal_scale = 1.0 + 0.01 * unit(rng);
  c.fx = 0.5 * c.width / std::tan(0.5 * lens->hfov_deg * kPi / 180.0) * focal_scale;
  c.fy = 0.5 * c.height / std::tan(0.5 * lens->vfov_deg * kPi / 180.0) * focal_scale;
  // Principal point within ±1.5 px of the image centre (pixel centres at integers).
  c.cx = 0.5 * (c.width - 1) + 1.5 * unit(rng);
  c.cy = 0.5 * (c.height - 1) + 1.5 * unit(rng);
  // Radial terms ±15 % around the lens's nominal values, tangential within ±2e-4.
  c.distortion = {lens->k1 * (1.0 + 0.15 * unit(rng)), lens->k2 * (1.0 + 0.15 * unit(rng)),
                  2e-4 * unit(rng), 2e-4 * unit(rng), 0.0};
  // Camera looks along head +x: camera z → head +x, camera x → head −y, camera y → head −z.
  Eigen::Matrix3d R_head_camera_nominal;
  R_head_camera_nominal << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  // Mount misalignment: a rotation of at most 0.5° about a random axis.
  Eigen::Vector3d axis(unit(rng), unit(rng), unit(rng));
  if (axis.norm() < 1e-6) axis = Eigen::Vector3d::UnitZ();
  const double angle = 0.5 * kPi / 180.0 * 0.5 * (1.0 + unit(rng));
  c.T_head_camera.linear() =
      Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix() * R_head_camera_nominal;
  // Mounted 0.12 m above the scanner centre, ±5 mm per axis.
  c.T_head_camera.translation() =
      Eigen::Vector3d(0.005 * unit(rng), 0.005 * unit(rng), 0.12 + 0.005 * unit(rng));
  c.netd_k = spec.netd_k;
  c.noise = spec.noise;
  // Accuracy offset within ±1 K (inside the datasheet's ±2 K).
  c.offset_k = unit(rng);
  c.images_per_turn = spec.images_per_turn;
  return c;
}

double HeadAngle(const CameraModel& camera, int k) {
  if (camera.images_per_turn < 1)
    throw std::invalid_argument("CameraModel.images_per_turn must be >= 1");
  return 2.0 * kPi * static_cast<double>(k) / static_cast<double>(camera.images_per_turn);
}

Eigen::Vector2d ProjectPoint(const CameraModel& camera, const Eigen::Vector3d& p_camera) {
  if (!(p_camera.z() > 0))
    return Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
  const Eigen::Vector2d d =
      Distort(camera.distortion, p_camera.x() / p_camera.z(), p_camera.y() / p_camera.z(), nullptr);
  return {camera.fx * d.x() + camera.cx, camera.fy * d.y() + camera.cy};
}

Eigen::Vector3d PixelRay(const CameraModel& camera, double u, double v) {
  const Eigen::Vector2d target((u - camera.cx) / camera.fx, (v - camera.cy) / camera.fy);
  Eigen::Vector2d x = target;
  for (int iter = 0; iter < 30; ++iter) {
    Eigen::Matrix2d J;
    const Eigen::Vector2d r = Distort(camera.distortion, x.x(), x.y(), &J) - target;
    if (r.squaredNorm() < 1e-28) break;
    x -= J.inverse() * r;
  }
  return Eigen::Vector3d(x.x(), x.y(), 1.0).normalized();
}

double BandRadiance(double celsius) { return Table().Radiance(celsius); }

double BandTemperature(double radiance) { return Table().Temperature(radiance); }

double ApparentTemperature(double surface_c, double emissivity, double reflected_c) {
  const RadianceTable& t = Table();
  return t.Temperature(emissivity * t.Radiance(surface_c) +
                       (1.0 - emissivity) * t.Radiance(reflected_c));
}

namespace {

// The first half of shading a primary hit: emitted radiance ε·B(T_s) (B(T_sky) for a
// miss), the reflection's weight 1 − ε, and either a fixed reflected temperature or
// the specular ray to trace for it.
struct PrimaryShade {
  double emitted = 0.0;
  double reflect_weight = 0.0;
  double reflected_c = 0.0;  // when !trace
  bool trace = false;
  Eigen::Vector3f origin_world = Eigen::Vector3f::Zero(), dir_world = Eigen::Vector3f::Zero();
};

PrimaryShade ShadePrimary(const World& world, const Eigen::Vector3f& origin_world,
                          const Eigen::Vector3f& dir_world, const RayHit& hit,
                          const CameraModel& camera) {
  const RadianceTable& table = Table();
  PrimaryShade shade;
  if (!hit.hit) {
    shade.emitted = table.Radiance(world.SkyTemperature());
    return shade;
  }
  const Surface& surface = world.surfaces().at(hit.surface);
  const Eigen::Vector3f p_world = origin_world + hit.distance * dir_world;
  const double t_surface = world.TemperatureAt(hit.surface, p_world.cast<double>());
  const double emissivity =
      camera.emissivity_override > 0 ? camera.emissivity_override : surface.emissivity;
  shade.emitted = emissivity * table.Radiance(t_surface);
  shade.reflect_weight = 1.0 - emissivity;
  if (shade.reflect_weight <= 0.0) return shade;
  // Diffuse surfaces reflect the room's mean radiant temperature (indoor_c), outside
  // surfaces the outdoor air temperature.
  shade.reflected_c =
      surface.label == SurfaceLabel::kOutside ? world.spec().outdoor_c : world.spec().indoor_c;
  if (surface.glass && camera.reflections) {
    // Specular reflection of the ray about the glass normal (which faces the camera).
    const Eigen::Vector3f n = hit.normal_world;
    shade.trace = true;
    shade.dir_world = (dir_world - 2.0f * dir_world.dot(n) * n).normalized();
    shade.origin_world = p_world + static_cast<float>(kReflectOffset) * n;
  }
  return shade;
}

// Temperature seen by a traced specular ray: the field at its hit (one bounce), or the sky.
double ReflectedTemperature(const World& world, const PrimaryShade& shade, const RayHit& hit) {
  if (!hit.hit) return world.SkyTemperature();
  return world.TemperatureAt(hit.surface,
                             (shade.origin_world + hit.distance * shade.dir_world).cast<double>());
}

// Undistorted camera-frame sub-ray directions of a camera (row-major pixels, n×n
// sub-rays each), cached for the last camera seen: the Newton inverse of the
// distortion is the same for every frame of a camera.
struct RayTable {
  int width = 0, height = 0, n = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
  std::array<double, 5> distortion{};
  std::vector<Eigen::Vector3d> dirs_camera;

  bool Matches(const CameraModel& c) const {
    return width == c.width && height == c.height && n == c.supersample && fx == c.fx &&
           fy == c.fy && cx == c.cx && cy == c.cy && distortion == c.distortion;
  }
};

std::shared_ptr<const RayTable> CameraRays(const CameraModel& camera) {
  static std::mutex mutex;
  static std::shared_ptr<const RayTable> last;
  {
    std::lock_guard<std::mutex> lock(mutex);
    if (last && last->Matches(camera)) return last;
  }
  auto table = std::make_shared<RayTable>();
  table->width = camera.width;
  table->height = camera.height;
  table->n = camera.supersample;
  table->fx = camera.fx;
  table->fy = camera.fy;
  table->cx = camera.cx;
  table->cy = camera.cy;
  table->distortion = camera.distortion;
  const int n = camera.supersample;
  table->dirs_camera.resize(static_cast<std::size_t>(camera.width) *
                            static_cast<std::size_t>(camera.height) *
                            static_cast<std::size_t>(n * n));
  ParallelRows(camera.height, ThreadCount(camera), [&](int v) {
    for (int u = 0; u < camera.width; ++u) {
      for (int j = 0; j < n; ++j) {
        for (int i = 0; i < n; ++i) {
          const double su = u + (i + 0.5) / n - 0.5, sv = v + (j + 0.5) / n - 0.5;
          table
              ->dirs_camera[((static_cast<std::size_t>(v) * static_cast<std::size_t>(camera.width) +
                              static_cast<std::size_t>(u)) *
                                 static_cast<std::size_t>(n) +
                             static_cast<std::size_t>(j)) *
                                static_cast<std::size_t>(n) +
                            static_cast<std::size_t>(i)] = PixelRay(camera, su, sv);
        }
      }
    }
  });
  std::lock_guard<std::mutex> lock(mutex);
  last = table;
  return table;
}

}  // namespace

double ApparentTemperatureOfHit(const World& world, const Eigen::Vector3f& origin_world,
                                const Eigen::Vector3f& dir_world, const RayHit& hit,
                                const CameraModel& camera) {
  const RadianceTable& table = Table();
  const PrimaryShade shade = ShadePrimary(world, origin_world, dir_world, hit, camera);
  double reflected_c = shade.reflected_c;
  if (shade.trace) {
    reflected_c = ReflectedTemperature(
        world, shade,
        world.Intersect(shade.origin_world, shade.dir_world, 0.0f, static_cast<float>(kRayFar)));
  }
  return table.Temperature(shade.emitted + shade.reflect_weight * table.Radiance(reflected_c));
}

std::vector<double> RenderApparent(const World& world, const Eigen::Isometry3d& T_world_camera,
                                   const CameraModel& camera) {
  ValidateCamera(camera);
  const RadianceTable& table = Table();
  const int w = camera.width, h = camera.height, n = camera.supersample;
  const std::size_t per_row = static_cast<std::size_t>(w) * static_cast<std::size_t>(n * n);
  const std::shared_ptr<const RayTable> rays = CameraRays(camera);
  const Eigen::Matrix3d R_world_camera = T_world_camera.linear();
  const Eigen::Vector3f origin_world = T_world_camera.translation().cast<float>();
  std::vector<double> radiance(static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
  ParallelRows(h, ThreadCount(camera), [&](int v) {
    std::vector<Eigen::Vector3f> origins(per_row, origin_world), dirs(per_row);
    for (std::size_t k = 0; k < per_row; ++k) {
      dirs[k] = (R_world_camera * rays->dirs_camera[static_cast<std::size_t>(v) * per_row + k])
                    .normalized()
                    .cast<float>();
    }
    std::vector<RayHit> hits;
    world.IntersectMany(origins, dirs, static_cast<float>(kRayNear), static_cast<float>(kRayFar),
                        &hits);
    // Shade every sub-ray, then trace all specular reflections of the row in one batch.
    std::vector<PrimaryShade> shades(per_row);
    std::vector<std::size_t> traced;
    std::vector<Eigen::Vector3f> reflect_origins, reflect_dirs;
    for (std::size_t k = 0; k < per_row; ++k) {
      shades[k] = ShadePrimary(world, origins[k], dirs[k], hits[k], camera);
      if (shades[k].trace) {
        traced.push_back(k);
        reflect_origins.push_back(shades[k].origin_world);
        reflect_dirs.push_back(shades[k].dir_world);
      }
    }
    std::vector<RayHit> reflect_hits;
    if (!traced.empty()) {
      world.IntersectMany(reflect_origins, reflect_dirs, 0.0f, static_cast<float>(kRayFar),
                          &reflect_hits);
    }
    for (std::size_t t = 0; t < traced.size(); ++t) {
      PrimaryShade& shade = shades[traced[t]];
      shade.reflected_c = ReflectedTemperature(world, shade, reflect_hits[t]);
    }
    for (int u = 0; u < w; ++u) {
      double sum = 0;
      for (int k = 0; k < n * n; ++k) {
        const PrimaryShade& shade = shades[static_cast<std::size_t>(u * n * n + k)];
        sum += shade.emitted;
        if (shade.reflect_weight > 0)
          sum += shade.reflect_weight * table.Radiance(shade.reflected_c);
      }
      radiance[static_cast<std::size_t>(v) * static_cast<std::size_t>(w) +
               static_cast<std::size_t>(u)] = sum / (n * n);
    }
  });
  GaussianBlur(w, h, camera.blur_sigma_px, &radiance);
  for (double& r : radiance) r = BandTemperature(r);
  return radiance;
}

std::uint16_t EncodeOptris(double celsius) {
  if (!std::isfinite(celsius))
    throw std::invalid_argument("EncodeOptris: temperature must be finite");
  return static_cast<std::uint16_t>(std::clamp(std::lround(10.0 * celsius + 1000.0), 0L, 65535L));
}

double DecodeOptris(std::uint16_t raw) { return (static_cast<double>(raw) - 1000.0) / 10.0; }

ThermalFrame ApplySensor(const CameraModel& camera, const std::vector<double>& apparent_c,
                         std::uint64_t seed) {
  ValidateCamera(camera);
  const std::size_t n =
      static_cast<std::size_t>(camera.width) * static_cast<std::size_t>(camera.height);
  if (apparent_c.size() != n) {
    throw std::invalid_argument("ApplySensor: image has " + std::to_string(apparent_c.size()) +
                                " pixels, the camera " + std::to_string(n));
  }
  ThermalFrame frame;
  frame.width = camera.width;
  frame.height = camera.height;
  frame.celsius.resize(n);
  frame.raw.resize(n);
  const std::uint64_t frame_seed = Mix(seed ^ 0x6e65746466726d73ULL);  // "netdfrms"
  for (int v = 0; v < camera.height; ++v) {
    std::mt19937_64 rng(Mix(frame_seed ^ Mix(static_cast<std::uint64_t>(v))));
    std::normal_distribution<double> noise(0.0, camera.netd_k);
    for (int u = 0; u < camera.width; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * static_cast<std::size_t>(camera.width) +
                            static_cast<std::size_t>(u);
      double t = apparent_c[i] + camera.offset_k;
      if (camera.noise && camera.netd_k > 0) t += noise(rng);
      if (!std::isfinite(t)) t = kMinCelsius;
      // 0.1 °C steps, then the −20…100 °C range.
      t = std::clamp(std::round(10.0 * t) / 10.0, kMinCelsius, kMaxCelsius);
      frame.raw[i] = EncodeOptris(t);
      frame.celsius[i] = static_cast<float>(DecodeOptris(frame.raw[i]));
    }
  }
  return frame;
}

ThermalFrame RenderThermal(const World& world, const Eigen::Isometry3d& T_world_camera,
                           const CameraModel& camera, std::uint64_t seed) {
  return ApplySensor(camera, RenderApparent(world, T_world_camera, camera), seed);
}

}  // namespace thermo::sim
