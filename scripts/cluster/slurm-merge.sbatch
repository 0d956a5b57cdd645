#!/usr/bin/env bash
# Joins the shards in $OUT into the whole study's CSV and recording (the bytes the unsharded
# run writes); refuses, with a message naming them, shards missing, doubled or torn.
#SBATCH --job-name=geardyn-merge
#SBATCH --cpus-per-task=1
#SBATCH --time=00:20:00
#SBATCH --output=geardyn-merge-%j.log
set -euo pipefail
: "${GEARDYN:=geardyn}"
: "${COMMAND:=vr-map}"
: "${OUT:=$COMMAND-shards}"
"$GEARDYN" merge "$OUT" --csv "$OUT/$COMMAND.csv" --save "$OUT/$COMMAND.rrd"
