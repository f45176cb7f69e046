// OpenGL rasterization of the World through OSMesa (see osmesa_renderer.h).
// Fixed-function pipeline: vertex arrays with one colour per corner carrying
// (triangle index, barycentric b0, b1), a projection matrix built from the
// OpenCV intrinsics so that pixel (u, v) centres coincide with OpenCV's, and a
// float RGBA buffer read back directly (OSMesa renders into our memory).
#include "thermo/sim/osmesa_renderer.h"

#include <GL/gl.h>
#include <GL/osmesa.h>

#include <cmath>
#include <stdexcept>
#include <string>

namespace thermo::sim {

namespace {

// The GL projection of the OpenCV intrinsics for a w × h window: OpenCV pixel
// u (centres at integers) is GL window x = u + 0.5; image row v is window
// y = h − v − 0.5 (GL's origin is at the bottom); depth from near_m to far_m.
Eigen::Matrix4d GlProjection(const CameraModel& camera, int width, int height,
                             const OsmesaOptions& options) {
  const double w = width, h = height, n = options.near_m, f = options.far_m;
  Eigen::Matrix4d projection = Eigen::Matrix4d::Zero();
  projection(0, 0) = 2.0 * camera.fx / w;
  projection(0, 2) = 1.0 - 2.0 * (camera.cx + 0.5) / w;
  projection(1, 1) = 2.0 * camera.fy / h;
  projection(1, 2) = 2.0 * (camera.cy + 0.5) / h - 1.0;
  projection(2, 2) = -(f + n) / (f - n);
  projection(2, 3) = -2.0 * f * n / (f - n);
  projection(3, 2) = -1.0;
  return projection;
}

// The GL modelview of a camera pose: eye frame = camera frame with y and z flipped.
Eigen::Matrix4d GlModelview(const Eigen::Isometry3d& T_world_camera) {
  Eigen::Matrix4d flip = Eigen::Matrix4d::Identity();
  flip(1, 1) = -1.0;
  flip(2, 2) = -1.0;
  return flip * T_world_camera.inverse().matrix();
}

}  // namespace

struct OsmesaRenderer::Impl {
  int width = 0, height = 0;
  OsmesaOptions options;
  OSMesaContext context = nullptr;
  std::vector<float> buffer;  // RGBA32F, row 0 at the bottom (OSMESA_Y_UP)
  // Expanded per-triangle vertex and colour arrays, rebuilt when the world changes.
  const World* world = nullptr;
  std::vector<float> positions, colours;

  ~Impl() {
    if (context == nullptr) return;
    if (OSMesaGetCurrentContext() == context) OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);
    OSMesaDestroyContext(context);
  }

  // Three vertices per triangle with colour (encoded index, b0, b1).
  void Upload(const World& w) {
    if (world == &w && !positions.empty()) return;
    world = &w;
    const auto& vertices = w.vertices();
    const auto& triangles = w.triangles();
    const double scale = static_cast<double>(triangles.size()) + 1.0;
    positions.assign(triangles.size() * 9, 0.0f);
    colours.assign(triangles.size() * 12, 0.0f);
    for (std::size_t t = 0; t < triangles.size(); ++t) {
      const auto code = static_cast<float>((static_cast<double>(t) + 1.0) / scale);
      for (int k = 0; k < 3; ++k) {
        const int index = triangles[t][k];
        if (index < 0 || static_cast<std::size_t>(index) >= vertices.size()) {
          throw std::runtime_error("OsmesaRenderer: triangle " + std::to_string(t) +
                                   " refers to a missing vertex");
        }
        const Eigen::Vector3f& p = vertices[static_cast<std::size_t>(index)];
        for (int c = 0; c < 3; ++c) positions[t * 9 + static_cast<std::size_t>(k * 3 + c)] = p[c];
        float* colour = &colours[t * 12 + static_cast<std::size_t>(k * 4)];
        colour[0] = code;
        colour[1] = k == 0 ? 1.0f : 0.0f;
        colour[2] = k == 1 ? 1.0f : 0.0f;
        colour[3] = 1.0f;
      }
    }
  }

