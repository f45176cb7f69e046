// libFuzzer target: the scenario parser (thermo-scenario/1) on arbitrary text.
// An accepted room must pass ValidateRoom and write back to YAML that parses to
// the same YAML; a rejection must name the file.
#include <cstdio>
#include <cstdlib>

#include "fuzz_util.h"
#include "thermo/scenarios/scenario.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace thermo::scenarios;
  const std::string source = "fuzz.yaml";
  thermo::sim::RoomSpec spec;
  std::string error;
  const bool ok = ParseScenario(thermo::fuzz::AsString(data, size), source, &spec, &error);
  thermo::fuzz::CheckRejection(ok, error, source);
  if (!ok) return 0;
  if (!ValidateRoom(spec, &error)) {
    std::fprintf(stderr, "fuzz: accepted room fails ValidateRoom: %s\n", error.c_str());
    std::abort();
  }
  const std::string yaml = ScenarioToYaml(spec);
  thermo::sim::RoomSpec back;
  if (!ParseScenario(yaml, "roundtrip.yaml", &back, &error) || ScenarioToYaml(back) != yaml) {
    std::fprintf(stderr, "fuzz: accepted room does not round-trip: %s\n", error.c_str());
    std::abort();
  }
  return 0;
}
