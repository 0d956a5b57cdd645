#!/usr/bin/env bash
# Fails if `cargo test` would compile a shared crate with other features than `cargo build`
# (then the second README command rebuilds much of the Rerun tree): for every crate of the
# normal dependency tree, the feature sets it is built with (one per build context: a build
# script's or proc macro's host build has its own) must be the same with the dev-dependencies.
set -euo pipefail
cd "$(dirname "$0")/.."
sets() { # crate@version -> its feature sets, one line per crate
    cargo tree --workspace "$@" -f '{p}|{f}' --prefix none | sed 's/ (\*)//; s/ (proc-macro)//' |
        awk -F'|' '{ split($1, a, " "); print a[1] "@" a[2], "[" $2 "]" }' | sort -u |
        awk '{ k = $1; $1 = ""; s[k] = s[k] $0 } END { for (k in s) print k s[k] }' | sort
}
normal=$(mktemp) && all=$(mktemp)
trap 'rm -f "$normal" "$all"' EXIT
sets -e no-dev >"$normal"
sets >"$all"
# Crates of the normal tree whose feature sets differ in the tree with the dev-dependencies.
differ=$(comm -23 "$normal" "$all")
if [ -n "$differ" ]; then
    echo "features differ between cargo build and cargo test:" >&2
    while read -r line; do
        c=${line%% *}
        echo "  build: $line" >&2
        grep "^$c " "$all" | sed 's/^/  test:  /' >&2
    done <<<"$differ"
    exit 1
fi
echo "cargo build and cargo test compile every shared crate with the same features"
