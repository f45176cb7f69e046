// The 3DTK file boundary: axis and unit conversion, poses with 3DTK's Euler
// convention, and the uosr / uos_rrgbt .3d formats (see threedtk.h).
#include "thermo/hw/threedtk.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>

#include "io_util.h"

namespace thermo::hw::threedtk {

using internal::FileError;

namespace {

constexpr double kPi = 3.14159265358979323846;
// Coordinates and pose positions beyond 100 km are refused: no scan reaches
// them, and larger values overflow the float points (1e300 cm would be inf).
constexpr double kMaxCoordinateCm = 1e7;

// A: right-handed z-up metres → 3DTK axes (without the factor 100).
Eigen::Matrix3d AxisMap() {
  Eigen::Matrix3d A;
  A << 0, -1, 0, 0, 0, 1, 1, 0, 0;
  return A;
}

}  // namespace

Eigen::Vector3d ToThreeDtk(const Eigen::Vector3d& p) {
  return Eigen::Vector3d(-100.0 * p.y(), 100.0 * p.z(), 100.0 * p.x());
}

Eigen::Vector3d FromThreeDtk(const Eigen::Vector3d& p_3dtk) {
  return Eigen::Vector3d(p_3dtk.z() / 100.0, -p_3dtk.x() / 100.0, p_3dtk.y() / 100.0);
}

Pose PoseToThreeDtk(const Eigen::Isometry3d& T) {
  const Eigen::Matrix3d A = AxisMap();
  const Eigen::Matrix3d R = A * T.linear() * A.transpose();
  Pose pose;
  pose.position_cm = ToThreeDtk(T.translation());
  // R = Rx(a)·Ry(b)·Rz(c): R(0,2) = sin b, R(1,2) = −sin a cos b, R(2,2) = cos a cos b,
  // R(0,1) = −cos b sin c, R(0,0) = cos b cos c (3DTK EulerToMatrix4).
  const double cb = std::hypot(R(1, 2), R(2, 2));
  const double b = std::atan2(R(0, 2), cb);  // in [−90°, 90°], accurate near ±90°
  double a = 0.0, c = 0.0;
  if (cb > 1e-10) {
    a = std::atan2(-R(1, 2), R(2, 2));
    c = std::atan2(-R(0, 1), R(0, 0));
  } else {  // gimbal lock: cos b = 0, take c = 0 and a from the Rx·Ry part.
    a = std::atan2(R(2, 1), R(1, 1));
  }
  pose.euler_deg = Eigen::Vector3d(a, b, c) * (180.0 / kPi);
  return pose;
}

Eigen::Isometry3d PoseFromThreeDtk(const Pose& pose) {
  const Eigen::Vector3d r = pose.euler_deg * (kPi / 180.0);
  const Eigen::Matrix3d R_3dtk = (Eigen::AngleAxisd(r.x(), Eigen::Vector3d::UnitX()) *
                                  Eigen::AngleAxisd(r.y(), Eigen::Vector3d::UnitY()) *
                                  Eigen::AngleAxisd(r.z(), Eigen::Vector3d::UnitZ()))
                                     .toRotationMatrix();
  const Eigen::Matrix3d A = AxisMap();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = A.transpose() * R_3dtk * A;
  T.translation() = FromThreeDtk(pose.position_cm);
  return T;
}

bool WritePoseFile(const Eigen::Isometry3d& T, const std::filesystem::path& file,
                   std::string* error) {
  const Pose pose = PoseToThreeDtk(T);
  internal::BufferedWriter out(file);
  if (!out.Opened(error)) return false;
  std::string& line = out.line();
  for (int i = 0; i < 3; ++i) {
    internal::AppendNumber(&line, pose.position_cm[i]);
    line += i < 2 ? ' ' : '\n';
  }
  for (int i = 0; i < 3; ++i) {
    internal::AppendNumber(&line, pose.euler_deg[i]);
    line += i < 2 ? ' ' : '\n';
  }
  return out.Close(error);
}

namespace {

// Reads every line of a text file, calling on_line(line_number, fields) for
// each non-empty line; stops at the first false.
template <typename OnLine>
bool ForEachLine(const std::filesystem::path& file, std::string* error, OnLine on_line) {
  std::ifstream in;
  if (!internal::OpenForBinaryReading(file, &in, error)) return false;
  std::string line;
  long long line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    auto fields = internal::SplitFields(line);
    if (fields.empty()) continue;
    if (!on_line(line_number, fields, line)) return false;
  }
  return true;
}

std::string LineError(const std::filesystem::path& file, long long line_number,
                      const std::string& what) {
  return file.string() + ":" + std::to_string(line_number) + ": " + what;
}

}  // namespace

bool ReadPoseFile(const std::filesystem::path& file, Eigen::Isometry3d* T, std::string* error) {
  std::vector<double> values;
  bool ok = ForEachLine(file, error, [&](long long n, const auto& fields, const std::string& line) {
    if (values.size() >= 6 || fields.size() != 3) {
      *error = LineError(file, n,
                         "a 3DTK pose is two lines of three numbers \"x y z\" and "
                         "\"rx ry rz\" (cm, degrees); got '" +
                             line + "'");
      return false;
    }
    for (const auto& f : fields) {
      double v = 0;
      if (!internal::ParseDouble(f, &v)) {
        *error = LineError(file, n, "not a finite number: '" + std::string(f) + "'");
        return false;
      }
      if (values.size() < 3 && std::abs(v) > kMaxCoordinateCm) {
        *error = LineError(file, n, "position " + std::string(f) + " cm is beyond ±1e7 cm");
        return false;
      }
      values.push_back(v);
    }
    return true;
  });
  if (!ok) return false;
  if (values.size() != 6) {
    *error = FileError(file, "a 3DTK pose needs two lines \"x y z\" and \"rx ry rz\"");
    return false;
  }
  Pose pose;
  pose.position_cm = Eigen::Vector3d(values[0], values[1], values[2]);
  pose.euler_deg = Eigen::Vector3d(values[3], values[4], values[5]);
  *T = PoseFromThreeDtk(pose);
  return true;
}

