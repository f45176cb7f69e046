// libFuzzer target: the sweep parser (thermo-sweep/1) on arbitrary text,
// through a temporary sweep file. A rejection must name the sweep file; an
// accepted sweep must have one or two parameters, at most kMaxSweepCells
// cells, and the suite text of its first and last cell must be accepted by
// LoadSuite.
#include <cstdio>
#include <cstdlib>

#include "fuzz_util.h"
#include "thermo/scenarios/scenario.h"
#include "thermo/scenarios/sweep.h"

namespace {

void CheckCellSuite(const thermo::scenarios::SweepSpec& sweep,
                    const thermo::scenarios::SweepCell& cell) {
  const std::string text = thermo::scenarios::CellSuiteYaml(sweep, cell);
  const std::filesystem::path file = thermo::fuzz::WriteTempInput(
      reinterpret_cast<const std::uint8_t*>(text.data()), text.size(), "cell.yaml");
  thermo::scenarios::SuiteSpec suite;
  std::string error;
  if (!thermo::scenarios::LoadSuite(file, &suite, &error)) {
    std::fprintf(stderr, "fuzz: suite of cell %d is rejected: %s\n%s\n", cell.index, error.c_str(),
                 text.c_str());
    std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace thermo::scenarios;
  const std::filesystem::path file = thermo::fuzz::WriteTempInput(data, size, "sweep.yaml");
  SweepSpec sweep;
  std::string error;
  const bool ok = LoadSweep(file, &sweep, &error);
  thermo::fuzz::CheckRejection(ok, error, file.string());
  if (!ok) return 0;
  const std::vector<SweepCell> cells = SweepCells(sweep);
  if (sweep.parameters.empty() || sweep.parameters.size() > 2 || cells.empty() ||
      cells.size() > kMaxSweepCells) {
    std::fprintf(stderr, "fuzz: accepted sweep with %zu parameters and %zu cells\n",
                 sweep.parameters.size(), cells.size());
    std::abort();
  }
  CheckCellSuite(sweep, cells.front());
  CheckCellSuite(sweep, cells.back());
  return 0;
}
