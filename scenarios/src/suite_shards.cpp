// Shards, locks, stale temporaries and `thermo summarize` (suite_shards.h).
#include "thermo/scenarios/suite_shards.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <numeric>
#include <sstream>

#include "thermo/scenarios/room_record.h"
#include "thermo/scenarios/scenario.h"
#include "thermo/scenarios/suite_runner.h"

namespace thermo::scenarios {
namespace fs = std::filesystem;
using nlohmann::json;

bool ParseShard(const std::string& text, const std::string& option, ShardSpec* shard,
                std::string* error) {
  const std::string allowed =
      " (allowed: K/N with N from 1 to 1000000 shards and K from 0 to N-1, e.g. 0/4)";
  const std::size_t slash = text.find('/');
  auto number = [](const std::string& digits, long* value) {
    if (digits.empty() || digits.size() > 7) return false;
    for (const char c : digits)
      if (c < '0' || c > '9') return false;
    *value = std::strtol(digits.c_str(), nullptr, 10);
    return true;
  };
  long k = -1, n = -1;
  if (slash == std::string::npos || !number(text.substr(0, slash), &k) ||
      !number(text.substr(slash + 1), &n)) {
    *error = option + ": '" + text + "' is not a shard" + allowed;
    return false;
  }
  if (n < 1 || n > 1000000 || k >= n) {
    *error = option + ": '" + text + "': " +
             (n < 1 || n > 1000000 ? std::string("N out of range")
                                   : "K must be below N (shards are numbered from 0)") +
             allowed;
    return false;
  }
  shard->index = static_cast<int>(k);
  shard->count = static_cast<int>(n);
  return true;
}

std::string ToString(const ShardSpec& shard) {
  return std::to_string(shard.index) + "/" + std::to_string(shard.count);
}

std::string ShardStem(const ShardSpec& shard) {
  return std::to_string(shard.index) + "-of-" + std::to_string(shard.count);
}

std::vector<int> AssignShards(const std::vector<std::uint64_t>& costs,
                              const std::vector<std::string>& names, int count) {
  std::vector<std::size_t> order(costs.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    if (costs[a] != costs[b]) return costs[a] > costs[b];
    if (names[a] != names[b]) return names[a] < names[b];
    return a < b;
  });
  std::vector<int> shard(costs.size(), 0);
  std::vector<std::uint64_t> load(static_cast<std::size_t>(std::max(count, 1)), 0);
  for (const std::size_t i : order) {
    const auto least = std::min_element(load.begin(), load.end());  // first on a tie
    shard[i] = static_cast<int>(least - load.begin());
    *least += std::max<std::uint64_t>(costs[i], 1);
  }
  return shard;
}

namespace {

std::string HostName() {
  char host[HOST_NAME_MAX + 1] = {};
  if (::gethostname(host, sizeof(host) - 1) != 0 || host[0] == '\0') return "unknown-host";
  std::string name = host;
  // The tag is part of file names: keep it to characters safe in them.
  for (char& c : name) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_')) c = '_';
  }
  return name;
}

bool ProcessAlive(long pid) {
  if (pid <= 0) return false;
  if (pid == static_cast<long>(::getpid())) return false;  // this process: nothing in flight
  return ::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM;
}

}  // namespace

FileLock::~FileLock() {
  if (fd_ >= 0) ::close(fd_);
}

bool FileLock::Acquire(const fs::path& file, bool* busy, std::string* error) {
  *busy = false;
  std::error_code ec;
  fs::create_directories(file.parent_path(), ec);
  const int fd = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) {
    *error = file.string() + ": cannot open the lock file: " + std::strerror(errno);
    return false;
  }
  struct flock lock {};
  lock.l_type = F_WRLCK;
  lock.l_whence = SEEK_SET;
#ifdef F_OFD_SETLK
  const int command = F_OFD_SETLK;
#else
  const int command = F_SETLK;
