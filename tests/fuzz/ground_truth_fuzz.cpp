// libFuzzer target: the ground truth reader (truth/ground_truth.json,
// thermo-truth/1, ReadGroundTruth) on arbitrary bytes, through a temporary
// ground_truth.json. A rejection must name the file; an accepted truth must
// write back to JSON that reads back and writes the same text again.
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>

#include "fuzz_util.h"
#include "thermo/scenarios/ground_truth.h"

namespace {

std::string FileText(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace thermo::scenarios;
  const std::filesystem::path file = thermo::fuzz::WriteTempInput(data, size, "ground_truth.json");
  GroundTruth truth;
  std::string error;
  const bool ok = ReadGroundTruth(file, &truth, &error);
  thermo::fuzz::CheckRejection(ok, error, file.string());
  if (!ok) return 0;
  const std::filesystem::path first = file.parent_path() / "roundtrip1.json";
  const std::filesystem::path second = file.parent_path() / "roundtrip2.json";
  GroundTruth back;
  if (!WriteGroundTruth(truth, first, &error) || !ReadGroundTruth(first, &back, &error) ||
      !WriteGroundTruth(back, second, &error) || FileText(first) != FileText(second)) {
    std::fprintf(stderr, "fuzz: accepted ground truth does not round-trip: %s\n", error.c_str());
    std::abort();
  }
  return 0;
}
