#include "thermo/scenarios/dataset_folder.h"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <string_view>
#include <system_error>

#include "thermo/hw/dataset.h"
#include "thermo/scenarios/suite_runner.h"

namespace thermo::scenarios {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// Written first into a staging folder: the folder is thermo's to delete.
constexpr const char* kStagingMarker = ".thermo-staging";
constexpr std::string_view kStagingInfix = ".thermo-tmp-";
constexpr std::string_view kAsideInfix = ".thermo-old-";

// Test hook: THERMO_TEST_KILL_AT=<point> kills the process with SIGKILL at that
// point of WriteDatasetAtomically (parts, manifest, swap), as an interrupted
// run would end, so tests can check what a kill leaves behind.
void KillPoint(const char* point) {
  const char* at = std::getenv("THERMO_TEST_KILL_AT");
  if (at != nullptr && std::strcmp(at, point) == 0) ::kill(::getpid(), SIGKILL);
}

// dir as an absolute path without a trailing separator, so that its parent is
// the folder its siblings live in.
fs::path Normalized(const fs::path& dir) {
  std::error_code ec;
  fs::path p = fs::absolute(dir, ec).lexically_normal();
  if (p.filename().empty() && p.has_parent_path()) p = p.parent_path();
  return p;
}

// 64-bit FNV-1a of the file's bytes as 16 hex digits (the HashHex of its
// contents), streamed; false when it cannot be read.
bool FileDigest(const fs::path& file, std::uint64_t* bytes, std::string* hex) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return false;
  std::uint64_t hash = 14695981039346656037ull;
  std::uint64_t count = 0;
  std::vector<char> buffer(1 << 16);
  while (in) {
    in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    const std::streamsize n = in.gcount();
    for (std::streamsize i = 0; i < n; ++i) {
      hash ^= static_cast<unsigned char>(buffer[static_cast<std::size_t>(i)]);
      hash *= 1099511628211ull;
    }
    count += static_cast<std::uint64_t>(n);
  }
  if (in.bad()) return false;
  char out[17];
  std::snprintf(out, sizeof(out), "%016llx", static_cast<unsigned long long>(hash));
  *bytes = count;
  *hex = out;
  return true;
}

bool ProcessGone(long pid) {
  if (pid <= 0 || pid == static_cast<long>(::getpid())) return false;
  return ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH;
}

// The pid of a sibling named .<base><infix><digits>, or -1.
long SiblingPid(const std::string& entry, const std::string& base, std::string_view infix) {
  const std::string prefix = "." + base + std::string(infix);
  if (entry.size() <= prefix.size() || entry.compare(0, prefix.size(), prefix) != 0) return -1;
  const std::string digits = entry.substr(prefix.size());
  if (digits.size() > 9 ||
      !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; })) {
    return -1;
  }
  return std::stol(digits);
}

// Whether the folder holds a file only thermo writes there.
bool HoldsThermoFile(const fs::path& folder) {
  std::error_code ec;
  for (const char* file : {kStagingMarker, kManifestFile, "dataset.yaml"}) {
    if (fs::exists(folder / file, ec)) return true;
  }
  return false;
}

// Removes the staging and set-aside siblings of dir that killed writers left:
// a set-aside old dataset goes back to dir when dir is missing (a kill between
// the two renames of the fallback swap), else it is deleted.
void CleanStaleSiblings(const fs::path& dir) {
  std::error_code ec;
  const std::string base = dir.filename().string();
  for (fs::directory_iterator it(dir.parent_path(), ec), end; !ec && it != end; it.increment(ec)) {
    const std::string entry = it->path().filename().string();
    const long staging = SiblingPid(entry, base, kStagingInfix);
    const long aside = SiblingPid(entry, base, kAsideInfix);
    const long pid = staging >= 0 ? staging : aside;
    std::error_code e2;
    if (pid < 0 || !it->is_directory(e2) || !ProcessGone(pid) || !HoldsThermoFile(it->path())) {
      continue;
    }
    if (aside >= 0 && !fs::exists(dir, e2)) {
      fs::rename(it->path(), dir, e2);
      if (!e2) continue;
    }
    fs::remove_all(it->path(), e2);
  }
}

