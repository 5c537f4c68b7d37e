#!/usr/bin/env python3
"""Side-by-side of a rubble run of an elastic frame with the same frame in OpenSees.

Reads the rubble recording (HDF5) and builds, from what it holds, the elastic
frame OpenSees analyses: the grid and storeys and the sections and concrete
from the scene text stored in `/scene`, the block masses from
`/model/blocks/mass` lumped onto the frame's nodes, the applied scale from
`/ground_motion/scale`. Then compares

* the first periods in x and y: OpenSees eigenvalues, and for both programs the
  mean period between upward zero crossings of the roof's free vibration after
  the record ends;
* the roof displacement history relative to the ground (x and y), its peaks,
  correlation and normalised RMS difference.

Usage: compare.py RECORDING.h5 [--plot PNG] [--table MD]
"""

import argparse
import sys
import tomllib

import h5py
import numpy as np
import openseespy.opensees as ops

G = 9.80665


# ---------------------------------------------------------------- the recording

def read_recording(path):
    f = h5py.File(path, "r")
    scene = tomllib.loads(f["scene"][()].decode() if isinstance(f["scene"][()], bytes) else f["scene"][()])
    b = f["model/blocks"]
    names = [n.decode() if isinstance(n, bytes) else n for n in b["kind"].attrs["names"]]
    rec = dict(
        scene=scene,
        kind=np.array([names[k] for k in b["kind"][:]]),
        storey=b["storey"][:],
        mass=b["mass"][:],
        pos0=b["initial_positions"][:],
        time=f["frames/time"][:],
        positions=f["frames/positions"],
        gm=dict(f["ground_motion"].attrs) if "ground_motion" in f else None,
        file=f,
    )
    return rec


def roof_relative(rec):
    """Mean roof-joint displacement minus mean foundation displacement, per frame."""
    kind, storey = rec["kind"], rec["storey"]
    top = storey[kind == "joint"].max()
    roof = np.where((kind == "joint") & (storey == top))[0]
    base = np.where(kind == "foundation")[0]
    p = rec["positions"]
    out = np.empty((len(rec["time"]), 3))
    for k in range(len(rec["time"])):
        frame = p[k]
        out[k] = (frame[roof] - rec["pos0"][roof]).mean(0) - (frame[base] - rec["pos0"][base]).mean(0)
    return out


# ---------------------------------------------------------- the applied record

def read_at2(path):
    lines = open(path).read().splitlines()
    h = next(i for i, l in enumerate(lines[:10]) if "NPTS" in l.upper())
    head = lines[h].upper().replace(",", " ")
    npts = int(head.split("NPTS=")[1].split()[0])
    dt = float(head.split("DT=")[1].split()[0])
    values = np.array([float(t) for l in lines[h + 1:] for t in l.split()])
    assert len(values) == npts
    return dt, values * G


def applied_acceleration(dt, acc, duration, scale):
    """The ground acceleration rubble applies: the record cut to `duration`,
    scaled, and baseline-corrected to end at rest where it started (the same
    exact integrals of the piecewise-linear acceleration as rubble)."""
    n = min(int(round(duration / dt)) + 1, len(acc)) if duration else len(acc)
    a = acc[:n] * scale

    def integrate(a):
        v = np.zeros_like(a)
        d = np.zeros_like(a)
        for k in range(len(a) - 1):
            v[k + 1] = v[k] + 0.5 * dt * (a[k] + a[k + 1])
            d[k + 1] = d[k] + v[k] * dt + dt * dt * (2 * a[k] + a[k + 1]) / 6
        return v, d

    v, d = integrate(a)
    t_end = dt * (n - 1)
    c3 = (v[-1] - 2 * d[-1] / t_end) / t_end**2
    c2 = (d[-1] - c3 * t_end**3) / t_end**2
    t = dt * np.arange(n)
    return a - (2 * c2 + 6 * c3 * t)


# ------------------------------------------------------------ the OpenSees frame

def cumulative(v):
    return np.concatenate([[0.0], np.cumsum(v)])


