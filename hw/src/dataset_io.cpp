// Reading and writing the dataset folder (docs/file-formats.md): dataset.yaml,
// scans/ (3DTK uosr .3d, .pose, binary PLY in frame D), thermal/ (Optris
// 16-bit PNG, per-frame YAML, 8-bit previews), calibration/camera.yaml, and the
// mapped cloud PLY. Every YAML file goes through cv::FileStorage.
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string_view>
#include <system_error>

#include "io_util.h"
#include "thermo/hw/dataset.h"
#include "thermo/hw/palette.h"
#include "thermo/hw/threedtk.h"
#include "thermo/hw/version.h"

namespace thermo::hw {

namespace fs = std::filesystem;
using internal::FileError;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr const char* kFormat = "thermo-dataset/1";
constexpr const char* kEncoding = "optris-raw16";
// The largest thermal image side read (thermal cameras have at most about 1k
// pixels a side); PNGs are checked against it before they are decoded.
constexpr int kMaxImageSide = 4096;
// The largest magnitude of a distortion coefficient (real lenses: below 1).
constexpr double kMaxDistortion = 10.0;

const std::vector<std::pair<std::string, std::string>>& ScanPlyProperties() {
  static const std::vector<std::pair<std::string, std::string>> kProperties = {
      {"float", "x"},           {"float", "y"},  {"float", "z"},
      {"float", "reflectance"}, {"uint", "row"}, {"uint", "column"}};
  return kProperties;
}

const std::vector<std::pair<std::string, std::string>>& MappedPlyProperties() {
  static const std::vector<std::pair<std::string, std::string>> kProperties = {
      {"float", "x"},           {"float", "y"},           {"float", "z"},
      {"float", "temperature"}, {"float", "reflectance"}, {"uchar", "seen"}};
  return kProperties;
}

// The mapped cloud with its station column (the layout without it reads too):
// ushort station after seen, and one header
// comment "station_origin S X Y Z" (metres, frame D) per station.
const std::vector<std::pair<std::string, std::string>>& MappedPlyPropertiesWithStation() {
  static const std::vector<std::pair<std::string, std::string>> kProperties = [] {
    auto properties = MappedPlyProperties();
    properties.emplace_back("ushort", "station");
    return properties;
  }();
  return kProperties;
}
constexpr const char* kStationOrigin = "station_origin";

cv::Mat ToMat(const Eigen::Matrix4d& M) {
  cv::Mat mat(4, 4, CV_64F);
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) mat.at<double>(r, c) = M(r, c);
  return mat;
}

// Checks that T is a rigid transform (orthonormal rotation, det +1, last row 0 0 0 1).
bool IsRigid(const Eigen::Matrix4d& T, double tolerance = 1e-6) {
  const Eigen::Matrix3d R = T.topLeftCorner<3, 3>();
  if (!T.allFinite()) return false;
  if ((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > tolerance)
    return false;
  if (std::abs(R.determinant() - 1.0) > tolerance) return false;
  return T.row(3).isApprox(Eigen::RowVector4d(0, 0, 0, 1));
}

// Checks, before node is decoded, that a present node is an OpenCV matrix
// (!!opencv-matrix) with integer rows and cols of at most max_rows x
// max_cols, so that a file announcing a huge matrix is refused without
// allocating it. An absent node passes (the size check after decoding names
// it).
bool CheckMatrixNode(const cv::FileNode& node, const fs::path& file, const std::string& key,
                     int max_rows, int max_cols, std::string* error) {
  if (node.empty()) return true;
  bool ok = node.isMap() && node["rows"].isInt() && node["cols"].isInt();
  if (ok) {
    const int rows = static_cast<int>(node["rows"]), cols = static_cast<int>(node["cols"]);
    ok = rows >= 0 && rows <= max_rows && cols >= 0 && cols <= max_cols;
  }
  if (!ok)
    *error = FileError(file, "'" + key +
                                 "' must be an opencv-matrix with integer rows and cols of "
                                 "at most " +
                                 std::to_string(max_rows) + "x" + std::to_string(max_cols));
  return ok;
}

// Reads a 4×4 rigid transform from node; the error names file and key.
bool ReadTransform(const cv::FileNode& node, const fs::path& file, const std::string& key,
                   Eigen::Isometry3d* T, std::string* error) {
  if (!CheckMatrixNode(node, file, key, 4, 4, error)) return false;
  cv::Mat mat;
  node >> mat;
  if (mat.rows != 4 || mat.cols != 4 || mat.channels() != 1) {
    *error = FileError(file, "'" + key + "' must be a 4x4 matrix, got " + std::to_string(mat.rows) +
                                 "x" + std::to_string(mat.cols));
    return false;
  }
  mat.convertTo(mat, CV_64F);
  Eigen::Matrix4d M;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) M(r, c) = mat.at<double>(r, c);
  if (!IsRigid(M)) {
    *error = FileError(file, "'" + key +
                                 "' is not a rigid transform (rotation must be orthonormal with "
                                 "det +1, last row 0 0 0 1)");
    return false;
  }
  T->matrix() = M;
  return true;
}

// Reads parent[key] with `accepts` checking the node's type and `convert`
// storing it. An absent key is an error only when required; a wrong type is
// always an error, "'key' must be <what>", naming the file.
template <typename T, typename Accepts, typename Convert>
bool ReadKey(const cv::FileNode& parent, const char* key, const fs::path& file, T* v,
             std::string* error, bool required, const char* what, const Accepts& accepts,
             const Convert& convert) {
  const cv::FileNode node = parent[key];
  if (node.empty() || node.isNone()) {
    if (!required) return true;
    *error = FileError(file, std::string("missing key '") + key + "'");
    return false;
  }
  if (!accepts(node)) {
    *error = FileError(file, std::string("'") + key + "' must be " + what);
    return false;
  }
  *v = convert(node);
  return true;
}

bool ReadIntKey(const cv::FileNode& parent, const char* key, const fs::path& file, int* v,
                std::string* error, bool required = true) {
  return ReadKey(
      parent, key, file, v, error, required, "an integer",
      [](const cv::FileNode& n) { return n.isInt(); },
      [](const cv::FileNode& n) { return static_cast<int>(n); });
}

bool ReadRealKey(const cv::FileNode& parent, const char* key, const fs::path& file, double* v,
                 std::string* error, bool required = true) {
  return ReadKey(
      parent, key, file, v, error, required, "a finite number",
      [](const cv::FileNode& n) {
        return (n.isReal() || n.isInt()) && std::isfinite(static_cast<double>(n));
      },
      [](const cv::FileNode& n) { return static_cast<double>(n); });
}

