// libFuzzer target: the thermal frame reader (ReadImage: thermal/STEM.yaml
// metadata and thermal/STEM.png, 16-bit Optris raw) on arbitrary bytes. The
// input is split at the first PNG signature: the bytes before it are
// frame.yaml, the rest frame.png (no signature: all yaml, an empty png). The
// frame is read twice, first against a 160x120 calibration and then, when the
// yaml has been read, against one of the size the yaml says, so that the PNG
// decoder is reached for any size. A rejection must name the frame's folder;
// an accepted frame must have one raw and one Celsius value per pixel.
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "fuzz_util.h"
#include "thermo/hw/dataset.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::uint8_t kSignature[4] = {0x89, 'P', 'N', 'G'};
  std::size_t split = size;
  for (std::size_t i = 0; i + 4 <= size; ++i)
    if (std::memcmp(data + i, kSignature, 4) == 0) {
      split = i;
      break;
    }
  const std::filesystem::path yaml = thermo::fuzz::WriteTempInput(data, split, "frame.yaml");
  thermo::fuzz::WriteTempInput(data + split, size - split, "frame.png");
  const std::filesystem::path folder = yaml.parent_path();
  thermo::hw::CameraCalibration calib;
  calib.width = 160;
  calib.height = 120;
  for (int pass = 0; pass < 2; ++pass) {
    thermo::hw::ThermalImage image;
    std::string error;
    double reference_c = 0.0;
    const bool ok = thermo::hw::ReadImage(folder, "frame", calib, &image, &error, &reference_c);
    thermo::fuzz::CheckRejection(ok, error, folder.string());
    const std::size_t pixels = static_cast<std::size_t>(image.width > 0 ? image.width : 0) *
                               static_cast<std::size_t>(image.height > 0 ? image.height : 0);
    if (ok && (image.width != calib.width || image.height != calib.height ||
               image.raw.size() != pixels || image.celsius.size() != pixels)) {
      std::fprintf(stderr, "fuzz: accepted frame with inconsistent size\n");
      std::abort();
    }
    if (ok || image.width <= 0 || image.height <= 0 ||
        (image.width == calib.width && image.height == calib.height))
      break;
    calib.width = image.width;
    calib.height = image.height;
  }
  return 0;
}
