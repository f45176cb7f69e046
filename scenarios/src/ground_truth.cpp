// Ground truth of a room in the data frame D (docs/frames.md): the walls as 2D
// lines with inward unit normals, windows' corners on the interior wall
// planes, floor and ceiling heights and the true station poses; and its JSON
// file truth/ground_truth.json.
#include "thermo/scenarios/ground_truth.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

namespace thermo::scenarios {

namespace {

constexpr double kPi = 3.14159265358979323846;

double Radians(double degrees) { return degrees * kPi / 180.0; }

// A wall of the room frame R: start corner, unit direction along it and
// unit normal into the room (docs/scenario-schema.md: a wall starts at its corner with the
// smaller room-frame coordinate).
struct RoomWall {
  Eigen::Vector2d start, direction, normal;
  double length;
};

RoomWall WallInRoom(const sim::RoomSpec& spec, sim::WallSide side) {
  const double x = spec.size.x(), y = spec.size.y();
  switch (side) {
    case sim::WallSide::kSouth:
      return {{0, 0}, {1, 0}, {0, 1}, x};
    case sim::WallSide::kEast:
      return {{x, 0}, {0, 1}, {-1, 0}, y};
    case sim::WallSide::kNorth:
      return {{0, y}, {1, 0}, {0, -1}, x};
    case sim::WallSide::kWest:
      return {{0, 0}, {0, 1}, {1, 0}, y};
  }
  return {{0, 0}, {1, 0}, {0, 1}, x};
}

nlohmann::json MatrixJson(const Eigen::Isometry3d& T) {
  nlohmann::json rows = nlohmann::json::array();
  for (int r = 0; r < 4; ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (int c = 0; c < 4; ++c) row.push_back(T.matrix()(r, c));
    rows.push_back(row);
  }
  return rows;
}

bool MatrixFromJson(const nlohmann::json& j, Eigen::Isometry3d* T) {
  if (!j.is_array() || j.size() != 4) return false;
  Eigen::Matrix4d m;
  for (int r = 0; r < 4; ++r) {
    if (!j[r].is_array() || j[r].size() != 4) return false;
    for (int c = 0; c < 4; ++c) {
      if (!j[r][c].is_number()) return false;
      m(r, c) = j[r][c].get<double>();
    }
  }
  T->matrix() = m;
  return true;
}

template <typename Enum>
bool EnumFromString(const std::string& text, int count, Enum* out) {
  for (int i = 0; i < count; ++i) {
    if (text == sim::ToString(static_cast<Enum>(i))) {
      *out = static_cast<Enum>(i);
      return true;
    }
  }
  return false;
}

}  // namespace

std::vector<Eigen::Isometry3d> TrueWorldStationPoses(const sim::RoomSpec& spec) {
  const Eigen::Isometry3d T_world_room(
      Eigen::AngleAxisd(Radians(spec.yaw_deg), Eigen::Vector3d::UnitZ()));
  std::vector<Eigen::Isometry3d> T_world_station;
  for (const sim::StationSpec& station : spec.stations) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() =
        Eigen::AngleAxisd(Radians(station.yaw_deg), Eigen::Vector3d::UnitZ()).toRotationMatrix();
    T.translation() = T_world_room * station.position;
    T_world_station.push_back(T);
  }
  return T_world_station;
}

GroundTruth ComputeGroundTruth(const sim::RoomSpec& spec) {
  const std::vector<Eigen::Isometry3d> T_world_station = TrueWorldStationPoses(spec);
  const Eigen::Isometry3d T_data_world =
      T_world_station.empty() ? Eigen::Isometry3d::Identity() : T_world_station[0].inverse();
  std::vector<Eigen::Isometry3d> T_data_station;
  for (const Eigen::Isometry3d& T : T_world_station) T_data_station.push_back(T_data_world * T);
  return ComputeGroundTruth(spec, T_data_world, T_data_station);
}

