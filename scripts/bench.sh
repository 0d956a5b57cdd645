#!/usr/bin/env bash
# Builds geardyn in release and prints one table of its performance figures:
#   - ns per RK4 step (flexible 14 states, rigid 12) and the time of a 0.005 s DOPRI5 run, from
#     the criterion bench `step`; the step also as the fastest of 300 batches (example
#     `step_timing`), which moves less with the load of a shared machine, and the compiled copy
#     of the step this CPU runs (`StepPath`: avx512, fma or portable, the same bits), and the
#     step with the computed mesh stiffness at 1, 8, 32 and 64 harmonics,
#   - simulated seconds per wall second: `simulate` 0.05 s (samples kept for its recording) and
#     summaries only (RK4 0.5 s, DOPRI5 0.25 s); the wall time of `simulate` 0.01 / 0.05 / 0.25 s,
#   - size (MB) and time (s) of writing a `compare` recording,
#   - Q-map cells per second on 1 and 2 threads and the speed-up,
#   - the peak memory (max RSS) of a summaries-only run of 0.05 s and of 0.5 s.
# Usage: scripts/bench.sh            (about 3 minutes once built)
# The machine is shared: wall-clock figures vary by 10-30 % between runs; rerun when it is idle.
set -euo pipefail

cd "$(dirname "$0")/.."
bin=./target/release/geardyn
summary_bin=./target/release/examples/summary_only
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

echo "building (release)..." >&2
cargo build --release --quiet
cargo build --release --quiet --example summary_only --example step_timing
cargo bench --bench step --no-run --quiet 2>/dev/null

# Criterion prints "<name>  time:   [low est high]" with a unit after each number; keep the
# estimate converted to ns.
echo "running criterion rk4_step and dopri5 benches..." >&2
cargo bench --quiet --bench step -- 'rk4_step|dopri5' --noplot >"$tmp/criterion.txt" 2>&1
ns_of() {
    awk -v name="$1" '
        $1 == name && $2 == "time:" {
            v = $5; u = $6
            if (u == "ps") v /= 1000; else if (u == "µs" || u == "us") v *= 1000; else if (u == "ms") v *= 1e6; else if (u == "s") v *= 1e9
            printf "%.1f", v; found = 1
        }
        END { if (!found) printf "?" }' "$tmp/criterion.txt"
}
flex_ns=$(ns_of rk4_step_flexible)
rigid_ns=$(ns_of rk4_step_rigid)
dp_ms=$(awk -v ns="$(ns_of dopri5_0.005s_flexible)" 'BEGIN { if (ns != "?") printf "%.2f", ns / 1e6; else print "?" }')

# The same steps as the fastest of many batches (steadier than criterion's mean under load).
echo "running the step_timing example..." >&2
./target/release/examples/step_timing >"$tmp/timing.txt"
min_ns() { sed -n "s/^RK4 step, $1: \([0-9.]*\) ns.*/\1/p" "$tmp/timing.txt"; }
flex_min=$(min_ns flexible)
rigid_min=$(min_ns rigid)
geo_ns() { sed -n "s/^RK4 step, flexible, computed stiffness with $1 harmonics: \([0-9.]*\) ns.*/\1/p" "$tmp/timing.txt"; }
geo1=$(geo_ns 1); geo8=$(geo_ns 8); geo32=$(geo_ns 32); geo64=$(geo_ns 64)
step_path=$(sed -n 's/^RK4 step, flexible: .*, path \(.*\))$/\1/p' "$tmp/timing.txt")

# Wall time of `simulate` (with its recording) from its own report "... in T s, ..." (to 0.01 s).
sim_seconds() {
    "$bin" simulate --design ordinary --duration "$1" --save "$tmp/d.rrd" >"$tmp/sim.txt"
    sed -n 's/.* in \([0-9.]*\) s,.*/\1/p' "$tmp/sim.txt" | head -n 1
}
echo "running simulate 0.01 / 0.05 / 0.25 s..." >&2
t001=$(sim_seconds 0.01)
t005=$(sim_seconds 0.05)
t025=$(sim_seconds 0.25)
rate=$(awk -v t="$t005" 'BEGIN { if (t > 0) printf "%.2f", 0.05 / t; else print "?" }')

