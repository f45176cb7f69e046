// Plots for reports: log-log scatter plots, the reliability diagram and curves with bands.
#include "thermo/scenarios/plots.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace thermo::scenarios {

namespace {

// The data range of the curves' x and of their y, lo and hi.
void CurveExtent(const std::vector<CurveSeries>& series, double* x0, double* x1, double* y0,
                 double* y1) {
  *x0 = *y0 = std::numeric_limits<double>::infinity();
  *x1 = *y1 = -*x0;
  for (const CurveSeries& s : series) {
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      *x0 = std::min(*x0, s.x[i]);
      *x1 = std::max(*x1, s.x[i]);
      for (const std::vector<double>* v : {&s.y, &s.lo, &s.hi}) {
        if (i >= v->size() || !std::isfinite((*v)[i])) continue;
        *y0 = std::min(*y0, (*v)[i]);
        *y1 = std::max(*y1, (*v)[i]);
      }
    }
  }
  if (!std::isfinite(*x0)) *x0 = 0, *x1 = 1, *y0 = 0, *y1 = 1;
  if (*x1 <= *x0) *x0 -= 0.5, *x1 += 0.5;
  if (*y1 <= *y0) *y0 -= 0.5, *y1 += 0.5;
}

// A colour between c and white (t = 0: c, 1: white).
cv::Scalar Lighter(const cv::Scalar& c, double t) {
  return cv::Scalar(c[0] + (255 - c[0]) * t, c[1] + (255 - c[1]) * t, c[2] + (255 - c[2]) * t);
}

// Draws the segment a→b in dashes of about 8 px.
void DashedLine(cv::Mat* image, cv::Point2d a, cv::Point2d b, const cv::Scalar& colour) {
  const double length = std::hypot(b.x - a.x, b.y - a.y);
  const int dashes = std::max(1, static_cast<int>(length / 8.0));
  for (int k = 0; k < dashes; k += 2) {
    const double t0 = static_cast<double>(k) / dashes, t1 = std::min(1.0, (k + 1.0) / dashes);
    cv::line(*image, a + (b - a) * t0, a + (b - a) * t1, colour, 2, cv::LINE_AA);
  }
}

// The shaded bands (blended, so overlaps stay visible) and the lines.
template <typename PX, typename PY>
void DrawCurves(const std::vector<CurveSeries>& series, PX px, PY py, cv::Mat* image) {
  for (const CurveSeries& s : series) {
    const cv::Scalar colour(s.b, s.g, s.r);
    cv::Mat band = image->clone();
    for (std::size_t i = 0; i + 1 < s.x.size(); ++i) {
      if (i + 1 >= s.lo.size() || i + 1 >= s.hi.size()) break;
      const double v[4] = {s.lo[i], s.hi[i], s.lo[i + 1], s.hi[i + 1]};
      if (!std::all_of(v, v + 4, [](double d) { return std::isfinite(d); })) continue;
      const std::vector<cv::Point> quad = {{px(s.x[i]), py(s.lo[i])},
                                           {px(s.x[i]), py(s.hi[i])},
                                           {px(s.x[i + 1]), py(s.hi[i + 1])},
                                           {px(s.x[i + 1]), py(s.lo[i + 1])}};
      cv::fillConvexPoly(band, quad, Lighter(colour, 0.6), cv::LINE_AA);
    }
    cv::addWeighted(band, 0.45, *image, 0.55, 0.0, *image);
  }
  for (const CurveSeries& s : series) {
    const cv::Scalar colour(s.b, s.g, s.r);
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.y[i])) continue;
      const cv::Point2d p(px(s.x[i]), py(s.y[i]));
      cv::circle(*image, p, 4, colour, cv::FILLED, cv::LINE_AA);
      if (i + 1 >= s.y.size() || !std::isfinite(s.y[i + 1])) continue;
      const cv::Point2d q(px(s.x[i + 1]), py(s.y[i + 1]));
      if (s.dashed) {
        DashedLine(image, p, q, colour);
      } else {
        cv::line(*image, p, q, colour, 2, cv::LINE_AA);
      }
    }
  }
}

// The frame of a plot with the given margins, its title above, the x label
// below and the y label rotated along the left edge (the scatter and curve
// plots' layout).
void DrawFrame(cv::Mat* image, int left, int top, int right, int bottom, const std::string& title,
               const std::string& x_label, const std::string& y_label) {
  const cv::Scalar black(0, 0, 0);
  const int font = cv::FONT_HERSHEY_SIMPLEX;
  const int width = image->cols, height = image->rows;
  cv::rectangle(*image, {left, top}, {width - right, height - bottom}, black);
  cv::putText(*image, title, {left, top - 14}, font, 0.55, black);
  cv::putText(*image, x_label, {left + 120, height - 15}, font, 0.5, black);
  cv::Mat label_image(24, height - top - bottom, CV_8UC3, cv::Scalar(255, 255, 255));
  cv::putText(label_image, y_label, {10, 17}, font, 0.5, black);
  cv::rotate(label_image, label_image, cv::ROTATE_90_COUNTERCLOCKWISE);
  label_image.copyTo((*image)(cv::Rect(8, top, label_image.cols, label_image.rows)));
}

