// Memory estimate of a room from its scenario and the budget it must fit
// (memory_budget.h).
#include "thermo/scenarios/memory_budget.h"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

#include "thermo/sim/scanner.h"

namespace thermo::scenarios {

MemoryEstimate EstimateRoomMemory(const sim::RoomSpec& spec) {
  MemoryEstimate estimate;
  const sim::ScanGrid grid = sim::MakeScanGrid(spec.scanner);
  estimate.rays_per_station = std::uint64_t{grid.rows} * grid.cols;
  estimate.stations = spec.stations.size();
  estimate.images =
      estimate.stations * static_cast<std::uint64_t>(std::max(0, spec.camera.images_per_turn));
  estimate.bytes = kMemoryFixedBytes + estimate.images * kMemoryBytesPerImage +
                   estimate.stations * estimate.rays_per_station * kMemoryBytesPerRay;
  return estimate;
}

std::uint64_t DefaultMemoryBudget() {
  const long pages = ::sysconf(_SC_PHYS_PAGES);
  const long page_bytes = ::sysconf(_SC_PAGESIZE);
  if (pages <= 0 || page_bytes <= 0) return std::uint64_t{8} << 30;
  return static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(page_bytes) / 2;
}

bool ParseMemorySize(const std::string& text, const std::string& option, std::uint64_t* bytes,
                     std::string* error) {
  const std::string allowed =
      " (allowed: a size such as 512M, 16G or 1.5T, binary units K M G T, or a number of bytes; "
      "at least 1M)";
  char* end = nullptr;
  const double value = text.empty() ? -1 : std::strtod(text.c_str(), &end);
  // The unit after the number: K, M, G or T, also as KB or KiB (any case), all
  // binary; nothing or B for bytes.
  std::string unit;
  for (const char* c = end ? end : ""; *c; ++c)
    unit += static_cast<char>(std::toupper(static_cast<unsigned char>(*c)));
  if (!unit.empty() && unit.back() == 'B') unit.pop_back();
  if (unit.size() == 2 && unit[1] == 'I') unit.pop_back();
  const std::string units = "KMGT";
  double scale = unit.empty() ? 1.0 : -1.0;
  if (unit.size() == 1 && units.find(unit[0]) != std::string::npos)
    scale = std::pow(1024.0, static_cast<double>(units.find(unit[0]) + 1));
  const double total = value * scale;
  if (end == text.c_str() || scale < 0 || !std::isfinite(total) || total < 1024.0 * 1024 ||
      total > 1e18) {
    *error = option + ": '" + text + "' is not a memory size" + allowed;
    return false;
  }
  *bytes = static_cast<std::uint64_t>(total);
  return true;
}

std::string FormatBytes(std::uint64_t bytes) {
  const char* units[] = {"bytes", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
  double value = static_cast<double>(bytes);
  int unit = 0;
  while (value >= 1024 && unit < 6) {
    value /= 1024;
    ++unit;
  }
  char buffer[48];
  if (unit == 0) {
    std::snprintf(buffer, sizeof(buffer), "%llu bytes", static_cast<unsigned long long>(bytes));
  } else {
    std::snprintf(buffer, sizeof(buffer), "%.1f %s", value, units[unit]);
  }
  return buffer;
}

bool CheckRoomMemory(const sim::RoomSpec& spec, std::uint64_t budget_bytes,
                     const std::string& budget_from, const std::string& where, std::string* error) {
  const MemoryEstimate estimate = EstimateRoomMemory(spec);
  if (estimate.bytes <= budget_bytes) return true;
  // The finest step (two significant digits, rounded up) whose estimate fits:
  // the rays scale with 1/step².
  const double fixed =
      static_cast<double>(kMemoryFixedBytes + estimate.images * kMemoryBytesPerImage);
  const double ray_bytes = static_cast<double>(estimate.bytes) - fixed;
  std::string hint = "; no scanner.step_deg up to 5 fits (the fixed part alone is " +
                     FormatBytes(static_cast<std::uint64_t>(fixed)) + ")";
  if (static_cast<double>(budget_bytes) > fixed && ray_bytes > 0) {
    double step =
        spec.scanner.step_deg * std::sqrt(ray_bytes / (static_cast<double>(budget_bytes) - fixed));
    for (int attempt = 0; attempt < 20 && step <= 5.0; ++attempt) {
      const double unit = std::pow(10.0, std::floor(std::log10(step)) - 1);
      step = std::ceil(step / unit - 1e-9) * unit;
      sim::RoomSpec coarser = spec;
      coarser.scanner.step_deg = step;
      if (EstimateRoomMemory(coarser).bytes <= budget_bytes) {
        char buffer[64];
        std::snprintf(buffer, sizeof(buffer), "%.2g", step);
        hint = "; step_deg " + std::string(buffer) + " or coarser fits";
        break;
      }
      step *= 1.02;
    }
  }
  char step_text[32];
  std::snprintf(step_text, sizeof(step_text), "%g", spec.scanner.step_deg);
  *error = where + ": key 'scanner.step_deg': " + step_text + " degrees gives " +
           std::to_string(estimate.rays_per_station) + " rays per station x " +
           std::to_string(estimate.stations) + " station(s), an estimated " +
           FormatBytes(estimate.bytes) + " of memory, over the budget of " +
           FormatBytes(budget_bytes) + " (" + budget_from + ")" + hint;
  return false;
}

}  // namespace thermo::scenarios
