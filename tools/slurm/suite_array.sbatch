#!/usr/bin/env bash
# One shard of a suite per Slurm array task: task K of an array 0..N-1 runs
# `thermo suite SUITE --out OUT --shard K/N --threads <cpus of the task>`.
# Submitted by submit.sh, which sets the array range and the environment:
#   THERMO      the thermo executable (a path every node can read)
#   SUITE       the suite file;  OUT  the shared output folder
#   SHARDS      N, the number of array tasks
#   THERMO_ARGS further `thermo suite` options (e.g. "--variant paper"), optional
# A task's rooms are kept by the suite's resume logic, so rerunning a failed
# index redoes only its rooms that have no record.
#SBATCH --job-name=thermo-shard
#SBATCH --cpus-per-task=2
#SBATCH --output=slurm-%A_%a.out
set -euo pipefail
: "${THERMO:?}" "${SUITE:?}" "${OUT:?}" "${SHARDS:?}" "${SLURM_ARRAY_TASK_ID:?not an array task}"
threads=${SLURM_CPUS_PER_TASK:-1}
# shellcheck disable=SC2086 # THERMO_ARGS is a list of options
exec "$THERMO" suite "$SUITE" --out "$OUT" --shard "$SLURM_ARRAY_TASK_ID/$SHARDS" \
  --threads "$threads" --no-progress ${THERMO_ARGS:-}
