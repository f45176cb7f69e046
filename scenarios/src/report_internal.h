// Helpers shared by the suite report (report.cpp) and the sweep report
// (report_sweep.cpp).
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

namespace thermo::scenarios::internal {

// An inline script that counts, once the page has loaded, its images and those
// that failed to load into the body's data-images and data-images-failed
// attributes (read back by tests/scenarios/check_report_page.sh).
extern const char* const kImageCountScript;
// `text` with < > & " as HTML entities.
std::string HtmlEscape(const std::string& text);
// object[key] when it is a number, else `fallback`.
double NumberOr(const nlohmann::json& object, const char* key, double fallback);
// Sort key of a room record: windows f1 (0 for a failed room), then label
// accuracy (1 when nothing was matched, so that rooms without windows are not
// ranked as bad labelers). Lower is worse.
std::pair<double, double> RoomQuality(const nlohmann::json& record);
// The room records DIR/rooms/*.json in file name order (none when the folder
// is missing); false with *error naming a file that is not a room record.
bool ReadRoomRecords(const std::filesystem::path& dir, std::vector<nlohmann::json>* rooms,
                     std::string* error);

}  // namespace thermo::scenarios::internal