# Summaries only (example `summary_only`): "... in T s (R simulated s per s)", and the peak
# memory (max RSS) of the whole process.
echo "running summaries-only runs (RK4 0.05 s and 0.5 s, DOPRI5 0.25 s)..." >&2
summary_run() {
    /usr/bin/time -v "$summary_bin" ordinary "$1" "$2" >"$tmp/sum.txt" 2>"$tmp/time.txt"
}
max_rss_mb() { awk '/Maximum resident set size/ { printf "%.1f", $NF / 1024 }' "$tmp/time.txt"; }
sum_rate() { sed -n 's/.*(\([0-9.]*\) simulated s per s).*/\1/p' "$tmp/sum.txt"; }
# (The rates come from the longer runs: a 0.1 s run still feels the start-up of the process.)
summary_run 0.05 rk4
rss005=$(max_rss_mb)
summary_run 0.5 rk4
rss05=$(max_rss_mb)
rate_sum=$(sum_rate)
summary_run 0.25 dopri5
rate_dp=$(sum_rate)

# "recording: <path> (N MB, T s; ...)"
echo "running compare --save..." >&2
"$bin" compare --save "$tmp/x.rrd" >"$tmp/compare.txt"
rec_line=$(grep -m1 '^recording:' "$tmp/compare.txt" || true)
rec_mb=$(printf '%s\n' "$rec_line" | sed -n 's/.*(\([0-9.]*\) MB, .*/\1/p')
rec_s=$(printf '%s\n' "$rec_line" | sed -n 's/.* MB, \([0-9.]*\) s[;)].*/\1/p')

# Q-map cells per second: a 16 x 16 map of one design on 1 and on 2 threads (wall time of the
# whole command, so it includes the set-up and the CSV).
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
speedup=$(awk -v a="$q1" -v b="$q2" 'BEGIN { if (a > 0) printf "%.2f", b / a; else print "?" }')
q64=$(awk -v r="$q2" 'BEGIN { if (r > 0) printf "%.1f", 4096 / r; else print "?" }')

row() { printf '| %-56s | %14s |\n' "$1" "$2"; }
printf '| %-56s | %14s |\n' "figure" "value"
printf '|%s|%s|\n' "$(printf -- '-%.0s' $(seq 58))" "$(printf -- '-%.0s' $(seq 16))"
row "fused RK4 step compiled for (StepPath)" "${step_path:-?}"
row "RK4 step, flexible joint (14 states), criterion [ns]" "$flex_ns"
row "RK4 step, rigid joint (12 states), criterion [ns]" "$rigid_ns"
row "RK4 step, flexible, fastest of 300 batches [ns]" "${flex_min:-?}"
row "RK4 step, rigid, fastest of 300 batches [ns]" "${rigid_min:-?}"
row "RK4 step, flexible, computed stiffness, 1 / 8 / 32 / 64 harmonics [ns]" "${geo1:-?} / ${geo8:-?} / ${geo32:-?} / ${geo64:-?}"
row "DOPRI5, 0.005 s of the flexible model from rest [ms]" "$dp_ms"
row "simulate 0.05 s, RK4 (with samples): simulated s / s" "$rate"
row "summaries only 0.5 s, RK4: simulated s per wall s" "${rate_sum:-?}"
row "summaries only 0.25 s, DOPRI5: simulated s per wall s" "${rate_dp:-?}"
row "simulate ordinary 0.01 s: wall time [s]" "${t001:-?}"
row "simulate ordinary 0.05 s: wall time [s]" "${t005:-?}"
row "simulate ordinary 0.25 s: wall time [s]" "${t025:-?}"
row "compare --save recording size [MB]" "${rec_mb:-?}"
row "compare --save recording time [s]" "${rec_s:-?}"
row "Q map (16x16, ordinary): cells per s, 1 thread" "$q1"
row "Q map (16x16, ordinary): cells per s, 2 threads" "$q2"
row "Q map: speed-up 1 -> 2 threads" "$speedup"
row "Q map 64x64, one design, 2 threads: projected [s]" "$q64"
row "summaries only 0.05 s: peak memory (max RSS) [MB]" "${rss005:-?}"
row "summaries only 0.5 s: peak memory (max RSS) [MB]" "${rss05:-?}"
