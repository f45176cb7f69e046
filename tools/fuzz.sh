#!/usr/bin/env bash
# The fuzz phase of the test job (tools/test.sh): builds the libFuzzer
# executables of tests/fuzz (target fuzz_targets: the fuzz_<target> binaries
# and the libraries they link; no tests, no benchmarks) with clang-14 into
# $FUZZ_BUILD_DIR, then runs each for $FUZZ_SECONDS on a copy of its committed
# corpus and crash inputs in a temporary folder, so that new inputs and crash
# files never reach the repository. Fails when any target fails (libFuzzer
# exits non-zero on a crash, a leak, an input running over 25 s or running out
# of memory); the end of its log is printed and the failing input is kept in
# $FUZZ_BUILD_DIR/fuzz-findings/<target>/.
# Usage: tools/fuzz.sh   (env: FUZZ_BUILD_DIR default build-fuzz, FUZZ_SECONDS default 30)
set -euo pipefail
cd "$(dirname "$0")/.."
fuzz_dir=${FUZZ_BUILD_DIR:-build-fuzz}
seconds=${FUZZ_SECONDS:-30}

start=$SECONDS
SETUP_FUZZ=1 BUILD_DIR="$fuzz_dir" BUILD_TARGET=fuzz_targets tools/setup.sh \
  -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 \
  -DTHERMO_FUZZ=ON -DTHERMO_BUILD_TESTS=OFF -DTHERMO_BUILD_BENCH=OFF
echo "fuzz: build $((SECONDS - start)) s; running each target for $seconds s"
bin_dir="$(cd "$fuzz_dir" && pwd)/tests/fuzz"
repo=$(pwd)

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failed=()
for src in tests/fuzz/*_fuzz.cpp; do
  t=$(basename "$src" _fuzz.cpp)
  mkdir -p "$work/$t/corpus"
  cp "$repo/tests/fuzz/corpus/$t"/* "$work/$t/corpus/"
  if [ -d "$repo/tests/fuzz/crashes/$t" ]; then cp "$repo/tests/fuzz/crashes/$t"/* "$work/$t/corpus/"; fi
  if (cd "$work/$t" && "$bin_dir/fuzz_$t" -max_total_time="$seconds" -timeout=25 -rss_limit_mb=2048 \
    -max_len=65536 -artifact_prefix="$work/$t/" corpus >log 2>&1); then
    echo "fuzz_$t: $(grep -E '^#[0-9]+' "$work/$t/log" | tail -n 1)"
  else
    echo "fuzz_$t: FAILED; end of its log:" >&2
    tail -n 40 "$work/$t/log" >&2
    mkdir -p "$fuzz_dir/fuzz-findings/$t"
    cp "$work/$t"/crash-* "$work/$t"/leak-* "$work/$t"/timeout-* "$work/$t"/oom-* \
      "$fuzz_dir/fuzz-findings/$t/" 2>/dev/null || true
    failed+=("$t")
  fi
done
echo "fuzz: $((SECONDS - start)) s in all"
if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzz: failed: ${failed[*]} (inputs in $fuzz_dir/fuzz-findings/)" >&2
  exit 1
fi
