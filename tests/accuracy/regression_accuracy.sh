#!/usr/bin/env bash
# The accuracy regression (ctest `accuracy_regression`, label accuracy): runs
# the regression suite for both pipeline variants on all cores (--force: the
# code under test may have changed since an earlier run in OUT) and checks the
# summaries against the committed tests/accuracy/thresholds.yaml. A failure
# names the metric, the bound, the measured value and by how much it missed,
# the rooms that pull it down and the command that reruns one of them.
#
# usage: regression_accuracy.sh THERMO_EXE SOURCE_DIR OUT_DIR [extra `thermo suite` args...]
# (extra args, e.g. `--season cooling`, are for demonstrating a deliberate break)
set -euo pipefail
if [ $# -lt 3 ]; then
  echo "usage: $0 THERMO_EXE SOURCE_DIR OUT_DIR [extra thermo suite args...]" >&2
  exit 2
fi
thermo=$1 src=$2 out=$3
shift 3
mkdir -p "$out"
threads=$(nproc 2>/dev/null || echo 2)
for variant in robust paper; do
  "$thermo" suite "$src/scenarios/suites/regression.yaml" --out "$out/$variant" \
    --variant "$variant" --threads "$threads" --force --no-progress "$@" \
    > "$out/$variant.log" 2>&1 || { cat "$out/$variant.log"; exit 1; }
  tail -n 25 "$out/$variant.log" | sed -n '/^suite /,$p'
done
exec "$thermo" check "$out/robust" "$out/paper" --thresholds "$src/tests/accuracy/thresholds.yaml"
