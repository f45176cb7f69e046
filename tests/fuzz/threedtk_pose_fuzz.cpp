// libFuzzer target: the 3DTK .pose reader on arbitrary bytes. An accepted pose
// must be a finite rigid transform; a rejection must name the file.
#include <cstdio>
#include <cstdlib>

#include "fuzz_util.h"
#include "thermo/hw/threedtk.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::filesystem::path file = thermo::fuzz::WriteTempInput(data, size, "scan000.pose");
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  std::string error;
  const bool ok = thermo::hw::threedtk::ReadPoseFile(file, &T, &error);
  thermo::fuzz::CheckRejection(ok, error, file.string());
  if (ok && !T.matrix().allFinite()) {
    std::fprintf(stderr, "fuzz: accepted pose with a non-finite transform\n");
    std::abort();
  }
  return 0;
}
