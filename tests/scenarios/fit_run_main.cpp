// Driver for scenarios/cli/fit_command.cpp until `thermo fit` is wired into
// scenarios/cli/main.cpp: fit_run TRAIN_SUITE TEST_SUITE OUT [THREADS].
#include <cstdlib>
#include <iostream>

#include "thermo/scenarios/fit_command.h"

int main(int argc, char** argv) {
  if (argc < 4 || argc > 5) {
    std::cerr << "usage: fit_run TRAIN_SUITE TEST_SUITE OUT [THREADS]\n";
    return 2;
  }
  thermo::scenarios::FitCommandOptions options;
  if (argc == 5) options.threads = static_cast<unsigned>(std::strtoul(argv[4], nullptr, 10));
  return thermo::scenarios::FitCommand(argv[1], argv[2], argv[3], options);
}
