// libFuzzer target: the suite's per-room record reader (out/rooms/<room>.json:
// ReadJsonFile, RoomScoreFromRecord, WindowStatsFromJson, the way the suite
// runner and the shard merge read it) on arbitrary bytes, through a temporary
// room.json. A rejection must come with a message; it is prefixed with the
// file name as the callers do. An accepted record must have one outcome per
// true window.
#include <cstdio>
#include <cstdlib>

#include "fuzz_util.h"
#include "thermo/scenarios/room_record.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace thermo::scenarios;
  const std::filesystem::path file = thermo::fuzz::WriteTempInput(data, size, "room.json");
  nlohmann::json record;
  std::string error;
  if (!ReadJsonFile(file, &record, &error)) {
    thermo::fuzz::CheckRejection(false, error, file.string());
    return 0;
  }
  if (!record.is_object()) return 0;  // both callers refuse a record that is no object
  RoomScore score;
  std::vector<WindowStats> stats;
  const bool ok =
      RoomScoreFromRecord(record, &score, &error) &&
      WindowStatsFromJson(record.value("window_stats", nlohmann::json::array()), &stats, &error);
  thermo::fuzz::CheckRejection(ok, ok || error.empty() ? error : file.string() + ": " + error,
                               file.string());
  if (ok && static_cast<int>(score.window_outcomes.size()) != score.true_windows) {
    std::fprintf(stderr, "fuzz: accepted record with %zu outcomes for %d true windows\n",
                 score.window_outcomes.size(), score.true_windows);
    std::abort();
  }
  return 0;
}
