// The simulated world: the room mesh (mesh_builder.h) moved into the world
// frame W, one Embree 3 device and robust, high-quality scene over it, and the
// thermal field. Embree stays behind the PImpl; nothing else in the project
// includes rtcore.h except the raw-Embree benchmark.
#include "thermo/sim/world.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <stdexcept>
#include <string>

#include "mesh_builder.h"
#include "thermo/sim/thermal_field.h"
#include "world_access.h"

namespace thermo::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Collects Embree's error messages (the device callback may fire on any thread).
struct EmbreeErrors {
  std::mutex mutex;
  std::string message;
};

void OnEmbreeError(void* user, RTCError code, const char* text) {
  auto* errors = static_cast<EmbreeErrors*>(user);
  std::lock_guard<std::mutex> lock(errors->mutex);
  if (!errors->message.empty()) errors->message += "; ";
  errors->message += "Embree error " + std::to_string(static_cast<int>(code)) + ": " +
                     (text != nullptr ? text : "(no message)");
}

Eigen::Isometry3d RotZ(double deg) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(deg * kPi / 180.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return T;
}

RayHit ToRayHit(const RTCRayHit& rayhit, const std::vector<std::uint32_t>& triangle_surfaces) {
  RayHit hit;
  if (rayhit.hit.geomID == RTC_INVALID_GEOMETRY_ID) return hit;
  hit.hit = true;
  hit.distance = rayhit.ray.tfar;
  Eigen::Vector3f normal(rayhit.hit.Ng_x, rayhit.hit.Ng_y, rayhit.hit.Ng_z);
  const Eigen::Vector3f dir(rayhit.ray.dir_x, rayhit.ray.dir_y, rayhit.ray.dir_z);
  const float norm = normal.norm();
  if (norm > 0.0f) normal /= norm;
  if (normal.dot(dir) > 0.0f) normal = -normal;
  hit.normal_world = normal;
  hit.surface = triangle_surfaces[rayhit.hit.primID];
  return hit;
}

}  // namespace

const char* ToString(SurfaceLabel label) {
  switch (label) {
    case SurfaceLabel::kNone:
      return "none";
    case SurfaceLabel::kWall:
      return "wall";
    case SurfaceLabel::kFloor:
      return "floor";
    case SurfaceLabel::kCeiling:
      return "ceiling";
    case SurfaceLabel::kGlass:
      return "glass";
    case SurfaceLabel::kFrame:
      return "frame";
    case SurfaceLabel::kSash:
      return "sash";
    case SurfaceLabel::kClutter:
      return "clutter";
    case SurfaceLabel::kHeater:
      return "heater";
    case SurfaceLabel::kOutside:
      return "outside";
  }
  return "?";
}

struct World::Impl {
  explicit Impl(const RoomSpec& room_spec)
      : spec(room_spec), field(room_spec, ThermalFieldParams(), room_spec.seed) {}
  ~Impl() {
    if (scene != nullptr) rtcReleaseScene(scene);
    if (device != nullptr) rtcReleaseDevice(device);
  }

  // Throws with Embree's collected messages if the device reported an error.
  void CheckEmbree(const char* step) {
    const RTCError code = rtcGetDeviceError(device);
    std::lock_guard<std::mutex> lock(errors.mutex);
    if (code != RTC_ERROR_NONE || !errors.message.empty()) {
      throw std::runtime_error(
          std::string("sim::World: Embree failed during ") + step + ": " +
          (errors.message.empty() ? "error code " + std::to_string(code) : errors.message));
    }
  }

  RoomSpec spec;
  ThermalField field;
  Eigen::Isometry3d T_world_room = Eigen::Isometry3d::Identity();
  std::vector<Surface> surfaces;
  std::vector<Eigen::Vector3f> vertices_world;
  std::vector<Eigen::Vector3i> triangles;
  std::vector<std::uint32_t> triangle_surfaces;
  EmbreeErrors errors;
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
};

