"""Capacity curves of rubble and OpenSees side by side: the key points read
the same way on each (rubble's `pushover::capacity`: Park's 75 % secant for
the stiffness and the yield point, the peak and the 20 % drop, all on the
base shear smoothed over 2 % of the push), the plastic mechanism loads of
the frame, a table (Markdown) and a plot (PNG).
"""

import argparse
import csv
import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from pushover import (  # noqa: E402
    COLUMN_CLEAR, DENSITY, FC, FLOOR_MASS, FY, G, HEIGHT, LEVELS,
)


def read(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return ([float(r["displacement_m"]) for r in rows],
            [float(r["base_shear_kn"]) for r in rows])


def smoothed(v, half):
    n = len(v)
    return [sum(v[max(0, i - half):min(n, i + half + 1)])
            / (min(n, i + half + 1) - max(0, i - half)) for i in range(n)]


def key_points(u, v):
    """As `CapacityCurve::key_points`: displacements [m], shears [kN]."""
    s = smoothed(v, max(len(v) // 100, 1))
    ip = max(range(len(s)), key=lambda i: s[i])
    peak = s[ip]
    level = 0.75 * peak
    k = next(i for i in range(ip + 1) if s[i] >= level)
    u75 = u[k - 1] + (u[k] - u[k - 1]) * (level - s[k - 1]) / (s[k] - s[k - 1]) if k else u[0]
    stiffness = level / u75
    ult = next((u[i] for i in range(ip, len(s)) if s[i] <= 0.8 * peak), None)
    return {"stiffness": stiffness, "yield_u": peak / stiffness, "peak": peak,
            "peak_u": u[ip], "ultimate_u": ult, "end": s[-1]}


def plastic_moment(b, h, bars, axial=0.0):
    """Full plastic moment [N m] of a rectangular section under the axial
    compression `axial` [N], as engine/tests/pushover.rs has it: concrete at
    f_c over the compression depth c, every bar at +-f_y, c from equilibrium
    (a bar at the neutral axis carries what balances); `bars`: (depth from
    the compressed face [m], area [m2])."""
    def net(c):
        return FC * b * c + sum(a * FY * (1 if d < c else -1 if d > c else 0)
                                for d, a in bars) - axial
    lo, hi = 0.0, h
    for _ in range(200):
        m = 0.5 * (lo + hi)
        lo, hi = (m, hi) if net(m) < 0 else (lo, m)
    c = hi
    at_axis = sum(a for d, a in bars if abs(d - c) < 1e-6)
    rest = FC * b * c + sum(a * FY * (1 if d < c else -1)
                            for d, a in bars if abs(d - c) >= 1e-6) - axial
    balance = -rest / at_axis if at_axis > 0 else 0.0

    def stress(d):
        return balance if abs(d - c) < 1e-6 else FY if d < c else -FY
    return FC * b * c * (h / 2 - c / 2) + sum(stress(d) * a * (h / 2 - d) for d, a in bars)


def mechanisms():
    """Upper-bound loads [kN] of the sway mechanisms under the triangular
    pattern (floor forces proportional to z_s, the floors of equal mass):
    hinges at the member ends of the centre-line frame (and the beam
    sway's also with the beam hinges at the column faces), the columns'
    plastic moments at their gravity axial force; and the rigid rotation's
    P-delta, the fall of the mechanism load per unit drift."""
    a20, a22 = math.pi * 0.010 ** 2, math.pi * 0.011 ** 2
    d_c, d_b = 0.030 + 0.008 + 0.011, 0.030 + 0.008 + 0.010
    y = 0.25 - d_c
    col_bars = [(d_c, 4 * a22), (0.25 - y / 3, 2 * a22), (0.25 + y / 3, 2 * a22), (0.5 - d_c, 4 * a22)]
    weight_above = []
    for s in range(3):
        floors = 3 - s
        cols = sum(COLUMN_CLEAR[s:]) * 0.25 * DENSITY * 2
        weight_above.append((floors * FLOOR_MASS + cols) * G / 2)
    mc = [plastic_moment(0.5, 0.5, col_bars, n) for n in weight_above]
    # Sagging (bottom 3 bars in tension) and hogging (top 4 in tension).
    mb_pos = plastic_moment(0.25, 0.6, [(d_b, 4 * a20), (0.6 - d_b, 3 * a20)])
    mb_neg = plastic_moment(0.25, 0.6, [(d_b, 3 * a20), (0.6 - d_b, 4 * a20)])
    w = [z / sum(LEVELS) for z in LEVELS]
    arm = sum(ws * z for ws, z in zip(w, LEVELS))
    # Beam sway: every beam end and the column bases hinge, the frame turns
    # about its base by theta; work of the load V theta sum(w_s z_s). With
    # the beam hinges at the column faces (where rubble's beam-joint
    # interfaces are), the clear span turns by theta L / L_clear.
    beam_sway = (3 * (mb_pos + mb_neg) + 2 * mc[0]) / arm
    beam_sway_faces = (3 * (mb_pos + mb_neg) * 6.0 / 5.5 + 2 * mc[0]) / arm
    # P-delta of the rigid rotation: the weights W_i at z_i lose
    # theta^2/2 W_i z_i of height, V falls by theta sum(W_i z_i) / arm.
    wz = sum(FLOOR_MASS * G * z for z in LEVELS) + sum(
        2 * COLUMN_CLEAR[s] * 0.25 * DENSITY * G * (z0 + COLUMN_CLEAR[s] / 2)
        for s, z0 in enumerate([0.0, LEVELS[0] + 0.3, LEVELS[1] + 0.3]))
    p_delta = wz / arm
    # Storey mechanism of storey s: both columns hinge at both ends; the
    # load above it moves by theta h_s.
    z0 = [0.0] + LEVELS[:-1]
    storey = []
    for s in range(3):
        share = sum(w[s:])
        storey.append(2 * (mc[s] + mc[s]) / ((LEVELS[s] - z0[s]) * share))
    return {"M_c (kN m)": [m / 1e3 for m in mc], "M_b+ / M_b- (kN m)": (mb_pos / 1e3, mb_neg / 1e3),
            "beam sway": beam_sway / 1e3, "beam sway, face hinges": beam_sway_faces / 1e3,
            "P-delta (kN per unit drift)": p_delta / 1e3, "storey": [v / 1e3 for v in storey]}


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--rubble", required=True, help="NAME.capacity.csv of `rubble run`")
    p.add_argument("--opensees", nargs="+", required=True, help="LABEL=CSV of pushover.py")
    p.add_argument("--plot", required=True, help="PNG to write")
    a = p.parse_args()

    curves = [("rubble", read(a.rubble))]
    for item in a.opensees:
        label, path = item.split("=", 1)
        curves.append((label, read(path)))
    mech = mechanisms()
    v_mech = min([mech["beam sway"]] + mech["storey"])

    def pct(x, ref):
        return f"{100 * (x - ref) / ref:+.1f} %"

    pts = [(label, key_points(u, v)) for label, (u, v) in curves]
    ref = pts[0][1]
    print("| | " + " | ".join(label for label, _ in pts) + " |")
    print("|---|" + "---|" * len(pts))
    rows = [
        ("initial stiffness (75 % secant), kN/m", lambda k: k["stiffness"], "{:.0f}"),
        ("yield drift (Park), %", lambda k: 100 * k["yield_u"] / HEIGHT, "{:.2f}"),
        ("yield / peak base shear, kN", lambda k: k["peak"], "{:.1f}"),
        ("drift at the peak, %", lambda k: 100 * k["peak_u"] / HEIGHT, "{:.2f}"),
        ("base shear at 4 % drift, kN", lambda k: k["end"], "{:.1f}"),
    ]
    for name, f, fmt in rows:
        cells = []
        for i, (_, k) in enumerate(pts):
            c = fmt.format(f(k))
            if i:
                c += f" ({pct(f(k), f(ref))})"
            cells.append(c)
        print(f"| {name} | " + " | ".join(cells) + " |")
    ult = [("—" if k["ultimate_u"] is None else f"{100 * k['ultimate_u'] / HEIGHT:.2f}") for _, k in pts]
    print("| ultimate (20 % drop), drift % | " + " | ".join(ult) + " |")
    print()
    print("plastic moments: columns (storeys 1-3, gravity axial force) "
          + ", ".join(f"{m:.1f}" for m in mech["M_c (kN m)"])
          + " kN m; beams %.1f (sagging), %.1f (hogging) kN m" % mech["M_b+ / M_b- (kN m)"])
    print(f"mechanism loads: beam sway {mech['beam sway']:.1f} kN, storey mechanisms "
          + ", ".join(f"{v:.1f}" for v in mech["storey"]) + " kN")
    v_faces = mech["beam sway, face hinges"]
    pd = mech["P-delta (kN per unit drift)"]
    print(f"beam sway with the beam hinges at the column faces: {v_faces:.1f} kN; "
          f"P-delta: {pd * 0.01:.1f} kN less per 1 % drift")
    for label, k in pts:
        d = k["peak_u"] / HEIGHT
        print(f"{label}: peak {k['peak']:.1f} kN against the beam sway less P-delta at its drift "
              f"({100 * d:.2f} %): centre lines {v_mech - pd * d:.1f} kN "
              f"({pct(k['peak'], v_mech - pd * d)}), face hinges {v_faces - pd * d:.1f} kN "
              f"({pct(k['peak'], v_faces - pd * d)})")

    fig, ax = plt.subplots(figsize=(9, 5.5), dpi=110)
    styles = {"rubble": dict(color="tab:blue", lw=0.6, alpha=0.55)}
    others = iter(["tab:red", "tab:green", "tab:orange", "tab:purple", "tab:brown"])
    for label, (u, v) in curves:
        drift = [100 * x / HEIGHT for x in u]
        if label == "rubble":
            ax.plot(drift, v, label="rubble (raw samples)", **styles["rubble"])
            ax.plot(drift, smoothed(v, max(len(v) // 100, 1)), color="navy", lw=1.6,
                    label="rubble (smoothed over 2 % of the push)")
        else:
            ax.plot(drift, v, color=next(others), lw=1.8, label=label)
    v_faces = mech["beam sway, face hinges"]
    for v0, ls, name in ((v_mech, "--", "centre-line hinges"), (v_faces, ":", "hinges at the column faces")):
        ax.plot([0, 4], [v0, v0 - mech["P-delta (kN per unit drift)"] * 0.04], color="k", ls=ls, lw=1,
                label=f"beam-sway mechanism less P-delta, {name} ({v0:.0f} kN at 0)")
    ax.set_xlabel("roof drift [%]")
    ax.set_ylabel("base shear [kN]")
    ax.set_title("Pushover of models/pushover-3storey.toml: rubble against OpenSees fibre models")
    ax.set_xlim(0, 4)
    ax.set_ylim(0, 1.25 * max(max(v) for _, (_, v) in curves[1:]))
    ax.grid(alpha=0.3)
    ax.legend(loc="lower right")
    fig.tight_layout()
    fig.savefig(a.plot)
    print(f"plot {a.plot}")


if __name__ == "__main__":
    main()