bool WritePng(const cv::Mat& image, const std::filesystem::path& file, std::string* error) {
  std::error_code ec;
  if (file.has_parent_path()) std::filesystem::create_directories(file.parent_path(), ec);
  if (!cv::imwrite(file.string(), image)) {
    *error = file.string() + ": cannot write PNG";
    return false;
  }
  return true;
}

}  // namespace

bool WriteLogLogScatter(const std::vector<ScatterSeries>& series, const std::string& title,
                        const std::string& x_label, const std::string& y_label,
                        const std::filesystem::path& file, std::string* error) {
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  for (const ScatterSeries& s : series) {
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (s.x[i] <= 0.0 || s.y[i] <= 0.0) continue;
      x0 = std::min(x0, std::log10(s.x[i]));
      x1 = std::max(x1, std::log10(s.x[i]));
      y0 = std::min(y0, std::log10(s.y[i]));
      y1 = std::max(y1, std::log10(s.y[i]));
    }
  }
  if (!std::isfinite(x0)) x0 = -2, x1 = 1, y0 = -2, y1 = 1;
  x0 = std::floor(x0), x1 = std::max(std::ceil(x1), x0 + 1);
  y0 = std::floor(y0), y1 = std::max(std::ceil(y1), y0 + 1);

  const int width = 720, height = 520, left = 80, right = 170, top = 40, bottom = 60;
  cv::Mat image(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  auto px = [&](double lx) { return left + (lx - x0) / (x1 - x0) * (width - left - right); };
  auto py = [&](double ly) {
    return height - bottom - (ly - y0) / (y1 - y0) * (height - top - bottom);
  };
  const cv::Scalar black(0, 0, 0), grey(210, 210, 210);
  const int font = cv::FONT_HERSHEY_SIMPLEX;
  for (double d = x0; d <= x1 + 1e-9; d += 1.0) {
    cv::line(image, {int(px(d)), top}, {int(px(d)), height - bottom}, grey);
    cv::putText(image, "1e" + std::to_string(int(d)), {int(px(d)) - 14, height - bottom + 20}, font,
                0.45, black);
  }
  for (double d = y0; d <= y1 + 1e-9; d += 1.0) {
    cv::line(image, {left, int(py(d))}, {width - right, int(py(d))}, grey);
    cv::putText(image, "1e" + std::to_string(int(d)), {left - 45, int(py(d)) + 5}, font, 0.45,
                black);
  }
  DrawFrame(&image, left, top, right, bottom, title, x_label, y_label);
  for (std::size_t k = 0; k < series.size(); ++k) {
    const ScatterSeries& s = series[k];
    const cv::Scalar colour(s.b, s.g, s.r);
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (s.x[i] <= 0.0 || s.y[i] <= 0.0) continue;
      cv::circle(image, {int(px(std::log10(s.x[i]))), int(py(std::log10(s.y[i])))}, 4, colour,
                 cv::FILLED, cv::LINE_AA);
    }
    const int ly = top + 20 + static_cast<int>(k) * 22;
    cv::circle(image, {width - right + 20, ly - 4}, 5, colour, cv::FILLED, cv::LINE_AA);
    cv::putText(image, s.name, {width - right + 32, ly}, font, 0.5, black);
  }
  std::error_code ec;
  if (file.has_parent_path()) std::filesystem::create_directories(file.parent_path(), ec);
  if (!cv::imwrite(file.string(), image)) {
    *error = file.string() + ": cannot write PNG";
    return false;
  }
  return true;
}