#endif
  if (::fcntl(fd, command, &lock) != 0) {
    const int why = errno;
    if (why == EAGAIN || why == EACCES) {
      char text[256] = {};
      const ssize_t n = ::pread(fd, text, sizeof(text) - 1, 0);
      std::string holder = n > 0 ? std::string(text, static_cast<std::size_t>(n)) : "";
      while (!holder.empty() && (holder.back() == '\n' || holder.back() == ' ')) holder.pop_back();
      *busy = true;
      *error = file.string() + ": locked by another run (" +
               (holder.empty() ? std::string("holder unknown") : holder) + ")";
    } else {
      *error = file.string() + ": cannot lock: " + std::strerror(why);
    }
    ::close(fd);
    return false;
  }
  // Who holds it, for the message of a run that finds it locked.
  const std::string holder = "host " + HostName() + " pid " + std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd, 0) != 0 ||
      ::pwrite(fd, holder.data(), holder.size(), 0) != static_cast<ssize_t>(holder.size())) {
    // The lock is held; only the holder's name is lost.
  }
  fd_ = fd;
  return true;
}

std::string TemporaryTag() { return HostName() + "." + std::to_string(::getpid()); }

fs::path TemporaryPath(const fs::path& path) {
  // Unique per host, process and call: shards on several hosts of a network
  // file system, and threads of one process, never share a temporary.
  static std::atomic<std::uint64_t> counter{0};
  return path.string() + ".tmp." + TemporaryTag() + "." + std::to_string(counter.fetch_add(1));
}

bool IsStaleTemporary(const std::string& name) {
  // X.tmp.<host>.<pid>.<n>
  const std::size_t at = name.rfind(".tmp.");
  if (at == std::string::npos) return false;
  const std::string tag = name.substr(at + 5);
  const std::size_t last = tag.rfind('.');
  if (last == std::string::npos || last == 0) return false;
  const std::size_t before = tag.rfind('.', last - 1);
  if (before == std::string::npos) return false;
  const std::string host = tag.substr(0, before);
  const std::string pid_text = tag.substr(before + 1, last - before - 1);
  if (pid_text.empty() || pid_text.size() > 10 ||
      !std::all_of(pid_text.begin(), pid_text.end(), [](char c) { return c >= '0' && c <= '9'; }))
    return false;
  if (host != HostName()) return false;
  return !ProcessAlive(std::strtol(pid_text.c_str(), nullptr, 10));
}

void RemoveStaleTemporaries(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return;
  std::vector<fs::path> stale;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    if (IsStaleTemporary(entry.path().filename().string())) stale.push_back(entry.path());
  }
  for (const fs::path& f : stale) fs::remove(f, ec);
}

