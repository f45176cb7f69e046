// The report's off-screen OpenGL canvas (see report_canvas.h): an OSMesa
// context rendering into our own RGBA8 buffer (as sim/src/osmesa_renderer.cpp
// does with a float buffer), fixed-function vertex arrays, no blending, no
// anti-aliasing, so every pixel is exactly the colour it was drawn with.
#include "thermo/scenarios/report_canvas.h"

#include <GL/gl.h>
#include <GL/osmesa.h>

#include <Eigen/Geometry>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>

namespace thermo::scenarios {

static_assert(sizeof(Rgb) == 3, "Rgb is handed to glColorPointer as packed bytes");

Eigen::Matrix4d PerspectiveMatrix(double fovy_rad, double aspect, double near_m, double far_m) {
  const double f = 1.0 / std::tan(fovy_rad / 2.0);
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  m(0, 0) = f / aspect;
  m(1, 1) = f;
  m(2, 2) = (far_m + near_m) / (near_m - far_m);
  m(2, 3) = 2.0 * far_m * near_m / (near_m - far_m);
  m(3, 2) = -1.0;
  return m;
}

Eigen::Matrix4d OrthographicMatrix(double left, double right, double bottom, double top,
                                   double near_m, double far_m) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m(0, 0) = 2.0 / (right - left);
  m(1, 1) = 2.0 / (top - bottom);
  m(2, 2) = -2.0 / (far_m - near_m);
  m(0, 3) = -(right + left) / (right - left);
  m(1, 3) = -(top + bottom) / (top - bottom);
  m(2, 3) = -(far_m + near_m) / (far_m - near_m);
  return m;
}

Eigen::Matrix4d LookAtMatrix(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                             const Eigen::Vector3d& up) {
  const Eigen::Vector3d forward = (target - eye).normalized();
  const Eigen::Vector3d side = forward.cross(up).normalized();
  const Eigen::Vector3d true_up = side.cross(forward);
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<1, 3>(0, 0) = side.transpose();
  m.block<1, 3>(1, 0) = true_up.transpose();
  m.block<1, 3>(2, 0) = -forward.transpose();
  m(0, 3) = -side.dot(eye);
  m(1, 3) = -true_up.dot(eye);
  m(2, 3) = forward.dot(eye);
  return m;
}

bool ProjectToPixel(const Eigen::Matrix4d& projection, const Eigen::Matrix4d& modelview, int width,
                    int height, const Eigen::Vector3d& p, Eigen::Vector2d* pixel) {
  const Eigen::Vector4d clip = projection * modelview * p.homogeneous();
  if (!(clip.w() > 0.0)) return false;
  const double x_ndc = clip.x() / clip.w(), y_ndc = clip.y() / clip.w();
  // Window coordinates have their origin at the bottom-left; images at the top-left.
  pixel->x() = (x_ndc + 1.0) / 2.0 * width;
  pixel->y() = height - (y_ndc + 1.0) / 2.0 * height;
  return true;
}

GlCanvas::GlCanvas(int width, int height) : width_(width), height_(height) {
  if (width < 1 || height < 1 || width > 4096 || height > 4096) {
    throw std::invalid_argument("GlCanvas: width and height must be in 1..4096, got " +
                                std::to_string(width) + "x" + std::to_string(height));
  }
  buffer_.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4, 0);
  context_ = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
  if (context_ == nullptr) {
    throw std::runtime_error(
        "GlCanvas: OSMesaCreateContextExt failed (is Mesa's OSMesa, libosmesa6, installed?)");
  }
  MakeCurrent();
}

GlCanvas::~GlCanvas() {
  auto context = static_cast<OSMesaContext>(context_);
  if (OSMesaGetCurrentContext() == context) OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);
  OSMesaDestroyContext(context);
}

void GlCanvas::MakeCurrent() {
  if (!OSMesaMakeCurrent(static_cast<OSMesaContext>(context_), buffer_.data(), GL_UNSIGNED_BYTE,
                         width_, height_)) {
    throw std::runtime_error("GlCanvas: OSMesaMakeCurrent failed for an RGBA8 buffer");
  }
  glViewport(0, 0, width_, height_);
  glDisable(GL_DITHER);
  glDisable(GL_BLEND);
  glDisable(GL_LIGHTING);
  glDisable(GL_CULL_FACE);
  glDisable(GL_POINT_SMOOTH);
  glDisable(GL_LINE_SMOOTH);
  glDepthFunc(GL_LEQUAL);
  glShadeModel(GL_FLAT);
}

void GlCanvas::CheckError(const char* what) {
  glFinish();
  const GLenum error = glGetError();
  if (error != GL_NO_ERROR) {
    throw std::runtime_error(std::string("GlCanvas::") + what + ": OpenGL error " +
                             std::to_string(error));
  }
}

