// Simulated rooms shared between suite runs (see sim_cache.h).
//
// mapping_truth.bin, little-endian (the cache is local to one machine):
//   "thermo-mapping-truth/1\n"
//   then four arrays, each a uint64 element count followed by the elements:
//   true_c (float32), occluded (uint8), near_depth_edge (uint8),
//   on_window (uint8). An empty array means "not known" (MappingTruth).
#include "thermo/scenarios/sim_cache.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>
#include <system_error>
#include <vector>

#include "simulation_id.h"  // generated: THERMO_SIMULATION_ID (scenarios/CMakeLists.txt)
#include "thermo/hw/dataset.h"
#include "thermo/hw/version.h"
#include "thermo/scenarios/room_record.h"
#include "thermo/scenarios/scenario.h"
#include "thermo/scenarios/suite_shards.h"

namespace thermo::scenarios {

namespace fs = std::filesystem;

namespace {

constexpr char kMagic[] = "thermo-mapping-truth/1\n";
constexpr std::size_t kMagicSize = sizeof(kMagic) - 1;

template <typename T>
void WriteArray(std::ofstream& out, const std::vector<T>& values) {
  const std::uint64_t n = values.size();
  out.write(reinterpret_cast<const char*>(&n), sizeof n);
  if (n)
    out.write(reinterpret_cast<const char*>(values.data()),
              static_cast<std::streamsize>(n * sizeof(T)));
}

// Reads one array, its declared size checked against the bytes left first.
template <typename T>
bool ReadArray(std::ifstream& in, std::uint64_t* left, std::vector<T>* values) {
  std::uint64_t n = 0;
  if (*left < sizeof n || !in.read(reinterpret_cast<char*>(&n), sizeof n)) return false;
  *left -= sizeof n;
  if (n > *left / sizeof(T)) return false;
  values->resize(n);
  if (n && !in.read(reinterpret_cast<char*>(values->data()),
                    static_cast<std::streamsize>(n * sizeof(T))))
    return false;
  *left -= n * sizeof(T);
  return true;
}

bool WriteMappingTruth(const MappingTruth& truth, const fs::path& file, std::string* error) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  if (!out) {
    *error = file.string() + ": cannot open for writing";
    return false;
  }
  out.write(kMagic, static_cast<std::streamsize>(kMagicSize));
  WriteArray(out, truth.true_c);
  WriteArray(out, truth.occluded);
  WriteArray(out, truth.near_depth_edge);
  WriteArray(out, truth.on_window);
  out.close();
  if (!out) {
    *error = file.string() + ": write failed (disk full?)";
    return false;
  }
  return true;
}

bool ReadMappingTruth(const fs::path& file, MappingTruth* truth, std::string* why) {
  std::error_code ec;
  const std::uintmax_t size = fs::file_size(file, ec);
  std::ifstream in(file, std::ios::binary);
  char magic[kMagicSize];
  if (ec || !in || size < kMagicSize || !in.read(magic, kMagicSize) ||
      std::memcmp(magic, kMagic, kMagicSize) != 0) {
    *why = file.string() + " is missing or not a thermo-mapping-truth/1 file";
    return false;
  }
  std::uint64_t left = size - kMagicSize;
  if (!ReadArray(in, &left, &truth->true_c) || !ReadArray(in, &left, &truth->occluded) ||
      !ReadArray(in, &left, &truth->near_depth_edge) || !ReadArray(in, &left, &truth->on_window) ||
      left != 0) {
    *why = file.string() + ": truncated, or its array sizes disagree with its length";
    return false;
  }
  return true;
}

// The first line of entry/key; empty when there is none.
std::string StoredKey(const fs::path& entry) {
  std::ifstream in(entry / "key");
  std::string stored;
  std::getline(in, stored);
  return stored;
}

// Removes the entries "<room>-<16 hex>" of the room of `entry_name` other
// than entry_name itself: the cache keeps one entry per room name, so
// rebuilding and rerunning does not grow it.
void RemoveOtherEntriesOfRoom(const fs::path& dir, const std::string& entry_name) {
  constexpr std::size_t kKeyDigits = 16;
  if (entry_name.size() <= kKeyDigits + 1) return;
  const std::string room_prefix = entry_name.substr(0, entry_name.size() - kKeyDigits);
  std::error_code ec;
  std::vector<fs::path> others;
  for (const auto& item : fs::directory_iterator(dir, ec)) {
    const std::string name = item.path().filename().string();
    if (name == entry_name || name.size() != entry_name.size() ||
        name.compare(0, room_prefix.size(), room_prefix) != 0)
      continue;
    const bool hex = std::all_of(name.end() - kKeyDigits, name.end(), [](char c) {
      return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f');
    });
    if (hex) others.push_back(item.path());
  }
  for (const fs::path& other : others) fs::remove_all(other, ec);
}

}  // namespace