// Every regular file under dir, '/'-separated relative paths, sorted.
bool ListFiles(const fs::path& dir, std::vector<std::string>* files, std::string* error) {
  std::error_code ec;
  for (fs::recursive_directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    std::error_code e2;
    if (!it->is_regular_file(e2)) continue;
    const std::string rel = it->path().lexically_relative(dir).generic_string();
    if (rel == kManifestFile || rel == kStagingMarker) continue;
    files->push_back(rel);
  }
  if (ec) {
    *error = dir.string() + ": cannot list files: " + ec.message();
    return false;
  }
  std::sort(files->begin(), files->end());
  return true;
}

json ManifestToJson(const DatasetManifest& m) {
  json files = json::object();
  for (const ManifestFile& f : m.files)
    files[f.path] = {{"bytes", f.bytes}, {"fnv1a64", f.fnv1a64}};
  return {{"format", kManifestFormat},
          {"name", m.name},
          {"seed", std::to_string(m.seed)},
          {"stations", m.stations},
          {"scan_points", m.scan_points},
          {"thermal_images", m.thermal_images},
          {"mapped_points", m.mapped_points},
          {"truth_points", m.truth_points},
          {"files", files}};
}

bool ManifestFromJson(const json& j, const fs::path& file, DatasetManifest* m, std::string* error) {
  try {
    if (j.value("format", "") != kManifestFormat) {
      *error = file.string() + ": format: expected " + kManifestFormat;
      return false;
    }
    m->name = j.at("name").get<std::string>();
    const std::string seed = j.at("seed").get<std::string>();
    std::size_t used = 0;
    m->seed = std::stoull(seed, &used);
    if (used != seed.size()) throw std::invalid_argument("seed");
    m->stations = j.at("stations").get<std::size_t>();
    m->scan_points = j.at("scan_points").get<std::size_t>();
    m->thermal_images = j.at("thermal_images").get<std::size_t>();
    m->mapped_points = j.at("mapped_points").get<std::size_t>();
    m->truth_points = j.at("truth_points").get<std::size_t>();
    m->files.clear();
    for (const auto& [path, f] : j.at("files").items()) {
      m->files.push_back(
          {path, f.at("bytes").get<std::uint64_t>(), f.at("fnv1a64").get<std::string>()});
    }
    return true;
  } catch (const std::exception& e) {
    *error = file.string() + ": malformed manifest (" + e.what() + ")";
    return false;
  }
}

// Exchanges two paths in one rename (Linux renameat2 RENAME_EXCHANGE); errno
// is EINVAL or ENOSYS where the file system or kernel lacks it.
bool ExchangePaths(const fs::path& a, const fs::path& b) {
#ifdef RENAME_EXCHANGE
  return ::renameat2(AT_FDCWD, a.c_str(), AT_FDCWD, b.c_str(), RENAME_EXCHANGE) == 0;
#else
  errno = ENOSYS;
  return false;
#endif
}

}  // namespace

std::string ResimulateAdvice(const fs::path& dir) {
  return "rerun `thermo simulate SCENARIO --out " + dir.string() + " --force`";
}

bool CheckDatasetDestination(const fs::path& dir, bool replace, std::string* error) {
  std::error_code ec;
  if (!fs::exists(dir, ec)) return true;
  if (!fs::is_directory(dir, ec)) {
    *error = dir.string() + ": exists and is not a folder; choose another --out";
    return false;
  }
  if (fs::is_empty(dir, ec)) return true;
  if (!replace) {
    *error = dir.string() +
             ": folder exists and is not empty; choose another --out or pass --force to "
             "overwrite it";
    return false;
  }
  if (!fs::exists(dir / "dataset.yaml", ec) && !fs::exists(dir / kManifestFile, ec)) {
    *error = dir.string() +
             ": --force replaces a dataset folder, and this folder holds neither dataset.yaml "
             "nor manifest.json; choose another --out";
    return false;
  }
  return true;
}

