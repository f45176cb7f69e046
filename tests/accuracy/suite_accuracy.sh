#!/usr/bin/env bash
# Accuracy of one committed suite against its committed thresholds (ctest
# `accuracy_regression` through regression_accuracy.sh; `accuracy_test`,
# `accuracy_shifted_*`, label `slow`): runs the suite for each listed variant
# on all cores (--force: the code under test may have changed since an
# earlier run in OUT; the variants share each room's simulation through
# OUT/sim-cache, whose entries belong to the build that wrote them) and
# checks the summaries with `thermo check`, which names every metric that
# misses its bound, by how much, the rooms that pull it down and the command
# that reruns one of them. The thresholds were
# measured on the same suite (their header says how); the test and shifted
# suites are reporting-only, so their bounds catch regressions and never feed
# a choice.
#
# usage: suite_accuracy.sh THERMO_EXE SOURCE_DIR OUT_DIR SUITE THRESHOLDS VARIANT... [-- ARGS...]
# (ARGS go to every `thermo suite`, e.g. `--season cooling` to demonstrate a
# deliberate break)
set -euo pipefail
if [ $# -lt 6 ]; then
  echo "usage: $0 THERMO_EXE SOURCE_DIR OUT_DIR SUITE THRESHOLDS VARIANT... [-- ARGS...]" >&2
  exit 2
fi
thermo=$1 src=$2 out=$3 suite=$4 thresholds=$5
shift 5
variants=()
while [ $# -gt 0 ] && [ "$1" != "--" ]; do variants+=("$1"); shift; done
[ $# -gt 0 ] && shift
mkdir -p "$out"
threads=$(nproc 2>/dev/null || echo 2)
dirs=()
for variant in "${variants[@]}"; do
  "$thermo" suite "$src/scenarios/suites/$suite.yaml" --out "$out/$variant" \
    --variant "$variant" --threads "$threads" --force --no-progress \
    --sim-cache "$out/sim-cache" "$@" \
    > "$out/$variant.log" 2>&1 || { cat "$out/$variant.log"; exit 1; }
  tail -n 25 "$out/$variant.log" | sed -n '/^suite /,$p'
  dirs+=("$out/$variant")
done
exec "$thermo" check "${dirs[@]}" --thresholds "$thresholds"