bool ReadStringKey(const cv::FileNode& parent, const char* key, const fs::path& file,
                   std::string* v, std::string* error, bool required = true) {
  return ReadKey(
      parent, key, file, v, error, required, "a string",
      [](const cv::FileNode& n) { return n.isString(); },
      [](const cv::FileNode& n) { return static_cast<std::string>(n); });
}

bool ReadRealList(const cv::FileNode& parent, const char* key, const fs::path& file,
                  std::vector<double>* values, std::string* error, bool* present) {
  const cv::FileNode node = parent[key];
  *present = !(node.empty() || node.isNone());
  values->clear();
  if (!*present) return true;
  if (!node.isSeq()) {
    *error = FileError(file, std::string("'") + key + "' must be a list of finite numbers");
    return false;
  }
  for (const cv::FileNode& item : node) {
    if ((!item.isReal() && !item.isInt()) || !std::isfinite(static_cast<double>(item))) {
      *error =
          FileError(file, std::string("'") + key + "' must be a list of finite numbers; item " +
                              std::to_string(values->size()) + " is not");
      return false;
    }
    values->push_back(static_cast<double>(item));
  }
  return true;
}

// Opens a YAML file with cv::FileStorage from the text ReadYamlText checked;
// the error names the file.
bool OpenForReading(const fs::path& file, cv::FileStorage* storage, std::string* error) {
  std::string text;
  if (!ReadYamlText(file, &text, error)) return false;
  try {
    if (!storage->open(
            text, cv::FileStorage::READ | cv::FileStorage::FORMAT_YAML | cv::FileStorage::MEMORY)) {
      *error = FileError(file, "cannot be read as YAML");
      return false;
    }
  } catch (const cv::Exception& e) {
    *error = FileError(file, std::string("not valid YAML: ") + e.what());
    return false;
  } catch (const std::exception& e) {
    // OpenCV's parser lets std::length_error and std::bad_alloc through on
    // some malformed text.
    *error = FileError(file, std::string("not valid YAML: ") + e.what());
    return false;
  }
  return true;
}

bool OpenForWriting(const fs::path& file, cv::FileStorage* storage, std::string* error) {
  try {
    if (storage->open(file.string(), cv::FileStorage::WRITE | cv::FileStorage::FORMAT_YAML))
      return true;
  } catch (const cv::Exception& e) {
    *error = FileError(file, std::string("cannot write: ") + e.what());
    return false;
  }
  *error = FileError(file, "cannot open for writing");
  return false;
}

bool WriteScanPly(const StationData& station, const fs::path& file, std::string* error) {
  const ScanFrame& scan = station.scan;
  internal::BufferedWriter out(file);
  if (!out.Opened(error)) return false;
  const std::string header =
      internal::PlyHeader(scan.points_scanner.size(), ScanPlyProperties(),
                          "thermo raw scan in the data frame D via the odometry pose, metres");
  out.Write(header.data(), header.size());
  std::string record;
  for (std::size_t i = 0; i < scan.points_scanner.size(); ++i) {
    record.clear();
    const Eigen::Vector3d p_data = station.T_data_scanner * scan.points_scanner[i].cast<double>();
    for (int a = 0; a < 3; ++a) internal::AppendBinary(&record, static_cast<float>(p_data[a]));
    internal::AppendBinary(&record, scan.reflectance[i]);
    internal::AppendBinary(&record, scan.row[i]);
    internal::AppendBinary(&record, scan.col[i]);
    out.Write(record.data(), record.size());
  }
  return out.Close(error);
}

// Reads row/column of a scan PLY into scan (whose points came from the .3d).
bool ReadScanPly(const fs::path& file, ScanFrame* scan, std::string* error) {
  internal::PlyLayout layout;
  if (!internal::ReadPlyHeader(file, ScanPlyProperties(), &layout, error)) return false;
  if (layout.vertex_count != scan->points_scanner.size()) {
    *error = FileError(file, "has " + std::to_string(layout.vertex_count) +
                                 " points but the .3d scan beside it has " +
                                 std::to_string(scan->points_scanner.size()));
    return false;
  }
  std::vector<char> buffer;
  if (!internal::ReadPlyRecords(file, layout, &buffer, error)) return false;
  scan->row.resize(layout.vertex_count);
  scan->col.resize(layout.vertex_count);
  for (std::size_t i = 0; i < layout.vertex_count; ++i) {
    const char* p = buffer.data() + i * layout.record_bytes;
    scan->row[i] = internal::LoadBinary<std::uint32_t>(p + 16);
    scan->col[i] = internal::LoadBinary<std::uint32_t>(p + 20);
  }
  return true;
}

bool WriteCalibration(const CameraCalibration& calib, const fs::path& file, std::string* error) {
  cv::FileStorage storage;
  if (!OpenForWriting(file, &storage, error)) return false;
  cv::Mat K(3, 3, CV_64F), distortion(1, 5, CV_64F);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) K.at<double>(r, c) = calib.K(r, c);
  for (int i = 0; i < 5; ++i) distortion.at<double>(0, i) = calib.distortion[i];
  storage.writeComment(
      "Thermal camera calibration. K: pinhole intrinsics (pixels, pixel centres at integer "
      "coordinates); distortion: OpenCV k1 k2 p1 p2 k3; T_scanner_camera: camera frame (OpenCV "
      "x right, y down, z forward) -> scanner frame at head angle 0 (= T_head_camera; at head "
      "angle a the camera pose is Rz(a) * T_scanner_camera). Metres. temperature_offset_k: the "
      "camera's accuracy offset (image - true black-body temperature, K), estimated against the "
      "board's contact-thermometer reference; mapping subtracts it (0 when absent).");
  storage << "K" << K << "distortion" << distortion << "image_width" << calib.width
          << "image_height" << calib.height << "T_scanner_camera"
          << ToMat(calib.T_head_camera.matrix()) << "temperature_offset_k"
          << calib.temperature_offset_k;
  storage.release();
  return true;
}

}  // namespace

