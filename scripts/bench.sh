#!/usr/bin/env bash
# Builds geardyn in release and prints one table of its performance figures:
#   - ns per RK4 step (flexible 14 states, rigid 12) from the criterion bench `step`,
#   - simulated seconds per wall second of the default 0.05 s run, and its wall time for
#     0.01 / 0.05 / 0.25 s (the cost is linear in the duration),
#   - size (MB) and time (s) of writing a `compare` recording.
# Usage: scripts/bench.sh            (about 1-2 minutes once built)
# The machine is shared: figures vary by ~10% between runs; rerun when it is idle.
set -euo pipefail

cd "$(dirname "$0")/.."
bin=./target/release/geardyn
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

echo "building (release)..." >&2
cargo build --release --quiet
cargo bench --bench step --no-run --quiet 2>/dev/null

# Criterion prints "<name>  time:   [low est high]" with a unit after each number; keep the
# estimate converted to ns.
echo "running criterion rk4_step benches..." >&2
cargo bench --quiet --bench step -- rk4_step --noplot >"$tmp/criterion.txt" 2>&1
ns_of() {
    awk -v name="$1" '
        $1 == name && $2 == "time:" {
            v = $5; u = $6
            if (u == "ps") v /= 1000; else if (u == "µs" || u == "us") v *= 1000; else if (u == "ms") v *= 1e6
            printf "%.1f", v; found = 1
        }
        END { if (!found) printf "?" }' "$tmp/criterion.txt"
}
flex_ns=$(ns_of rk4_step_flexible)
rigid_ns=$(ns_of rk4_step_rigid)

# Wall time of `simulate` from its own report "... N steps of dτ = h in T s, ...".
sim_seconds() {
    "$bin" simulate --design ordinary --duration "$1" --save "$tmp/d.rrd" >"$tmp/sim.txt"
    sed -n 's/.* steps of dτ = [^ ]* in \([0-9.]*\) s,.*/\1/p' "$tmp/sim.txt" | head -n 1
}
echo "running simulate 0.01 / 0.05 / 0.25 s..." >&2
t001=$(sim_seconds 0.01)
t005=$(sim_seconds 0.05)
t025=$(sim_seconds 0.25)
rate=$(awk -v t="$t005" 'BEGIN { if (t > 0) printf "%.3f", 0.05 / t; else print "?" }')

# "recording: <path> (N MB, T s; ...)"
echo "running compare --save..." >&2
"$bin" compare --save "$tmp/x.rrd" >"$tmp/compare.txt"
rec_line=$(grep -m1 '^recording:' "$tmp/compare.txt" || true)
rec_mb=$(printf '%s\n' "$rec_line" | sed -n 's/.*(\([0-9.]*\) MB, .*/\1/p')
rec_s=$(printf '%s\n' "$rec_line" | sed -n 's/.* MB, \([0-9.]*\) s[;)].*/\1/p')

# Q-map cells per second: a 16 x 16 map of one design on 1 and on 2 threads.
echo "running vr-map 16x16 on 1 and 2 threads..." >&2
map_cells_per_s() {
    local start end
    start=$(date +%s.%N)
    RAYON_NUM_THREADS="$1" "$bin" vr-map --designs ordinary --grid 16x16 --csv "$tmp/q.csv" >/dev/null 2>&1
    end=$(date +%s.%N)
    awk -v a="$start" -v b="$end" 'BEGIN { printf "%.0f", 256 / (b - a) }'
}
q1=$(map_cells_per_s 1)
q2=$(map_cells_per_s 2)
q64=$(awk -v r="$q2" 'BEGIN { if (r > 0) printf "%.1f", 4096 / r; else print "?" }')

row() { printf '| %-52s | %22s |\n' "$1" "$2"; }
printf '| %-52s | %22s |\n' "figure" "value"
printf '|%s|%s|\n' "$(printf -- '-%.0s' $(seq 54))" "$(printf -- '-%.0s' $(seq 24))"
row "RK4 step, flexible joint (14 states) [ns]" "$flex_ns"
row "RK4 step, rigid joint (12 states) [ns]" "$rigid_ns"
row "simulate ordinary 0.05 s: simulated s per wall s" "$rate"
row "simulate ordinary 0.01 s: wall time [s]" "${t001:-?}"
row "simulate ordinary 0.05 s: wall time [s]" "${t005:-?}"
row "simulate ordinary 0.25 s: wall time [s]" "${t025:-?}"
row "compare --save recording size [MB]" "${rec_mb:-?}"
row "compare --save recording time [s]" "${rec_s:-?}"
row "Q map (16x16, ordinary): cells per s, 1 thread" "$q1"
row "Q map (16x16, ordinary): cells per s, 2 threads" "$q2"
row "Q map 64x64, one design, 2 threads: projected [s]" "$q64"
