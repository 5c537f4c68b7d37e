#!/usr/bin/env bash
# Runs the whole test suite from a fresh machine: system packages, the lint
# gates, then every test in one cargo invocation (one build: running the window
# test as a second `cargo test -p rubble` would recompile the workspace with
# other features).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
cargo fmt --all --check
cargo clippy --workspace --all-targets --all-features --quiet -- -D warnings
RUSTDOCFLAGS="-D warnings" cargo doc --workspace --no-deps --quiet
# The window smoke test needs a display: the whole suite runs under a virtual
# X server (the off-screen renders do not use it).
xvfb-run -a -s "-screen 0 1280x1024x24" cargo test --workspace --all-targets "$@"
