// Tests of the dataset folder (hw/src/dataset_io.cpp): every file of
// docs/file-formats.md round-trips within its precision (bit for bit where the format allows),
// the layout and formats are as documented, and every error names the file.
#include "thermo/hw/dataset.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "test_util.h"

namespace thermo::hw {
namespace {

namespace fs = std::filesystem;

std::string ReadText(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

void WriteText(const fs::path& file, const std::string& text) {
  std::ofstream(file, std::ios::binary | std::ios::trunc) << text;
}

class DatasetFiles : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { dataset_ = new Dataset(testing::MakeSyntheticDataset(2, 3.0, 4)); }
  static void TearDownTestSuite() { delete dataset_; }
  // Writes the dataset into a fresh folder.
  void WriteFresh(const fs::path& dir) {
    std::string error;
    ASSERT_TRUE(WriteDataset(*dataset_, dir, false, &error)) << error;
  }
  // Reading must fail with a message that contains `needle`.
  void ExpectReadError(const fs::path& dir, const std::string& needle) {
    Dataset back;
    std::string error;
    EXPECT_FALSE(ReadDataset(dir, &back, &error));
    EXPECT_NE(error.find(needle), std::string::npos) << "error was: " << error;
  }
  static Dataset* dataset_;
};
Dataset* DatasetFiles::dataset_ = nullptr;

TEST_F(DatasetFiles, WritesTheDocumentedLayout) {
  testing::TempDir dir("layout");
  WriteFresh(dir.path());
  for (const char* file :
       {"dataset.yaml", "calibration/camera.yaml", "scans/scan000.3d", "scans/scan000.pose",
        "scans/scan000.ply", "scans/scan001.3d", "scans/scan001.pose", "scans/scan001.ply",
        "thermal/scan000_img00.png", "thermal/scan000_img00.yaml", "thermal/scan001_img03.png",
        "thermal/preview/scan000_img00.png", "thermal/preview/scan001_img03.png"})
    EXPECT_TRUE(fs::is_regular_file(dir.path() / file)) << file;
  // Station 0's pose is the identity in 3DTK form too.
  std::istringstream pose(ReadText(dir.path() / "scans/scan000.pose"));
  double v, sum = 0;
  int count = 0;
  while (pose >> v) {
    sum += std::abs(v);
    ++count;
  }
  EXPECT_EQ(count, 6);
  EXPECT_EQ(sum, 0.0);
  // The raw PNG is 16-bit single channel, the preview 8-bit colour.
  const cv::Mat raw =
      cv::imread((dir.path() / "thermal/scan000_img01.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(raw.type(), CV_16UC1);
  EXPECT_EQ(raw.at<std::uint16_t>(7, 9), dataset_->stations[0].images[1].raw[7 * 160 + 9]);
  const cv::Mat preview =
      cv::imread((dir.path() / "thermal/preview/scan000_img01.png").string(), cv::IMREAD_UNCHANGED);
  EXPECT_EQ(preview.type(), CV_8UC3);
  // dataset.yaml carries the software version and per-station image counts.
  const std::string yaml = ReadText(dir.path() / "dataset.yaml");
  EXPECT_NE(yaml.find("software_version"), std::string::npos);
  EXPECT_NE(yaml.find("head_angles_deg"), std::string::npos);
  // calibration/camera.yaml names the extrinsic as docs/file-formats.md does.
  const std::string camera = ReadText(dir.path() / "calibration/camera.yaml");
  EXPECT_NE(camera.find("T_scanner_camera"), std::string::npos);
}

TEST_F(DatasetFiles, ScanPlyIsInFrameDViaTheOdometryPose) {
  testing::TempDir dir("ply");
  WriteFresh(dir.path());
  const StationData& station = dataset_->stations[1];
  const std::string bytes = ReadText(dir.path() / "scans/scan001.ply");
  const std::string end = "end_header\n";
  const std::size_t offset = bytes.find(end) + end.size();
  const std::string header = bytes.substr(0, offset);
  EXPECT_NE(header.find("format binary_little_endian 1.0"), std::string::npos);
  EXPECT_NE(header.find("property uint column"), std::string::npos);
  ASSERT_EQ(bytes.size() - offset, station.scan.points_scanner.size() * 24);
  for (std::size_t i = 0; i < station.scan.points_scanner.size(); i += 97) {
    float xyz[3];
    std::uint32_t row_col[2];
    std::memcpy(xyz, bytes.data() + offset + 24 * i, 12);
    std::memcpy(row_col, bytes.data() + offset + 24 * i + 16, 8);
    const Eigen::Vector3d expected =
        station.T_data_scanner * station.scan.points_scanner[i].cast<double>();
    EXPECT_NEAR(xyz[0], expected.x(), 1e-5);
    EXPECT_NEAR(xyz[1], expected.y(), 1e-5);
    EXPECT_NEAR(xyz[2], expected.z(), 1e-5);
    EXPECT_EQ(row_col[0], station.scan.row[i]);
    EXPECT_EQ(row_col[1], station.scan.col[i]);
  }
}

TEST_F(DatasetFiles, RoundTripIsBitExact) {
  testing::TempDir dir("roundtrip");
  WriteFresh(dir.path());
  Dataset back;
  std::string error;
  ASSERT_TRUE(ReadDataset(dir.path(), &back, &error)) << error;
  EXPECT_EQ(back.name, dataset_->name);
  EXPECT_EQ(back.seed, dataset_->seed);
  EXPECT_EQ(back.scanner_model, dataset_->scanner_model);
  EXPECT_EQ(back.calibration.K, dataset_->calibration.K);
  EXPECT_EQ(back.calibration.distortion, dataset_->calibration.distortion);
  EXPECT_EQ(back.calibration.T_head_camera.matrix(), dataset_->calibration.T_head_camera.matrix());
  EXPECT_EQ(back.calibration.width, 160);
  ASSERT_EQ(back.stations.size(), dataset_->stations.size());
  for (std::size_t s = 0; s < back.stations.size(); ++s) {
    const StationData& a = dataset_->stations[s];
    const StationData& b = back.stations[s];
    EXPECT_EQ(a.T_data_scanner.matrix(), b.T_data_scanner.matrix());
    EXPECT_EQ(a.scan.points_scanner, b.scan.points_scanner);
    EXPECT_EQ(a.scan.reflectance, b.scan.reflectance);
    EXPECT_EQ(a.scan.row, b.scan.row);
    EXPECT_EQ(a.scan.col, b.scan.col);
    EXPECT_EQ(a.scan.rows, b.scan.rows);
    EXPECT_EQ(a.scan.cols, b.scan.cols);
    EXPECT_EQ(a.scan.timestamp_end_s, b.scan.timestamp_end_s);
    ASSERT_EQ(a.images.size(), b.images.size());
    for (std::size_t k = 0; k < a.images.size(); ++k) {
      EXPECT_EQ(a.images[k].raw, b.images[k].raw);
      EXPECT_EQ(a.images[k].celsius, b.images[k].celsius);
      EXPECT_EQ(a.images[k].head_angle_rad, b.images[k].head_angle_rad);
      EXPECT_EQ(a.images[k].timestamp_s, b.images[k].timestamp_s);
    }
  }
}

TEST_F(DatasetFiles, PoseFileAloneGivesThePoseWithinRounding) {
  // A real recording has only the 3DTK .pose: drop the exact matrix from dataset.yaml.
  testing::TempDir dir("posefile");
  WriteFresh(dir.path());
  cv::FileStorage in((dir.path() / "dataset.yaml").string(), cv::FileStorage::READ);
  std::string yaml = ReadText(dir.path() / "dataset.yaml");
  std::size_t pos;
  while ((pos = yaml.find("T_data_scanner")) != std::string::npos) {
    const std::size_t end = yaml.find("images:", pos);
    yaml.erase(pos, end - pos);
  }
  WriteText(dir.path() / "dataset.yaml", yaml);
  Dataset back;
  std::string error;
  ASSERT_TRUE(ReadDataset(dir.path(), &back, &error)) << error;
  EXPECT_LT(
      (back.stations[1].T_data_scanner.matrix() - dataset_->stations[1].T_data_scanner.matrix())
          .cwiseAbs()
          .maxCoeff(),
      1e-12);
}

TEST_F(DatasetFiles, RefusesNonEmptyFolderUnlessOverwrite) {
  testing::TempDir dir("refuse");
  fs::create_directories(dir.path());
  WriteText(dir.path() / "notes.txt", "user file");
  std::string error;
  EXPECT_FALSE(WriteDataset(*dataset_, dir.path(), false, &error));
  EXPECT_NE(error.find(dir.path().string()), std::string::npos) << error;
  EXPECT_NE(error.find("not empty"), std::string::npos) << error;
  EXPECT_FALSE(fs::exists(dir.path() / "dataset.yaml"));
  EXPECT_TRUE(WriteDataset(*dataset_, dir.path(), true, &error)) << error;
  EXPECT_EQ(ReadText(dir.path() / "notes.txt"), "user file");
}

TEST_F(DatasetFiles, MissingFilesAreNamed) {
  testing::TempDir dir("missing");
  WriteFresh(dir.path());
  fs::remove(dir.path() / "thermal/scan001_img02.png");
  ExpectReadError(dir.path(), "scan001_img02.png: missing file");
  fs::remove(dir.path() / "scans/scan001.3d");
  ExpectReadError(dir.path(), "scan001.3d: missing file");
  fs::remove(dir.path() / "calibration/camera.yaml");
  ExpectReadError(dir.path(), "camera.yaml: missing file");
  fs::remove(dir.path() / "dataset.yaml");
  ExpectReadError(dir.path(), "dataset.yaml: missing file");
  ExpectReadError(dir.path() / "nowhere", "nowhere: dataset folder does not exist");
}

TEST_F(DatasetFiles, WrongImageSizeAndUnreadablePngAreNamed) {
  testing::TempDir dir("png");
  WriteFresh(dir.path());
  const fs::path png = dir.path() / "thermal/scan000_img01.png";
  cv::imwrite(png.string(), cv::Mat(80, 100, CV_16UC1, cv::Scalar(1200)));
  ExpectReadError(dir.path(), "scan000_img01.png: image is 100x80");
  cv::imwrite(png.string(), cv::Mat(120, 160, CV_8UC1, cv::Scalar(12)));
  ExpectReadError(dir.path(), "scan000_img01.png: must be a 16-bit single-channel PNG");
  WriteText(png, "this is not a PNG");
  ExpectReadError(dir.path(), "scan000_img01.png: unreadable PNG");
}

TEST_F(DatasetFiles, CalibrationMatrixOfWrongShapeIsNamed) {
  testing::TempDir dir("calib");
  WriteFresh(dir.path());
  const fs::path file = dir.path() / "calibration/camera.yaml";
  {
    cv::FileStorage out(file.string(), cv::FileStorage::WRITE);
    out << "K" << cv::Mat::eye(2, 3, CV_64F) << "distortion" << cv::Mat::zeros(1, 5, CV_64F)
        << "image_width" << 160 << "image_height" << 120 << "T_scanner_camera"
        << cv::Mat::eye(4, 4, CV_64F);
  }
  ExpectReadError(dir.path(), "camera.yaml: calibration matrix 'K' must be 3x3, got 2x3");
  {
    cv::FileStorage out(file.string(), cv::FileStorage::WRITE);
    out << "K" << cv::Mat::eye(3, 3, CV_64F) << "distortion" << cv::Mat::zeros(1, 5, CV_64F)
        << "image_width" << 160 << "image_height" << 120 << "T_scanner_camera"
        << cv::Mat::eye(3, 4, CV_64F);
  }
  ExpectReadError(dir.path(), "camera.yaml: 'T_scanner_camera' must be a 4x4 matrix, got 3x4");
  {
    cv::FileStorage out(file.string(), cv::FileStorage::WRITE);
    out << "K" << cv::Mat::eye(3, 3, CV_64F) << "distortion" << cv::Mat::zeros(1, 4, CV_64F)
        << "image_width" << 160 << "image_height" << 120 << "T_scanner_camera"
        << cv::Mat::eye(4, 4, CV_64F);
  }
  ExpectReadError(dir.path(), "camera.yaml: 'distortion' must be 1x5");
  WriteText(file, "K: [1, 2\n  : : bad yaml {");
  ExpectReadError(dir.path(), "camera.yaml:");
}

// OpenCV 4.6's YAML parser loops without end when its first collection ends
// before the end of the text and a '-' follows; such files are refused with
// their line before OpenCV sees them (on broken code this test hangs until
// the ctest timeout).
TEST_F(DatasetFiles, YamlThatWouldHangOpenCvIsRefusedWithItsLine) {
  testing::TempDir dir("hang");
  WriteFresh(dir.path());
  const fs::path camera = dir.path() / "calibration/camera.yaml";
  WriteText(camera, "%YAML:1.0\n s:4\nd) -\n");  // the fuzzer's input, minimized
  ExpectReadError(dir.path(), "camera.yaml:3: indented less than the first key (0 < 1 spaces)");
  WriteText(camera, "%YAML:1.0\nK: 1\n...\n-\n");
  ExpectReadError(dir.path(), "camera.yaml:3: a YAML document ends here ('...')");
  WriteText(camera, "%YAML:1.0\n---s:5\nwid-\nw");  // the mapping would start at column 3
  ExpectReadError(dir.path(), "camera.yaml:2: text after '---' on its line");
  WriteText(camera, "%YAML:1.0\n---\n- 1\n");
  ExpectReadError(dir.path(), "camera.yaml:3: the top level must be a mapping of keys");
  WriteText(camera, "%YAML:1.0\n# only a comment\n");
  ExpectReadError(dir.path(), "camera.yaml: no YAML content");
  // dataset.yaml and the thermal frames' YAML go through the same reader.
  testing::TempDir frame_dir("hang_frame");
  WriteFresh(frame_dir.path());
  const fs::path frame = frame_dir.path() / "thermal/scan000_img01.yaml";
  ASSERT_TRUE(fs::exists(frame));
  WriteText(frame, "%YAML:1.0\n  head_angle_rad: 0.1\n d: -\n");
  ExpectReadError(frame_dir.path(), "scan000_img01.yaml:3: indented less than the first key");
  testing::TempDir top_dir("hang_dataset");
  WriteFresh(top_dir.path());
  WriteText(top_dir.path() / "dataset.yaml",
            ReadText(top_dir.path() / "dataset.yaml") + "...\n-\n");
  ExpectReadError(top_dir.path(), "dataset.yaml:");
  // What the layout admits: directives, '---', comments and blank lines at
  // any indentation, continuation lines indented further.
  std::string error;
  EXPECT_TRUE(CheckYamlLayout("%YAML:1.0\n---  # c\n# c\nK: 1\n\n      # x\n  \na: [1,\n    2]\n",
                              "f.yaml", &error))
      << error;
  EXPECT_FALSE(CheckYamlLayout("a: 1\n---\nb: 2\n", "f.yaml", &error));
  EXPECT_EQ(error.rfind("f.yaml:2: a YAML document ends here ('---')", 0), 0u) << error;
}

TEST_F(DatasetFiles, MoreImagesThanHeadAnglesIsNamed) {
  testing::TempDir dir("angles");
  WriteFresh(dir.path());
  std::string yaml = ReadText(dir.path() / "dataset.yaml");
  const std::size_t pos = yaml.find("images: 4");
  ASSERT_NE(pos, std::string::npos) << yaml;
  yaml.replace(pos, 9, "images: 6");
  WriteText(dir.path() / "dataset.yaml", yaml);
  ExpectReadError(dir.path(), "dataset.yaml: stations[0].lists 6 images but only 4 head angles");
}

TEST_F(DatasetFiles, TruncatedPlyAndBadScanLineAreNamed) {
  testing::TempDir dir("truncated");
  WriteFresh(dir.path());
  const fs::path ply = dir.path() / "scans/scan001.ply";
  fs::resize_file(ply, fs::file_size(ply) - 10);
  ExpectReadError(dir.path(), "scan001.ply: truncated PLY");
  const fs::path scan = dir.path() / "scans/scan000.3d";
  const std::string text = ReadText(scan);
  const std::size_t lines = static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
  WriteText(scan, text + "1 2 3\n");
  ExpectReadError(dir.path(), "scan000.3d:" + std::to_string(lines + 1) + ":");
}

TEST_F(DatasetFiles, EditedPoseFileThatDisagreesIsNamed) {
  testing::TempDir dir("pose_edit");
  WriteFresh(dir.path());
  WriteText(dir.path() / "scans/scan001.pose", "10 20 30\n0 5 0\n");
  ExpectReadError(dir.path(), "scan001.pose: disagrees with stations[1].T_data_scanner");
}

TEST(MappedCloud, RoundTripsAndRejectsTruncation) {
  testing::TempDir dir("mapped");
  core::ThermalCloud cloud;
  std::vector<std::uint8_t> seen;
  for (int i = 0; i < 1000; ++i) {
    cloud.points_data.emplace_back(0.01f * i, -0.02f * i, 1.5f);
    const bool is_seen = i % 3 != 0;
    cloud.temperature_c.push_back(is_seen ? 10.0f + 0.01f * i : std::nanf(""));
    cloud.reflectance.push_back(0.001f * i);
    seen.push_back(is_seen ? 1 : 0);
  }
  const fs::path file = dir.path() / "mapped" / "cloud.ply";
  std::string error;
  ASSERT_TRUE(WriteMappedCloud(cloud, seen, file, &error)) << error;
  core::ThermalCloud back;
  std::vector<std::uint8_t> back_seen;
  ASSERT_TRUE(ReadMappedCloud(file, &back, &back_seen, &error)) << error;
  EXPECT_EQ(back.points_data, cloud.points_data);
  EXPECT_EQ(back.reflectance, cloud.reflectance);
  EXPECT_EQ(back_seen, seen);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (seen[i]) {
      EXPECT_EQ(back.temperature_c[i], cloud.temperature_c[i]);
    } else {
      EXPECT_TRUE(std::isnan(back.temperature_c[i]));
    }
  }
  // Without stations no station column is written, and none is read back.
  EXPECT_TRUE(back.station.empty());
  // With stations: a ushort column and the origins in the header, read back exactly.
  core::ThermalCloud with_stations = cloud;
  with_stations.station_origins_data = {Eigen::Vector3f(0, 0, 0),
                                        Eigen::Vector3f(1.25f, -0.1f, 0.03f)};
  for (int i = 0; i < 1000; ++i) with_stations.station.push_back(i < 600 ? 0 : 1);
  const fs::path file2 = dir.path() / "mapped" / "cloud2.ply";
  ASSERT_TRUE(WriteMappedCloud(with_stations, seen, file2, &error)) << error;
  ASSERT_TRUE(ReadMappedCloud(file2, &back, &back_seen, &error)) << error;
  EXPECT_EQ(back.station, with_stations.station);
  EXPECT_EQ(back.station_origins_data, with_stations.station_origins_data);
  EXPECT_EQ(back.points_data, cloud.points_data);
  EXPECT_EQ(back_seen, seen);
  EXPECT_TRUE(back.IsConsistent());
  fs::resize_file(file2, fs::file_size(file2) - 1);
  EXPECT_FALSE(ReadMappedCloud(file2, &back, &back_seen, &error));
  EXPECT_NE(error.find("cloud2.ply: truncated PLY"), std::string::npos) << error;
  fs::resize_file(file, fs::file_size(file) - 1);
  EXPECT_FALSE(ReadMappedCloud(file, &back, &back_seen, &error));
  EXPECT_NE(error.find("cloud.ply: truncated PLY"), std::string::npos) << error;
  seen.pop_back();
  EXPECT_FALSE(WriteMappedCloud(cloud, seen, file, &error));
  EXPECT_NE(error.find("cloud.ply"), std::string::npos) << error;
}

// Replaces the first occurrence of `from` in file by `to`; false when absent.
bool EditFile(const fs::path& file, const std::string& from, const std::string& to) {
  std::string text = ReadText(file);
  const std::size_t at = text.find(from);
  if (at == std::string::npos) return false;
  text.replace(at, from.size(), to);
  WriteText(file, text);
  return true;
}

// Numbers that parse but are not finite (or overflow the float points) are
// refused by the reader, naming the file, the line or key.
TEST_F(DatasetFiles, NonFiniteAndHugeNumbersAreNamed) {
  testing::TempDir dir("nonfinite");
  WriteFresh(dir.path());
  const fs::path scan = dir.path() / "scans/scan000.3d";
  const std::string scan_text = ReadText(scan);
  WriteText(scan, "1e300 " + scan_text.substr(scan_text.find(' ') + 1));
  ExpectReadError(dir.path(), "scan000.3d:1: expected 4 numbers");
  WriteText(scan, scan_text);
  const fs::path pose = dir.path() / "scans/scan001.pose";
  const std::string pose_text = ReadText(pose);
  WriteText(pose, "1e300 0 0\n0 0 0\n");
  ExpectReadError(dir.path(), "scan001.pose:1: position 1e300 cm is beyond");
  WriteText(pose, pose_text);

  const fs::path camera = dir.path() / "calibration/camera.yaml";
  const std::string camera_text = ReadText(camera);
  const cv::Mat K = (cv::Mat_<double>(3, 3) << 150, 0, 80, 0, 150, 60, 0, 0, 1);
  for (const double k1 : {std::nan(""), 1e6}) {
    cv::FileStorage out(camera.string(), cv::FileStorage::WRITE);
    out << "K" << K << "distortion" << (cv::Mat_<double>(1, 5) << k1, 0, 0, 0, 0) << "image_width"
        << 160 << "image_height" << 120 << "T_scanner_camera" << cv::Mat::eye(4, 4, CV_64F);
    out.release();
    ExpectReadError(dir.path(),
                    "camera.yaml: 'distortion' k1 must be a finite number in [-10, 10]");
  }
  WriteText(camera, camera_text);

  // A NaN head angle: in the frame's yaml and in dataset.yaml's list.
  const fs::path frame = dir.path() / "thermal/scan000_img01.yaml";
  const std::string frame_text = ReadText(frame);
  const std::size_t at = frame_text.find("head_angle_deg: ");
  ASSERT_NE(at, std::string::npos) << frame_text;
  const std::size_t end = frame_text.find('\n', at);
  WriteText(frame, frame_text.substr(0, at) + "head_angle_deg: .nan" + frame_text.substr(end));
  ExpectReadError(dir.path(), "scan000_img01.yaml: 'head_angle_deg' must be a finite number");
  WriteText(frame, frame_text);
  const fs::path yaml = dir.path() / "dataset.yaml";
  const std::string yaml_text = ReadText(yaml);
  const std::size_t list = yaml_text.find("head_angles_deg: [ ");
  ASSERT_NE(list, std::string::npos) << yaml_text;
  const std::size_t comma = yaml_text.find(',', list);
  WriteText(yaml, yaml_text.substr(0, list) + "head_angles_deg: [ .nan" + yaml_text.substr(comma));
  ExpectReadError(dir.path(), "dataset.yaml: 'head_angles_deg' must be a list of finite numbers");
  WriteText(yaml, yaml_text);
  Dataset back;
  std::string error;
  EXPECT_TRUE(ReadDataset(dir.path(), &back, &error)) << error;
}

// The CRC-32 of PNG chunks (ISO 3309).
std::uint32_t Crc32(const unsigned char* data, std::size_t size) {
  std::uint32_t crc = 0xffffffffu;
  for (std::size_t i = 0; i < size; ++i) {
    crc ^= data[i];
    for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xedb88320u & (0u - (crc & 1u)));
  }
  return crc ^ 0xffffffffu;
}

// A PNG whose header announces 30000 x 30000 pixels (valid IHDR chunk, CRC
// included) is refused from its header, before it is decoded.
TEST_F(DatasetFiles, HugePngHeaderIsRefusedBeforeDecoding) {
  testing::TempDir dir("huge_png");
  WriteFresh(dir.path());
  const fs::path png = dir.path() / "thermal/scan001_img02.png";
  std::string bytes = ReadText(png);
  ASSERT_GT(bytes.size(), 33u);
  ASSERT_EQ(bytes.substr(12, 4), "IHDR");
  auto* ihdr = reinterpret_cast<unsigned char*>(bytes.data());
  for (int at : {16, 20}) {
    const std::uint32_t side = 30000;
    for (int b = 0; b < 4; ++b) ihdr[at + b] = static_cast<unsigned char>(side >> (24 - 8 * b));
  }
  const std::uint32_t crc = Crc32(ihdr + 12, 17);
  for (int b = 0; b < 4; ++b) ihdr[29 + b] = static_cast<unsigned char>(crc >> (24 - 8 * b));
  WriteText(png, bytes);
  ExpectReadError(dir.path(),
                  "scan001_img02.png: PNG header announces 30000x30000 pixels; at most 4096");
  // camera.yaml is held to the same limit.
  const fs::path camera = dir.path() / "calibration/camera.yaml";
  ASSERT_TRUE(EditFile(camera, "image_width: 160", "image_width: 30000"));
  ExpectReadError(dir.path(),
                  "camera.yaml: image_width and image_height must be whole numbers in "
                  "[1, 4096] (got 30000x120)");
}

// A PLY header announcing more vertices than the file holds is refused from
// the sizes, before anything is allocated for them (count x record size would
// wrap around in 64 bits).
TEST(MappedCloud, HugeVertexCountIsRefusedFromTheFileSize) {
  testing::TempDir dir("huge_ply");
  fs::create_directories(dir.path());
  const fs::path file = dir.path() / "cloud.ply";
  std::string text =
      "ply\nformat binary_little_endian 1.0\nelement vertex 8800000000000000000\n"
      "property float x\nproperty float y\nproperty float z\nproperty float temperature\n"
      "property float reflectance\nproperty uchar seen\nend_header\n";
  text += std::string(10 * 21, '\0');
  WriteText(file, text);
  core::ThermalCloud cloud;
  std::vector<std::uint8_t> seen;
  std::string error;
  EXPECT_FALSE(ReadMappedCloud(file, &cloud, &seen, &error));
  EXPECT_NE(error.find("cloud.ply: truncated PLY: header announces 8800000000000000000 vertices of "
                       "21 bytes but the file has "),
            std::string::npos)
      << error;
  EXPECT_NE(error.find("(room for 10 vertices)"), std::string::npos) << error;
}

// A NaN coordinate or reflectance in the mapped cloud is bad input, named
// with the vertex.
TEST(MappedCloud, NonFiniteCoordinateIsNamed) {
  testing::TempDir dir("nan_ply");
  core::ThermalCloud cloud;
  std::vector<std::uint8_t> seen;
  for (int i = 0; i < 10; ++i) {
    cloud.points_data.emplace_back(0.1f * i, 1.0f, 1.5f);
    cloud.temperature_c.push_back(20.0f);
    cloud.reflectance.push_back(0.5f);
    seen.push_back(1);
  }
  const fs::path file = dir.path() / "mapped" / "cloud.ply";
  std::string error;
  core::ThermalCloud back;
  std::vector<std::uint8_t> back_seen;
  cloud.points_data[3].y() = std::nanf("");
  ASSERT_TRUE(WriteMappedCloud(cloud, seen, file, &error)) << error;
  EXPECT_FALSE(ReadMappedCloud(file, &back, &back_seen, &error));
  EXPECT_NE(error.find("cloud.ply: vertex 3: x, y, z and reflectance must be finite"),
            std::string::npos)
      << error;
  cloud.points_data[3].y() = 1.0f;
  cloud.reflectance[7] = std::numeric_limits<float>::infinity();
  ASSERT_TRUE(WriteMappedCloud(cloud, seen, file, &error)) << error;
  EXPECT_FALSE(ReadMappedCloud(file, &back, &back_seen, &error));
  EXPECT_NE(error.find("cloud.ply: vertex 7:"), std::string::npos) << error;
}

TEST(Optris, DecodeMatchesTheDatasheetEncoding) {
  EXPECT_EQ(DecodeOptrisRaw(1000), 0.0f);
  EXPECT_EQ(DecodeOptrisRaw(1215), 21.5f);
  EXPECT_EQ(DecodeOptrisRaw(800), -20.0f);
  EXPECT_EQ(ScanStem(7), "scan007");
  EXPECT_EQ(ImageStem(12, 3), "scan012_img03");
}

}  // namespace
}  // namespace thermo::hw
