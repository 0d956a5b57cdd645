#!/usr/bin/env bash
# A Q map as a Slurm array job: each task computes its shard (cell i to task i mod N + 1) into
# $OUT. Submit with scripts/cluster/slurm-submit.sh, which chains the merge after it.
# Edit the resources and the study below; the same arguments go to every task.
#SBATCH --job-name=geardyn-vr-map
#SBATCH --array=1-8
#SBATCH --cpus-per-task=2
#SBATCH --time=01:00:00
#SBATCH --output=vr-map-%A_%a.log
set -euo pipefail
: "${GEARDYN:=geardyn}"            # the binary (cargo install --path . puts it on PATH)
: "${OUT:=vr-map-shards}"          # the shared folder every task writes into
# --shard auto reads SLURM_ARRAY_TASK_ID, _MIN and _COUNT; --resume skips a finished shard
# when the job is submitted again after a failure.
# The study: the same arguments for every task (and for an unsharded run to compare with).
: "${STUDY:=--grid 64x64 --designs ordinary,composite-gears}"
# shellcheck disable=SC2086 # STUDY is a list of arguments
"$GEARDYN" vr-map $STUDY --shard auto --out "$OUT" --resume
