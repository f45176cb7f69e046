// `thermo report DIR`: a self-contained index.html (no network access needed)
// over a suite output folder: the summary tables and one row per room.
#pragma once

#include <filesystem>
#include <string>

namespace thermo::scenarios {

// Reads DIR/summary.json and DIR/rooms/*.json, writes DIR/index.html.
bool WriteReport(const std::filesystem::path& dir, std::filesystem::path* page, std::string* error);

}  // namespace thermo::scenarios