bool CheckYamlLayout(const std::string& text, const fs::path& file, std::string* error) {
  int root_indent = -1;
  int line_number = 0;
  for (std::size_t begin = 0; begin < text.size();) {
    std::size_t end = text.find('\n', begin);
    if (end == std::string::npos) end = text.size();
    const std::string_view line(text.data() + begin, end - begin);
    begin = end + 1;
    ++line_number;
    const std::size_t indent = line.find_first_not_of(' ');
    if (indent == std::string_view::npos) continue;  // blank
    const std::string_view content = line.substr(indent);
    if (content[0] == '#' || content[0] == '\r') continue;  // comment, blank CRLF line
    const auto fail = [&](const std::string& what) {
      *error = file.string() + ":" + std::to_string(line_number) + ": " + what +
               " (a dataset YAML file is one block mapping: its first key at the first line "
               "of content, every later line indented at least as far, no second document)";
      return false;
    };
    if (root_indent < 0) {
      if (content[0] == '%') continue;  // a directive
      if (content.substr(0, 3) == "---") {
        // The document's start; text after it on the line would start the
        // mapping at column indent + 3, which the next line can undercut.
        const std::size_t rest = content.find_first_not_of(" \r", 3);
        if (rest != std::string_view::npos && content[rest] != '#')
          return fail("text after '---' on its line");
        continue;
      }
      if (!std::isalnum(static_cast<unsigned char>(content[0])) && content[0] != '_')
        return fail("the top level must be a mapping of keys");
      root_indent = static_cast<int>(indent);
      continue;
    }
    if (content.substr(0, 3) == "..." || content.substr(0, 3) == "---")
      return fail("a YAML document ends here ('" + std::string(content.substr(0, 3)) + "')");
    if (static_cast<int>(indent) < root_indent)
      return fail("indented less than the first key (" + std::to_string(indent) + " < " +
                  std::to_string(root_indent) + " spaces)");
  }
  if (root_indent < 0) {
    *error = file.string() + ": no YAML content (expected a mapping of keys)";
    return false;
  }
  return true;
}

bool ReadYamlText(const fs::path& file, std::string* text, std::string* error) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) {
    *error = FileError(file, "missing file");
    return false;
  }
  const std::uintmax_t bytes = fs::file_size(file, ec);
  if (ec || bytes > kMaxYamlBytes) {
    *error = FileError(file, ec ? "cannot be read (" + ec.message() + ")"
                                : std::to_string(bytes) +
                                      " bytes, more than a dataset YAML file "
                                      "may have (" +
                                      std::to_string(kMaxYamlBytes) + ")");
    return false;
  }
  std::ifstream in(file, std::ios::binary);
  text->assign(static_cast<std::size_t>(bytes), '\0');
  if (!in || !in.read(text->data(), static_cast<std::streamsize>(bytes))) {
    *error = FileError(file, "cannot be read");
    return false;
  }
  return CheckYamlLayout(*text, file, error);
}

bool ReadCalibration(const fs::path& file, CameraCalibration* calib, std::string* error) {
  cv::FileStorage storage;
  if (!OpenForReading(file, &storage, error)) return false;
  try {
    cv::Mat K, distortion;
    if (!CheckMatrixNode(storage["K"], file, "K", 3, 3, error) ||
        !CheckMatrixNode(storage["distortion"], file, "distortion", 5, 5, error))
      return false;
    storage["K"] >> K;
    if (K.rows != 3 || K.cols != 3 || K.channels() != 1) {
      *error = FileError(file, "calibration matrix 'K' must be 3x3, got " + std::to_string(K.rows) +
                                   "x" + std::to_string(K.cols));
      return false;
    }
    storage["distortion"] >> distortion;
    if (distortion.total() != 5 || (distortion.rows != 1 && distortion.cols != 1) ||
        distortion.channels() != 1) {
      *error = FileError(file, "'distortion' must be 1x5 (k1 k2 p1 p2 k3), got " +
                                   std::to_string(distortion.rows) + "x" +
                                   std::to_string(distortion.cols));
      return false;
    }
    K.convertTo(K, CV_64F);
    distortion.convertTo(distortion, CV_64F);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) calib->K(r, c) = K.at<double>(r, c);
    if (!calib->K.allFinite() || calib->K(0, 0) <= 0 || calib->K(1, 1) <= 0 ||
        calib->K(1, 0) != 0 || calib->K(2, 0) != 0 || calib->K(2, 1) != 0 || calib->K(2, 2) != 1) {
      *error = FileError(file, "'K' must be [fx s cx; 0 fy cy; 0 0 1] with fx, fy > 0");
      return false;
    }
    const char* names[5] = {"k1", "k2", "p1", "p2", "k3"};
    for (int i = 0; i < 5; ++i) {
      calib->distortion[i] = distortion.at<double>(static_cast<int>(i));
      if (!std::isfinite(calib->distortion[i]) || std::abs(calib->distortion[i]) > kMaxDistortion) {
        *error = FileError(file, std::string("'distortion' ") + names[i] +
                                     " must be a finite number in [-10, 10] (got " +
                                     std::to_string(calib->distortion[i]) + ")");
        return false;
      }
    }
    if (!ReadIntKey(storage.root(), "image_width", file, &calib->width, error) ||
        !ReadIntKey(storage.root(), "image_height", file, &calib->height, error))
      return false;
    if (calib->width <= 0 || calib->height <= 0 || calib->width > kMaxImageSide ||
        calib->height > kMaxImageSide) {
      *error = FileError(file, "image_width and image_height must be whole numbers in [1, " +
                                   std::to_string(kMaxImageSide) + "] (got " +
                                   std::to_string(calib->width) + "x" +
                                   std::to_string(calib->height) + ")");
      return false;
    }
    calib->temperature_offset_k = 0.0;
    if (!ReadRealKey(storage.root(), "temperature_offset_k", file, &calib->temperature_offset_k,
                     error, false))
      return false;
    if (!std::isfinite(calib->temperature_offset_k) || std::abs(calib->temperature_offset_k) > 20) {
      *error = FileError(file,
                         "'temperature_offset_k' must be a finite number of kelvin in "
                         "[-20, 20]");
      return false;
    }
    return ReadTransform(storage["T_scanner_camera"], file, "T_scanner_camera",
                         &calib->T_head_camera, error);
  } catch (const std::exception& e) {  // cv::Exception and what OpenCV lets through
    *error = FileError(file, std::string("malformed calibration: ") + e.what());
    return false;
  }
}