bool WriteDatasetAtomically(const fs::path& target, bool replace,
                            const std::function<bool(const fs::path&, std::string*)>& write_parts,
                            DatasetManifest manifest, std::string* error) {
  const fs::path dir = Normalized(target);
  if (!CheckDatasetDestination(dir, replace, error)) return false;
  std::error_code ec;
  fs::create_directories(dir.parent_path(), ec);
  if (ec) {
    *error = dir.parent_path().string() + ": cannot create folder: " + ec.message();
    return false;
  }
  CleanStaleSiblings(dir);
  const std::string pid = std::to_string(::getpid());
  const fs::path staging =
      dir.parent_path() / ("." + dir.filename().string() + std::string(kStagingInfix) + pid);
  fs::remove_all(staging, ec);
  fs::create_directory(staging, ec);
  if (ec) {
    *error = staging.string() + ": cannot create the staging folder: " + ec.message();
    return false;
  }
  const auto fail = [&](const std::string& message) {
    *error = message;
    std::error_code e2;
    fs::remove_all(staging, e2);
    return false;
  };
  { std::ofstream(staging / kStagingMarker) << "thermo simulate staging folder\n"; }
  std::string part_error;
  if (!write_parts(staging, &part_error)) return fail(part_error);
  KillPoint("parts");
  std::vector<std::string> files;
  if (!ListFiles(staging, &files, &part_error)) return fail(part_error);
  manifest.files.clear();
  for (const std::string& rel : files) {
    ManifestFile f{rel, 0, ""};
    if (!FileDigest(staging / rel, &f.bytes, &f.fnv1a64)) {
      return fail((staging / rel).string() + ": cannot read back");
    }
    manifest.files.push_back(f);
  }
  if (!WriteFileAtomic(staging / kManifestFile, ManifestToJson(manifest).dump(2) + "\n",
                       &part_error)) {
    return fail(part_error);
  }
  fs::remove(staging / kStagingMarker, ec);
  KillPoint("manifest");
  // A missing or empty dir: one rename (it replaces an empty folder).
  const bool occupied = fs::exists(dir, ec) && !fs::is_empty(dir, ec);
  if (!occupied) {
    fs::rename(staging, dir, ec);
    if (ec) return fail(dir.string() + ": cannot rename the dataset into place: " + ec.message());
    return true;
  }
  if (!ExchangePaths(staging, dir)) {
    if (errno != EINVAL && errno != ENOSYS && errno != EOPNOTSUPP) {
      return fail(dir.string() + ": cannot swap the new dataset in: " + std::strerror(errno));
    }
    // No atomic exchange here: set the old dataset aside, rename the new one
    // in. A kill between the two leaves the old one aside, and the next
    // simulate renames it back before anything else (CleanStaleSiblings).
    const fs::path aside =
        dir.parent_path() / ("." + dir.filename().string() + std::string(kAsideInfix) + pid);
    fs::rename(dir, aside, ec);
    if (ec) return fail(dir.string() + ": cannot set the old dataset aside: " + ec.message());
    fs::rename(staging, dir, ec);
    if (ec) {
      std::error_code e2;
      fs::rename(aside, dir, e2);
      return fail(dir.string() + ": cannot rename the dataset into place: " + ec.message());
    }
    KillPoint("swap");
    fs::remove_all(aside, ec);
    return true;
  }
  // After the exchange the staging name holds the old dataset.
  KillPoint("swap");
  fs::remove_all(staging, ec);
  return true;
}

