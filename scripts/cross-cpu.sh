#!/usr/bin/env bash
# Runs the bit-for-bit reproducibility tests (tests/it/reproducible.rs, the pinned hashes, and
# the fused step's copies in tests/it/step_reference.rs) on emulated CPUs: a Nehalem (x86-64
# without FMA: the portable copy of the step, software fma) and a Haswell (FMA), under
# qemu-user. The same hashes on both, and natively, are what "the same bits on any CPU" means.
# qemu-user has no AVX-512, so the AVX-512 copy of the step is checked natively only (on a CPU
# that has it, `cargo test` compares every copy it can run).
# Needs qemu-user (Debian: apt-get install qemu-user). Takes a few minutes.
set -euo pipefail
cd "$(dirname "$0")/.."
command -v qemu-x86_64 >/dev/null || {
    echo "qemu-x86_64 not found: apt-get install qemu-user" >&2
    exit 2
}
# The test binary `it`, not the geardyn binary it runs (both are artifacts of the build, in
# an order cargo does not promise).
bin=$(cargo test --release --test it --no-run --message-format=json 2>/dev/null |
    { grep '"target":{[^}]*"name":"it"' || true; } |
    sed -n 's/.*"executable":"\([^"]*\)".*/\1/p' | tail -n 1)
[ -x "$bin" ] || { echo "could not build the integration tests" >&2; exit 1; }
for cpu in Nehalem Haswell; do
    echo "== qemu-x86_64 -cpu $cpu" >&2
    qemu-x86_64 -cpu "$cpu" "$bin" --test-threads 2 reproducible step_reference batched_runs
done
