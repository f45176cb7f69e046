// Small PNG plots for reports, drawn with OpenCV (no fonts or network needed).
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace thermo::scenarios {

struct ScatterSeries {
  std::string name;
  std::vector<double> x, y;
  unsigned char r = 0, g = 0, b = 0;
};

// A log-log scatter plot (non-positive values are left out) with axis labels,
// decade ticks and a legend. Returns false with *error when the file cannot be written.
bool WriteLogLogScatter(const std::vector<ScatterSeries>& series, const std::string& title,
                        const std::string& x_label, const std::string& y_label,
                        const std::filesystem::path& file, std::string* error);

// A reliability diagram of the label posteriors: one bar per confidence bin
// (its accuracy; bins as in summary.json labels.reliability: lo, hi, count,
// mean_confidence, accuracy), a dot at the bin's mean confidence, the diagonal
// of perfect calibration, and the window count of each bin along the bottom.
// Empty bins draw nothing. Returns false with *error when the file cannot be written.
bool WriteReliabilityDiagram(const nlohmann::json& reliability, double ece,
                             const std::filesystem::path& file, std::string* error);

// One curve of WriteCurvePlot: y over x with a shaded band [lo, hi] (lo/hi
// empty = no band); dashed draws the line in dashes. NaN points are skipped.
struct CurveSeries {
  std::string name;
  std::vector<double> x, y, lo, hi;
  unsigned char r = 0, g = 0, b = 0;
  bool dashed = false;
};

// Curves on linear axes with axis labels, ticks and a legend; the y range is
// [0, 1] when unit_range (rates), else the data's; a dotted horizontal
// reference line at reference_y unless it is NaN. Returns false with *error
// when the file cannot be written.
bool WriteCurvePlot(const std::vector<CurveSeries>& series, const std::string& title,
                    const std::string& x_label, const std::string& y_label, bool unit_range,
                    double reference_y, const std::filesystem::path& file, std::string* error);

}  // namespace thermo::scenarios
