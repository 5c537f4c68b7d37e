#!/usr/bin/env bash
# The main job from a fresh machine: install what is missing, build, simulate a
# bundled scene to a recording, and render pictures of it (no GPU needed).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scene="${1:-models/frame-3storey-column-removal.toml}"
stem="$(basename "$scene" .toml)"
cargo build --release --bin rubble
mkdir -p out
./target/release/rubble run "$scene" -o "out/$stem.h5" --force
./target/release/rubble render "out/$stem.h5" --time 0 -o "out/$stem-start.png" --force
./target/release/rubble render "out/$stem.h5" -o "out/$stem.png" --force
echo "recording out/$stem.h5; pictures out/$stem-start.png (t = 0), out/$stem.png (end)"
echo "the rubble command is ./target/release/rubble (or put it on PATH: cargo install --path .);"
echo "try: ./target/release/rubble view out/$stem.h5    ./target/release/rubble --help"