bool WriteReliabilityDiagram(const nlohmann::json& reliability, double ece,
                             const std::filesystem::path& file, std::string* error) {
  const int width = 560, height = 560, left = 70, right = 30, top = 50, bottom = 80;
  cv::Mat image(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  auto px = [&](double x) { return static_cast<int>(left + x * (width - left - right)); };
  auto py = [&](double y) {
    return static_cast<int>(height - bottom - y * (height - top - bottom));
  };
  const cv::Scalar black(0, 0, 0), grey(210, 210, 210), bar(200, 140, 60), dot(40, 40, 200);
  const int font = cv::FONT_HERSHEY_SIMPLEX;
  for (int k = 0; k <= 10; k += 2) {
    const double v = k / 10.0;
    char label[8];
    std::snprintf(label, sizeof label, "%.1f", v);
    cv::line(image, {px(v), top}, {px(v), height - bottom}, grey);
    cv::line(image, {left, py(v)}, {width - right, py(v)}, grey);
    cv::putText(image, label, {px(v) - 12, height - bottom + 18}, font, 0.42, black);
    cv::putText(image, label, {left - 34, py(v) + 5}, font, 0.42, black);
  }
  if (reliability.is_array()) {
    for (const nlohmann::json& b : reliability) {
      const int count = b.value("count", 0);
      if (count <= 0) continue;
      const double lo = b.value("lo", 0.0), hi = b.value("hi", 0.0);
      const double accuracy = b.value("accuracy", 0.0), conf = b.value("mean_confidence", 0.0);
      cv::rectangle(image, {px(lo) + 2, py(accuracy)}, {px(hi) - 2, py(0.0)}, bar, cv::FILLED);
      cv::rectangle(image, {px(lo) + 2, py(accuracy)}, {px(hi) - 2, py(0.0)}, black);
      cv::circle(image, {px(conf), py(accuracy)}, 4, dot, cv::FILLED, cv::LINE_AA);
      cv::putText(image, std::to_string(count), {px(lo) + 4, height - bottom + 36}, font, 0.38,
                  black);
    }
  }
  cv::line(image, {px(0), py(0)}, {px(1), py(1)}, black, 1, cv::LINE_AA);
  cv::rectangle(image, {left, top}, {width - right, height - bottom}, black);
  char title[96];
  std::snprintf(title, sizeof title, "Label reliability (ECE %.3f)", ece);
  cv::putText(image, title, {left, top - 18}, font, 0.55, black);
  cv::putText(image, "confidence (predicted label's probability); windows per bin below",
              {left - 20, height - 12}, font, 0.42, black);
  cv::Mat label_image(24, height - top - bottom, CV_8UC3, cv::Scalar(255, 255, 255));
  cv::putText(label_image, "accuracy", {10, 17}, font, 0.5, black);
  cv::rotate(label_image, label_image, cv::ROTATE_90_COUNTERCLOCKWISE);
  label_image.copyTo(image(cv::Rect(4, top, label_image.cols, label_image.rows)));
  std::error_code ec;
  if (file.has_parent_path()) std::filesystem::create_directories(file.parent_path(), ec);
  if (!cv::imwrite(file.string(), image)) {
    *error = file.string() + ": cannot write PNG";
    return false;
  }
  return true;
}

bool WriteCurvePlot(const std::vector<CurveSeries>& series, const std::string& title,
                    const std::string& x_label, const std::string& y_label, bool unit_range,
                    double reference_y, const std::filesystem::path& file, std::string* error) {
  double x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  CurveExtent(series, &x0, &x1, &y0, &y1);
  if (unit_range) y0 = 0.0, y1 = 1.0;
  const int width = 780, height = 520, left = 100, right = 210, top = 40, bottom = 60;
  cv::Mat image(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  auto px = [&](double x) {
    return static_cast<int>(left + (x - x0) / (x1 - x0) * (width - left - right));
  };
  auto py = [&](double y) {
    return static_cast<int>(height - bottom - (y - y0) / (y1 - y0) * (height - top - bottom));
  };
  const cv::Scalar black(0, 0, 0), grey(210, 210, 210);
  const int font = cv::FONT_HERSHEY_SIMPLEX;
  char label[32];
  for (int k = 0; k <= 5; ++k) {
    const double x = x0 + (x1 - x0) * k / 5.0, y = y0 + (y1 - y0) * k / 5.0;
    cv::line(image, {px(x), top}, {px(x), height - bottom}, grey);
    cv::line(image, {left, py(y)}, {width - right, py(y)}, grey);
    std::snprintf(label, sizeof label, "%.3g", x);
    cv::putText(image, label, {px(x) - 14, height - bottom + 20}, font, 0.42, black);
    std::snprintf(label, sizeof label, "%.3g", y);
    cv::putText(image, label, {left - 56, py(y) + 5}, font, 0.42, black);
  }
  DrawCurves(series, px, py, &image);
  if (std::isfinite(reference_y) && reference_y >= y0 && reference_y <= y1) {
    for (int x = left; x < width - right; x += 6)
      cv::line(image, {x, py(reference_y)}, {x + 2, py(reference_y)}, black, 1);
  }
  DrawFrame(&image, left, top, right, bottom, title, x_label, y_label);
  for (std::size_t k = 0; k < series.size(); ++k) {
    const int ly = top + 20 + static_cast<int>(k) * 22;
    const cv::Scalar colour(series[k].b, series[k].g, series[k].r);
    if (series[k].dashed) {
      DashedLine(&image, cv::Point2d(width - right + 12, ly - 4),
                 cv::Point2d(width - right + 36, ly - 4), colour);
    } else {
      cv::line(image, {width - right + 12, ly - 4}, {width - right + 30, ly - 4}, colour, 2);
    }
    cv::putText(image, series[k].name, {width - right + 40, ly}, font, 0.45, black);
  }
  return WritePng(image, file, error);
}

}  // namespace thermo::scenarios
