#!/usr/bin/env bash
# A geardyn study with GNU parallel, on this machine or several (add -S host1,host2 and a
# shared folder): {#} is the 1-based job number, so --shard {#}/N. Then the merge.
# Usage: scripts/cluster/parallel-shards.sh [N] [OUT]; COMMAND (default vr-map) and STUDY the
# study, JOBS the jobs at once, GEARDYN the binary.
set -euo pipefail
n=${1:-8}
: "${GEARDYN:=geardyn}"
: "${COMMAND:=vr-map}"
: "${STUDY:=--grid 64x64 --designs ordinary,composite-gears}"
out=${2:-$COMMAND-shards}
# shellcheck disable=SC2086 # STUDY is a list of arguments
seq "$n" | parallel --halt now,fail=1 -j "${JOBS:-2}" \
    "$GEARDYN" "$COMMAND" $STUDY --shard '{#}'/"$n" --out "$out" --resume
"$GEARDYN" merge "$out" --csv "$out/$COMMAND.csv" --save "$out/$COMMAND.rrd"
