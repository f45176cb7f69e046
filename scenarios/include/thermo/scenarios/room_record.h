// The per-room record of a suite run (out/rooms/<room>.json) read back into
// the structs it was written from, so that `thermo suite` can keep rooms an
// earlier run already scored (resume) and still summarise every room exactly
// as if it had just computed them. Also the input hash that decides whether a
// kept record still belongs to the room being asked for.
#pragma once

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "thermo/scenarios/scoring.h"
#include "thermo/scenarios/window_stats.h"

namespace thermo::scenarios {

// Version of the room record layout; a record written with another version is
// never kept (bump it whenever the record or the scoring that fills it changes).
inline constexpr int kRoomRecordVersion = 8;

// 64-bit FNV-1a of `text` as 16 lowercase hex digits. Deterministic across
// runs, machines and thread counts.
std::string HashHex(const std::string& text);

// The exact sums of a score that RoomScoreToJson only writes as ratios
// (sum of IoUs, sum of log losses), as a JSON object for the room record.
nlohmann::json RoomScoreSums(const RoomScore& score);

// Reads a room record written by the suite runner (RoomScoreToJson plus the
// "sums" object of RoomScoreSums) back into a RoomScore whose Summarize
// contribution equals the original's bit for bit. Returns false with *error
// naming the missing or malformed field.
bool RoomScoreFromRecord(const nlohmann::json& record, RoomScore* score, std::string* error);

// The label named "closed", "open" or "damaged" (core::ToString), or nullopt.
std::optional<core::WindowLabel> ParseWindowLabel(const std::string& name);

// Parses a JSON file into *j. Returns false with *error naming the file and
// whether it could not be opened or is not valid JSON.
bool ReadJsonFile(const std::filesystem::path& file, nlohmann::json* j, std::string* error);

// Inverse of WindowStatsToJson. Returns false with *error on a malformed entry.
bool WindowStatsFromJson(const nlohmann::json& json, std::vector<WindowStats>* stats,
                         std::string* error);

}  // namespace thermo::scenarios
