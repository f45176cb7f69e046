#!/usr/bin/env bash
# The accuracy regression (ctest `accuracy_regression`, label accuracy): the
# regression suite, both variants, against tests/accuracy/thresholds.yaml
# (suite_accuracy.sh does the work).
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
exec bash "$(dirname "$0")/suite_accuracy.sh" "$thermo" "$src" "$out" regression \
  "$src/tests/accuracy/thresholds.yaml" robust paper -- "$@"
