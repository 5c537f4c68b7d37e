#!/usr/bin/env bash
# Runs the whole test suite from a fresh machine: system packages, then cargo.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
cargo test --workspace --all-targets "$@"
