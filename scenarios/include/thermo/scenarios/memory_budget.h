// The memory a room needs to be simulated, mapped, run and scored, estimated
// from its scenario before anything is allocated, and the budget it is checked
// against (docs/cli.md: `--max-memory`). The estimate is an upper bound of the
// measured peak (docs/cli.md gives the figures): every ray of the scan grid is
// counted as a return.
#pragma once

#include <cstdint>
#include <string>

#include "thermo/sim/room_spec.h"

namespace thermo::scenarios {

struct MemoryEstimate {
  std::uint64_t rays_per_station = 0;  // scan grid rows × columns
  std::uint64_t stations = 0;
  std::uint64_t images = 0;  // thermal images of all stations
  std::uint64_t bytes = 0;   // estimated peak
};

// Bytes per scan ray and fixed bytes of the estimate.
inline constexpr std::uint64_t kMemoryBytesPerRay = 160;
inline constexpr std::uint64_t kMemoryBytesPerImage = 1u << 20;
inline constexpr std::uint64_t kMemoryFixedBytes = 512u << 20;

// The estimate for a validated spec.
MemoryEstimate EstimateRoomMemory(const sim::RoomSpec& spec);

// Half of the physical memory (sysconf _SC_PHYS_PAGES × _SC_PAGESIZE); 8 GiB
// when the system does not say.
std::uint64_t DefaultMemoryBudget();

// "512M", "16G", "2T", "1.5G" (binary units: K = 1024 bytes) or a plain number
// of bytes; false with *error naming the option and the allowed forms.
bool ParseMemorySize(const std::string& text, const std::string& option, std::uint64_t* bytes,
                     std::string* error);

// "34.5 GiB"-style text.
std::string FormatBytes(std::uint64_t bytes);

// true when the room's estimate fits budget_bytes; otherwise false with
// *error "WHERE: key 'scanner.step_deg': ..." giving the step, the rays, the
// estimate, the budget and the finest step that fits. budget_from names the
// budget's source for the message ("--max-memory", "half of the physical
// memory; --max-memory changes it").
bool CheckRoomMemory(const sim::RoomSpec& spec, std::uint64_t budget_bytes,
                     const std::string& budget_from, const std::string& where, std::string* error);

}  // namespace thermo::scenarios
