// truth/labels.bin: the simulator's per-point truth aligned with the raw scans.
// Little-endian binary: 8-byte magic "THRMLBL\0", uint32 version (1), uint32
// station count; per station a uint64 point count then that many packed
// 11-byte records {uint8 label, int16 window, uint32 surface, float32
// temperature_c}. Documented in hw/README.md.
#include <cstring>
#include <fstream>
#include <system_error>

#include "thermo/hw/sim/sim_backend.h"

namespace thermo::hw::simbackend {

namespace {

constexpr char kMagic[8] = {'T', 'H', 'R', 'M', 'L', 'B', 'L', '\0'};
constexpr std::uint32_t kVersion = 1;
constexpr std::size_t kRecordBytes = 11;

template <typename T>
void Put(std::string* out, T v) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &v, sizeof(T));
  out->append(bytes, sizeof(T));
}

template <typename T>
T Get(const char* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  return v;
}

}  // namespace

bool WritePointTruth(const std::vector<std::vector<PointTruth>>& truth,
                     const std::filesystem::path& file, std::string* error) {
  std::error_code ec;
  if (file.has_parent_path()) std::filesystem::create_directories(file.parent_path(), ec);
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  if (!out) {
    *error = file.string() + ": cannot open for writing";
    return false;
  }
  std::string buffer(kMagic, sizeof(kMagic));
  Put(&buffer, kVersion);
  Put(&buffer, static_cast<std::uint32_t>(truth.size()));
  for (const auto& station : truth) {
    Put(&buffer, static_cast<std::uint64_t>(station.size()));
    for (const PointTruth& t : station) {
      Put(&buffer, t.label);
      Put(&buffer, t.window);
      Put(&buffer, t.surface);
      Put(&buffer, t.temperature_c);
      if (buffer.size() >= (1u << 20)) {
        out.write(buffer.data(), static_cast<std::streamsize>(buffer.size()));
        buffer.clear();
      }
    }
  }
  out.write(buffer.data(), static_cast<std::streamsize>(buffer.size()));
  out.close();
  if (!out) {
    *error = file.string() + ": write failed (disk full or no permission?)";
    return false;
  }
  return true;
}

bool ReadPointTruth(const std::filesystem::path& file, std::vector<std::vector<PointTruth>>* truth,
                    std::string* error) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) {
    *error = file.string() + ": missing file";
    return false;
  }
  std::ifstream in(file, std::ios::binary);
  std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (data.size() < 16 || std::memcmp(data.data(), kMagic, sizeof(kMagic)) != 0) {
    *error = file.string() + ": not a thermo labels file (bad magic)";
    return false;
  }
  const std::uint32_t version = Get<std::uint32_t>(data.data() + 8);
  if (version != kVersion) {
    *error = file.string() + ": labels format version " + std::to_string(version) +
             " is not supported (expected 1)";
    return false;
  }
  const std::uint32_t stations = Get<std::uint32_t>(data.data() + 12);
  std::size_t offset = 16;
  std::vector<std::vector<PointTruth>> result;
  for (std::uint32_t s = 0; s < stations; ++s) {
    if (data.size() - offset < 8) {
      *error = file.string() + ": truncated (station " + std::to_string(s) + " count missing)";
      return false;
    }
    const std::uint64_t count = Get<std::uint64_t>(data.data() + offset);
    offset += 8;
    if (count > (data.size() - offset) / kRecordBytes) {
      *error = file.string() + ": truncated (station " + std::to_string(s) + " announces " +
               std::to_string(count) + " records)";
      return false;
    }
    std::vector<PointTruth> station(static_cast<std::size_t>(count));
    for (PointTruth& t : station) {
      const char* p = data.data() + offset;
      t.label = Get<std::uint8_t>(p);
      t.window = Get<std::int16_t>(p + 1);
      t.surface = Get<std::uint32_t>(p + 3);
      t.temperature_c = Get<float>(p + 7);
      offset += kRecordBytes;
    }
    result.push_back(std::move(station));
  }
  if (offset != data.size()) {
    *error = file.string() + ": " + std::to_string(data.size() - offset) +
             " unexpected bytes after the last station";
    return false;
  }
  *truth = std::move(result);
  return true;
}

}  // namespace thermo::hw::simbackend
