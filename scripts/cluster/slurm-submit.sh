#!/usr/bin/env bash
# Submits the array job and the merge job that runs once every task has succeeded
# (--dependency=afterok). Usage: scripts/cluster/slurm-submit.sh [OUT]; COMMAND (default
# vr-map) and STUDY the study, SHARDS (default 8) the array's size, GEARDYN the binary.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
export COMMAND=${COMMAND:-vr-map}
export OUT=${1:-${OUT:-$COMMAND-shards}}
array=$(sbatch --parsable --export=ALL --array="1-${SHARDS:-8}" "$here/slurm-array.sbatch")
merge=$(sbatch --parsable --export=ALL --dependency="afterok:${array%%;*}" "$here/slurm-merge.sbatch")
echo "array job $array, merge job $merge; results in $OUT"
