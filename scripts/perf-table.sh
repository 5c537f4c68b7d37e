#!/usr/bin/env bash
# The performance record of docs/performance.md: `rubble bench --json` on the
# benchmark frames (kept as out/perf/bench.json), printed as a Markdown table
# with each stage's share of the step, then the bundled scenes' wall time and
# stage shares (scripts/stage-shares.sh, full runs; skipped with --frames-only).
# With --baseline FILE (an earlier bench.json) a column gives each rate as a
# ratio to that record: below 1 is a regression. Needs a release build
# (cargo build --release --bin rubble) and python3.
#
#   scripts/perf-table.sh [--frames-only] [--steps N] [--baseline FILE] [SCENES...]
set -euo pipefail
cd "$(dirname "$0")/.."
bin=./target/release/rubble
[ -x "$bin" ] || { echo "build first: cargo build --release --bin rubble" >&2; exit 1; }
frames_only=0 steps=1000 baseline=""
scenes=()
while [ $# -gt 0 ]; do
    case "$1" in
        --frames-only) frames_only=1 ;;
        --steps) steps="$2"; shift ;;
        --baseline) baseline="$2"; shift ;;
        *) scenes+=("$1") ;;
    esac
    shift
done
mkdir -p out/perf
record=out/perf/bench.json
"$bin" bench --json --steps "$steps" > "$record.new"
mv "$record.new" "$record"
python3 - "$record" "$baseline" <<'EOF'
import json, sys
rec = json.load(open(sys.argv[1]))
base = json.load(open(sys.argv[2])) if sys.argv[2] else None
m = rec["machine"]
load = m["load_average"]
print(f"{m['cpu']}, {m['cores']} cores, {m['threads']} rayon threads, "
      f"load average {load if load is not None else '?'} at the start")
print()
head = "| storeys | blocks | springs | step | updates/s, whole step | updates/s, bond stage | bond traffic | wall s per simulated s | stages (share of the step) |"
rule = "|---:|---:|---:|---:|---:|---:|---:|---:|---|"
if base:
    head += " vs baseline (whole / bond) |"
    rule += "---|"
print(head)
print(rule)
old = {f["storeys"]: f for f in base["frames"]} if base else {}
for f in rec["frames"]:
    shares = ", ".join(f"{s['name']} {100 * s['share']:.1f} %" for s in f["stages"] if s["share"] >= 0.0005)
    row = (f"| {f['storeys']} | {f['blocks']} | {f['springs']} | {f['time_step_s']:.1e} s "
           f"| {f['updates_per_s'] / 1e6:.1f} M | {f['bond_updates_per_s'] / 1e6:.1f} M "
           f"| {f['bond_bytes_per_spring']} B/spring, {f['bond_bandwidth'] / 1e9:.1f} GB/s "
           f"| {f['wall_per_simulated_s']:.1f} | {shares} |")
    if base:
        o = old.get(f["storeys"])
        row += (f" {f['updates_per_s'] / o['updates_per_s']:.2f} / "
                f"{f['bond_updates_per_s'] / o['bond_updates_per_s']:.2f} |" if o else " – |")
    print(row)
EOF
if [ "$frames_only" -eq 0 ]; then
    echo
    scripts/stage-shares.sh "${scenes[@]}"
fi
