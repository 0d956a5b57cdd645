#!/usr/bin/env bash
# A geardyn study as a Slurm array job: each task computes its shard (case i to task
# i mod N + 1) into $OUT. Submit with scripts/cluster/slurm-submit.sh, which chains the merge.
# Edit the resources and the study below; the same arguments go to every task.
#SBATCH --job-name=geardyn-shards
#SBATCH --array=1-8
#SBATCH --cpus-per-task=2
#SBATCH --time=01:00:00
#SBATCH --output=geardyn-shard-%A_%a.log
set -euo pipefail
: "${GEARDYN:=geardyn}"            # the binary (cargo install --path . puts it on PATH)
: "${COMMAND:=vr-map}"             # vr-map, vr-curve, study or sweep
: "${OUT:=$COMMAND-shards}"        # the shared folder every task writes into
# The study: the same arguments for every task (and for an unsharded run to compare with).
: "${STUDY:=--grid 64x64 --designs ordinary,composite-gears}"
# --shard auto reads SLURM_ARRAY_TASK_ID, _MIN and _COUNT; --resume skips a finished shard
# when the job is submitted again after a failure.
# shellcheck disable=SC2086 # STUDY is a list of arguments
"$GEARDYN" "$COMMAND" $STUDY --shard auto --out "$OUT" --resume
