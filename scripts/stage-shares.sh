#!/usr/bin/env bash
# Runs every bundled scene (or the ones named) and prints a Markdown table of
# the stages each one built and their share of the run time, as in
# docs/performance.md. Needs a release build: cargo build --release.
set -euo pipefail
cd "$(dirname "$0")/.."
bin=./target/release/rubble
[ -x "$bin" ] || { echo "build first: cargo build --release" >&2; exit 1; }
mkdir -p out/shares
scenes=("$@")
[ ${#scenes[@]} -gt 0 ] || scenes=(models/*.toml)
echo "| scene | simulated | wall | stages (share of the run time) |"
echo "|---|---:|---:|---|"
for scene in "${scenes[@]}"; do
    stem=$(basename "$scene" .toml)
    log=out/shares/$stem.log
    "$bin" run "$scene" -q -o "out/shares/$stem.h5" > "$log" 2>&1 || true
    awk -v stem="$stem" '
        /^simulated/ { sim = $2 " s"; wall = $8 " s" }
        /^stage timings:/ { on = 1; next }
        on && /^    / { next }  # the phases of the stage above
        on && /^  / {
            name = substr($0, 3, 14); sub(/ +$/, "", name)
            for (i = 1; i <= NF; i++) if ($i == "%") share = $(i - 1)
            shares = shares (shares ? ", " : "") name " " share " %"; next
        }
        on { on = 0 }
        END { printf "| %s | %s | %s | %s |\n", stem, sim, wall, shares }
    ' "$log"
done
