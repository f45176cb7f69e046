// The room memory estimate and budget of scenarios/memory_budget.h: the scan
// grid's rays, the --max-memory sizes and the message of a refused room.
#include "thermo/scenarios/memory_budget.h"

#include <gtest/gtest.h>

#include <string>

namespace thermo::scenarios {
namespace {

sim::RoomSpec OneStationRoom() {
  sim::RoomSpec spec;
  spec.name = "budget";
  spec.stations.resize(1);
  return spec;
}

TEST(MemoryBudget, EstimateCountsEveryRayOfEveryStation) {
  sim::RoomSpec spec = OneStationRoom();
  // 0.2°: 1800 columns x 501 rows (elevation -40..60).
  MemoryEstimate e = EstimateRoomMemory(spec);
  EXPECT_EQ(e.rays_per_station, 1800u * 501u);
  EXPECT_EQ(e.images, static_cast<std::uint64_t>(spec.camera.images_per_turn));
  EXPECT_EQ(e.bytes, kMemoryFixedBytes + e.images * kMemoryBytesPerImage +
                         e.rays_per_station * kMemoryBytesPerRay);
  spec.stations.resize(3);
  spec.scanner.step_deg = 0.01;
  e = EstimateRoomMemory(spec);
  EXPECT_EQ(e.rays_per_station, 36000u * 10001u);
  EXPECT_EQ(e.stations, 3u);
  EXPECT_GT(e.bytes, std::uint64_t{3} * 36000u * 10001u * 88u);  // the measured simulate peak
}

TEST(MemoryBudget, SizesAreBinaryAndBadOnesNameTheOption) {
  std::uint64_t bytes = 0;
  std::string error;
  const struct {
    const char* text;
    std::uint64_t bytes;
  } good[] = {{"16G", std::uint64_t{16} << 30}, {"512M", std::uint64_t{512} << 20},
              {"1.5T", std::uint64_t{3} << 39}, {"2GiB", std::uint64_t{2} << 30},
              {"4gb", std::uint64_t{4} << 30},  {"2097152", std::uint64_t{2} << 20}};
  for (const auto& g : good) {
    EXPECT_TRUE(ParseMemorySize(g.text, "--max-memory", &bytes, &error)) << g.text << ": " << error;
    EXPECT_EQ(bytes, g.bytes) << g.text;
  }
  for (const char* bad : {"", "lots", "16X", "-1G", "0.5M", "nan", "inf", "1e30T", "G"}) {
    EXPECT_FALSE(ParseMemorySize(bad, "--max-memory", &bytes, &error)) << bad;
    EXPECT_EQ(error.rfind("--max-memory: '" + std::string(bad) + "' is not a memory size", 0), 0u)
        << error;
  }
  EXPECT_EQ(FormatBytes(std::uint64_t{3} << 29), "1.5 GiB");
  EXPECT_EQ(FormatBytes(512), "512 bytes");
  EXPECT_GT(DefaultMemoryBudget(), 0u);
}

TEST(MemoryBudget, ARoomOverTheBudgetNamesTheStepEstimateAndBudget) {
  sim::RoomSpec spec = OneStationRoom();
  std::string error;
  EXPECT_TRUE(CheckRoomMemory(spec, std::uint64_t{4} << 30, "--max-memory", "room.yaml", &error));
  spec.scanner.step_deg = 0.05;
  EXPECT_FALSE(CheckRoomMemory(spec, std::uint64_t{2} << 30, "--max-memory", "room.yaml", &error));
  EXPECT_EQ(error.rfind("room.yaml: key 'scanner.step_deg': 0.05 degrees gives 14407200 rays per "
                        "station x 1 station(s), an estimated 2.7 GiB of memory, over the budget "
                        "of 2.0 GiB (--max-memory); step_deg ",
                        0),
            0u)
      << error;
  // The step it suggests fits, and one a tenth finer does not.
  const std::size_t at = error.find("; step_deg ");
  ASSERT_NE(at, std::string::npos) << error;
  const double suggested = std::stod(error.substr(at + 11));
  EXPECT_NE(error.find(" or coarser fits", at), std::string::npos) << error;
  spec.scanner.step_deg = suggested;
  EXPECT_TRUE(CheckRoomMemory(spec, std::uint64_t{2} << 30, "--max-memory", "room.yaml", &error))
      << suggested << ": " << error;
  spec.scanner.step_deg = 0.9 * suggested;
  EXPECT_FALSE(CheckRoomMemory(spec, std::uint64_t{2} << 30, "--max-memory", "room.yaml", &error))
      << suggested;
  // Below the fixed part no step fits.
  EXPECT_FALSE(
      CheckRoomMemory(spec, std::uint64_t{100} << 20, "--max-memory", "room.yaml", &error));
  EXPECT_NE(error.find("; no scanner.step_deg up to 5 fits (the fixed part alone is 521.0 MiB)"),
            std::string::npos)
      << error;
}

}  // namespace
}  // namespace thermo::scenarios
