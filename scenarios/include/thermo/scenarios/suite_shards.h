// Shards of a suite (`thermo suite --shard K/N`), the files that let several
// shards write one output folder at once, and `thermo summarize`, which builds
// a suite's summary from the room records of any set of output folders.
//
// Output folder layout shared by all shards (docs/file-formats.md):
//   OUT/suite.json          the suite's room list (name, input hash, cost), the
//                           same bytes from every shard of one suite and options
//   OUT/shards/K-of-N.json  one manifest per shard: its rooms, the rooms whose
//                           simulation threw (no record), its status
//   OUT/shards/K-of-N.lock  held (fcntl lock) while shard K/N runs
//   OUT/rooms/NAME.json     room records, OUT/scenarios/NAME.yaml effective scenarios
// Every file is written whole (temporary file, then rename); no file is
// appended to. An unsharded run is shard 0/1 and also writes the summary.
#pragma once

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace thermo::scenarios {

// Shard `index` of `count` (0 <= index < count).
struct ShardSpec {
  int index = 0;
  int count = 1;
};

// "K/N" → ShardSpec; false with *error naming `option` and the allowed form
// for anything else (N from 1 to 1000000, K from 0 to N-1).
bool ParseShard(const std::string& text, const std::string& option, ShardSpec* shard,
                std::string* error);
// "K/N", and the file stem "K-of-N".
std::string ToString(const ShardSpec& shard);
std::string ShardStem(const ShardSpec& shard);

// The shard (0..count-1) of every room: greedy longest-processing-time over
// the rooms sorted by cost (descending), then name, each room going to the
// shard with the least cost so far (the lowest index on a tie). Depends only
// on costs, names and count, so every shard computes the same assignment.
std::vector<int> AssignShards(const std::vector<std::uint64_t>& costs,
                              const std::vector<std::string>& names, int count);

// A held lock on a file (an open-file-description fcntl write lock, released
// when the holder exits in any way, also on NFS). Acquire fails at once when
// another process holds it; *holder then says who ("host NAME pid N", as the
// holder wrote into the file).
class FileLock {
 public:
  FileLock() = default;
  FileLock(const FileLock&) = delete;
  FileLock& operator=(const FileLock&) = delete;
  ~FileLock();
  // false with *error (cannot open) or *busy set (held by another process;
  // *error names the holder).
  bool Acquire(const std::filesystem::path& file, bool* busy, std::string* error);

 private:
  int fd_ = -1;
};

// "<host>.<pid>": the tag of this process's temporary files.
std::string TemporaryTag();
// "<path>.tmp.<host>.<pid>.<n>", n counting up per process: a temporary name
// for `path` (a file or a folder) that no other host, process or call uses,
// and that IsStaleTemporary recognizes once its writer is gone.
std::filesystem::path TemporaryPath(const std::filesystem::path& path);
// True when `name` (a file name) is a temporary file of WriteFileAtomic
// ("X.tmp.<host>.<pid>.<n>") whose writer provably is gone: written on this
// host by a process id that is not alive (or is this process, which has no
// temporary files in flight when it asks). Another host's, or a live
// process's, temporaries are never stale.
bool IsStaleTemporary(const std::string& name);
// Removes the stale temporaries (IsStaleTemporary) in `dir`, not recursively.
void RemoveStaleTemporaries(const std::filesystem::path& dir);

// `thermo summarize`: the summary of the suite whose room records are in
// `dirs` (suite.json, shards/, rooms/, scenarios/ of `thermo suite`), written
// to out/summary.json, out/summary.md and out/plots/ by the code path of
// RunSuite, so that the result equals an unsharded run's, timings aside
// (runtime_s.total is the sum of the rooms' runtimes). Refused (false,
// *exit_code 2, *error naming the files) when a folder holds no suite.json or
// no record, when folders, manifests or records disagree on the suite, its
// options or a room's inputs, or when a record is of a room not in the suite.
// Rooms with neither a record nor a simulation failure in a shard manifest
// are missing: named with their shard, refused (*exit_code 1) unless
// `partial`, when the summary covers the rooms present and lists the others
// under "missing_rooms". A summary file that cannot be written: *exit_code 1.
bool SummarizeSuite(const std::vector<std::filesystem::path>& dirs,
                    const std::filesystem::path& out, bool partial, nlohmann::json* summary,
                    std::string* error, int* exit_code);

}  // namespace thermo::scenarios
