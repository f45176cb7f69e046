// An off-screen OpenGL canvas for the report's renders: real OpenGL through
// OSMesa (Mesa's software rasterizer, headless, no display or GPU needed),
// fixed-function pipeline, 8-bit RGB. It draws coloured points, lines and
// filled quads under a projection and model-view matrix and reads the pixels
// back top row first. OpenGL has no text: titles and legends belong in the
// HTML around the images.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace thermo::scenarios {

struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
  bool operator==(const Rgb& o) const { return r == o.r && g == o.g && b == o.b; }
  bool operator!=(const Rgb& o) const { return !(*this == o); }
};

// A column-major 4×4 perspective projection (as gluPerspective): vertical
// field of view fovy_rad, aspect = width / height, 0 < near < far.
Eigen::Matrix4d PerspectiveMatrix(double fovy_rad, double aspect, double near_m, double far_m);

// An orthographic projection (as glOrtho) of the box [left, right] ×
// [bottom, top] × [−far, −near] of eye coordinates onto the clip cube.
Eigen::Matrix4d OrthographicMatrix(double left, double right, double bottom, double top,
                                   double near_m, double far_m);

// The model-view matrix of an eye at `eye` looking at `target` with `up` (as
// gluLookAt). Precondition: eye ≠ target and up not parallel to the view.
Eigen::Matrix4d LookAtMatrix(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                             const Eigen::Vector3d& up);

// Where a point lands on a width × height image under projection · modelview:
// (x, y) in pixels from the top-left corner of the image (pixel (u, v) covers
// [u, u+1) × [v, v+1)). Returns false when the point is behind the eye.
bool ProjectToPixel(const Eigen::Matrix4d& projection, const Eigen::Matrix4d& modelview, int width,
                    int height, const Eigen::Vector3d& p, Eigen::Vector2d* pixel);

class GlCanvas {
 public:
  // An RGB canvas of width × height pixels (1..4096 each). Throws
  // std::invalid_argument on a bad size and std::runtime_error when OSMesa
  // cannot create a context.
  GlCanvas(int width, int height);
  ~GlCanvas();
  GlCanvas(const GlCanvas&) = delete;
  GlCanvas& operator=(const GlCanvas&) = delete;

  int width() const { return width_; }
  int height() const { return height_; }

  // Fills every pixel with `background` and resets the depth buffer.
  void Clear(Rgb background);
  // The matrices that map world coordinates to clip coordinates for the draws
  // that follow (column-major, as OpenGL).
  void SetView(const Eigen::Matrix4d& projection, const Eigen::Matrix4d& modelview);
  // Square points of size_px pixels, one colour per point (sizes must match;
  // throws std::invalid_argument otherwise). depth_test: nearer points win.
  void DrawPoints(const std::vector<Eigen::Vector3f>& points, const std::vector<Rgb>& colours,
                  float size_px, bool depth_test);
  // Line segments between ends[2k] and ends[2k+1] (an odd count throws
  // std::invalid_argument), width_px wide, one colour.
  void DrawLines(const std::vector<Eigen::Vector3d>& ends, Rgb colour, float width_px,
                 bool depth_test);
  // Filled axis-aligned rectangles [x0, x1] × [y0, y1] at z = 0 given as
  // (x0, y0, x1, y1), one colour, no depth test (for 2D charts).
  void DrawRects(const std::vector<Eigen::Vector4d>& rects, Rgb colour);

  // The pixel at column u, row v (row 0 at the top). Precondition: in range.
  Rgb Pixel(int u, int v) const;
  // Writes the canvas as an 8-bit RGB PNG; false with *error when it cannot.
  bool WritePng(const std::filesystem::path& file, std::string* error) const;

 private:
  void MakeCurrent();
  void CheckError(const char* what);

  int width_ = 0, height_ = 0;
  void* context_ = nullptr;           // OSMesaContext
  std::vector<std::uint8_t> buffer_;  // RGBA, row 0 at the bottom
};

}  // namespace thermo::scenarios
