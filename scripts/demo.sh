#!/usr/bin/env bash
# The main job from a fresh machine: install what is missing, build, simulate a
# bundled scene to a recording and render a picture of it.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scene="${1:-models/frame-3storey-bcj.toml}"
stem="$(basename "$scene" .toml)"
cargo build --release --bin rubble
mkdir -p out
./target/release/rubble run "$scene" -o "out/$stem.h5"
./target/release/rubble inspect "out/$stem.h5"
./target/release/rubble render "out/$stem.h5" --out "out/$stem.png" --width 1280 --height 720
echo "picture of the last frame: out/$stem.png"