GroundTruth ComputeGroundTruth(const sim::RoomSpec& spec, const Eigen::Isometry3d& T_data_world,
                               const std::vector<Eigen::Isometry3d>& T_data_station) {
  GroundTruth truth;
  truth.room = spec.name;
  truth.T_data_world = T_data_world;
  truth.T_data_station = T_data_station;
  const Eigen::Isometry3d T_world_room(
      Eigen::AngleAxisd(Radians(spec.yaw_deg), Eigen::Vector3d::UnitZ()));
  const Eigen::Isometry3d T_data_room = T_data_world * T_world_room;
  auto to_data = [&](const Eigen::Vector3d& p_room) {
    return Eigen::Vector3d(T_data_room * p_room);
  };

  for (int side = 0; side < 4; ++side) {
    const RoomWall wall = WallInRoom(spec, static_cast<sim::WallSide>(side));
    TruthWall& out = truth.walls[side];
    out.side = static_cast<sim::WallSide>(side);
    const Eigen::Vector3d start_data = to_data(Eigen::Vector3d(wall.start.x(), wall.start.y(), 0));
    Eigen::Vector3d normal_data =
        T_data_room.linear() * Eigen::Vector3d(wall.normal.x(), wall.normal.y(), 0);
    Eigen::Vector3d direction_data =
        T_data_room.linear() * Eigen::Vector3d(wall.direction.x(), wall.direction.y(), 0);
    out.normal_data = normal_data.head<2>().normalized();
    out.direction_data = direction_data.head<2>().normalized();
    out.start_data = start_data.head<2>();
    out.offset = out.normal_data.dot(out.start_data);
    out.length = wall.length;
  }

  for (const sim::WindowSpec& w : spec.windows) {
    TruthWindow window;
    window.id = w.id;
    window.wall = static_cast<int>(w.wall);
    window.state = w.state;
    window.opening = (w.state == sim::WindowState::kOpen || w.state == sim::WindowState::kTilted)
                         ? w.opening
                         : 0.0;
    window.leak_severity = w.leak_severity;
    window.leak_edges = w.leak_edges;
    window.glazing_u = w.glazing_u;
    const RoomWall wall = WallInRoom(spec, w.wall);
    const Eigen::Vector2d a = wall.start + wall.direction * w.offset;
    const Eigen::Vector2d b = wall.start + wall.direction * (w.offset + w.width);
    // Seen from inside, "right" is −n × z; the end with the smaller coordinate
    // along it is the left end.
    const Eigen::Vector3d right =
        -Eigen::Vector3d(wall.normal.x(), wall.normal.y(), 0).cross(Eigen::Vector3d::UnitZ());
    const bool a_is_left = right.head<2>().dot(a) < right.head<2>().dot(b);
    const Eigen::Vector2d left = a_is_left ? a : b, right_end = a_is_left ? b : a;
    const double z0 = w.sill, z1 = w.sill + w.height;
    window.corners_data = {
        to_data({left.x(), left.y(), z0}), to_data({right_end.x(), right_end.y(), z0}),
        to_data({right_end.x(), right_end.y(), z1}), to_data({left.x(), left.y(), z1})};
    truth.windows.push_back(window);
  }
  truth.floor_z_data = to_data(Eigen::Vector3d::Zero()).z();
  truth.ceiling_z_data = to_data(Eigen::Vector3d(0, 0, spec.size.z())).z();
  truth.features = RoomFeatures(spec);
  truth.indoor_c = spec.indoor_c;
  truth.outdoor_c = spec.outdoor_c;
  truth.wall_thickness_m = spec.wall_thickness;
  return truth;
}

