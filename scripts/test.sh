#!/usr/bin/env bash
# Runs the whole test suite from a fresh machine: system packages, then cargo.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
cargo test --workspace --all-targets "$@"
# The window smoke test needs a display: a virtual X server.
if command -v xvfb-run >/dev/null 2>&1; then
    xvfb-run -a -s "-screen 0 1280x1024x24" cargo test -p rubble --test view_smoke
fi
