#!/usr/bin/env bash
# Regenerates the committed results/ with one command: the reference run of
# the regression suite (both variants: summary.json, summary.md, the report's
# plots; results/report/: screenshots and renders, needs chromium), the
# benchmark figures (results/bench/scanner.json, thermal.json — named after
# the bench binaries without `_bench`), the Z convergence study
# (results/convergence/) and the labeling fit (results/labeling/). Overwrites
# results/ — that is what it is for; nothing else writes there.
#
# usage: tools/regenerate_results.sh [--thresholds]
#   --thresholds  also rewrite tests/accuracy/thresholds.yaml from the fresh
#                 regression summaries (today's numbers minus the stated margin)
set -euo pipefail
cd "$(dirname "$0")/.."
write_thresholds=0
for arg in "$@"; do
  case "$arg" in
    --thresholds) write_thresholds=1 ;;
    *) echo "regenerate_results.sh: unknown argument '$arg' (allowed: --thresholds)" >&2; exit 2 ;;
  esac
done
BUILD_DIR=${BUILD_DIR:-build}
BUILD_DIR="$BUILD_DIR" tools/setup.sh -DTHERMO_BUILD_BENCH=ON
THERMO=$BUILD_DIR/scenarios/thermo
threads=$(nproc 2>/dev/null || echo 2)
mkdir -p results/regression results/bench results/convergence results/labeling

for variant in robust paper; do
  out=out/results-regression-$variant
  echo "regression suite, variant $variant -> $out" >&2
  "$THERMO" suite scenarios/suites/regression.yaml --out "$out" --variant "$variant" \
    --threads "$threads" --no-progress --force
  if [ "$variant" = robust ]; then
    # The report with its renders, checked in headless Chromium, and its
    # screenshots and a few renders in results/report/.
    results/report/regenerate.sh "$THERMO" "$out" >/dev/null
  else
    "$THERMO" report "$out" --renders none --no-progress >/dev/null
  fi
  mkdir -p results/regression/$variant
  cp "$out/summary.json" "$out/summary.md" results/regression/$variant/
done
cp out/results-regression-robust/plots/window_stats.png results/regression/window_stats.png

if [ "$write_thresholds" = 1 ]; then
  "$THERMO" thresholds out/results-regression-robust/summary.json \
    out/results-regression-paper/summary.json --out tests/accuracy/thresholds.yaml --force
fi

# Speed benchmarks: results/bench/<name>.json for build/bench/*/<name>_bench.
for name in scanner thermal; do
  b=$BUILD_DIR/bench/sim/${name}_bench
  [ -x "$b" ] || { echo "regenerate_results.sh: $b missing (THERMO_BUILD_BENCH=ON?)" >&2; exit 1; }
  echo "benchmark $name -> results/bench/$name.json" >&2
  "$b" --benchmark_format=console --benchmark_out="results/bench/$name.json" \
       --benchmark_out_format=json >/dev/null
done

# Sampler convergence (convergence.json, convergence.csv, table1.md).
"$BUILD_DIR/bench/core/convergence_bench" --out=results/convergence --threads="$threads" >/dev/null

# Labeling fit on the train suite (role train), evaluated on the dev suite
# (role dev): the model choices follow from these numbers, so they are dev
# numbers. The test and shifted suites are never used here.
"$THERMO" fit scenarios/suites/train.yaml scenarios/suites/regression.yaml --out results/labeling \
  --threads "$threads"

echo "results/ regenerated"