std::vector<std::string> RoomFeatures(const sim::RoomSpec& spec) {
  std::vector<std::string> features;
  const double yaw_mod = std::fmod(std::abs(spec.yaw_deg), 90.0);
  if (std::min(yaw_mod, 90.0 - yaw_mod) > 0.5) features.push_back("rotated");
  const double dt = spec.indoor_c - spec.outdoor_c;
  if (std::abs(dt) < 10.0) features.push_back("low_dt");
  if (std::abs(dt) >= 20.0) features.push_back("high_dt");
  if (spec.outdoor_c > spec.indoor_c) features.push_back("cooling");
  if (spec.stations.size() > 1) features.push_back("multi_station");
  if (spec.stations.size() > 1 &&
      (spec.pose_noise_translation_m > 0 || spec.pose_noise_rotation_deg > 0))
    features.push_back("pose_noise");
  int boxes = 0;
  bool heater = false, hot = false, cold = false;
  for (const sim::ObjectSpec& o : spec.objects) {
    if (o.kind == sim::ObjectKind::kHeater) {
      heater = true;
      continue;
    }
    ++boxes;
    if (o.temp_c >= spec.indoor_c + 10.0) hot = true;
    if (o.temp_c <= spec.indoor_c - 10.0) cold = true;
  }
  if (heater) features.push_back("heater");
  if (hot) features.push_back("hot_objects");
  if (cold) features.push_back("cold_objects");
  if (boxes >= 4) features.push_back("clutter");
  int per_wall[4] = {0, 0, 0, 0};
  std::set<int> states;
  for (const sim::WindowSpec& w : spec.windows) {
    ++per_wall[static_cast<int>(w.wall) & 3];
    states.insert(static_cast<int>(w.state));
  }
  if (*std::max_element(per_wall, per_wall + 4) >= 2) features.push_back("multi_window_wall");
  for (const sim::StationSpec& s : spec.stations) {
    const double d = std::min({s.position.x(), s.position.y(), spec.size.x() - s.position.x(),
                               spec.size.y() - s.position.y()});
    if (d < 0.8) {
      features.push_back("near_wall_station");
      break;
    }
  }
  if (spec.size.x() * spec.size.y() >= 50.0) features.push_back("large_room");
  for (int s : states) {
    features.push_back(std::string("state_") + sim::ToString(static_cast<sim::WindowState>(s)));
  }
  return features;
}

bool WriteGroundTruth(const GroundTruth& truth, const std::filesystem::path& file,
                      std::string* error) {
  nlohmann::json j;
  j["schema"] = "thermo-truth/1";
  j["room"] = truth.room;
  j["frame"] = "D";
  j["features"] = truth.features;
  j["walls"] = nlohmann::json::array();
  for (const TruthWall& wall : truth.walls) {
    j["walls"].push_back({{"side", sim::ToString(wall.side)},
                          {"normal", {wall.normal_data.x(), wall.normal_data.y()}},
                          {"offset", wall.offset},
                          {"start", {wall.start_data.x(), wall.start_data.y()}},
                          {"direction", {wall.direction_data.x(), wall.direction_data.y()}},
                          {"length", wall.length}});
  }
  j["windows"] = nlohmann::json::array();
  for (const TruthWindow& w : truth.windows) {
    nlohmann::json corners = nlohmann::json::array();
    for (const Eigen::Vector3d& c : w.corners_data) corners.push_back({c.x(), c.y(), c.z()});
    nlohmann::json edges = nlohmann::json::array();
    for (sim::LeakEdge e : w.leak_edges) edges.push_back(sim::ToString(e));
    j["windows"].push_back({{"id", w.id},
                            {"wall", w.wall},
                            {"state", sim::ToString(w.state)},
                            {"opening", w.opening},
                            {"leak_severity", w.leak_severity},
                            {"leak_edges", edges},
                            {"glazing_u", w.glazing_u},
                            {"corners", corners}});
  }
  if (std::isfinite(truth.indoor_c) && std::isfinite(truth.outdoor_c) &&
      std::isfinite(truth.wall_thickness_m)) {
    j["conditions"] = {{"indoor_c", truth.indoor_c},
                       {"outdoor_c", truth.outdoor_c},
                       {"wall_thickness_m", truth.wall_thickness_m}};
  }
  j["floor_z"] = truth.floor_z_data;
  j["ceiling_z"] = truth.ceiling_z_data;
  j["T_data_world"] = MatrixJson(truth.T_data_world);
  j["T_data_station"] = nlohmann::json::array();
  for (const Eigen::Isometry3d& T : truth.T_data_station)
    j["T_data_station"].push_back(MatrixJson(T));
  std::error_code ec;
  if (file.has_parent_path()) std::filesystem::create_directories(file.parent_path(), ec);
  std::ofstream out(file);
  if (!out) {
    if (error) *error = file.string() + ": cannot write the ground truth file";
    return false;
  }
  out << j.dump(1) << "\n";
  if (!out) {
    if (error) *error = file.string() + ": write failed";
    return false;
  }
  return true;
}

