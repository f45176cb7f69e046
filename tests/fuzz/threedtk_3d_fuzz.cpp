// libFuzzer target: the 3DTK point readers on arbitrary bytes, as a uosr scan
// ("x y z reflectance") and as a uos_rrgbt cloud ("x y z reflectance r g b
// temperature"). An accepted scan has one reflectance per point; a rejection
// must name the file.
#include <cstdio>
#include <cstdlib>

#include "fuzz_util.h"
#include "thermo/hw/threedtk.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace threedtk = thermo::hw::threedtk;
  const std::filesystem::path file = thermo::fuzz::WriteTempInput(data, size, "scan000.3d");
  std::string error;
  thermo::hw::ScanFrame scan;
  const bool ok = threedtk::ReadUosr(file, &scan, &error);
  thermo::fuzz::CheckRejection(ok, error, file.string());
  if (ok && scan.reflectance.size() != scan.points_scanner.size()) {
    std::fprintf(stderr, "fuzz: accepted scan with inconsistent array sizes\n");
    std::abort();
  }
  std::vector<threedtk::ColoredPoint> points;
  error.clear();
  thermo::fuzz::CheckRejection(threedtk::ReadUosRrgbt(file, &points, &error), error, file.string());
  return 0;
}
