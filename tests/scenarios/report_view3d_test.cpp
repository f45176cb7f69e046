// Tests of the report's 3D-view payload (report_view3d.h): the decimation
// keeps at most kView3dMaxPoints points, evenly and deterministically; the
// quantized positions and palette indices decode to the cloud's points and
// the static renders' colours; the detected windows carry the recorded
// posteriors, P(error) = 1 − max posterior and the matched true window; the
// detected walls close at the room's corners; the figure cannot end its
// payload's <script> early.
#include "thermo/scenarios/report_view3d.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "thermo/scenarios/report_render.h"

namespace thermo::scenarios {
namespace {

using nlohmann::json;

std::vector<std::uint8_t> FromBase64(const std::string& text) {
  static const std::string kAlphabet =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::vector<std::uint8_t> out;
  std::uint32_t v = 0;
  int bits = 0;
  for (char c : text) {
    if (c == '=') break;
    v = (v << 6) | static_cast<std::uint32_t>(kAlphabet.find(c));
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<std::uint8_t>((v >> bits) & 0xff));
    }
  }
  return out;
}

GroundTruth BoxTruth(double x, double y) {
  GroundTruth truth;
  truth.floor_z_data = 0.0;
  truth.ceiling_z_data = 2.5;
  truth.walls[0] = {sim::WallSide::kSouth, {0, 1}, 0.0, {0, 0}, {1, 0}, x};
  truth.walls[1] = {sim::WallSide::kEast, {-1, 0}, -x, {x, 0}, {0, 1}, y};
  truth.walls[2] = {sim::WallSide::kNorth, {0, -1}, -y, {0, y}, {1, 0}, x};
  truth.walls[3] = {sim::WallSide::kWest, {1, 0}, 0.0, {0, 0}, {0, 1}, y};
  return truth;
}

std::array<Eigen::Vector3d, 4> SouthRectangle(double u0) {
  return {Eigen::Vector3d(u0, 0, 1), Eigen::Vector3d(u0 + 1, 0, 1), Eigen::Vector3d(u0 + 1, 0, 2),
          Eigen::Vector3d(u0, 0, 2)};
}

TEST(ReportView3d, DecimationKeepsAtMostTheCapEvenlyAndDeterministically) {
  std::vector<std::size_t> all(kView3dMaxPoints + 54321);
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = 3 * i;
  const std::vector<std::size_t> kept = DecimateEvenly(all, kView3dMaxPoints);
  ASSERT_EQ(kept.size(), kView3dMaxPoints);
  EXPECT_EQ(kept.front(), 0u);
  EXPECT_EQ(kept, DecimateEvenly(all, kView3dMaxPoints));
  for (std::size_t k = 1; k < kept.size(); ++k) {
    const std::size_t gap = (kept[k] - kept[k - 1]) / 3;  // 1 or 2 source points apart
    ASSERT_GE(gap, 1u);
    ASSERT_LE(gap, 2u);
  }
  EXPECT_GE(kept.back() / 3, all.size() - 2);  // reaches the end of the order
  const std::vector<std::size_t> few(all.begin(), all.begin() + 10);
  EXPECT_EQ(DecimateEvenly(few, kView3dMaxPoints), few);
}

TEST(ReportView3d, Base64MatchesRfc4648) {
  const std::string text = "foobar";
  const auto* bytes = reinterpret_cast<const std::uint8_t*>(text.data());
  const char* expected[] = {"", "Zg==", "Zm8=", "Zm9v", "Zm9vYg==", "Zm9vYmE=", "Zm9vYmFy"};
  for (std::size_t n = 0; n <= text.size(); ++n) EXPECT_EQ(Base64(bytes, n), expected[n]) << n;
}

struct Fixture {
  GroundTruth truth = BoxTruth(6.0, 4.0);
  core::ThermalCloud cloud;
  std::vector<std::size_t> shown;
  core::PipelineResult recorded;
  std::array<double, 2> range{18.0, 22.0};
  Fixture() {
    const std::size_t n = kView3dMaxPoints + 1000;
    for (std::size_t i = 0; i < n; ++i) {
      cloud.points_data.emplace_back(6.0f * (i % 1000) / 1000.0f, 4.0f * (i / 1000 % 200) / 200.0f,
                                     2.5f * static_cast<float>(i % 7) / 7.0f);
      cloud.temperature_c.push_back(i == 0 ? NAN : 17.0f + 6.0f * static_cast<float>(i % 11) / 10);
      shown.push_back(i);
    }
    truth.windows.resize(2);
    truth.windows[0].id = "w0";
    truth.windows[0].corners_data = SouthRectangle(1.0);
    truth.windows[0].state = sim::WindowState::kTilted;
    truth.windows[1].id = "w1";
    truth.windows[1].corners_data = SouthRectangle(3.0);
    truth.windows[1].state = sim::WindowState::kDamaged;
    recorded.walls.ok = true;
    for (std::size_t k = 0; k < 4; ++k) {
      recorded.walls.walls[k].normal = truth.walls[k].normal_data;
      recorded.walls.walls[k].offset = truth.walls[k].offset;
    }
    core::DetectedWindow a;
    a.corners_data = SouthRectangle(1.05);
    a.label = core::WindowLabel::kOpen;
    a.posterior = {0.2, 0.7, 0.1};
    core::DetectedWindow b = a;
    b.corners_data = SouthRectangle(4.5);
    b.label = core::WindowLabel::kDamaged;
    b.posterior = {0.25, 0.3, 0.45};
    recorded.windows = {a, b};
  }
};

