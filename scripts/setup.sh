#!/usr/bin/env bash
# Installs the system libraries rubble builds against, when they are missing.
# Safe to run repeatedly; needs root (or sudo) only the first time.
#
#   scripts/setup.sh         everything
#   scripts/setup.sh build   what compiling needs (the toolchain check, HDF5)
#   scripts/setup.sh run     what running the tests and the viewer needs (Mesa,
#                            Xvfb, h5py, VTK, fonts, Slurm): scripts/test.sh
#                            installs it while the lints compile.
set -euo pipefail

part="${1:-all}"
case "$part" in
    all | build | run) ;;
    *)
        echo "rubble setup: unknown part '$part' (all, build or run)" >&2
        exit 2
        ;;
esac

# The Rust toolchain: rubble is edition 2024 and needs cargo >= 1.85, newer than
# Debian 12's packaged one (1.63); it comes from rustup.
if ! command -v cargo >/dev/null 2>&1; then
    echo "rubble setup: cargo not found. Install Rust >= 1.85 with rustup" >&2
    exit 1
fi
cargo_version=$(cargo --version | awk '{print $2}')
if [ "$(printf '%s\n1.85.0\n' "$cargo_version" | sort -V | head -n 1)" != "1.85.0" ]; then
    echo "rubble setup: cargo $cargo_version is too old; rubble needs >= 1.85 (rustup update)" >&2
    exit 1
fi

need=()
if [ "$part" != run ]; then
    # HDF5 (recording format): the hdf5-metno crate's build script finds the
    # system library.
    if ! { [ -f /usr/include/hdf5/serial/hdf5.h ] || [ -f /usr/include/hdf5.h ]; }; then
        need+=(libhdf5-dev pkg-config)
    fi
fi

if [ "$part" != build ]; then
    command -v h5dump >/dev/null 2>&1 || need+=(hdf5-tools)
    # The recording tests read recordings back with h5py, as users do.
    /usr/bin/python3 -c 'import h5py' >/dev/null 2>&1 || need+=(python3-h5py)
    # The ParaView export test opens the series with VTK's own XML reader (VTK 9.1,
    # the generation of Debian's ParaView 5.11; python3-vtk9 is far lighter than paraview).
    /usr/bin/python3 -c 'import vtkmodules.vtkIOXML' >/dev/null 2>&1 || need+=(python3-vtk9)
    # Off-screen rendering without a GPU: Mesa's software rasterisers (llvmpipe, lavapipe).
    # (`grep >/dev/null`, not `grep -q`: under pipefail, grep -q leaving early can
    # kill ldconfig's 100 kB listing with SIGPIPE and make a present library look missing.)
    if ! ldconfig -p 2>/dev/null | grep libvulkan.so.1 >/dev/null; then
        need+=(libvulkan1 mesa-vulkan-drivers)
    fi
    if ! ldconfig -p 2>/dev/null | grep libEGL.so.1 >/dev/null; then
        need+=(libegl1 libgl1-mesa-dri)
    fi
    # Text in the accuracy study's plot (rubble study accuracy).
    [ -f /usr/share/fonts/truetype/dejavu/DejaVuSans.ttf ] || need+=(fonts-dejavu-core)
    # The window smoke test runs under a virtual X server.
    command -v xvfb-run >/dev/null 2>&1 || need+=(xvfb xauth)
    # The sweep test brings up a single-node Slurm (slurmctld, slurmd) with munge.
    command -v slurmctld >/dev/null 2>&1 || need+=(slurm-wlm)
    command -v munged >/dev/null 2>&1 || need+=(munge)
fi

if [ ${#need[@]} -gt 0 ]; then
    sudo=""
    [ "$(id -u)" -eq 0 ] || sudo="sudo"
    echo "rubble setup: installing ${need[*]}" >&2
    $sudo apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${need[@]}" >&2
fi