namespace {

// One output folder's suite.json and shard manifests.
struct FolderIndex {
  fs::path dir;
  json suite;                                        // suite.json
  std::string digest;                                // HashHex of its bytes
  std::map<std::string, fs::path> manifests;         // file stem → file
  std::map<std::string, json> failed;                // room → {stage, failure} of a manifest
  std::map<int, std::map<int, std::string>> status;  // count → index → status
};

bool LoadFolder(const fs::path& dir, FolderIndex* folder, std::string* error) {
  folder->dir = dir;
  const fs::path suite_file = dir / "suite.json";
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    *error = dir.string() + (fs::exists(dir, ec) ? ": not a folder" : ": no such folder") +
             " (give output folders of `thermo suite`)";
    return false;
  }
  if (!fs::exists(suite_file, ec)) {
    bool records = false;
    if (fs::is_directory(dir / "rooms", ec)) {
      for (const auto& entry : fs::directory_iterator(dir / "rooms", ec))
        if (entry.path().extension() == ".json") records = true;
    }
    *error = records ? suite_file.string() +
                           ": missing; the folder holds room records but no suite room list "
                           "(rerun `thermo suite` into it: kept rooms are not recomputed)"
                     : dir.string() +
                           ": no room records (rooms/*.json) and no suite.json: not an output "
                           "folder of `thermo suite`";
    return false;
  }
  std::ifstream in(suite_file, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  try {
    folder->suite = json::parse(bytes.str());
  } catch (const json::exception& e) {
    *error = suite_file.string() + ": not valid JSON: " + e.what();
    return false;
  }
  if (!folder->suite.is_object() || folder->suite.value("schema", "") != "thermo-suite-rooms/1" ||
      !folder->suite.contains("rooms") || !folder->suite["rooms"].is_array()) {
    *error = suite_file.string() + ": not a suite room list (schema thermo-suite-rooms/1)";
    return false;
  }
  folder->digest = HashHex(bytes.str());
  if (fs::is_directory(dir / "shards", ec)) {
    std::vector<fs::path> files;
    for (const auto& entry : fs::directory_iterator(dir / "shards", ec))
      if (entry.path().extension() == ".json") files.push_back(entry.path());
    std::sort(files.begin(), files.end());
    for (const fs::path& file : files) {
      json manifest;
      if (!ReadJsonFile(file, &manifest, error)) return false;
      if (manifest.value("suite_digest", "") != folder->digest) {
        *error = file.string() + ": shard of another suite or options than " + suite_file.string() +
                 " (suite '" + manifest.value("suite", "?") + "', variant '" +
                 manifest.value("variant", "?") + "'); give each suite and variant its own --out";
        return false;
      }
      const int index = manifest.value("index", -1), count = manifest.value("count", 0);
      folder->status[count][index] = manifest.value("status", "?");
      folder->manifests[file.stem().string()] = file;
      for (const json& f : manifest.value("failed", json::array())) {
        folder->failed[f.value("room", "")] = f;
      }
    }
  }
  return true;
}

std::string Join(const std::vector<std::string>& items, std::size_t limit = 20) {
  std::string text;
  for (std::size_t i = 0; i < items.size() && i < limit; ++i) text += (i ? ", " : "") + items[i];
  if (items.size() > limit) text += ", … (" + std::to_string(items.size() - limit) + " more)";
  return text;
}

// False with *error naming them when a folder holds records of rooms that
// are not in the suite (hash_of: the suite's rooms).
bool CheckNoForeignRecords(const std::vector<FolderIndex>& folders,
                           const std::map<std::string, std::string>& hash_of, std::string* error) {
  for (const FolderIndex& folder : folders) {
    std::error_code ec;
    if (!fs::is_directory(folder.dir / "rooms", ec)) continue;
    std::vector<std::string> foreign;
    for (const auto& entry : fs::directory_iterator(folder.dir / "rooms", ec)) {
      if (entry.path().extension() != ".json") continue;
      if (!hash_of.count(entry.path().stem().string())) foreign.push_back(entry.path().string());
    }
    std::sort(foreign.begin(), foreign.end());
    if (!foreign.empty()) {
      *error = Join(foreign, 5) + ": record(s) of room(s) not in suite '" +
               folder.suite.value("suite", "?") + "' (" + (folder.dir / "suite.json").string() +
               "); records of another suite? give each suite its own --out";
      return false;
    }
  }
  return true;
}

// For every room: its shard under the shard count of the folders' manifests
// and that shard's state ("shard 1/3, no shards/1-of-3.json: not run",
// "started, not finished" or "complete"); empty without manifests.
std::map<std::string, std::string> MissingShardNotes(const std::vector<FolderIndex>& folders,
                                                     const std::vector<std::string>& names,
                                                     const std::vector<std::uint64_t>& costs) {
  std::map<std::string, std::string> note;
  for (const FolderIndex& folder : folders) {
    for (const auto& [count, by_index] : folder.status) {
      if (count < 1) continue;
      const std::vector<int> assignment = AssignShards(costs, names, count);
      for (std::size_t i = 0; i < names.size(); ++i) {
        const ShardSpec shard{assignment[i], count};
        const auto it = by_index.find(shard.index);
        const std::string status =
            it == by_index.end()       ? "no shards/" + ShardStem(shard) + ".json: not run"
            : it->second == "complete" ? std::string("complete")
                                       : std::string("started, not finished");
        note[names[i]] = "shard " + ToString(shard) + ", " + status;
      }
    }
  }
  return note;
}

// The folders' indexes (LoadFolder) into *folders; false with *error when one
// cannot be read or is of another suite or options than the first.
bool LoadFolders(const std::vector<fs::path>& dirs, std::vector<FolderIndex>* folders,
                 std::string* error) {
  folders->resize(dirs.size());
  for (std::size_t d = 0; d < dirs.size(); ++d) {
    if (!LoadFolder(dirs[d], &(*folders)[d], error)) return false;
    if (d > 0 && (*folders)[d].digest != (*folders)[0].digest) {
      const json& a = (*folders)[0].suite;
      const json& b = (*folders)[d].suite;
      std::string what = "room list";
      for (const char* key : {"suite", "variant", "label_model", "role", "suite_file"})
        if (a.value(key, json()) != b.value(key, json())) what = key;
      *error = (dirs[d] / "suite.json").string() + " and " + (dirs[0] / "suite.json").string() +
               " are of different suites or options (they differ in " + what +
               "); summarize one suite and variant at a time";
      return false;
    }
  }
  return true;
}

// Room `name`'s record from the first folder that has one: *record and
// *from (null when no folder has one). False with *error when a record in
// any folder is of another variant or input hash.
bool FindRoomRecord(const std::vector<FolderIndex>& folders, const std::string& name,
                    const std::string& variant, const std::string& input_hash,
                    const FolderIndex** from, json* record, std::string* error) {
  *from = nullptr;
  for (const FolderIndex& folder : folders) {
    const fs::path file = folder.dir / "rooms" / (name + ".json");
    std::error_code ec;
    if (!fs::exists(file, ec)) continue;
    json j;
    if (!ReadJsonFile(file, &j, error)) return false;
    if (!j.is_object()) {
      *error = file.string() + ": not a room record (a JSON object with 'variant', " +
               "'input_hash' and the room's scores)";
      return false;
    }
    if (j.value("variant", "") != variant) {
      *error = file.string() + ": record of variant '" + j.value("variant", "?") + "', but " +
               (folder.dir / "suite.json").string() + " is of variant '" + variant +
               "'; give each variant its own --out";
      return false;
    }
    if (j.value("input_hash", "") != input_hash) {
      *error = file.string() + ": its input hash differs from the one " +
               (folder.dir / "suite.json").string() +
               " lists for the room (another scenario, seed or options); rerun the suite "
               "into this folder to recompute it";
      return false;
    }
    if (*from) continue;  // the same room in two folders: equal inputs, the first is used
    *from = &folder;
    *record = std::move(j);
  }
  return true;
}

// Appends room `name` of `folder` to *input: its effective scenario, and its
// score and statistics from `record` (with_record; counted in *records) or,
// without one, its failure from the folder's shard manifests. False with
// *error naming the file that cannot be read.
bool AppendRoom(const FolderIndex& folder, const std::string& name, bool with_record,
                const json& record, SuiteSummaryInput* input, std::size_t* records,
                std::string* error) {
  sim::RoomSpec spec;
  if (!LoadScenario(folder.dir / "scenarios" / (name + ".yaml"), &spec, error)) return false;
  RoomScore score;
  std::vector<WindowStats> stats;
  if (with_record) {
    const fs::path file = folder.dir / "rooms" / (name + ".json");
    if (!RoomScoreFromRecord(record, &score, error) ||
        !WindowStatsFromJson(record.value("window_stats", json::array()), &stats, error)) {
      *error = file.string() + ": " + *error;
      return false;
    }
    ++*records;
  } else {
    const json& f = folder.failed.at(name);
    score.room = name;
    score.failed_stage = f.value("stage", "simulation");
    score.failure = f.value("failure", "");
  }
  input->total_runtime_s += score.runtime_s;
  input->scores.push_back(std::move(score));
  input->window_stats.push_back(std::move(stats));
  input->specs.push_back(std::move(spec));
  return true;
}

// "N of M rooms of suite 'S' have no record: ROOM (shard note), ...".
std::string MissingRoomsText(const std::vector<FolderIndex>& folders,
                             const std::vector<std::string>& names,
                             const std::vector<std::uint64_t>& costs,
                             const std::vector<std::string>& missing, const std::string& suite) {
  const std::map<std::string, std::string> note = MissingShardNotes(folders, names, costs);
  std::vector<std::string> named;
  for (const std::string& name : missing)
    named.push_back(name + (note.count(name) ? " (" + note.at(name) + ")" : ""));
  return std::to_string(missing.size()) + " of " + std::to_string(names.size()) +
         " rooms of suite '" + suite + "' have no record: " + Join(named);
}

}  // namespace