namespace {

// The exact cm value of a float coordinate (float·100 is exact in double).
void AppendCoordinates(std::string* line, const Eigen::Vector3f& p) {
  internal::AppendNumber(line, -100.0 * static_cast<double>(p.y()));
  *line += ' ';
  internal::AppendNumber(line, 100.0 * static_cast<double>(p.z()));
  *line += ' ';
  internal::AppendNumber(line, 100.0 * static_cast<double>(p.x()));
}

bool ParseCoordinates(const std::vector<std::string_view>& fields, Eigen::Vector3f* p) {
  double v[3];
  for (int i = 0; i < 3; ++i)
    if (!internal::ParseDouble(fields[i], &v[i]) || std::abs(v[i]) > kMaxCoordinateCm) return false;
  *p = Eigen::Vector3f(static_cast<float>(v[2] / 100.0), static_cast<float>(-v[0] / 100.0),
                       static_cast<float>(v[1] / 100.0));
  return true;
}

}  // namespace

bool WriteUosr(const ScanFrame& scan, const std::filesystem::path& file, std::string* error) {
  if (scan.reflectance.size() != scan.points_scanner.size()) {
    *error =
        FileError(file, "scan has " + std::to_string(scan.points_scanner.size()) + " points but " +
                            std::to_string(scan.reflectance.size()) + " reflectances");
    return false;
  }
  internal::BufferedWriter out(file);
  if (!out.Opened(error)) return false;
  for (std::size_t i = 0; i < scan.points_scanner.size(); ++i) {
    std::string& line = out.line();
    AppendCoordinates(&line, scan.points_scanner[i]);
    line += ' ';
    internal::AppendNumber(&line, scan.reflectance[i]);
    line += '\n';
    out.FlushLine();
  }
  return out.Close(error);
}

bool ReadUosr(const std::filesystem::path& file, ScanFrame* scan, std::string* error) {
  scan->points_scanner.clear();
  scan->reflectance.clear();
  return ForEachLine(file, error, [&](long long n, const auto& fields, const std::string& line) {
    Eigen::Vector3f p;
    float reflectance = 0;
    if (fields.size() != 4 || !ParseCoordinates(fields, &p) ||
        !internal::ParseFloat(fields[3], &reflectance)) {
      *error = LineError(
          file, n,
          "expected 4 numbers \"x y z reflectance\" (uosr; finite, x y z within ±1e7 cm), "
          "got '" +
              line.substr(0, 120) + "'");
      return false;
    }
    scan->points_scanner.push_back(p);
    scan->reflectance.push_back(reflectance);
    return true;
  });
}

bool WriteUosRrgbt(const std::vector<ColoredPoint>& points, const std::filesystem::path& file,
                   std::string* error) {
  internal::BufferedWriter out(file);
  if (!out.Opened(error)) return false;
  for (const ColoredPoint& point : points) {
    std::string& line = out.line();
    AppendCoordinates(&line, point.p_scanner);
    line += ' ';
    internal::AppendNumber(&line, point.reflectance);
    const bool seen = std::isfinite(point.temperature_c);
    for (int c = 0; c < 3; ++c) {
      line += ' ';
      internal::AppendInt(&line, seen ? point.rgb[c] : 0);
    }
    line += ' ';
    if (seen) {
      internal::AppendNumber(&line, point.temperature_c);
    } else {
      internal::AppendNumber(&line, kUnseenTemperature);
    }
    line += '\n';
    out.FlushLine();
  }
  return out.Close(error);
}

bool ReadUosRrgbt(const std::filesystem::path& file, std::vector<ColoredPoint>* points,
                  std::string* error) {
  points->clear();
  return ForEachLine(file, error, [&](long long n, const auto& fields, const std::string& line) {
    ColoredPoint point;
    bool ok = fields.size() == 8 && ParseCoordinates(fields, &point.p_scanner) &&
              internal::ParseFloat(fields[3], &point.reflectance) &&
              internal::ParseFloat(fields[7], &point.temperature_c);
    for (int c = 0; ok && c < 3; ++c) {
      long long v = 0;
      ok = internal::ParseInt(fields[4 + c], &v) && v >= 0 && v <= 255;
      point.rgb[c] = static_cast<std::uint8_t>(v);
    }
    if (!ok) {
      *error = LineError(file, n,
                         "expected 8 values \"x y z reflectance r g b temperature\" (uos_rrgbt, "
                         "x y z within ±1e7 cm, r g b integers 0..255), got '" +
                             line.substr(0, 120) + "'");
      return false;
    }
    if (point.temperature_c == static_cast<float>(kUnseenTemperature))
      point.temperature_c = std::numeric_limits<float>::quiet_NaN();
    points->push_back(point);
    return true;
  });
}

}  // namespace thermo::hw::threedtk