namespace {

// Writes FOLDER/STEM.png (16-bit Optris raw), FOLDER/STEM.yaml (metadata, with
// `reference_c` when finite: a board view's contact-thermometer reading) and,
// unless preview_folder is empty, preview_folder/STEM.png (8-bit ironbow).
bool WriteImageFiles(const ThermalImage& image, const fs::path& folder, const std::string& stem,
                     const fs::path& preview_folder, std::string* error,
                     double reference_c = std::numeric_limits<double>::quiet_NaN()) {
  const fs::path png = folder / (stem + ".png");
  const cv::Mat raw(image.height, image.width, CV_16UC1,
                    const_cast<std::uint16_t*>(image.raw.data()));
  try {
    if (!cv::imwrite(png.string(), raw)) {
      *error = FileError(png, "cannot write PNG");
      return false;
    }
  } catch (const cv::Exception& e) {
    *error = FileError(png, std::string("cannot write PNG: ") + e.what());
    return false;
  }
  if (!preview_folder.empty()) {
    // Preview: ironbow over the frame's own display range.
    const auto range = DisplayRange(image.celsius);
    cv::Mat preview(image.height, image.width, CV_8UC3);
    for (int v = 0; v < image.height; ++v)
      for (int u = 0; u < image.width; ++u) {
        const float t = image.celsius[static_cast<std::size_t>(v) * image.width + u];
        const auto rgb = Ironbow((t - range[0]) / (range[1] - range[0]));
        preview.at<cv::Vec3b>(v, u) = cv::Vec3b(rgb[2], rgb[1], rgb[0]);  // BGR
      }
    const fs::path preview_file = preview_folder / (stem + ".png");
    bool written = false;
    try {
      written = cv::imwrite(preview_file.string(), preview);
    } catch (const cv::Exception&) {
      written = false;
    }
    if (!written) {
      *error = FileError(preview_file, "cannot write PNG");
      return false;
    }
  }
  const fs::path yaml = folder / (stem + ".yaml");
  cv::FileStorage storage;
  if (!OpenForWriting(yaml, &storage, error)) return false;
  storage << "head_angle_deg" << image.head_angle_rad * 180.0 / kPi << "head_angle_rad"
          << image.head_angle_rad << "timestamp_s" << image.timestamp_s << "width" << image.width
          << "height" << image.height << "encoding" << kEncoding;
  storage.writeComment("encoding optris-raw16: T[degC] = (value - 1000) / 10");
  if (std::isfinite(reference_c)) {
    storage.writeComment(
        "reference_c: board panel temperature (degC) by contact thermometer; the panel is a "
        "high-emissivity reference for the camera offset");
    storage << "reference_c" << reference_c;
  }
  storage.release();
  return true;
}

// Reads the width and height of a PNG's IHDR chunk (bytes 16-23, big-endian)
// and checks them against the frame's yaml before anything is decoded, so a
// PNG announcing a huge image is refused without allocating it.
bool CheckPngSize(const fs::path& png, int width, int height, const fs::path& yaml,
                  std::string* error) {
  unsigned char header[24] = {};
  std::ifstream in(png, std::ios::binary);
  in.read(reinterpret_cast<char*>(header), sizeof(header));
  static const unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (!in || std::memcmp(header, kSignature, 8) != 0 || std::memcmp(header + 12, "IHDR", 4) != 0) {
    *error = FileError(png, "unreadable PNG (no PNG signature and IHDR chunk)");
    return false;
  }
  auto big_endian = [&](int at) {
    return (std::uint32_t{header[at]} << 24) | (std::uint32_t{header[at + 1]} << 16) |
           (std::uint32_t{header[at + 2]} << 8) | std::uint32_t{header[at + 3]};
  };
  const std::uint32_t png_width = big_endian(16), png_height = big_endian(20);
  if (png_width > static_cast<std::uint32_t>(kMaxImageSide) ||
      png_height > static_cast<std::uint32_t>(kMaxImageSide)) {
    *error = FileError(png, "PNG header announces " + std::to_string(png_width) + "x" +
                                std::to_string(png_height) + " pixels; at most " +
                                std::to_string(kMaxImageSide) + " a side is read");
    return false;
  }
  if (png_width != static_cast<std::uint32_t>(width) ||
      png_height != static_cast<std::uint32_t>(height)) {
    *error = FileError(png, "image is " + std::to_string(png_width) + "x" +
                                std::to_string(png_height) + " but " + yaml.filename().string() +
                                " says " + std::to_string(width) + "x" + std::to_string(height));
    return false;
  }
  return true;
}

// Reads the metadata of the frame file yaml into *image (timestamp, width,
// height), *encoding and the head angle in degrees and (optional, NaN when
// absent) radians; with reference_c, also the optional `reference_c` key (NaN
// when absent, else -100..250 degC).
bool ReadFrameYaml(const fs::path& yaml, ThermalImage* image, std::string* encoding,
                   double* head_angle_deg, double* head_angle_rad, double* reference_c,
                   std::string* error) {
  cv::FileStorage storage;
  if (!OpenForReading(yaml, &storage, error)) return false;
  try {
    if (!ReadRealKey(storage.root(), "head_angle_deg", yaml, head_angle_deg, error) ||
        !ReadRealKey(storage.root(), "head_angle_rad", yaml, head_angle_rad, error, false) ||
        !ReadRealKey(storage.root(), "timestamp_s", yaml, &image->timestamp_s, error) ||
        !ReadIntKey(storage.root(), "width", yaml, &image->width, error) ||
        !ReadIntKey(storage.root(), "height", yaml, &image->height, error) ||
        !ReadStringKey(storage.root(), "encoding", yaml, encoding, error, false))
      return false;
    if (reference_c) {
      *reference_c = std::numeric_limits<double>::quiet_NaN();
      if (!ReadRealKey(storage.root(), "reference_c", yaml, reference_c, error, false))
        return false;
      if (!std::isnan(*reference_c) && !(*reference_c > -100 && *reference_c < 250)) {
        *error = FileError(yaml, "'reference_c' must be a temperature in degC (-100..250)");
        return false;
      }
    }
  } catch (const std::exception& e) {  // cv::Exception and what OpenCV lets through
    *error = FileError(yaml, std::string("malformed frame metadata: ") + e.what());
    return false;
  }
  return true;
}

// Reads the 16-bit Optris PNG png of image's size (as yaml says) into
// image->raw and its decoded image->celsius.
bool ReadRawPng(const fs::path& png, const fs::path& yaml, ThermalImage* image,
                std::string* error) {
  std::error_code ec;
  if (!fs::is_regular_file(png, ec)) {
    *error = FileError(png, "missing file");
    return false;
  }
  if (!CheckPngSize(png, image->width, image->height, yaml, error)) return false;
  cv::Mat raw;
  try {
    raw = cv::imread(png.string(), cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    raw = cv::Mat();
  }
  if (raw.empty()) {
    *error = FileError(png, "unreadable PNG");
    return false;
  }
  if (raw.type() != CV_16UC1) {
    *error = FileError(png, "must be a 16-bit single-channel PNG (Optris raw)");
    return false;
  }
  if (raw.cols != image->width || raw.rows != image->height) {
    *error =
        FileError(png, "image is " + std::to_string(raw.cols) + "x" + std::to_string(raw.rows) +
                           " but " + yaml.filename().string() + " says " +
                           std::to_string(image->width) + "x" + std::to_string(image->height));
    return false;
  }
  const std::size_t n = static_cast<std::size_t>(image->width) * image->height;
  image->raw.resize(n);
  image->celsius.resize(n);
  for (int v = 0; v < raw.rows; ++v)
    for (int u = 0; u < raw.cols; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * image->width + u;
      image->raw[i] = raw.at<std::uint16_t>(v, u);
      image->celsius[i] = DecodeOptrisRaw(image->raw[i]);
    }
  return true;
}

}  // namespace

bool ReadImage(const fs::path& folder, const std::string& stem, const CameraCalibration& calib,
               ThermalImage* image, std::string* error, double* reference_c) {
  const fs::path yaml = folder / (stem + ".yaml");
  std::string encoding = kEncoding;
  double head_angle_deg = 0.0, head_angle_rad = std::nan("");
  if (!ReadFrameYaml(yaml, image, &encoding, &head_angle_deg, &head_angle_rad, reference_c, error))
    return false;
  if (encoding != kEncoding) {
    *error = FileError(yaml, "encoding '" + encoding + "' is not supported (only optris-raw16)");
    return false;
  }
  // head_angle_rad (exact) is preferred; it must agree with the degrees people edit.
  if (std::isnan(head_angle_rad)) {
    head_angle_rad = head_angle_deg * kPi / 180.0;
  } else if (std::abs(head_angle_rad * 180.0 / kPi - head_angle_deg) > 1e-6) {
    *error = FileError(yaml,
                       "head_angle_deg and head_angle_rad disagree; edit both or remove "
                       "head_angle_rad");
    return false;
  }
  image->head_angle_rad = head_angle_rad;
  if (image->width != calib.width || image->height != calib.height) {
    *error =
        FileError(yaml, "frame is " + std::to_string(image->width) + "x" +
                            std::to_string(image->height) + " but calibration/camera.yaml is for " +
                            std::to_string(calib.width) + "x" + std::to_string(calib.height));
    return false;
  }
  return ReadRawPng(folder / (stem + ".png"), yaml, image, error);
}

float DecodeOptrisRaw(std::uint16_t raw) {
  return static_cast<float>((static_cast<double>(raw) - 1000.0) / 10.0);
}

std::string ScanStem(int station) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "scan%03d", station);
  return buf;
}

