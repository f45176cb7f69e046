#!/usr/bin/env bash
# The main job: set up, build, and run the default suite (regression) through
# the whole harness, printing a readable summary. Full output goes to
# out/<suite>/ (git-ignored); the committed results/ is only rewritten by
# tools/regenerate_results.sh.
# Usage: tools/main.sh [SUITE.yaml] [extra thermo suite args...]
# Every room is recomputed (--force): kept room records are keyed by scenario
# and options, not by the build, so a rebuilt tree must not reuse them. To
# resume an interrupted run of the same build, call `thermo suite` directly.
set -euo pipefail
cd "$(dirname "$0")/.."
SUITE=${1:-scenarios/suites/regression.yaml}
shift || true
tools/setup.sh
name=$(basename "$SUITE" .yaml)
OUT=out/$name
build/scenarios/thermo suite "$SUITE" --out "$OUT" --force "$@"
echo
echo "Full output: $OUT/ (summary.json, summary.md, one JSON per room)"
