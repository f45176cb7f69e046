// libFuzzer target: the suite parser (thermo-suite/1) on arbitrary text,
// through a temporary suite file (LoadSuite resolves rooms beside the file).
// A rejection must name the suite file.
#include "fuzz_util.h"
#include "thermo/scenarios/scenario.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::filesystem::path file = thermo::fuzz::WriteTempInput(data, size, "suite.yaml");
  thermo::scenarios::SuiteSpec suite;
  std::string error;
  const bool ok = thermo::scenarios::LoadSuite(file, &suite, &error);
  thermo::fuzz::CheckRejection(ok, error, file.string());
  return 0;
}