def torsion_constant(b, h):
    a, c = max(b, h), min(b, h)
    return a * c**3 * (1 / 3 - 0.21 * c / a * (1 - c**4 / (12 * a**4)))


def build_opensees(rec, offsets=True):
    sc = rec["scene"]
    fr = sc["frame"]
    xs, ys = cumulative(fr.get("bays_x_m", [])), cumulative(fr.get("bays_y_m", []))
    zs = cumulative(fr["storeys_m"])
    secs = sc["sections"]
    col, beam = secs[fr["column_section"]], secs[fr["beam_section"]]
    conc = sc["materials"]["concrete"][col["concrete"]]
    model = sc.get("model", {})
    E = conc["ec_mpa"] * 1e6
    nu = model.get("concrete_poisson", 0.2)
    Gs = E / (2 * (1 + nu))
    kappa = model.get("shear_factor", 5 / 6)
    cb, ch = col["b_mm"] / 1000, col["h_mm"] / 1000
    bb, bh = beam["b_mm"] / 1000, beam["h_mm"] / 1000
    depth = bh

    ops.wipe()
    ops.model("basic", "-ndm", 3, "-ndf", 6)
    node = {}
    tag = 0
    for k, z in enumerate(zs):
        for i, x in enumerate(xs):
            for j, y in enumerate(ys):
                tag += 1
                zn = 0.0 if k == 0 else z - depth / 2
                ops.node(tag, x, y, zn)
                node[(i, j, k)] = tag
                if k == 0:
                    ops.fix(tag, 1, 1, 1, 1, 1, 1)
    coords = {t: np.array(ops.nodeCoord(t)) for t in node.values()}

    elements = []  # (i node, j node, rigid offset at i, at j) along the member axis
    etag = 0
    ttag = 0

    def element(ni, nj, vecxz, off_i, off_j, b, h, about_y_is_h):
        nonlocal etag, ttag
        ttag += 1
        if offsets:
            ops.geomTransf("Linear", ttag, *vecxz, "-jntOffset", *off_i, *off_j)
        else:
            ops.geomTransf("Linear", ttag, *vecxz)
        A = b * h
        # Iy: bending about local y; Iz: about local z.
        Iy, Iz = (b * h**3 / 12, h * b**3 / 12) if about_y_is_h else (h * b**3 / 12, b * h**3 / 12)
        etag += 1
        ops.element("ElasticTimoshenkoBeam", etag, ni, nj, E, Gs, A, torsion_constant(b, h),
                    Iy, Iz, kappa * A, kappa * A, ttag)
        elements.append((ni, nj, np.array(off_i), np.array(off_j)))

    ns = len(zs) - 1
    for k in range(1, ns + 1):
        for i in range(len(xs)):
            for j in range(len(ys)):
                off_i = (0.0, 0.0, 0.0 if k == 1 else depth / 2)
                off_j = (0.0, 0.0, -depth / 2)
                # Local x = Z, local z = X: Iy about Y uses the x-size cb.
                element(node[(i, j, k - 1)], node[(i, j, k)], (1, 0, 0), off_i, off_j, ch, cb, True)
        for j in range(len(ys)):
            for i in range(len(xs) - 1):
                element(node[(i, j, k)], node[(i + 1, j, k)], (0, 0, 1),
                        (cb / 2, 0, 0), (-cb / 2, 0, 0), bb, bh, True)
        for i in range(len(xs)):
            for j in range(len(ys) - 1):
                element(node[(i, j, k)], node[(i, j + 1, k)], (0, 0, 1),
                        (0, ch / 2, 0), (0, -ch / 2, 0), bb, bh, True)

    # Masses: every moving block lumped onto the two end nodes of the member
    # axis it lies on, by the lever rule (joints sit on their node).
    lumped = {t: 0.0 for t in node.values()}
    for m, p, kd in zip(rec["mass"], rec["pos0"], rec["kind"]):
        if kd == "foundation":
            continue
        best = None
        for ni, nj, oi, oj in elements:
            a, c = coords[ni], coords[nj]
            s = np.clip(np.dot(p - a, c - a) / np.dot(c - a, c - a), 0, 1)
            dist = np.linalg.norm(a + s * (c - a) - p)
            if best is None or dist < best[0]:
                best = (dist, ni, nj, s)
        _, ni, nj, s = best
        lumped[ni] += m * (1 - s)
        lumped[nj] += m * s
    moving = 0.0
    for (i, j, k), t in node.items():
        if k > 0:
            ops.mass(t, lumped[t], lumped[t], lumped[t], 0.0, 0.0, 0.0)
            moving += lumped[t]
    roof = [node[(i, j, ns)] for i in range(len(xs)) for j in range(len(ys))]
    return dict(roof=roof, moving_mass=moving, lost_mass=sum(lumped[node[(i, j, 0)]]
                for i in range(len(xs)) for j in range(len(ys))))