void GlCanvas::Clear(Rgb background) {
  MakeCurrent();
  glClearColor(background.r / 255.0f, background.g / 255.0f, background.b / 255.0f, 1.0f);
  glClearDepth(1.0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  CheckError("Clear");
}

void GlCanvas::SetView(const Eigen::Matrix4d& projection, const Eigen::Matrix4d& modelview) {
  MakeCurrent();
  glMatrixMode(GL_PROJECTION);
  glLoadMatrixd(projection.data());  // Eigen is column-major, as OpenGL
  glMatrixMode(GL_MODELVIEW);
  glLoadMatrixd(modelview.data());
  CheckError("SetView");
}

void GlCanvas::DrawPoints(const std::vector<Eigen::Vector3f>& points,
                          const std::vector<Rgb>& colours, float size_px, bool depth_test) {
  if (points.size() != colours.size()) {
    throw std::invalid_argument("GlCanvas::DrawPoints: " + std::to_string(points.size()) +
                                " points but " + std::to_string(colours.size()) + " colours");
  }
  if (points.empty()) return;
  MakeCurrent();
  if (depth_test) {
    glEnable(GL_DEPTH_TEST);
  } else {
    glDisable(GL_DEPTH_TEST);
  }
  glPointSize(size_px);
  glEnableClientState(GL_VERTEX_ARRAY);
  glEnableClientState(GL_COLOR_ARRAY);
  glVertexPointer(3, GL_FLOAT, sizeof(Eigen::Vector3f), points.data());
  glColorPointer(3, GL_UNSIGNED_BYTE, sizeof(Rgb), colours.data());
  glDrawArrays(GL_POINTS, 0, static_cast<GLsizei>(points.size()));
  glDisableClientState(GL_COLOR_ARRAY);
  glDisableClientState(GL_VERTEX_ARRAY);
  CheckError("DrawPoints");
}

void GlCanvas::DrawLines(const std::vector<Eigen::Vector3d>& ends, Rgb colour, float width_px,
                         bool depth_test) {
  if (ends.size() % 2 != 0) {
    throw std::invalid_argument(
        "GlCanvas::DrawLines: an even number of segment ends is needed, got " +
        std::to_string(ends.size()));
  }
  if (ends.empty()) return;
  MakeCurrent();
  if (depth_test) {
    glEnable(GL_DEPTH_TEST);
  } else {
    glDisable(GL_DEPTH_TEST);
  }
  glLineWidth(width_px);
  glColor3ub(colour.r, colour.g, colour.b);
  glEnableClientState(GL_VERTEX_ARRAY);
  glVertexPointer(3, GL_DOUBLE, sizeof(Eigen::Vector3d), ends.data());
  glDrawArrays(GL_LINES, 0, static_cast<GLsizei>(ends.size()));
  glDisableClientState(GL_VERTEX_ARRAY);
  CheckError("DrawLines");
}

void GlCanvas::DrawRects(const std::vector<Eigen::Vector4d>& rects, Rgb colour) {
  if (rects.empty()) return;
  MakeCurrent();
  glDisable(GL_DEPTH_TEST);
  glColor3ub(colour.r, colour.g, colour.b);
  std::vector<double> corners;
  corners.reserve(rects.size() * 12);
  for (const Eigen::Vector4d& r : rects) {
    const double quad[12] = {r[0], r[1], 0, r[2], r[1], 0, r[2], r[3], 0, r[0], r[3], 0};
    corners.insert(corners.end(), quad, quad + 12);
  }
  glEnableClientState(GL_VERTEX_ARRAY);
  glVertexPointer(3, GL_DOUBLE, 0, corners.data());
  glDrawArrays(GL_QUADS, 0, static_cast<GLsizei>(rects.size() * 4));
  glDisableClientState(GL_VERTEX_ARRAY);
  CheckError("DrawRects");
}

Rgb GlCanvas::Pixel(int u, int v) const {
  const std::size_t row = static_cast<std::size_t>(height_ - 1 - v);
  const std::uint8_t* p =
      &buffer_[(row * static_cast<std::size_t>(width_) + static_cast<std::size_t>(u)) * 4];
  return Rgb{p[0], p[1], p[2]};
}

bool GlCanvas::WritePng(const std::filesystem::path& file, std::string* error) const {
  cv::Mat image(height_, width_, CV_8UC3);
  for (int v = 0; v < height_; ++v) {
    for (int u = 0; u < width_; ++u) {
      const Rgb c = Pixel(u, v);
      image.at<cv::Vec3b>(v, u) = cv::Vec3b(c.b, c.g, c.r);
    }
  }
  std::error_code ec;
  if (file.has_parent_path()) std::filesystem::create_directories(file.parent_path(), ec);
  // Write beside the target, then rename: an interrupted report leaves no half PNG.
  const std::filesystem::path temporary = file.string() + ".tmp.png";
  bool written = false;
  try {
    written = cv::imwrite(temporary.string(), image, {cv::IMWRITE_PNG_COMPRESSION, 9});
  } catch (const cv::Exception& e) {
    *error = file.string() + ": cannot write PNG: " + e.what();
    return false;
  }
  if (!written) {
    *error = file.string() + ": cannot write PNG (is the folder writable?)";
    return false;
  }
  std::filesystem::rename(temporary, file, ec);
  if (ec) {
    *error = file.string() + ": cannot rename the PNG into place: " + ec.message();
    return false;
  }
  return true;
}

}  // namespace thermo::scenarios