std::string BoardStem(int view) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "board%02d", view);
  return buf;
}

std::string ImageStem(int station, int image) {
  char buf[48];
  std::snprintf(buf, sizeof(buf), "scan%03d_img%02d", station, image);
  return buf;
}

bool ValidateDataset(const Dataset& dataset, std::string* error) {
  const CameraCalibration& calib = dataset.calibration;
  if (calib.width <= 0 || calib.height <= 0) {
    *error = "dataset.calibration: width and height must be positive";
    return false;
  }
  if (!IsRigid(calib.T_head_camera.matrix())) {
    *error = "dataset.calibration.T_head_camera is not a rigid transform";
    return false;
  }
  if (dataset.stations.size() > 1000) {
    *error = "dataset has more than 1000 stations (file names have 3 digits)";
    return false;
  }
  for (std::size_t i = 0; i < dataset.stations.size(); ++i) {
    const StationData& station = dataset.stations[i];
    const std::string where = "station " + std::to_string(i);
    const std::size_t n = station.scan.points_scanner.size();
    if (station.scan.reflectance.size() != n || station.scan.row.size() != n ||
        station.scan.col.size() != n) {
      *error = where + ": scan arrays points_scanner, reflectance, row, col differ in length";
      return false;
    }
    if (!IsRigid(station.T_data_scanner.matrix())) {
      *error = where + ": T_data_scanner is not a rigid transform";
      return false;
    }
    if (station.images.size() > 100) {
      *error = where + ": more than 100 images (file names have 2 digits)";
      return false;
    }
    for (std::size_t k = 0; k < station.images.size(); ++k) {
      const ThermalImage& image = station.images[k];
      const std::size_t pixels = static_cast<std::size_t>(std::max(image.width, 0)) *
                                 static_cast<std::size_t>(std::max(image.height, 0));
      if (image.width != calib.width || image.height != calib.height ||
          image.raw.size() != pixels || image.celsius.size() != pixels) {
        *error = where + " image " + std::to_string(k) + ": size " + std::to_string(image.width) +
                 "x" + std::to_string(image.height) + " (raw " + std::to_string(image.raw.size()) +
                 ", celsius " + std::to_string(image.celsius.size()) +
                 " values) does not match the calibration's " + std::to_string(calib.width) + "x" +
                 std::to_string(calib.height);
        return false;
      }
      if (!std::isfinite(image.head_angle_rad)) {
        *error = where + " image " + std::to_string(k) + ": head angle is not finite";
        return false;
      }
    }
  }
  if (dataset.board_views.size() > 100) {
    *error = "more than 100 board views (file names have 2 digits)";
    return false;
  }
  for (std::size_t b = 0; b < dataset.board_views.size(); ++b) {
    const BoardView& view = dataset.board_views[b];
    const std::size_t pixels = static_cast<std::size_t>(calib.width) * calib.height;
    if (view.scan.reflectance.size() != view.scan.points_scanner.size() ||
        view.image.width != calib.width || view.image.height != calib.height ||
        view.image.raw.size() != pixels || view.image.celsius.size() != pixels) {
      *error = "board view " + std::to_string(b) +
               ": scan arrays differ in length or the image size does not match the calibration";
      return false;
    }
  }
  return true;
}

