#!/usr/bin/env bash
# Runs the whole test suite from a fresh machine: system packages, the lint
# gates, then every test in one cargo invocation (one build: running the window
# test as a second `cargo test -p rubble` would recompile the workspace with
# other features).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh build
# What the tests need at run time installs (mostly waiting on the network and
# the disk) while the lints compile the dependencies.
scripts/setup.sh run &
runtime_setup=$!
# A failed lint does not leave apt running on its own.
trap 'wait "$runtime_setup" 2>/dev/null || true' EXIT
cargo fmt --all --check
cargo clippy --workspace --all-targets --all-features --quiet -- -D warnings
RUSTDOCFLAGS="-D warnings" cargo doc --workspace --no-deps --quiet
wait "$runtime_setup"
# The window smoke test needs a display: the whole suite runs under a virtual
# X server (the off-screen renders do not use it).
xvfb-run -a -s "-screen 0 1280x1024x24" cargo test --workspace --all-targets "$@"