def eigen_periods(frame, n=6):
    lam = ops.eigen("-fullGenLapack", n)
    out = []
    for mode, l in enumerate(lam, start=1):
        T = 2 * np.pi / np.sqrt(l)
        phi = np.array([ops.nodeEigenvector(t, mode)[:3] for t in frame["roof"]]).mean(0)
        out.append((T, phi))
    return out


def first_period(periods, axis):
    """The longest period whose roof mode shape moves mostly along `axis`."""
    for T, phi in periods:
        if abs(phi[axis]) > 0.9 * np.linalg.norm(phi):
            return T
    return float("nan")


def transient(frame, rec, dt_out, end):
    gm = rec["gm"]
    sc = rec["scene"]
    g = sc["ground_motion"]
    scale = float(np.atleast_1d(gm["scale"])[0])
    duration = g.get("duration_s")
    series = []
    for d, key in enumerate(["x", "y", "z"], start=1):
        if key not in g:
            continue
        dt, acc = read_at2(gm["records"][d - 1])
        a = applied_acceleration(dt, acc, duration, scale)
        series.append((d, dt, a))
    alpha = sc.get("effects", {}).get("damping", {}).get("mass_proportional_per_s", 0.0)
    beta = sc.get("effects", {}).get("damping", {}).get("stiffness_proportional_s", 0.0)
    ops.wipeAnalysis()
    ops.setTime(0.0)
    ops.rayleigh(alpha, 0.0, beta, 0.0)
    for d, dt, a in series:
        ops.timeSeries("Path", 100 + d, "-dt", dt, "-values", *a.tolist())
        ops.pattern("UniformExcitation", 100 + d, d, "-accel", 100 + d)
    ops.constraints("Plain")
    ops.numberer("RCM")
    ops.system("BandGeneral")
    ops.test("NormDispIncr", 1e-10, 10)
    ops.algorithm("Linear")
    ops.integrator("Newmark", 0.5, 0.25)
    ops.analysis("Transient")
    sub = 4
    steps = int(round(end / dt_out))
    t = [0.0]
    u = [np.zeros(3)]
    for _ in range(steps):
        if ops.analyze(sub, dt_out / sub) != 0:
            sys.exit("OpenSees transient analysis failed")
        t.append(ops.getTime())
        u.append(np.mean([ops.nodeDisp(n)[:3] for n in frame["roof"]], axis=0))
    return np.array(t), np.array(u)


# ------------------------------------------------------------------ comparison

