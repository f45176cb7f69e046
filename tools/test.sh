#!/usr/bin/env bash
# The test job: set up, build, run every ctest label but `slow`, then rebuild
# with ASan+UBSan what the `unit` tests need (target unit_tests) and run them
# under it. With --fuzz, then build the libFuzzer targets of tests/fuzz with
# clang-14 and run each for 30 s on a temporary copy of its corpus
# (tools/fuzz.sh). The fuzz phase is off by default, so CI (.ci/run) does not
# run it: it would add about 11 minutes (docs/testing.md).
# Usage: tools/test.sh [--no-sanitize] [--fuzz]
set -euo pipefail
cd "$(dirname "$0")/.."
sanitize=1
fuzz=0
for arg in "$@"; do
  case "$arg" in
    --no-sanitize) sanitize=0 ;;
    --fuzz) fuzz=1 ;;
    *)
      echo "usage: tools/test.sh [--no-sanitize] [--fuzz]" >&2
      exit 2
      ;;
  esac
done

# Each phase's wall time goes to the log (the CI time budget is tracked per phase).
start=$SECONDS
phase() { echo "== [$((SECONDS - start)) s] $*"; }

phase "setup and Release build"
tools/setup.sh
phase "tests (Release, all labels but slow)"
ctest --test-dir build -LE slow --output-on-failure -j 2

if [ "$sanitize" -eq 1 ]; then
  phase "ASan+UBSan build of the unit tests"
  # -O1 -g1: line tables are all a sanitizer report needs, and this halves the
  # compile time of -O2 -g (measured on tests/scenarios/scoring_test.cpp).
  BUILD_DIR=build-asan BUILD_TYPE=RelWithDebInfo BUILD_TARGET=unit_tests tools/setup.sh \
    -DTHERMO_SANITIZE=address,undefined -DTHERMO_BUILD_BENCH=OFF \
    "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG" "-DCMAKE_C_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG"
  phase "unit tests under AddressSanitizer + UndefinedBehaviorSanitizer"
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir build-asan -L unit --output-on-failure -j 2
fi
if [ "$fuzz" -eq 1 ]; then
  phase "libFuzzer build and run of the fuzz targets (tools/fuzz.sh)"
  tools/fuzz.sh
fi
phase "done"