bool SummarizeSuite(const std::vector<fs::path>& dirs, const fs::path& out, bool partial,
                    json* summary, std::string* error, int* exit_code) {
  *exit_code = 2;
  if (dirs.empty()) {
    *error = "summarize: give at least one output folder of `thermo suite`";
    return false;
  }
  std::vector<FolderIndex> folders;
  if (!LoadFolders(dirs, &folders, error)) return false;
  const json& suite = folders[0].suite;
  const std::string variant = suite.value("variant", "");

  // The suite's rooms, their inputs and costs, in suite order.
  std::vector<std::string> names;
  std::vector<std::uint64_t> costs;
  std::map<std::string, std::string> hash_of;
  for (const json& r : suite["rooms"]) {
    names.push_back(r.value("room", ""));
    costs.push_back(r.value("cost", std::uint64_t{0}));
    hash_of[names.back()] = r.value("input_hash", "");
  }

  if (!CheckNoForeignRecords(folders, hash_of, error)) return false;

  SuiteSummaryInput input;
  input.suite = suite.value("suite", "");
  input.suite_file = suite.value("suite_file", "");
  input.role = suite.value("role", "");
  input.variant = variant;
  input.software = suite.value("software", "");
  input.label_model = suite.value("label_model", json());
  std::vector<std::string> missing;
  std::size_t records = 0;
  for (const std::string& name : names) {
    const FolderIndex* from = nullptr;
    json record;
    if (!FindRoomRecord(folders, name, variant, hash_of[name], &from, &record, error)) return false;
    const FolderIndex* failed_in = nullptr;
    if (!from) {
      for (const FolderIndex& folder : folders)
        if (folder.failed.count(name)) failed_in = &folder;
      if (!failed_in) {
        missing.push_back(name);
        continue;
      }
    }
    if (!AppendRoom(from ? *from : *failed_in, name, from != nullptr, record, &input, &records,
                    error)) {
      return false;
    }
  }
  if (records == 0) {
    std::string where;
    for (const fs::path& d : dirs) where += (where.empty() ? "" : ", ") + (d / "rooms").string();
    *error = where + ": no room records of suite '" + input.suite +
             "' (run `thermo suite` or its shards into the folder first)";
    return false;
  }
  if (!missing.empty()) {
    const std::string text = MissingRoomsText(folders, names, costs, missing, input.suite);
    if (!partial) {
      *error = text +
               "; run (or rerun) their shards into the folder, or pass --partial to summarize "
               "the rooms present";
      *exit_code = 1;
      return false;
    }
    std::fprintf(stderr, "thermo: warning: partial summary: %s\n", text.c_str());
  }
  json extra = json::object();
  if (!missing.empty()) extra["missing_rooms"] = missing;
  if (!WriteSuiteSummary(input, out, extra, summary, error)) {
    *exit_code = 1;  // a file not written: as for `thermo suite`
    return false;
  }
  *exit_code = 0;
  return true;
}

}  // namespace thermo::scenarios