def crossing_period(t, u, t_from):
    """Mean period between upward zero crossings of u (mean removed) after t_from."""
    sel = t >= t_from
    t, u = t[sel], u[sel] - u[sel].mean()
    up = [t[k] - u[k] * (t[k + 1] - t[k]) / (u[k + 1] - u[k])
          for k in range(len(u) - 1) if u[k] < 0 <= u[k + 1]]
    if len(up) < 2:
        return float("nan")
    return (up[-1] - up[0]) / (len(up) - 1)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("recording")
    ap.add_argument("--plot", help="PNG of the roof displacement histories")
    ap.add_argument("--table", help="write the comparison table (Markdown) here")
    ap.add_argument("--centreline", action="store_true",
                    help="no rigid joint offsets: members span centre to centre")
    args = ap.parse_args()

    rec = read_recording(args.recording)
    if rec["gm"] is None:
        sys.exit("the recording has no /ground_motion group (run it with this rubble)")
    t_r = rec["time"]
    u_r = roof_relative(rec)
    frame = build_opensees(rec, offsets=not args.centreline)
    periods = eigen_periods(frame)
    end = float(t_r[-1])
    dt_out = float(np.median(np.diff(t_r)))
    t_o, u_o = transient(frame, rec, dt_out, end)
    # Both on the rubble frame times.
    u_o = np.stack([np.interp(t_r, t_o, u_o[:, a]) for a in range(3)], axis=1)
    free_from = (rec["scene"]["ground_motion"].get("duration_s") or end) + 0.5

    rows = []
    rows.append("| quantity | rubble | OpenSees | difference |")
    rows.append("|---|---:|---:|---:|")
    summary = {}
    for axis, name in [(0, "x"), (1, "y")]:
        T_eig = first_period(periods, axis)
        T_r = crossing_period(t_r, u_r[:, axis], free_from)
        T_o = crossing_period(t_r, u_o[:, axis], free_from)
        rows.append(f"| first period {name}, eigen (OpenSees) / free vibration (rubble) [s] "
                    f"| {T_r:.4f} | {T_eig:.4f} | {100 * (T_r / T_eig - 1):+.1f} % |")
        rows.append(f"| first period {name}, free vibration, both [s] | {T_r:.4f} | {T_o:.4f} "
                    f"| {100 * (T_r / T_o - 1):+.1f} % |")
        pr, po = np.abs(u_r[:, axis]).max(), np.abs(u_o[:, axis]).max()
        rows.append(f"| peak roof displacement {name} [mm] | {1000 * pr:.2f} | {1000 * po:.2f} "
                    f"| {100 * (pr / po - 1):+.1f} % |")
        corr = np.corrcoef(u_r[:, axis], u_o[:, axis])[0, 1]
        nrms = np.sqrt(np.mean((u_r[:, axis] - u_o[:, axis]) ** 2) / np.mean(u_o[:, axis] ** 2))
        rows.append(f"| roof displacement {name}: correlation / normalised RMS difference "
                    f"| | | {corr:.3f} / {100 * nrms:.1f} % |")
        summary[name] = (T_r, T_eig, T_o, pr, po, corr, nrms)
    table = "\n".join(rows)
    masses = (f"moving mass: rubble {rec['mass'][rec['kind'] != 'foundation'].sum():.0f} kg, "
              f"OpenSees nodes {frame['moving_mass']:.0f} kg "
              f"(+ {frame['lost_mass']:.0f} kg lumped on the fixed base nodes)")
    print(table)
    print(masses)
    print("OpenSees periods [s]:", ", ".join(f"{T:.4f}" for T, _ in periods))
    if args.table:
        with open(args.table, "w") as out:
            out.write(table + "\n\n" + masses + "\n")
    if args.plot:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, axes = plt.subplots(2, 1, figsize=(9, 6), sharex=True)
        for axis, name, ax in [(0, "x", axes[0]), (1, "y", axes[1])]:
            ax.plot(t_r, 1000 * u_o[:, axis], color="0.2", lw=1.6, label="OpenSees")
            ax.plot(t_r, 1000 * u_r[:, axis], color="tab:red", lw=1.0, ls="--", label="rubble")
            ax.axvline(free_from - 0.5, color="0.6", lw=0.8)
            ax.set_ylabel(f"roof displacement {name} [mm]")
            ax.grid(alpha=0.3)
        axes[0].legend(loc="upper right")
        axes[0].set_title("Elastic 3-storey frame, El Centro 1940 at 0.2 g for 5 s, then free vibration")
        axes[1].set_xlabel("time [s]")
        fig.tight_layout()
        fig.savefig(args.plot, dpi=110)


if __name__ == "__main__":
    main()
