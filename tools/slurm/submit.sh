#!/usr/bin/env bash
# Submits a suite as a Slurm job array of N shards plus a summarize job that
# starts when every shard succeeded. Prints the two job ids ("ARRAY_ID
# SUMMARY_ID") on stdout.
# Usage: tools/slurm/submit.sh SUITE OUT N [sbatch options...] [-- thermo suite options...]
#   SUITE  suite file; OUT  output folder on a file system every node shares
#   N      number of shards (array tasks 0..N-1)
#   sbatch options go to both jobs (e.g. --partition=short --time=02:00:00
#   --cpus-per-task=8); options after `--` go to `thermo suite` (e.g.
#   --variant paper). Resubmitting one index: ARRAY=3 tools/slurm/submit.sh ...
# Environment: THERMO (default: thermo on PATH, resolved to an absolute path);
#   ARRAY (default 0-(N-1)): the array indices to submit, e.g. "3" or "1,4";
#   SUMMARIZE_ARGS (e.g. --partial) for the summarize job.
set -euo pipefail
if [ $# -lt 3 ]; then
  sed -n '2,15p' "$0" >&2
  exit 2
fi
here=$(cd "$(dirname "$0")" && pwd)
suite=$1 out=$2 shards=$3
shift 3
case $shards in
  '' | *[!0-9]* | 0) echo "submit.sh: N: '$shards' is not a shard count (allowed: 1, 2, ...)" >&2; exit 2 ;;
esac
sbatch_args=() thermo_args=()
while [ $# -gt 0 ]; do
  if [ "$1" = "--" ]; then shift; thermo_args=("$@"); break; fi
  sbatch_args+=("$1"); shift
done
thermo=${THERMO:-$(command -v thermo || true)}
[ -n "$thermo" ] && [ -x "$thermo" ] || { echo "submit.sh: set THERMO to the thermo executable" >&2; exit 2; }
thermo=$(cd "$(dirname "$thermo")" && pwd)/$(basename "$thermo")
suite=$(cd "$(dirname "$suite")" && pwd)/$(basename "$suite")
mkdir -p "$out"
out=$(cd "$out" && pwd)
mkdir -p "$out/slurm"
array=${ARRAY:-0-$((shards - 1))}
export THERMO="$thermo" SUITE="$suite" OUT="$out" SHARDS="$shards"
export THERMO_ARGS="${thermo_args[*]:-}" SUMMARIZE_ARGS="${SUMMARIZE_ARGS:-}"
array_id=$(sbatch --parsable --export=ALL --array="$array" --chdir="$out" \
  --output="$out/slurm/shard-%A_%a.out" "${sbatch_args[@]}" "$here/suite_array.sbatch")
array_id=${array_id%%;*}
summary_id=$(sbatch --parsable --export=ALL --dependency=afterok:"$array_id" --chdir="$out" \
  --output="$out/slurm/summarize-%j.out" "${sbatch_args[@]}" --cpus-per-task=1 \
  "$here/summarize.sbatch")
summary_id=${summary_id%%;*}
echo "$array_id $summary_id"
