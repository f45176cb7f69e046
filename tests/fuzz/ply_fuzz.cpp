// libFuzzer target: the binary PLY reader of mapped clouds (ReadMappedCloud,
// with and without the station column; the header reader it shares with the
// scan PLYs) on arbitrary bytes. An accepted cloud must have one `seen` flag,
// temperature and reflectance per point; a rejection must name the file.
#include <cstdio>
#include <cstdlib>

#include "fuzz_util.h"
#include "thermo/hw/dataset.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::filesystem::path file = thermo::fuzz::WriteTempInput(data, size, "cloud.ply");
  thermo::core::ThermalCloud cloud;
  std::vector<std::uint8_t> seen;
  std::string error;
  const bool ok = thermo::hw::ReadMappedCloud(file, &cloud, &seen, &error);
  thermo::fuzz::CheckRejection(ok, error, file.string());
  if (ok && (seen.size() != cloud.points_data.size() ||
             cloud.temperature_c.size() != cloud.points_data.size() ||
             cloud.reflectance.size() != cloud.points_data.size())) {
    std::fprintf(stderr, "fuzz: accepted cloud with inconsistent array sizes\n");
    std::abort();
  }
  return 0;
}