bool CheckDatasetFolder(const fs::path& dir, const std::vector<std::string>& required,
                        DatasetManifest* manifest, std::string* error) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    *error = dir.string() + ": no such dataset folder";
    return false;
  }
  const fs::path file = dir / kManifestFile;
  if (!fs::exists(file, ec)) {
    *error = dir.string() +
             ": no manifest.json, the completion marker `thermo simulate` writes last: the "
             "folder is incomplete (an interrupted or failed simulate) or was written by an "
             "older thermo; " +
             ResimulateAdvice(dir);
    return false;
  }
  json j;
  {
    std::ifstream in(file);
    j = json::parse(in, nullptr, false);
  }
  if (j.is_discarded() || !j.is_object()) {
    *error = file.string() + ": not valid JSON; " + ResimulateAdvice(dir);
    return false;
  }
  DatasetManifest m;
  if (!ManifestFromJson(j, file, &m, error)) {
    *error += "; " + ResimulateAdvice(dir);
    return false;
  }
  for (const std::string& rel : required) {
    const bool listed = std::any_of(m.files.begin(), m.files.end(),
                                    [&](const ManifestFile& f) { return f.path == rel; });
    if (!listed) {
      *error =
          dir.string() + ": " + rel + " is not listed in manifest.json; " + ResimulateAdvice(dir);
      return false;
    }
  }
  for (const ManifestFile& f : m.files) {
    std::uint64_t bytes = 0;
    std::string digest;
    if (!FileDigest(dir / f.path, &bytes, &digest)) {
      *error = dir.string() + ": " + f.path +
               " is missing or unreadable, but manifest.json lists it; " + ResimulateAdvice(dir);
      return false;
    }
    if (bytes != f.bytes || digest != f.fnv1a64) {
      *error = dir.string() + ": " + f.path + " differs from manifest.json (" +
               std::to_string(bytes) + " bytes, digest " + digest +
               "; manifest: " + std::to_string(f.bytes) + " bytes, digest " + f.fnv1a64 +
               "): the folder mixes parts of different simulations or was edited; " +
               ResimulateAdvice(dir);
      return false;
    }
  }
  const auto listed = [&](const char* rel) {
    return std::any_of(m.files.begin(), m.files.end(),
                       [&](const ManifestFile& f) { return f.path == rel; });
  };
  if (listed("dataset.yaml")) {
    std::string name, seed, text, yaml_error;
    // Name and seed stay empty (a mismatch below) when the file cannot be parsed.
    if (hw::ReadYamlText(dir / "dataset.yaml", &text, &yaml_error)) {
      try {
        cv::FileStorage fs_yaml(
            text, cv::FileStorage::READ | cv::FileStorage::FORMAT_YAML | cv::FileStorage::MEMORY);
        if (fs_yaml.isOpened()) {
          fs_yaml["name"] >> name;
          fs_yaml["seed"] >> seed;
        }
      } catch (const std::exception&) {  // cv::Exception, and what OpenCV lets through
      }
    }
    if (name != m.name || seed != std::to_string(m.seed)) {
      *error = dir.string() + ": dataset.yaml says name '" + name + "', seed " + seed +
               " but manifest.json says name '" + m.name + "', seed " + std::to_string(m.seed) +
               "; " + ResimulateAdvice(dir);
      return false;
    }
  }
  if (listed("truth/ground_truth.json")) {
    std::ifstream in(dir / "truth" / "ground_truth.json");
    const json truth = json::parse(in, nullptr, false);
    const std::string room =
        truth.is_object() && truth.contains("room") && truth["room"].is_string()
            ? truth["room"].get<std::string>()
            : std::string("?");
    if (room != m.name) {
      *error = dir.string() + ": truth/ground_truth.json is of room '" + room +
               "' but manifest.json says '" + m.name + "'; " + ResimulateAdvice(dir);
      return false;
    }
  }
  *manifest = std::move(m);
  return true;
}

}  // namespace thermo::scenarios