namespace {

// Makes dir ready for a dataset: an empty (or, with overwrite, any) existing
// folder or a new one, with its scans, thermal/preview and calibration folders.
bool PrepareDatasetFolder(const fs::path& dir, bool overwrite, std::string* error) {
  std::error_code ec;
  if (fs::exists(dir, ec)) {
    if (!fs::is_directory(dir, ec)) {
      *error = FileError(dir, "exists and is not a folder");
      return false;
    }
    if (!overwrite && !fs::is_empty(dir, ec)) {
      *error = FileError(dir,
                         "folder is not empty; choose an empty or new folder, or allow "
                         "overwriting");
      return false;
    }
  }
  for (const char* sub : {"scans", "thermal/preview", "calibration"}) {
    fs::create_directories(dir / sub, ec);
    if (ec) {
      *error = FileError(dir / sub, "cannot create folder: " + ec.message());
      return false;
    }
  }
  return true;
}

// dataset.yaml's units and frames maps: the conventions of the folder's files.
void WriteConventions(cv::FileStorage* storage) {
  *storage << "units"
           << "{"
           << "ply_length"
           << "m"
           << "threedtk_length"
           << "cm"
           << "angles_in_files"
           << "deg"
           << "temperature"
           << "degC"
           << "thermal_raw"
           << "optris-raw16: T[degC] = (value - 1000) / 10"
           << "}";
  *storage << "frames"
           << "{"
           << "data"
           << "D = frame of station 0 (right-handed, z up)"
           << "threedtk"
           << "x_3dtk = -100 y, y_3dtk = 100 z, z_3dtk = 100 x (left-handed, cm)"
           << "}";
}

// Station i's entry of dataset.yaml's stations list.
void WriteStationEntry(const StationData& station, std::size_t i, cv::FileStorage* storage) {
  const std::string stem = ScanStem(static_cast<int>(i));
  std::vector<double> angles_deg, angles_rad;
  for (const ThermalImage& image : station.images) {
    angles_rad.push_back(image.head_angle_rad);
    angles_deg.push_back(image.head_angle_rad * 180.0 / kPi);
  }
  *storage << "{"
           << "scan"
           << "scans/" + stem + ".3d"
           << "pose"
           << "scans/" + stem + ".pose"
           << "ply"
           << "scans/" + stem + ".ply"
           << "points" << static_cast<int>(station.scan.points_scanner.size()) << "rows"
           << static_cast<int>(station.scan.rows) << "cols" << static_cast<int>(station.scan.cols)
           << "timestamp_start_s" << station.scan.timestamp_start_s << "timestamp_end_s"
           << station.scan.timestamp_end_s << "T_data_scanner"
           << ToMat(station.T_data_scanner.matrix()) << "images"
           << static_cast<int>(station.images.size()) << "head_angles_deg" << angles_deg
           << "head_angles_rad" << angles_rad << "}";
}

// Writes file (dataset.yaml): the dataset's description and its stations.
bool WriteDatasetYaml(const Dataset& dataset, const fs::path& file, std::string* error) {
  cv::FileStorage storage;
  if (!OpenForWriting(file, &storage, error)) return false;
  storage << "format" << kFormat << "name" << dataset.name << "seed" << std::to_string(dataset.seed)
          << "software_version" << SoftwareVersion() << "scanner_model" << dataset.scanner_model
          << "camera_model" << dataset.camera_model;
  WriteConventions(&storage);
  storage << "calibration"
          << "calibration/camera.yaml";
  storage << "board_views" << static_cast<int>(dataset.board_views.size());
  storage << "station_count" << static_cast<int>(dataset.stations.size());
  storage << "stations"
          << "[";
  for (std::size_t i = 0; i < dataset.stations.size(); ++i)
    WriteStationEntry(dataset.stations[i], i, &storage);
  storage << "]";
  storage.release();
  return true;
}

// Writes every station's scans/ files (.3d, .pose, .ply) and thermal/ files.
bool WriteStationFiles(const Dataset& dataset, const fs::path& dir, std::string* error) {
  for (std::size_t i = 0; i < dataset.stations.size(); ++i) {
    const StationData& station = dataset.stations[i];
    const std::string stem = ScanStem(static_cast<int>(i));
    if (!threedtk::WriteUosr(station.scan, dir / "scans" / (stem + ".3d"), error) ||
        !threedtk::WritePoseFile(station.T_data_scanner, dir / "scans" / (stem + ".pose"), error) ||
        !WriteScanPly(station, dir / "scans" / (stem + ".ply"), error))
      return false;
    for (std::size_t k = 0; k < station.images.size(); ++k)
      if (!WriteImageFiles(station.images[k], dir / "thermal",
                           ImageStem(static_cast<int>(i), static_cast<int>(k)),
                           dir / "thermal" / "preview", error))
        return false;
  }
  return true;
}

// Writes calibration/board/boardNN.{3d,png,yaml}: the calibration session (none: no folder).
bool WriteBoardViews(const Dataset& dataset, const fs::path& dir, std::string* error) {
  if (dataset.board_views.empty()) return true;
  const fs::path board_dir = dir / "calibration" / "board";
  std::error_code ec;
  fs::create_directories(board_dir, ec);
  if (ec) {
    *error = FileError(board_dir, "cannot create folder: " + ec.message());
    return false;
  }
  for (std::size_t b = 0; b < dataset.board_views.size(); ++b) {
    const std::string stem = BoardStem(static_cast<int>(b));
    if (!threedtk::WriteUosr(dataset.board_views[b].scan, board_dir / (stem + ".3d"), error) ||
        !WriteImageFiles(dataset.board_views[b].image, board_dir, stem, fs::path(), error,
                         dataset.board_views[b].reference_c))
      return false;
  }
  return true;
}

}  // namespace

bool WriteDataset(const Dataset& dataset, const fs::path& dir, bool overwrite, std::string* error) {
  if (!ValidateDataset(dataset, error)) {
    *error = "WriteDataset(" + dir.string() + "): " + *error;
    return false;
  }
  return PrepareDatasetFolder(dir, overwrite, error) &&
         WriteDatasetYaml(dataset, dir / "dataset.yaml", error) &&
         WriteCalibration(dataset.calibration, dir / "calibration" / "camera.yaml", error) &&
         WriteStationFiles(dataset, dir, error) && WriteBoardViews(dataset, dir, error);
}