TEST(ReportView3d, PayloadDecodesToTheCloudInTheRendersColours) {
  const Fixture f;
  const json payload = View3dPayload(f.cloud, f.shown, f.range, f.truth, f.recorded, {0, -1});
  const json& cloud = payload["cloud"];
  ASSERT_EQ(cloud["count"].get<std::size_t>(), kView3dMaxPoints);
  const auto positions = FromBase64(cloud["positions_u16"]);
  const auto index = FromBase64(cloud["colour_index"]);
  const auto palette = FromBase64(cloud["palette_rgb"]);
  ASSERT_EQ(positions.size(), 6 * kView3dMaxPoints);
  ASSERT_EQ(index.size(), kView3dMaxPoints);
  ASSERT_EQ(palette.size(), 3u * 256u);
  const std::vector<std::size_t> kept = DecimateEvenly(f.shown, kView3dMaxPoints);
  for (std::size_t k = 0; k < kept.size(); k += 997) {
    for (int a = 0; a < 3; ++a) {
      const int q = positions[6 * k + 2 * a] | (positions[6 * k + 2 * a + 1] << 8);
      const double p = cloud["origin"][a].get<double>() + cloud["step"][a].get<double>() * q;
      ASSERT_NEAR(p, f.cloud.points_data[kept[k]][a], 1e-4) << k << " axis " << a;
    }
    const float t = f.cloud.temperature_c[kept[k]];
    const std::uint8_t i = index[k];
    if (!std::isfinite(t)) {
      EXPECT_EQ(i, 255);
      continue;
    }
    // The palette entry is the renders' colour of the quantized temperature.
    const double quantized = f.range[0] + (f.range[1] - f.range[0]) * i / 254.0;
    EXPECT_NEAR(quantized, std::clamp<double>(t, f.range[0], f.range[1]), 4.0 / 254.0);
    const Rgb c = TemperatureColour(static_cast<float>(quantized), f.range);
    EXPECT_EQ(Rgb({palette[3u * i], palette[3u * i + 1], palette[3u * i + 2]}), c) << int{i};
  }
  EXPECT_EQ(index[0], 255);  // the NaN point
  EXPECT_EQ(Rgb({palette[765], palette[766], palette[767]}), kUnseenColour);
}

TEST(ReportView3d, DetectedWindowsCarryTheRecordedPosteriorsAndTheirMatch) {
  const Fixture f;
  const json payload = View3dPayload(f.cloud, f.shown, f.range, f.truth, f.recorded, {0, -1});
  const json& detected = payload["detected_windows"];
  ASSERT_EQ(detected.size(), 2u);
  EXPECT_EQ(detected[0]["label"], "open");
  EXPECT_EQ(detected[0]["posterior"], json::array({0.2, 0.7, 0.1}));
  EXPECT_NEAR(detected[0]["p_error"].get<double>(), 0.3, 1e-12);
  EXPECT_EQ(detected[0]["truth"], json({{"id", "w0"}, {"state", "tilted"}}));
  EXPECT_EQ(detected[0]["colour"], CssColour(LabelColour(core::WindowLabel::kOpen)));
  EXPECT_EQ(detected[1]["label"], "damaged");
  EXPECT_NEAR(detected[1]["p_error"].get<double>(), 0.55, 1e-12);
  EXPECT_TRUE(detected[1]["truth"].is_null());
  const json& truth = payload["true_windows"];
  ASSERT_EQ(truth.size(), 2u);
  EXPECT_EQ(truth[0]["colour"], CssColour(LabelColour(core::WindowLabel::kOpen)));  // tilted
  EXPECT_EQ(truth[1]["colour"], CssColour(LabelColour(core::WindowLabel::kDamaged)));
  EXPECT_EQ(truth[1]["corners"][2], json::array({4.0, 0.0, 2.0}));
}

TEST(ReportView3d, DetectedWallsMeetAtTheRoomCorners) {
  Fixture f;
  const json walls =
      View3dPayload(f.cloud, f.shown, f.range, f.truth, f.recorded, {0, -1})["walls"];
  ASSERT_EQ(walls.size(), 4u);
  // Wall 0 (south, y = 0) runs from its meeting with the west wall to the east wall.
  const json& south = walls[0]["corners"];
  EXPECT_NEAR(south[0][0].get<double>(), 0.0, 1e-9);
  EXPECT_NEAR(south[1][0].get<double>(), 6.0, 1e-9);
  EXPECT_NEAR(south[0][1].get<double>(), 0.0, 1e-9);
  EXPECT_NEAR(south[2][2].get<double>(), f.cloud.points_data[6].z(), 1e-6);  // highest shown point
  f.recorded.walls.ok = false;
  EXPECT_TRUE(
      View3dPayload(f.cloud, f.shown, f.range, f.truth, f.recorded, {0, -1})["walls"].empty());
}

TEST(ReportView3d, FigureEscapesTheScriptEndInThePayload) {
  Fixture f;
  f.truth.windows[0].id = "</script><b>x";
  const json payload = View3dPayload(f.cloud, {1, 2, 3}, f.range, f.truth, f.recorded, {0, -1});
  const std::string html = View3dFigure("room<1>", payload, 300);
  const std::size_t begin = html.find("<script type=\"application/json\">");
  ASSERT_NE(begin, std::string::npos);
  const std::size_t end = html.find("</script>", begin);
  ASSERT_NE(end, std::string::npos);
  const std::string text = html.substr(begin + 32, end - begin - 32);
  EXPECT_EQ(json::parse(text), payload);
  EXPECT_NE(html.find("id=\"view3d-room_1_\""), std::string::npos);
  EXPECT_NE(html.find("<canvas width=\"300\" height=\"300\">"), std::string::npos);
}

}  // namespace
}  // namespace thermo::scenarios