const char* SimulationId() { return THERMO_SIMULATION_ID; }

std::string SimCacheKey(const sim::RoomSpec& spec) {
  return HashHex(ScenarioToYaml(spec) + "\n# software " + hw::SoftwareVersion() + " simulation " +
                 SimulationId() + "\n");
}

fs::path SimCacheEntry(const fs::path& dir, const sim::RoomSpec& spec, const std::string& key) {
  return dir / (spec.name + "-" + key.substr(0, 16));
}

bool ReadCachedRoom(const fs::path& entry, const std::string& key, CachedRoom* room,
                    std::string* why) {
  why->clear();
  std::error_code ec;
  if (!fs::exists(entry / "key", ec)) return false;
  if (StoredKey(entry) != key) {
    *why = (entry / "key").string() + " holds another key";
    return false;
  }
  std::string error;
  if (!hw::ReadMappedCloud(entry / "cloud.ply", &room->cloud, &room->seen, &error) ||
      !ReadGroundTruth(entry / "ground_truth.json", &room->truth, &error)) {
    *why = error;
    return false;
  }
  if (!ReadMappingTruth(entry / "mapping_truth.bin", &room->mapping_truth, why)) return false;
  MappingTruth& truth = room->mapping_truth;
  const std::size_t n = room->cloud.size();
  const auto fits = [n](std::size_t size) { return size == 0 || size == n; };
  if (!fits(truth.true_c.size()) || !fits(truth.occluded.size()) ||
      !fits(truth.near_depth_edge.size()) || !fits(truth.on_window.size())) {
    *why = (entry / "mapping_truth.bin").string() + ": its arrays do not match the " +
           std::to_string(n) + " points of cloud.ply";
    return false;
  }
  truth.mapped_c = room->cloud.temperature_c;
  truth.points_data = room->cloud.points_data;
  return true;
}

bool WriteCachedRoom(const fs::path& entry, const std::string& key, const CachedRoom& room,
                     std::string* error) {
  std::error_code ec;
  const fs::path parent = entry.parent_path();
  fs::create_directories(parent, ec);
  if (ec) {
    *error = parent.string() + ": cannot create folder: " + ec.message();
    return false;
  }
  const std::string entry_name = entry.filename().string();
  // Temporaries of this entry left by killed runs on this host (suite_shards.h).
  for (const auto& item : fs::directory_iterator(parent, ec)) {
    const std::string name = item.path().filename().string();
    if (name.compare(0, entry_name.size() + 5, entry_name + ".tmp.") == 0 &&
        IsStaleTemporary(name)) {
      std::error_code ignored;
      fs::remove_all(item.path(), ignored);
    }
  }
  const fs::path tmp = TemporaryPath(entry);
  fs::create_directories(tmp, ec);
  if (ec) {
    *error = tmp.string() + ": cannot create folder: " + ec.message();
    return false;
  }
  const auto abandon = [&tmp]() {
    std::error_code ignored;
    fs::remove_all(tmp, ignored);
    return false;
  };
  if (!hw::WriteMappedCloud(room.cloud, room.seen, tmp / "cloud.ply", error) ||
      !WriteGroundTruth(room.truth, tmp / "ground_truth.json", error) ||
      !WriteMappingTruth(room.mapping_truth, tmp / "mapping_truth.bin", error)) {
    return abandon();
  }
  {
    std::ofstream out(tmp / "key", std::ios::trunc);
    out << key << "\n";
    out.close();
    if (!out) {
      *error = (tmp / "key").string() + ": write failed (disk full?)";
      return abandon();
    }
  }
  // Whatever is at `entry` (another key, or a damaged entry of this key) is
  // moved aside in one rename and deleted after the new entry is in place,
  // so a reader finds a complete entry or none.
  const fs::path aside = TemporaryPath(entry);
  fs::rename(entry, aside, ec);
  ec.clear();
  fs::rename(tmp, entry, ec);
  if (ec) {
    abandon();
    std::error_code ignored;
    fs::remove_all(aside, ignored);
    // Another run renamed its entry into place between the two renames.
    if (StoredKey(entry) == key) return true;
    *error = entry.string() + ": cannot rename the new entry into place: " + ec.message();
    return false;
  }
  fs::remove_all(aside, ec);
  RemoveOtherEntriesOfRoom(parent, entry_name);
  return true;
}

}  // namespace thermo::scenarios