namespace {

// One station's entry of dataset.yaml.
struct StationInfo {
  int images = 0, rows = 0, cols = 0, points = -1;
  std::vector<double> angles_rad;
  bool have_pose = false;
  Eigen::Isometry3d T_data_scanner = Eigen::Isometry3d::Identity();
  double t0 = 0, t1 = 0;
};

// Reads the optional seed of file (a non-negative integer, as text or number) into *seed.
bool ReadSeed(const cv::FileStorage& storage, const fs::path& file, std::uint64_t* seed,
              std::string* error) {
  const cv::FileNode node = storage["seed"];
  if (node.isString()) {
    const std::string text = node;
    unsigned long long u = 0;
    auto parsed = std::from_chars(text.data(), text.data() + text.size(), u);
    if (parsed.ec != std::errc() || parsed.ptr != text.data() + text.size()) {
      *error = FileError(file, "'seed' must be a non-negative integer");
      return false;
    }
    *seed = u;
  } else if (node.isInt() && static_cast<int>(node) >= 0) {
    *seed = static_cast<std::uint64_t>(static_cast<int>(node));
  } else if (!node.empty() && !node.isNone()) {
    *error = FileError(file, "'seed' must be a non-negative integer");
    return false;
  }
  return true;
}

// Reads dataset.yaml's format, name, models, seed and board_views (0..100).
bool ReadDatasetHeader(const cv::FileStorage& storage, const fs::path& file, Dataset* result,
                       int* board_views, std::string* error) {
  std::string format = kFormat;
  if (!ReadStringKey(storage.root(), "format", file, &format, error, false)) return false;
  if (format != kFormat) {
    *error = FileError(file, "format '" + format + "' is not " + kFormat);
    return false;
  }
  if (!ReadStringKey(storage.root(), "name", file, &result->name, error) ||
      !ReadStringKey(storage.root(), "scanner_model", file, &result->scanner_model, error, false) ||
      !ReadStringKey(storage.root(), "camera_model", file, &result->camera_model, error, false))
    return false;
  if (!ReadSeed(storage, file, &result->seed, error)) return false;
  if (!ReadIntKey(storage.root(), "board_views", file, board_views, error, false)) return false;
  if (*board_views < 0 || *board_views > 100) {
    *error = FileError(file, "'board_views' must be 0..100");
    return false;
  }
  return true;
}

// Reads the entry stations[index] of file: counts, timestamps, head angles
// (radians from head_angles_rad when it matches head_angles_deg, else
// converted) and the optional T_data_scanner.
bool ReadStationInfo(const cv::FileNode& node, int index, const fs::path& file, StationInfo* info,
                     std::string* error) {
  const std::string where = "stations[" + std::to_string(index) + "].";
  if (!node.isMap()) {
    *error = FileError(file, where + " must be a map");
    return false;
  }
  if (!ReadIntKey(node, "images", file, &info->images, error) ||
      !ReadIntKey(node, "rows", file, &info->rows, error, false) ||
      !ReadIntKey(node, "cols", file, &info->cols, error, false) ||
      !ReadIntKey(node, "points", file, &info->points, error, false) ||
      !ReadRealKey(node, "timestamp_start_s", file, &info->t0, error, false) ||
      !ReadRealKey(node, "timestamp_end_s", file, &info->t1, error, false))
    return false;
  if (info->images < 0 || info->images > 100 || info->rows < 0 || info->cols < 0) {
    *error = FileError(file, where + "images must be 0..100 and rows, cols >= 0");
    return false;
  }
  std::vector<double> angles_deg;
  bool have_deg = false, have_rad = false;
  if (!ReadRealList(node, "head_angles_deg", file, &angles_deg, error, &have_deg) ||
      !ReadRealList(node, "head_angles_rad", file, &info->angles_rad, error, &have_rad))
    return false;
  if (!have_deg) {
    *error = FileError(file, where + "head_angles_deg is missing");
    return false;
  }
  if (info->images > static_cast<int>(angles_deg.size())) {
    *error = FileError(file, where + "lists " + std::to_string(info->images) + " images but only " +
                                 std::to_string(angles_deg.size()) +
                                 " head angles (head_angles_deg); more images than head "
                                 "angles");
    return false;
  }
  if (!have_rad || info->angles_rad.size() != angles_deg.size()) {
    info->angles_rad.clear();
    for (double a : angles_deg) info->angles_rad.push_back(a * kPi / 180.0);
  }
  const cv::FileNode pose = node["T_data_scanner"];
  if (!pose.empty() && !pose.isNone()) {
    if (!ReadTransform(pose, file, where + "T_data_scanner", &info->T_data_scanner, error))
      return false;
    info->have_pose = true;
  }
  return true;
}

// Reads file (dataset.yaml): the header into *result, one StationInfo per
// station (a non-empty list), the board view count.
bool ReadDatasetYaml(const fs::path& file, Dataset* result, std::vector<StationInfo>* infos,
                     int* board_views, std::string* error) {
  cv::FileStorage storage;
  if (!OpenForReading(file, &storage, error)) return false;
  try {
    if (!ReadDatasetHeader(storage, file, result, board_views, error)) return false;
    const cv::FileNode stations = storage["stations"];
    if (!stations.isSeq() || stations.size() == 0) {
      *error = FileError(file, "'stations' must be a non-empty list");
      return false;
    }
    int index = 0;
    for (const cv::FileNode& node : stations) {
      StationInfo info;
      if (!ReadStationInfo(node, index, file, &info, error)) return false;
      infos->push_back(std::move(info));
      ++index;
    }
  } catch (const cv::Exception& e) {
    *error = FileError(file, std::string("malformed dataset description: ") + e.what());
    return false;
  }
  return true;
}

// Station i's pose: the full-precision matrix of dataset.yaml when present,
// else the 3DTK pose_file; when both exist they must agree (someone edited one
// of them).
bool ReadStationPose(const fs::path& pose_file, const StationInfo& info, std::size_t i,
                     Eigen::Isometry3d* T_data_scanner, std::string* error) {
  Eigen::Isometry3d T_pose_file;
  if (!threedtk::ReadPoseFile(pose_file, &T_pose_file, error)) return false;
  if (!info.have_pose) {
    *T_data_scanner = T_pose_file;
    return true;
  }
  const double dt = (T_pose_file.translation() - info.T_data_scanner.translation()).norm();
  const double dr =
      Eigen::AngleAxisd(T_pose_file.linear().transpose() * info.T_data_scanner.linear()).angle();
  if (dt > 1e-6 || dr > 1e-8) {
    *error = FileError(pose_file, "disagrees with stations[" + std::to_string(i) +
                                      "].T_data_scanner in dataset.yaml; edit both or remove "
                                      "T_data_scanner from dataset.yaml");
    return false;
  }
  *T_data_scanner = info.T_data_scanner;
  return true;
}

// Reads station i of the folder dir as dataset.yaml describes it (info): its
// scan (.3d, checked against points; row/col from the .ply when present, else
// 0), pose and thermal images.
bool ReadStation(const fs::path& dir, std::size_t i, const StationInfo& info,
                 const CameraCalibration& calib, StationData* station, std::string* error) {
  const std::string stem = ScanStem(static_cast<int>(i));
  const fs::path scan_file = dir / "scans" / (stem + ".3d");
  if (!threedtk::ReadUosr(scan_file, &station->scan, error)) return false;
  if (info.points >= 0 &&
      static_cast<std::size_t>(info.points) != station->scan.points_scanner.size()) {
    *error = FileError(scan_file, "has " + std::to_string(station->scan.points_scanner.size()) +
                                      " points but dataset.yaml says " +
                                      std::to_string(info.points) + " (truncated file?)");
    return false;
  }
  station->scan.rows = static_cast<std::uint32_t>(info.rows);
  station->scan.cols = static_cast<std::uint32_t>(info.cols);
  station->scan.timestamp_start_s = info.t0;
  station->scan.timestamp_end_s = info.t1;
  const fs::path ply_file = dir / "scans" / (stem + ".ply");
  std::error_code ec;
  if (fs::exists(ply_file, ec)) {
    if (!ReadScanPly(ply_file, &station->scan, error)) return false;
  } else {
    station->scan.row.assign(station->scan.points_scanner.size(), 0);
    station->scan.col.assign(station->scan.points_scanner.size(), 0);
  }
  if (!ReadStationPose(dir / "scans" / (stem + ".pose"), info, i, &station->T_data_scanner, error))
    return false;
  station->images.resize(static_cast<std::size_t>(info.images));
  for (int k = 0; k < info.images; ++k) {
    ThermalImage& image = station->images[static_cast<std::size_t>(k)];
    if (!ReadImage(dir / "thermal", ImageStem(static_cast<int>(i), k), calib, &image, error))
      return false;
  }
  return true;
}

// Reads the count board views of calibration/board/ (scans without row/col indices).
bool ReadBoardViews(const fs::path& dir, int count, const CameraCalibration& calib,
                    std::vector<BoardView>* views, std::string* error) {
  const fs::path board_dir = dir / "calibration" / "board";
  views->resize(static_cast<std::size_t>(count));
  for (int b = 0; b < count; ++b) {
    BoardView& view = (*views)[static_cast<std::size_t>(b)];
    const std::string stem = BoardStem(b);
    if (!threedtk::ReadUosr(board_dir / (stem + ".3d"), &view.scan, error) ||
        !ReadImage(board_dir, stem, calib, &view.image, error, &view.reference_c))
      return false;
    view.scan.row.assign(view.scan.points_scanner.size(), 0);
    view.scan.col.assign(view.scan.points_scanner.size(), 0);
  }
  return true;
}

}  // namespace

