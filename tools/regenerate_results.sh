#!/usr/bin/env bash
# Regenerates the committed results/ with one command (nothing else writes
# there; every file it holds is written here or is a script run here):
#   labeling/      `thermo fit train.yaml regression.yaml` (train -> dev): the
#                  committed model's fit, its calibration and comparison fits
#   suites/        `thermo suite` summaries (summary.json, summary.md with the
#                  per-condition breakdown and reliability table) of the dev
#                  suite (robust, paper, paper-literal), the test suite
#                  (robust, paper) and the three shifted suites (robust)
#   generalization.md  every (suite, variant) side by side with 95 % intervals
#                  (tools/suite_table.py) and the cross-family fit
#   cross_family/  `thermo fit train_flow.yaml test.yaml` (flow -> fingers)
#   paper_failures.md, ablation.md  the paper baseline's per-room failure
#                  reasons on dev, and (--ablation) its stage ablation
#   report/        the dev suite's report page: screenshots and renders
#   bench/, convergence/, hw/  benchmark figures (scanner, thermal, labeling),
#                  the Z convergence study and the camera calibration accuracy
#   envelope/      (--envelope) every sweep of scenarios/sweeps/ (role test,
#                  fresh seeds), robust and paper: crossings, the tidy table,
#                  the headline curves and README.md (tools/analysis/envelope_table.py)
# The suites run with the committed model (models/label_model.json, built in);
# the script warns when the fresh fit differs from it. Order matters for the
# evaluation discipline: fit (train) and choices (dev) come before the test
# and shifted suites, which are only reported.
#
# usage: tools/regenerate_results.sh [--thresholds] [--skip-bench] [--ablation] [--envelope]
#   --thresholds  also rewrite tests/accuracy/thresholds*.yaml from the fresh
#                 summaries (today's numbers minus the stated margin)
#   --skip-bench  leave results/bench/ and results/convergence/ as they are
#   --ablation    also run the paper baseline's stage ablation (results/ablation.md)
#   --envelope    also run the operating envelope's sweeps (results/envelope/)
set -euo pipefail
cd "$(dirname "$0")/.."
write_thresholds=0 bench=1 ablation=0 envelope=0
for arg in "$@"; do
  case "$arg" in
    --thresholds) write_thresholds=1 ;;
    --skip-bench) bench=0 ;;
    --ablation) ablation=1 ;;
    --envelope) envelope=1 ;;
    *) echo "regenerate_results.sh: unknown argument '$arg' (allowed: --thresholds, --skip-bench, --ablation, --envelope)" >&2
       exit 2 ;;
  esac
done
BUILD_DIR=${BUILD_DIR:-build}
BUILD_DIR="$BUILD_DIR" tools/setup.sh -DTHERMO_BUILD_BENCH=ON
# The feature selection needs Debian's python3 with numpy.
if ! dpkg-query -W -f='${Status}' python3-numpy 2>/dev/null | grep -q "install ok installed"; then
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  $SUDO apt-get install -y -qq --no-install-recommends python3-numpy >/dev/null
fi
THERMO=$BUILD_DIR/scenarios/thermo
threads=$(nproc 2>/dev/null || echo 2)
OUT=${OUT:-out/results}
mkdir -p "$OUT" results/labeling results/suites results/cross_family
log() { echo "$(date -u +%H:%M:%S) $*" >&2; }

# 1. Labeling fit on the train suite (role train), evaluated on the dev suite.
# The fit reuses OUT's window files only for the same suite text and pipeline
# identity (options, software version, build), so a changed detection
# recomputes them.
log "fit train -> regression"
"$THERMO" fit scenarios/suites/train.yaml scenarios/suites/regression.yaml --out "$OUT/fit" \
  --threads "$threads" --sim-cache "$OUT/sim-cache/fit"
cp "$OUT/fit/fit.md" results/labeling/
python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); [d.pop(k,None) for k in ("train_windows","test_windows")]; json.dump(d,open(sys.argv[2],"w"),indent=1)' \
  "$OUT/fit/fit.json" results/labeling/fit.json
