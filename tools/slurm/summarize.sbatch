#!/usr/bin/env bash
# The summary of a sharded suite: `thermo summarize OUT`, run once every shard
# succeeded (submit.sh submits it with --dependency=afterok:<array job>).
# Environment: THERMO, OUT (as for suite_array.sbatch); SUMMARIZE_ARGS, e.g.
# "--partial", optional.
#SBATCH --job-name=thermo-summarize
#SBATCH --cpus-per-task=1
#SBATCH --output=slurm-%j.out
set -euo pipefail
: "${THERMO:?}" "${OUT:?}"
# shellcheck disable=SC2086 # SUMMARIZE_ARGS is a list of options
exec "$THERMO" summarize "$OUT" ${SUMMARIZE_ARGS:-}
