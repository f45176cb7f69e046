// libFuzzer target: the label model reader (thermo-label-model/1 JSON) on
// arbitrary text. An accepted model must be valid and write back to JSON that
// reads back to the same text; a rejection must name the source.
#include <cstdio>
#include <cstdlib>

#include "fuzz_util.h"
#include "thermo/scenarios/label_model_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace thermo::scenarios;
  const std::string source = "fuzz_model.json";
  thermo::core::LogStatModel model;
  std::string error;
  const bool ok = LabelModelFromJson(thermo::fuzz::AsString(data, size), source, &model, &error);
  thermo::fuzz::CheckRejection(ok, error, source);
  if (!ok) return 0;
  const std::string json = LabelModelToJson(model);
  thermo::core::LogStatModel back;
  if (!LabelModelFromJson(json, "roundtrip.json", &back, &error) ||
      LabelModelToJson(back) != json) {
    std::fprintf(stderr, "fuzz: accepted model does not round-trip: %s\n", error.c_str());
    std::abort();
  }
  return 0;
}