World::World(const RoomSpec& spec) : impl_(std::make_unique<Impl>(spec)) {
  Impl& impl = *impl_;
  impl.T_world_room = RotZ(spec.yaw_deg);
  internal::Mesh mesh = internal::BuildRoomMesh(spec);
  impl.surfaces = std::move(mesh.surfaces);
  impl.triangles = std::move(mesh.triangles);
  impl.triangle_surfaces = std::move(mesh.triangle_surfaces);
  impl.vertices_world.reserve(mesh.vertices.size());
  for (const Eigen::Vector3d& p_room : mesh.vertices) {
    impl.vertices_world.push_back((impl.T_world_room * p_room).cast<float>());
  }

  impl.device = rtcNewDevice(nullptr);
  if (impl.device == nullptr) {
    throw std::runtime_error("sim::World: rtcNewDevice failed: Embree error " +
                             std::to_string(static_cast<int>(rtcGetDeviceError(nullptr))));
  }
  rtcSetDeviceErrorFunction(impl.device, OnEmbreeError, &impl.errors);
  impl.scene = rtcNewScene(impl.device);
  rtcSetSceneFlags(impl.scene, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(impl.scene, RTC_BUILD_QUALITY_HIGH);
  RTCGeometry geometry = rtcNewGeometry(impl.device, RTC_GEOMETRY_TYPE_TRIANGLE);
  rtcSetGeometryBuildQuality(geometry, RTC_BUILD_QUALITY_HIGH);
  auto* vertex_buffer = static_cast<float*>(
      rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                              3 * sizeof(float), impl.vertices_world.size()));
  auto* index_buffer = static_cast<unsigned*>(
      rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                              3 * sizeof(unsigned), impl.triangles.size()));
  impl.CheckEmbree("buffer allocation");
  for (std::size_t i = 0; i < impl.vertices_world.size(); ++i) {
    for (int k = 0; k < 3; ++k) vertex_buffer[3 * i + k] = impl.vertices_world[i][k];
  }
  for (std::size_t i = 0; i < impl.triangles.size(); ++i) {
    for (int k = 0; k < 3; ++k)
      index_buffer[3 * i + k] = static_cast<unsigned>(impl.triangles[i][k]);
  }
  rtcCommitGeometry(geometry);
  rtcAttachGeometry(impl.scene, geometry);
  rtcReleaseGeometry(geometry);
  rtcCommitScene(impl.scene);
  impl.CheckEmbree("scene build");
}

World::~World() = default;

const RoomSpec& World::spec() const { return impl_->spec; }
const std::vector<Surface>& World::surfaces() const { return impl_->surfaces; }
const std::vector<Eigen::Vector3f>& World::vertices() const { return impl_->vertices_world; }
const std::vector<Eigen::Vector3i>& World::triangles() const { return impl_->triangles; }
const std::vector<std::uint32_t>& World::triangle_surfaces() const {
  return impl_->triangle_surfaces;
}

Eigen::Isometry3d World::T_world_room() const { return impl_->T_world_room; }

Eigen::Isometry3d World::T_world_station(int i) const {
  const auto& stations = impl_->spec.stations;
  if (i < 0 || i >= static_cast<int>(stations.size())) {
    throw std::out_of_range("sim::World::T_world_station: station " + std::to_string(i) +
                            " does not exist (the room has " + std::to_string(stations.size()) +
                            ")");
  }
  Eigen::Isometry3d T_world_station = RotZ(stations[i].yaw_deg);
  T_world_station.translation() = impl_->T_world_room * stations[i].position;
  return T_world_station;
}

RayHit World::Intersect(const Eigen::Vector3f& origin_world, const Eigen::Vector3f& dir_world,
                        float t_near, float t_far) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rayhit;
  internal::FillRayHit(origin_world, dir_world, t_near, t_far, &rayhit);
  rtcIntersect1(impl_->scene, &context, &rayhit);
  return ToRayHit(rayhit, impl_->triangle_surfaces);
}

void World::IntersectMany(const std::vector<Eigen::Vector3f>& origins_world,
                          const std::vector<Eigen::Vector3f>& dirs_world, float t_near, float t_far,
                          std::vector<RayHit>* hits) const {
  if (origins_world.size() != dirs_world.size()) {
    throw std::invalid_argument(
        "sim::World::IntersectMany: " + std::to_string(origins_world.size()) + " origins but " +
        std::to_string(dirs_world.size()) + " directions");
  }
  const std::size_t n = origins_world.size();
  hits->resize(n);
  // Per-thread scratch, reused across calls (the scanner calls this per column).
  thread_local std::vector<RTCRayHit> rayhits;
  rayhits.resize(n);
  for (std::size_t i = 0; i < n; ++i)
    internal::FillRayHit(origins_world[i], dirs_world[i], t_near, t_far, &rayhits[i]);
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  constexpr std::size_t kMaxStream = 1u << 20;  // rtcIntersect1M takes an unsigned count
  for (std::size_t begin = 0; begin < n; begin += kMaxStream) {
    const std::size_t count = std::min(kMaxStream, n - begin);
    rtcIntersect1M(impl_->scene, &context, rayhits.data() + begin, static_cast<unsigned>(count),
                   sizeof(RTCRayHit));
  }
  for (std::size_t i = 0; i < n; ++i) (*hits)[i] = ToRayHit(rayhits[i], impl_->triangle_surfaces);
}

double World::TemperatureAt(std::uint32_t surface, const Eigen::Vector3d& p_world) const {
  if (surface >= impl_->surfaces.size()) {
    throw std::out_of_range("sim::World::TemperatureAt: surface " + std::to_string(surface) +
                            " does not exist (the world has " +
                            std::to_string(impl_->surfaces.size()) + ")");
  }
  return impl_->field.SurfaceTemperature(impl_->surfaces[surface],
                                         impl_->T_world_room.inverse() * p_world);
}

double World::SkyTemperature() const { return impl_->field.SkyTemperature(); }

RTCScene internal::WorldAccess::Scene(const World& world) { return world.impl_->scene; }

}  // namespace thermo::sim