bool ReadGroundTruth(const std::filesystem::path& file, GroundTruth* truth, std::string* error) {
  std::string local;
  if (error == nullptr) error = &local;
  std::ifstream in(file);
  if (!in) {
    *error = file.string() + ": cannot open the ground truth file";
    return false;
  }
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const std::exception& e) {
    *error = file.string() + ": not valid JSON: " + e.what();
    return false;
  }
  auto fail = [&](const std::string& what) {
    *error = file.string() + ": " + what;
    return false;
  };
  try {
    if (!j.is_object() || j.value("schema", "") != "thermo-truth/1")
      return fail("field 'schema' must be \"thermo-truth/1\"");
    GroundTruth t;
    t.room = j.at("room").get<std::string>();
    if (j.contains("features")) t.features = j.at("features").get<std::vector<std::string>>();
    if (j.contains("conditions")) {
      const nlohmann::json& c = j.at("conditions");
      t.indoor_c = c.at("indoor_c").get<double>();
      t.outdoor_c = c.at("outdoor_c").get<double>();
      t.wall_thickness_m = c.at("wall_thickness_m").get<double>();
    }
    const nlohmann::json& walls = j.at("walls");
    if (!walls.is_array() || walls.size() != 4) return fail("field 'walls' must hold 4 walls");
    for (int i = 0; i < 4; ++i) {
      const nlohmann::json& w = walls[i];
      TruthWall& out = t.walls[i];
      if (!EnumFromString(w.at("side").get<std::string>(), 4, &out.side))
        return fail("walls[" + std::to_string(i) + "].side must be south, east, north or west");
      const auto n = w.at("normal").get<std::vector<double>>();
      const auto s = w.at("start").get<std::vector<double>>();
      const auto d = w.at("direction").get<std::vector<double>>();
      if (n.size() != 2 || s.size() != 2 || d.size() != 2)
        return fail("walls[" + std::to_string(i) + "]: normal, start and direction need 2 numbers");
      out.normal_data = {n[0], n[1]};
      out.start_data = {s[0], s[1]};
      out.direction_data = {d[0], d[1]};
      out.offset = w.at("offset").get<double>();
      out.length = w.at("length").get<double>();
    }
    for (const nlohmann::json& w : j.at("windows")) {
      TruthWindow out;
      out.id = w.at("id").get<std::string>();
      out.wall = w.at("wall").get<int>();
      if (out.wall < 0 || out.wall > 3) return fail("window '" + out.id + "': wall must be 0..3");
      if (!EnumFromString(w.at("state").get<std::string>(), 4, &out.state))
        return fail("window '" + out.id + "': state must be closed, open, tilted or damaged");
      out.opening = w.at("opening").get<double>();
      out.leak_severity = w.at("leak_severity").get<double>();
      out.glazing_u = w.value("glazing_u", 0.0);
      for (const auto& e : w.at("leak_edges")) {
        sim::LeakEdge edge;
        if (!EnumFromString(e.get<std::string>(), 4, &edge))
          return fail("window '" + out.id + "': leak edge must be top, bottom, left or right");
        out.leak_edges.push_back(edge);
      }
      const nlohmann::json& corners = w.at("corners");
      if (!corners.is_array() || corners.size() != 4)
        return fail("window '" + out.id + "': needs 4 corners");
      for (int c = 0; c < 4; ++c) {
        const auto p = corners[c].get<std::vector<double>>();
        if (p.size() != 3) return fail("window '" + out.id + "': a corner needs 3 numbers");
        out.corners_data[c] = {p[0], p[1], p[2]};
      }
      t.windows.push_back(out);
    }
    t.floor_z_data = j.at("floor_z").get<double>();
    t.ceiling_z_data = j.at("ceiling_z").get<double>();
    if (!MatrixFromJson(j.at("T_data_world"), &t.T_data_world))
      return fail("field 'T_data_world' must be a 4x4 matrix");
    for (const nlohmann::json& m : j.at("T_data_station")) {
      Eigen::Isometry3d T;
      if (!MatrixFromJson(m, &T)) return fail("field 'T_data_station' must hold 4x4 matrices");
      t.T_data_station.push_back(T);
    }
    *truth = std::move(t);
  } catch (const nlohmann::json::exception& e) {
    return fail(std::string("missing or wrong field: ") + e.what());
  }
  return true;
}

}  // namespace thermo::scenarios
