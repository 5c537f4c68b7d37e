"""Opens a `rubble export --paraview` series with VTK's own XML reader (the
reader ParaView uses for .vtu files) and checks it against the recording read
with h5py: cell count, cell type, time steps, one block's corners and volume,
and the cell arrays. Prints one `key value` line per figure; exits non-zero on
the first mismatch.

usage: check_series.py SERIES.pvd RECORDING.h5
"""

import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import h5py
import numpy as np
from vtkmodules.vtkFiltersVerdict import vtkMeshQuality
from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader
from vtkmodules.util.numpy_support import vtk_to_numpy

VTK_HEXAHEDRON = 12
# The unit cube's corners in VTK's hexahedron order (base, then top).
CUBE = np.array(
    [[-1, -1, -1], [1, -1, -1], [1, 1, -1], [-1, 1, -1],
     [-1, -1, 1], [1, -1, 1], [1, 1, 1], [-1, 1, 1]], dtype=float)


def rotate(q, v):
    """Rotates the rows of v by the unit quaternion q = (x, y, z, w)."""
    u, w = np.asarray(q[:3]), q[3]
    t = 2.0 * np.cross(u, v)
    return v + w * t + np.cross(u, t)


def fail(what):
    print(f"mismatch {what}")
    sys.exit(1)


def main(pvd, h5):
    pvd = Path(pvd)
    steps = [(float(d.get("timestep")), d.get("file"))
             for d in ET.parse(pvd).getroot().iter("DataSet")]
    with h5py.File(h5, "r") as f:
        times = f["frames/time"][:]
        half = f["model/blocks/half_extents"][:]
        storey = f["model/blocks/storey"][:]
        kind = f["model/blocks/kind"][:]
        last = len(times) - 1
        pos = f["frames/positions"][last]
        quat = f["frames/orientations"][last]
        state = f["frames/block_state"][last]
    print(f"steps {len(steps)}")
    if len(steps) != len(times):
        fail(f"steps: {len(steps)} in the series, {len(times)} frames recorded")
    if any(s[0] != t for s, t in zip(steps, times)):
        fail("step times differ from the recorded frame times")

    reader = vtkXMLUnstructuredGridReader()
    reader.SetFileName(str(pvd.parent / steps[-1][1]))
    reader.Update()
    grid = reader.GetOutput()
    n = len(half)
    print(f"cells {grid.GetNumberOfCells()}")
    if grid.GetNumberOfCells() != n:
        fail(f"cells: {grid.GetNumberOfCells()} for {n} blocks")
    types = {grid.GetCellType(i) for i in range(n)}
    print(f"cell_types {sorted(types)}")
    if types != {VTK_HEXAHEDRON}:
        fail(f"cell types {types}")

    # The block turned furthest from its rest orientation.
    b = int(np.argmin(np.abs(quat[:, 3])))
    angle = 2.0 * np.degrees(np.arccos(min(1.0, abs(quat[b, 3]))))
    want = pos[b] + rotate(quat[b], CUBE * half[b])
    ids = grid.GetCell(b).GetPointIds()
    got = np.array([grid.GetPoint(ids.GetId(k)) for k in range(8)])
    error = float(np.abs(got - want).max())
    print(f"block {b} turned {angle:.3f} deg corner0 {got[0].tolist()} corner_error {error:.3e}")
    if error > 1e-9:
        fail(f"corners of block {b}: {got.tolist()} against {want.tolist()}")

    quality = vtkMeshQuality()
    quality.SetInputData(grid)
    quality.SetHexQualityMeasureToVolume()
    quality.Update()
    volume = vtk_to_numpy(quality.GetOutput().GetCellData().GetArray("Quality"))
    expected = 8.0 * np.prod(half, axis=1)
    volume_error = float(np.abs(volume / expected - 1.0).max())
    print(f"volume_error {volume_error:.3e}")
    if volume_error > 1e-6:
        fail("hexahedron volumes (corner order) against the blocks' sizes")

    cells = grid.GetCellData()
    arrays = [cells.GetArrayName(i) for i in range(cells.GetNumberOfArrays())]
    print(f"arrays {','.join(arrays)}")
    a = {name: vtk_to_numpy(cells.GetArray(name)) for name in arrays}
    for name in ["damage_index", "state", "member_kind", "storey", "speed", "block"]:
        if name not in a or len(a[name]) != n:
            fail(f"cell array {name}")
    if not (np.array_equal(a["state"], state) and np.array_equal(a["storey"], storey)
            and np.array_equal(a["member_kind"], kind)):
        fail("state, storey or member kind differ from the recording")
    d = a["damage_index"]
    print(f"damage_index {d.min():.4f}..{d.max():.4f}")
    if d.min() < 0.0 or d.max() > 1.0:
        fail("damage index outside 0..1")


if __name__ == "__main__":
    main(*sys.argv[1:])