  // Rasterizes the uploaded arrays into buffer with depth test and smooth
  // colours, no dithering, blending, lighting or culling; throws on a GL error.
  void Draw(const Eigen::Matrix4d& projection, const Eigen::Matrix4d& modelview) {
    glViewport(0, 0, width, height);
    glDisable(GL_DITHER);
    glDisable(GL_BLEND);
    glDisable(GL_LIGHTING);
    glDisable(GL_CULL_FACE);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glShadeModel(GL_SMOOTH);
    glHint(GL_PERSPECTIVE_CORRECTION_HINT, GL_NICEST);
    glClearColor(0.0f, 0.0f, 0.0f, 0.0f);
    glClearDepth(1.0);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glMatrixMode(GL_PROJECTION);
    glLoadMatrixd(projection.data());  // Eigen is column-major, as OpenGL
    glMatrixMode(GL_MODELVIEW);
    glLoadMatrixd(modelview.data());
    glEnableClientState(GL_VERTEX_ARRAY);
    glEnableClientState(GL_COLOR_ARRAY);
    glVertexPointer(3, GL_FLOAT, 0, positions.data());
    glColorPointer(4, GL_FLOAT, 0, colours.data());
    glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(positions.size() / 3));
    glDisableClientState(GL_COLOR_ARRAY);
    glDisableClientState(GL_VERTEX_ARRAY);
    glFinish();
    const GLenum error = glGetError();
    if (error != GL_NO_ERROR) {
      throw std::runtime_error("OsmesaRenderer: OpenGL error " + std::to_string(error));
    }
  }

  // The frame decoded from buffer: per pixel the triangle (index code) and
  // its barycentric point, then surface, depth, point and apparent
  // temperature; pixels without a triangle keep the sky.
  RasterFrame ReadBack(const World& world, const Eigen::Isometry3d& T_world_camera,
                       const CameraModel& camera) const {
    RasterFrame frame;
    frame.width = width;
    frame.height = height;
    const std::size_t pixels = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
    frame.celsius.assign(pixels, world.SkyTemperature());
    frame.triangle.assign(pixels, -1);
    frame.surface.assign(pixels, -1);
    frame.depth_m.assign(pixels, 0.0f);
    frame.p_world.assign(pixels, Eigen::Vector3f::Zero());
    const auto& vertices = world.vertices();
    const auto& triangles = world.triangles();
    const auto& triangle_surfaces = world.triangle_surfaces();
    const double scale = static_cast<double>(triangles.size()) + 1.0;
    const Eigen::Vector3f origin_world = T_world_camera.translation().cast<float>();
    const Eigen::Isometry3d T_camera_world = T_world_camera.inverse();
    for (int row = 0; row < height; ++row) {
      const int v = height - 1 - row;
      for (int u = 0; u < width; ++u) {
        const float* rgba =
            &buffer[(static_cast<std::size_t>(row) * static_cast<std::size_t>(width) +
                     static_cast<std::size_t>(u)) *
                    4];
        const long code = std::lround(static_cast<double>(rgba[0]) * scale) - 1;
        if (code < 0 || static_cast<std::size_t>(code) >= triangles.size()) continue;
        const auto t = static_cast<std::size_t>(code);
        const Eigen::Vector3i& tri = triangles[t];
        const Eigen::Vector3f& a = vertices[static_cast<std::size_t>(tri[0])];
        const Eigen::Vector3f& b = vertices[static_cast<std::size_t>(tri[1])];
        const Eigen::Vector3f& c = vertices[static_cast<std::size_t>(tri[2])];
        const float b0 = rgba[1], b1 = rgba[2];
        const Eigen::Vector3f p_world = b0 * a + b1 * b + (1.0f - b0 - b1) * c;
        const std::size_t i = static_cast<std::size_t>(v) * static_cast<std::size_t>(width) +
                              static_cast<std::size_t>(u);
        RayHit hit;
        hit.hit = true;
        const Eigen::Vector3f to_point = p_world - origin_world;
        hit.distance = to_point.norm();
        const Eigen::Vector3f dir_world = to_point / std::max(hit.distance, 1e-9f);
        Eigen::Vector3f normal = (b - a).cross(c - a);
        normal /= std::max(normal.norm(), 1e-20f);
        hit.normal_world = normal.dot(dir_world) > 0 ? -normal : normal;
        hit.surface = triangle_surfaces[t];
        frame.triangle[i] = static_cast<std::int32_t>(t);
        frame.surface[i] = static_cast<std::int32_t>(hit.surface);
        frame.p_world[i] = p_world;
        frame.depth_m[i] = static_cast<float>((T_camera_world * p_world.cast<double>()).z());
        frame.celsius[i] = ApparentTemperatureOfHit(world, origin_world, dir_world, hit, camera);
      }
    }
    return frame;
  }
};

OsmesaRenderer::OsmesaRenderer(int width, int height, const OsmesaOptions& options)
    : impl_(std::make_unique<Impl>()) {
  if (width < 1 || height < 1 || width > 4096 || height > 4096) {
    throw std::invalid_argument("OsmesaRenderer: width and height must be in 1..4096, got " +
                                std::to_string(width) + "x" + std::to_string(height));
  }
  if (!(options.near_m > 0) || !(options.far_m > options.near_m)) {
    throw std::invalid_argument("OsmesaOptions: need 0 < near_m < far_m");
  }
  impl_->width = width;
  impl_->height = height;
  impl_->options = options;
  impl_->buffer.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4,
                       0.0f);
  impl_->context = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
  if (impl_->context == nullptr) {
    throw std::runtime_error(
        "OsmesaRenderer: OSMesaCreateContextExt failed (is Mesa's OSMesa installed?)");
  }
}

OsmesaRenderer::~OsmesaRenderer() = default;

RasterFrame OsmesaRenderer::Render(const World& world, const Eigen::Isometry3d& T_world_camera,
                                   const CameraModel& camera) {
  Impl& m = *impl_;
  if (camera.width != m.width || camera.height != m.height) {
    throw std::invalid_argument("OsmesaRenderer::Render: camera is " +
                                std::to_string(camera.width) + "x" + std::to_string(camera.height) +
                                " but the renderer " + std::to_string(m.width) + "x" +
                                std::to_string(m.height));
  }
  if (!(camera.fx > 0) || !(camera.fy > 0)) {
    throw std::invalid_argument("OsmesaRenderer::Render: camera fx and fy must be > 0");
  }
  if (!OSMesaMakeCurrent(m.context, m.buffer.data(), GL_FLOAT, m.width, m.height)) {
    throw std::runtime_error("OsmesaRenderer: OSMesaMakeCurrent failed for a float RGBA buffer");
  }
  m.Upload(world);
  m.Draw(GlProjection(camera, m.width, m.height, m.options), GlModelview(T_world_camera));
  return m.ReadBack(world, T_world_camera, camera);
}

}  // namespace thermo::sim