bool ReadDataset(const fs::path& dir, Dataset* dataset, std::string* error) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    *error = FileError(dir, "dataset folder does not exist");
    return false;
  }
  Dataset result;
  std::vector<StationInfo> infos;
  int board_views = 0;
  if (!ReadDatasetYaml(dir / "dataset.yaml", &result, &infos, &board_views, error)) return false;
  if (!ReadCalibration(dir / "calibration" / "camera.yaml", &result.calibration, error))
    return false;
  result.stations.resize(infos.size());
  for (std::size_t i = 0; i < infos.size(); ++i)
    if (!ReadStation(dir, i, infos[i], result.calibration, &result.stations[i], error))
      return false;
  if (!ReadBoardViews(dir, board_views, result.calibration, &result.board_views, error))
    return false;
  *dataset = std::move(result);
  return true;
}

bool WriteMappedCloud(const core::ThermalCloud& cloud, const std::vector<std::uint8_t>& seen,
                      const fs::path& file, std::string* error) {
  if (!cloud.IsConsistent() || seen.size() != cloud.size()) {
    *error = FileError(file,
                       "cloud arrays (points, temperature, reflectance, seen) differ in "
                       "length");
    return false;
  }
  std::error_code ec;
  if (file.has_parent_path()) fs::create_directories(file.parent_path(), ec);
  internal::BufferedWriter out(file);
  if (!out.Opened(error)) return false;
  const bool stations = !cloud.station.empty();
  std::vector<std::string> origins;
  for (std::size_t s = 0; stations && s < cloud.station_origins_data.size(); ++s) {
    std::string line = std::string(kStationOrigin) + " ";
    internal::AppendInt(&line, static_cast<long long>(s));
    for (int a = 0; a < 3; ++a) {
      line += ' ';
      internal::AppendNumber(&line, cloud.station_origins_data[s][a]);
    }
    origins.push_back(std::move(line));
  }
  const std::string header = internal::PlyHeader(
      cloud.size(), stations ? MappedPlyPropertiesWithStation() : MappedPlyProperties(),
      "thermo mapped thermal cloud, data frame D, metres, degC (NaN unseen)", origins);
  out.Write(header.data(), header.size());
  std::string record;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    record.clear();
    for (int a = 0; a < 3; ++a) internal::AppendBinary(&record, cloud.points_data[i][a]);
    internal::AppendBinary(&record, cloud.temperature_c[i]);
    internal::AppendBinary(&record, cloud.reflectance[i]);
    internal::AppendBinary(&record, seen[i]);
    if (stations) internal::AppendBinary(&record, cloud.station[i]);
    out.Write(record.data(), record.size());
  }
  return out.Close(error);
}

bool ReadMappedCloud(const fs::path& file, core::ThermalCloud* cloud,
                     std::vector<std::uint8_t>* seen, std::string* error) {
  // The layout with the station column first, then the one without it.
  internal::PlyLayout layout;
  bool stations = true;
  if (!internal::ReadPlyHeader(file, MappedPlyPropertiesWithStation(), &layout, error)) {
    std::string first_error = *error;
    layout = internal::PlyLayout();
    stations = false;
    if (!internal::ReadPlyHeader(file, MappedPlyProperties(), &layout, error)) {
      if (first_error.find("properties differ") == std::string::npos) *error = first_error;
      return false;
    }
  }
  core::ThermalCloud result;
  if (stations) {
    for (const std::string& comment : layout.comments) {
      const auto fields = internal::SplitFields(comment);
      if (fields.empty() || fields[0] != kStationOrigin) continue;
      long long index = 0;
      Eigen::Vector3f origin;
      if (fields.size() != 5 || !internal::ParseInt(fields[1], &index) ||
          index != static_cast<long long>(result.station_origins_data.size()) ||
          !internal::ParseFloat(fields[2], &origin.x()) ||
          !internal::ParseFloat(fields[3], &origin.y()) ||
          !internal::ParseFloat(fields[4], &origin.z())) {
        *error = FileError(file, "header comment '" + comment + "' must be '" + kStationOrigin +
                                     " S X Y Z' with S = 0, 1, … in order");
        return false;
      }
      result.station_origins_data.push_back(origin);
    }
  }
  std::vector<char> buffer;
  if (!internal::ReadPlyRecords(file, layout, &buffer, error)) return false;
  const std::size_t n = layout.vertex_count;
  result.points_data.resize(n);
  if (stations) result.station.resize(n);
  result.temperature_c.resize(n);
  result.reflectance.resize(n);
  std::vector<std::uint8_t> flags(n);
  for (std::size_t i = 0; i < n; ++i) {
    const char* p = buffer.data() + i * layout.record_bytes;
    result.points_data[i] =
        Eigen::Vector3f(internal::LoadBinary<float>(p), internal::LoadBinary<float>(p + 4),
                        internal::LoadBinary<float>(p + 8));
    result.temperature_c[i] = internal::LoadBinary<float>(p + 12);
    result.reflectance[i] = internal::LoadBinary<float>(p + 16);
    flags[i] = internal::LoadBinary<std::uint8_t>(p + 20);
    if (!result.points_data[i].allFinite() || !std::isfinite(result.reflectance[i])) {
      *error = FileError(
          file, "vertex " + std::to_string(i) + ": x, y, z and reflectance must be finite numbers");
      return false;
    }
    if (flags[i] > 1 || (flags[i] == 1) != std::isfinite(result.temperature_c[i])) {
      *error = FileError(file, "vertex " + std::to_string(i) +
                                   ": 'seen' must be 1 exactly where the temperature is finite");
      return false;
    }
    if (stations) {
      result.station[i] = internal::LoadBinary<std::uint16_t>(p + 21);
      if (result.station[i] >= result.station_origins_data.size()) {
        *error = FileError(file, "vertex " + std::to_string(i) + ": station " +
                                     std::to_string(result.station[i]) + " has no '" +
                                     kStationOrigin + "' header comment");
        return false;
      }
    }
  }
  *cloud = std::move(result);
  *seen = std::move(flags);
  return true;
}

}  // namespace thermo::hw