# Feature selection by cross-validation on the training windows (the
# committed kDefaultContextMask, scenarios/include/thermo/scenarios/fit_command.h).
/usr/bin/python3 tools/analysis/feature_selection.py "$OUT/fit/windows_train.json" --mixture \
  >results/labeling/feature_selection.txt
if ! cmp -s "$OUT/fit/label_model.json" models/label_model.json; then
  echo "regenerate_results.sh: warning: the fresh fit differs from models/label_model.json;" \
    "the suites below use the committed model (copy the file and rebuild to install the fit)" >&2
fi

# 2. Suites. dev first (choices are made there), then test and shifted. The
#    variants of one suite simulate each room once (--sim-cache; the results
#    are those of an uncached run).
run_suite() {  # run_suite SUITE VARIANT [STAGE]
  local suite=$1 variant=$2 stage=${3:-} name=$2
  [ -n "$stage" ] && name=${stage//=/-}
  local out="$OUT/$suite-$name"
  log "suite $suite, $name -> $out"
  local extra=()
  [ -n "$stage" ] && extra=(--stage "$stage")
  "$THERMO" suite "scenarios/suites/$suite.yaml" --out "$out" --variant "$variant" "${extra[@]}" \
    --threads "$threads" --no-progress --force --sim-cache "$OUT/sim-cache/$suite" \
    >"$OUT/$suite-$name.log" 2>&1 ||
    { tail -n 40 "$OUT/$suite-$name.log" >&2; exit 1; }
  # The variants' summaries are committed; the stage swaps of the ablation
  # are committed only as results/ablation.md.
  [ -n "$stage" ] && return 0
  mkdir -p "results/suites/$suite/$name"
  cp "$out/summary.json" "$out/summary.md" "results/suites/$suite/$name/"
}
run_suite regression robust
run_suite regression paper
run_suite regression paper-literal
run_suite test robust
run_suite test paper
for s in shifted_wide shifted_geometry shifted_flow; do run_suite "$s" robust; done
cp "$OUT/regression-robust/plots/reliability.png" results/suites/regression/robust/
for s in test shifted_wide shifted_geometry shifted_flow; do
  cp "$OUT/$s-robust/plots/reliability.png" "results/suites/$s/robust/"
done

# 3. Cross-family: the flow family's training draw scored on fingers rooms
#    (the reverse direction is the committed model on shifted_flow).
log "fit train_flow -> test"
"$THERMO" fit scenarios/suites/train_flow.yaml scenarios/suites/test.yaml \
  --out "$OUT/fit-flow" --threads "$threads" --sim-cache "$OUT/sim-cache/fit"
cp "$OUT/fit-flow/fit.md" results/cross_family/

# 4. Paper baseline: per-room failure reasons on dev, one reason per window it
#    misses (rooms without clutter, walls right), and with --ablation the stage
#    ablation on dev and test (each detection stage swapped one at a time both
#    ways, and the labelers; every run reads its suite's simulations from the
#    cache, about 2 minutes per run on 2 cores).
python3 tools/analysis/paper_failures.py "$OUT/regression-paper" >results/paper_failures.md
{
  echo "# Paper variant: why it misses windows (dev)"
  echo
  echo "Written by \`tools/regenerate_results.sh\` on $(hostname) ($(nproc) cores), $(date -u +%F):"
  echo "\`python3 tools/analysis/paper_windows.py\` on the regression (dev) runs of the paper and"
  echo "robust variants; the reasons are defined in the script's header."
  echo
  /usr/bin/python3 tools/analysis/paper_windows.py "$OUT/regression-paper" \
    "$OUT/sim-cache/regression" "$OUT/regression-robust"
} >results/paper_windows.md
if [ "$ablation" = 1 ]; then
  {
    echo "# Stage ablation of the paper baseline"
    echo
    echo "Measured on $(hostname) ($(nproc) cores, Debian 12), $(date -u +%F), with the runs"
    echo "\`tools/regenerate_results.sh --ablation\` makes and writes this file from:"
    echo "\`thermo suite scenarios/suites/SUITE.yaml --variant V [--stage STAGE=VARIANT] --sim-cache …\`"
    echo "(all runs of a suite share its simulations). Each detection stage swapped one at a"
    echo "time both ways (robust pipeline with one paper stage, paper pipeline with one robust"
    echo "stage), and the labelers. Intervals are 95 % Wilson; \"recall, no clutter\" counts"
    echo "the windows of rooms without the clutter feature. dev selects, test only reports."
    for s in regression test; do
      [ "$s" = regression ] || run_suite "$s" paper-literal
      rows=(robust="$OUT/$s-robust" paper="$OUT/$s-paper" paper-literal="$OUT/$s-paper-literal")
      for stage in walls wall_filter threshold clustering window_rect; do
        run_suite "$s" robust "$stage=paper"
        run_suite "$s" paper "$stage=robust"
        rows+=("robust, $stage paper=$OUT/$s-$stage-paper" "paper, $stage robust=$OUT/$s-$stage-robust")
      done
      for labeler in paper paper-fitted; do
        run_suite "$s" robust "labeling=$labeler"
        rows+=("robust, labeling $labeler=$OUT/$s-labeling-$labeler")
      done
      run_suite "$s" paper "labeling=robust"
      rows+=("paper, labeling robust=$OUT/$s-labeling-robust")
      echo
      echo "## $([ "$s" = regression ] && echo "dev (regression)" || echo "test (reporting only)")"
      echo
      python3 tools/analysis/ablation.py "${rows[@]}"
    done
  } >results/ablation.md
fi

# 5. The cross-suite table.
{
  echo "# Generalization: every suite and variant side by side"
  echo
  echo "Written by \`tools/regenerate_results.sh\` on $(hostname) ($(nproc) cores), $(date -u +%F)."
  echo "Roles (docs/suite-roles.md): the model was fitted on train and every choice made on dev"
  echo "(regression); test and shifted suites are reported only. Intervals are 95 % Wilson."
  echo
  python3 tools/suite_table.py "$OUT/regression-robust" "$OUT/regression-paper" \
    "$OUT/regression-paper-literal" "$OUT/test-robust" "$OUT/test-paper" \
    "$OUT/shifted_wide-robust" "$OUT/shifted_geometry-robust" "$OUT/shifted_flow-robust"
  echo
  echo "Cross-family (label accuracy on matched, labelled windows):"
  echo
  python3 - "$OUT/shifted_flow-robust/summary.json" "$OUT/fit-flow/fit.json" <<'PY'
import json, sys
flow = json.load(open(sys.argv[1]))
fit = json.load(open(sys.argv[2]))
lab = flow["labels"]
print("| trained on | evaluated on | label accuracy | log loss | ECE |")
print("|---|---|---|---|---|")
ci = lab.get("accuracy_ci95", [0, 1])
print("| fingers (train.yaml) | flow (shifted_flow.yaml) | %.3f [%.3f, %.3f] | %.3f | %.3f |" %
      (lab["accuracy"], ci[0], ci[1], lab["log_loss"], lab.get("ece", float("nan"))))
ev = fit["test_evaluation"]["fitted_forest"]
if ev:
    print("| flow (train_flow.yaml) | fingers (test.yaml) | %.3f (%d windows) | %.3f | %.3f |" %
          (ev.get("accuracy", float("nan")), ev.get("windows", 0), ev.get("log_loss", float("nan")),
           ev.get("ece", float("nan"))))
PY
} >results/generalization.md

# 6. Report page of the dev suite (needs chromium).
results/report/regenerate.sh "$THERMO" "$OUT/regression-robust" >/dev/null
cp "$OUT/regression-robust/plots/window_stats.png" results/suites/regression/robust/

# 7. The operating envelope (--envelope): each sweep from scratch into its own
#    folder (its own sim cache), timed; the committed files are the crossings,
#    the tidy table and the three headline curves per sweep, and the summary
#    table over all sweeps.
if [ "$envelope" = 1 ]; then
  rm -rf "$OUT/envelope" results/envelope
  mkdir -p "$OUT/envelope" results/envelope
  : >"$OUT/envelope/times.txt"
  dirs=()
  for f in scenarios/sweeps/*.yaml; do
    n=$(basename "$f" .yaml)
    log "sweep $n -> $OUT/envelope/$n"
    t0=$SECONDS
    "$THERMO" sweep "$f" --out "$OUT/envelope/$n" --threads "$threads" --no-progress \
      >"$OUT/envelope/$n.log" 2>&1 || { tail -n 40 "$OUT/envelope/$n.log" >&2; exit 1; }
    echo "$n $((SECONDS - t0))" >>"$OUT/envelope/times.txt"
    "$THERMO" report "$OUT/envelope/$n" >/dev/null
    mkdir -p "results/envelope/$n"
    cp "$OUT/envelope/$n/sweep.csv" "$OUT/envelope/$n/crossings.md" "results/envelope/$n/"
    for m in walls_success_rate windows_f1 label_accuracy; do
      cp "$OUT/envelope/$n/plots/$m.png" "results/envelope/$n/"
    done
    dirs+=("$OUT/envelope/$n")
  done
  {
    echo "# The operating envelope"
    echo
    echo "Written by \`tools/regenerate_results.sh --envelope\` on $(hostname) ($(nproc) cores), $(date -u +%F):"
    echo "\`thermo sweep scenarios/sweeps/NAME.yaml --out DIR --threads $threads\` for every sweep file"
    echo "(role test, fresh seeds 8101–8107, never a dev seed), each from scratch, then"
    echo "\`python3 tools/analysis/envelope_table.py\`. Crossings of 0.9 are interpolated between"
    echo "the cells around them on the point estimate; the interval is where the pointwise 95 %"
    echo "bounds cross (\"< x\" / \"> x\": a bound does not cross inside the swept range). Each"
    echo "folder holds the sweep's crossings.md, sweep.csv (every metric of every cell with its"
    echo "interval) and the curves of the three headline metrics; \`thermo report DIR\` on a"
    echo "fresh run's folder renders every curve, the worst cells and their rerun commands."
    echo
    python3 tools/analysis/envelope_table.py "${dirs[@]}" --times "$OUT/envelope/times.txt"
  } >results/envelope/README.md
fi

if [ "$write_thresholds" = 1 ]; then
  "$THERMO" thresholds "$OUT/regression-robust/summary.json" "$OUT/regression-paper/summary.json" \
    --out tests/accuracy/thresholds.yaml --force
  "$THERMO" thresholds "$OUT/test-robust/summary.json" "$OUT/test-paper/summary.json" \
    --out tests/accuracy/thresholds_test.yaml --force
  for s in shifted_wide shifted_geometry shifted_flow; do
    "$THERMO" thresholds "$OUT/$s-robust/summary.json" --out "tests/accuracy/thresholds_$s.yaml" \
      --force
  done
fi

if [ "$bench" = 1 ]; then
  # Speed benchmarks: results/bench/<name>.json for build/bench/*/<name>_bench.
  mkdir -p results/bench results/convergence
  for name in scanner thermal; do
    b=$BUILD_DIR/bench/sim/${name}_bench
    [ -x "$b" ] || { echo "regenerate_results.sh: $b missing (THERMO_BUILD_BENCH=ON?)" >&2; exit 1; }
    log "benchmark $name -> results/bench/$name.json"
    "$b" --benchmark_format=console --benchmark_out="results/bench/$name.json" \
      --benchmark_out_format=json >/dev/null
  done
  # Labeling throughput: energy evaluations and Z samples per second.
  log "benchmark labeling -> results/bench/labeling.json"
  "$BUILD_DIR/bench/core/labeling_bench" --benchmark_filter='BM_Energy|BM_LogStatEnergy|BM_ZSamples' \
    --benchmark_out=results/bench/labeling.json --benchmark_out_format=json >/dev/null
  # Camera calibration accuracy per lens over 8 board sessions (the test
  # asserts the targets and prints the table).
  mkdir -p results/hw
  "$BUILD_DIR/tests/hw/hw_calibration_accuracy_test" >"$OUT/calibration.log"
  grep -v -E '^\[|^Running main|^Note:' "$OUT/calibration.log" >results/hw/calibration.txt
  # Sampler convergence (convergence.json, convergence.csv, table1.md).
  "$BUILD_DIR/bench/core/convergence_bench" --out=results/convergence --threads="$threads" >/dev/null
fi
log "results/ regenerated"
