#!/bin/sh
# Pushover of models/pushover-3storey.toml in OpenSees (fibre sections) beside
# rubble's capacity curve: docs/opensees/pushover-*.csv (the OpenSees
# curves), the table on stdout and docs/images/pushover-opensees.png.
#
# Needs python3 with its venv module (Debian and Ubuntu: the package
# python3-venv, installed here with apt-get when it is missing and this runs
# as root) and PyPI for openseespy and matplotlib, put into
# docs/opensees/.venv (VENV overrides the folder). The rubble curve is
# out/pushover-3storey.capacity.csv; when it is missing the script runs
# `rubble run models/pushover-3storey.toml -o out/pushover-3storey.h5` with
# the `rubble` on PATH (RUBBLE overrides it; build it with
# `cargo build --release -p rubble`). Not part of CI. About a minute for
# OpenSees, a minute or two for rubble.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
venv=${VENV:-$here/.venv}
cd "$root"

if ! python3 -c 'import ensurepip, venv' 2>/dev/null; then
    if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null; then
        apt-get update -qq && apt-get install -y -qq python3-venv
    else
        echo "python3 -m venv needs the venv module (Debian: apt-get install python3-venv)" >&2
        exit 1
    fi
fi
if [ ! -x "$venv/bin/python" ]; then
    python3 -m venv "$venv"
fi
if ! "$venv/bin/python" -c 'import openseespy.opensees, matplotlib' 2>/dev/null; then
    # The version the committed curves were computed with.
    "$venv/bin/pip" install --quiet "openseespy==3.7.1.2" matplotlib
fi
py="$venv/bin/python"

rubble_csv=out/pushover-3storey.capacity.csv
if [ ! -f "$rubble_csv" ]; then
    mkdir -p out
    "${RUBBLE:-rubble}" run models/pushover-3storey.toml -o out/pushover-3storey.h5 --force
fi

# The OpenSees models: the usual fibre frame (5 Gauss-Lobatto points a
# member), the same with rubble's interfaces as integration points, and with
# rubble's springs as the fibres too; Concrete02 instead of Concrete04.
"$py" "$here/pushover.py" -o "$here/pushover-lobatto.csv"
"$py" "$here/pushover.py" --integration rubble -o "$here/pushover-interfaces.csv"
"$py" "$here/pushover.py" --integration rubble --section rubble -o "$here/pushover-springs.csv"
"$py" "$here/pushover.py" --concrete kent-park -o "$here/pushover-concrete02.csv"

"$py" "$here/pushover_compare.py" --rubble "$rubble_csv" --plot docs/images/pushover-opensees.png \
    --opensees \
    "OpenSees, 5 Lobatto points=$here/pushover-lobatto.csv" \
    "OpenSees, rubble's interfaces=$here/pushover-interfaces.csv" \
    "OpenSees, rubble's interfaces and springs=$here/pushover-springs.csv" \
    "OpenSees, 5 Lobatto points, Concrete02=$here/pushover-concrete02.csv"
