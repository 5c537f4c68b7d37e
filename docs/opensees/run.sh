#!/bin/sh
# Side-by-side of rubble and OpenSees on an elastic 3-storey frame.
# Creates a virtual environment with openseespy (from PyPI), runs the scene with
# the release build of the engine and compares: table on stdout and in
# out/opensees-comparison.md, plot in docs/images/opensees-roof-displacement.png.
# Run from anywhere; not part of CI. VENV overrides the environment's folder.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
venv=${VENV:-$here/.venv}
if [ ! -x "$venv/bin/python" ]; then
    python3 -m venv "$venv"
    "$venv/bin/pip" install --quiet openseespy h5py numpy matplotlib
fi
cd "$root"
# The engine alone (no viewer): the same simulation as `rubble run`, a lighter build.
cargo build --release -p engine --example record_scene
mkdir -p out
rm -f out/opensees-elastic-frame.h5
target/release/examples/record_scene "$here/elastic-frame-3storey.toml" out/opensees-elastic-frame.h5
"$venv/bin/python" "$here/compare.py" out/opensees-elastic-frame.h5 \
    --plot docs/images/opensees-roof-displacement.png --table out/opensees-comparison.md
