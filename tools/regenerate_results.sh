#!/usr/bin/env bash
# Regenerates the committed results/: the reference run of the regression
# suite (both variants), its report, and the benchmark figures. Overwrites
# results/ — that is what it is for; nothing else writes there.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/setup.sh
THERMO=build/scenarios/thermo
mkdir -p results
for variant in robust paper; do
  out=out/results-regression-$variant
  $THERMO suite scenarios/suites/regression.yaml --out "$out" --variant "$variant" --no-progress --force
  mkdir -p results/regression/$variant
  cp "$out/summary.json" "$out/summary.md" results/regression/$variant/
  $THERMO report "$out" >/dev/null
done
cp out/results-regression-robust/plots/window_stats.png results/regression/window_stats.png
mkdir -p results/bench
for b in build/bench/*/*_bench; do
  [ -x "$b" ] || continue
  name=$(basename "$b")
  "$b" --benchmark_format=json --benchmark_out="results/bench/$name.json" \
       --benchmark_out_format=json >/dev/null
done
echo "results/ regenerated"
