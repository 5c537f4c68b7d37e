"""OpenSees fibre pushover of the frame of models/pushover-3storey.toml.

The same planar frame as the rubble scene: one 6 m bay, storeys of 4.2, 3.6
and 3.6 m (floor top to floor top), 500 x 500 columns with 12 bars of 22 mm,
250 x 600 beams with 4 + 3 bars of 20 mm, C30 concrete (f_c 20.1 MPa, f_t
2.01 MPa, E_c 30 GPa, eps_co 0.002, eps_cu 0.0033), HRB335 steel (f_y 335
MPa, E_s 200 GPa, 1 % hardening, fracture at 10 % strain), the floor masses
rubble computes (21 750 kg a floor, columns at 2500 kg/m3), gravity first,
then the triangular pattern (floor force proportional to m_s z_s) pushed under
displacement control to 4 % roof drift.

Where rubble's model maps one to one (docs/spring-laws.md):
- the flexible length: rubble's rigid blocks are tied by springs standing for
  half of each neighbour's length, so the springs of a column line add up to
  its whole height up to the roof joint's centre (the joint depth included),
  and those of a beam to the centre-to-centre span: a centreline model with
  the levels at the beams' axes (z = 3.9, 7.5, 11.1 m above the foundations);
- concrete: Popovics' curve with the initial modulus E_c to (f_c, eps_co)
  (Concrete04 has the same curve, `--concrete popovics`); the core confined as
  rubble does it, f_cc = f_c (1 + 10 rho_sv), eps_cc = eps_co (1 + 10 rho_sv),
  eps_cu,c = eps_cu (2 + 600 rho_sv); tension linear to f_t;
- steel: bilinear with kinematic hardening b = 0.01 (Steel01), fracture at
  eps_su = 0.10 in tension (MinMax);
- bars where rubble puts them (cover + stirrup + half a bar from the faces;
  the perimeter layout's 4 bars a face);
- elastic shear kappa G A beside each section (kappa = 0.8333,
  G = E_c / 2.4), as rubble's elastic shear springs;
- large displacements (rubble's blocks move as rigid bodies, P-delta
  included): corotational columns;
- gravity: each block's weight where rubble has it (columns' at the joint
  above them, the beam blocks' at their centres, joints' at the nodes), the
  lateral load of a floor shared by its two joints.

What differs is listed in docs/validation.md ("Pushover against OpenSees").

Writes CSV rows `roof_drift, displacement_m, base_shear_kn` (the control
point's displacement from its place after gravity, the sum of the base
reactions along the push).
"""

import argparse
import csv
import math
import sys

import openseespy.opensees as ops

G = 9.80665

# Geometry [m]: column lines, beam-axis levels (floor top minus half the
# 600 mm floor depth), control height (the roof floor's centre of mass).
X = [0.0, 6.0]
STOREYS = [4.2, 3.6, 3.6]
FLOOR_DEPTH = 0.6
LEVELS = [sum(STOREYS[: s + 1]) - FLOOR_DEPTH / 2 for s in range(3)]
HEIGHT = LEVELS[-1]
TARGET_DRIFT = 0.04

# Masses [kg] as rubble builds them (docs/scene-format.md, "Floor mass").
DENSITY = 2500.0
JOINT_MASS = 0.5 * 0.5 * FLOOR_DEPTH * DENSITY
BEAM_BLOCKS = 4
CLEAR_SPAN = 6.0 - 0.5
BEAM_MASS = (
    CLEAR_SPAN * 0.25 * 0.6 * DENSITY
    + 0.120 * DENSITY * ((6.0 + 0.5) * 6.0 - CLEAR_SPAN * 0.25 - 2 * 0.25)
    + 200.0 * (6.0 + 0.5) * 6.0
)
FLOOR_MASS = 2 * JOINT_MASS + BEAM_MASS
COLUMN_CLEAR = [h - FLOOR_DEPTH for h in STOREYS]

# Materials [Pa].
FC, FT, EC, EPS_CO, EPS_CU = 20.1e6, 2.01e6, 30.0e9, 0.002, 0.0033
FY, ES, B_HARD, EPS_SU = 335e6, 200e9, 0.01, 0.10
KAPPA, NU = 0.8333, 0.2


def rho_sv(b, h, cover, s, d=0.008, legs=2):
    """Volume ratio of stirrups, rubble's (and the paper's) eq 8."""
    bc, hc = b - 2 * cover, h - 2 * cover
    return legs * (bc + hc) * math.pi * d * d / 4 / (bc * hc * s)


def concrete(tag, law, confined_rho):
    """Cover (confined_rho = 0) or core concrete."""
    k = 1 + 10 * confined_rho
    fc, eps_c = FC * k, EPS_CO * k
    eps_u = EPS_CU * (2 + 600 * confined_rho) if confined_rho > 0 else EPS_CU
    eps_t = FT / EC
    if law == "popovics":
        # Popovics to the peak with E_c, as rubble; tension drops to 1 % of
        # f_t within one more cracking strain (rubble drops it at once).
        ops.uniaxialMaterial(
            "Concrete04", tag, -fc, -eps_c, -eps_u, EC, FT, 2 * eps_t, 0.01
        )
    else:
        # Kent-Park-Scott: parabola (initial modulus 2 f_c / eps_c), straight
        # descent to 0.2 f_c at eps_u as rubble, linear tension softening.
        ops.uniaxialMaterial(
            "Concrete02", tag, -fc, -eps_c, -0.2 * fc, -eps_u, 0.1, FT, 0.1 * EC
        )


def fibre_section(tag, mats, b, h, cover, bars, nf):
    """Rectangular fibre section bending about the axis across `b` (depth
    `h` along the local y). `bars`: (y, count, diameter) layers."""
    cover_mat, core_mat, steel_mat = mats
    yc, zc = h / 2 - cover, b / 2 - cover
    ops.section("Fiber", tag)
    ops.patch("rect", core_mat, nf, 1, -yc, -zc, yc, zc)
    ops.patch("rect", cover_mat, max(nf // 10, 2), 1, yc, -b / 2, h / 2, b / 2)
    ops.patch("rect", cover_mat, max(nf // 10, 2), 1, -h / 2, -b / 2, -yc, b / 2)
    ops.patch("rect", cover_mat, nf, 1, -yc, -b / 2, yc, -zc)
    ops.patch("rect", cover_mat, nf, 1, -yc, zc, yc, b / 2)
    for y, n, d in bars:
        ops.layer(
            "straight", steel_mat, n, math.pi * d * d / 4, y, -zc, y, zc
        )


# rubble's springs of a column and a beam interface (the default
# moment-preserving placement, docs/scene-format.md `[model]`, as the
# recording's /model/springs holds them), gathered by their coordinate along
# the bending depth: (coordinate [m], area [m2]) of the shell and of the core.
RUBBLE_COLUMN = {
    "shell": [(-0.25, 0.0166794), (0.0, 0.0230412), (0.25, 0.0166794)],
    "core": [(-0.17041, 0.0484), (-0.0568, 0.0484), (0.0568, 0.0484), (0.17041, 0.0484)],
}
RUBBLE_BEAM = {
    "shell": [(-0.3, 0.011149), (0.0, 0.025102), (0.3, 0.011149)],
    "core": [(-0.20914, 0.02565), (-0.06971, 0.02565), (0.06971, 0.02565), (0.20914, 0.02565)],
}


def spring_section(tag, mats, springs, bars):
    """A fibre section with one fibre per rubble spring."""
    cover_mat, core_mat, steel_mat = mats
    ops.section("Fiber", tag)
    for y, a in springs["shell"]:
        ops.fiber(y, 0.0, a, cover_mat)
    for y, a in springs["core"]:
        ops.fiber(y, 0.0, a, core_mat)
    for y, n, d in bars:
        ops.fiber(y, 0.0, n * math.pi * d * d / 4, steel_mat)


def build(law, integration, section):
    ops.wipe()
    ops.model("basic", "-ndm", 2, "-ndf", 3)
    # Nodes: 10 i + level (level 0 = foundation), i = column line.
    for i, x in enumerate(X):
        ops.node(10 * i, x, 0.0)
        ops.fix(10 * i, 1, 1, 1)
        for s, z in enumerate(LEVELS, start=1):
            ops.node(10 * i + s, x, z)

    col_rho = rho_sv(0.5, 0.5, 0.030, 0.100)
    beam_rho = rho_sv(0.25, 0.6, 0.030, 0.150)
    concrete(1, law, 0.0)
    concrete(2, law, col_rho)
    concrete(3, law, beam_rho)
    ops.uniaxialMaterial("Steel01", 4, FY, ES, B_HARD)
    ops.uniaxialMaterial("MinMax", 5, 4, "-max", EPS_SU)
    g = EC / (2 * (1 + NU))
    ops.uniaxialMaterial("Elastic", 6, KAPPA * g * 0.5 * 0.5)
    ops.uniaxialMaterial("Elastic", 7, KAPPA * g * 0.25 * 0.6)

    # Bars at cover + stirrup + half a bar from the faces.
    e_col = 0.030 + 0.008 + 0.011
    yc = 0.25 - e_col
    col_bars = [(-yc, 4, 0.022), (-yc / 3, 2, 0.022), (yc / 3, 2, 0.022), (yc, 4, 0.022)]
    e_beam = 0.030 + 0.008 + 0.010
    beam_bars = [(0.3 - e_beam, 4, 0.020), (-(0.3 - e_beam), 3, 0.020)]
    if section == "fine":
        fibre_section(11, (1, 2, 5), 0.5, 0.5, 0.030, col_bars, 40)
        fibre_section(12, (1, 3, 5), 0.25, 0.6, 0.030, beam_bars, 40)
    else:
        spring_section(11, (1, 2, 5), RUBBLE_COLUMN, col_bars)
        spring_section(12, (1, 3, 5), RUBBLE_BEAM, beam_bars)
    ops.section("Aggregator", 21, 6, "Vy", "-section", 11)
    ops.section("Aggregator", 22, 7, "Vy", "-section", 12)
    if integration == "lobatto":
        ops.beamIntegration("Lobatto", 1, 21, 5)
        ops.beamIntegration("Lobatto", 2, 22, 5)
        ops.beamIntegration("Lobatto", 3, 21, 5)
    else:
        # rubble's interfaces as integration points, each weighted by its
        # representative length l_r (half of each neighbour block's length
        # along the member; docs/spring-laws.md): 4 blocks a member, the
        # joints 0.6 m deep and 0.5 m wide.
        def user(tag, sec, cuts, length):
            locs = [c[0] / length for c in cuts]
            wts = [c[1] / length for c in cuts]
            ops.beamIntegration("UserDefined", tag, len(cuts), *([sec] * len(cuts)), *locs, *wts)
        col1 = [(0.0, 0.45)] + [(0.9 * k, 0.9) for k in (1, 2, 3)] + [(3.6, 0.75)]
        col = [(0.3, 0.675)] + [(0.3 + 0.75 * k, 0.75) for k in (1, 2, 3)] + [(3.3, 0.675)]
        beam = [(0.25, 0.9375)] + [(0.25 + 1.375 * k, 1.375) for k in (1, 2, 3)] + [(5.75, 0.9375)]
        user(3, 21, col1, 3.9)
        user(1, 21, col, 3.6)
        user(2, 22, beam, 6.0)

    ops.geomTransf("Corotational", 1)
    ops.geomTransf("Linear", 2)
    tag = 1
    for i in range(len(X)):
        for s in range(3):
            ops.element("forceBeamColumn", tag, 10 * i + s, 10 * i + s + 1, 1,
                        3 if s == 0 else 1, "-iter", 100, 1e-12)
            tag += 1
    beams = []
    for s in range(1, 4):
        ops.element("forceBeamColumn", tag, s, 10 + s, 2, 2, "-iter", 100, 1e-12)
        beams.append(tag)
        tag += 1
    return beams


def gravity(beams):
    ops.timeSeries("Linear", 1)
    ops.pattern("Plain", 1, 1)
    for s in range(3):
        column_mass = COLUMN_CLEAR[s] * 0.25 * DENSITY
        for i in range(len(X)):
            ops.load(10 * i + s + 1, 0.0, -(column_mass + JOINT_MASS) * G, 0.0)
        # The four beam blocks at their centres, between the column faces.
        block = CLEAR_SPAN / BEAM_BLOCKS
        for k in range(BEAM_BLOCKS):
            x = 0.25 + block * (k + 0.5)
            ops.eleLoad(
                "-ele", beams[s], "-type", "-beamPoint",
                -BEAM_MASS / BEAM_BLOCKS * G, x / 6.0,
            )
    ops.constraints("Plain")
    ops.numberer("RCM")
    ops.system("BandGeneral")
    ops.test("NormDispIncr", 1e-9, 100)
    ops.algorithm("Newton")
    ops.integrator("LoadControl", 0.01)
    ops.analysis("Static")
    # 100 steps to the full weight (a step cut in parts where it must be).
    while 1.0 - ops.getTime() > 1e-12:
        dl = min(0.01, 1.0 - ops.getTime())
        if not robust_step(lambda cut: ops.integrator("LoadControl", dl / cut)):
            sys.exit("gravity analysis failed")
    ops.loadConst("-time", 0.0)


ALGORITHMS = [
    ("Newton", []),
    ("KrylovNewton", []),
    ("NewtonLineSearch", []),
    ("ModifiedNewton", ["-initial"]),
]


def part(algorithm, args):
    """One analysis step with `algorithm`; whether it converged."""
    ops.algorithm(algorithm, *args)
    return ops.analyze(1) == 0


# Steps that needed another algorithm or smaller parts, for the summary.
HARD_STEPS = [0]


def robust_step(integrator):
    """One step; where Newton fails (a fibre cracking or crushing at once),
    the step with the other algorithms, then the rest of it in tenths,
    hundredths or thousandths, each part tried with the algorithms in turn.
    `integrator(cut)` sets the integrator for a part of 1/cut of the step."""
    integrator(1)
    if ops.analyze(1) == 0:
        return True
    HARD_STEPS[0] += 1
    left = 1.0
    for cut in (1, 10, 100, 1000):
        integrator(cut)
        parts = round(left * cut)
        done = 0
        while done < parts:
            if not any(part(name, args) for name, args in ALGORITHMS):
                break
            done += 1
        ops.algorithm("Newton")
        left -= done / cut
        if done == parts:
            return True
    return False


def roof_x():
    return 0.5 * (ops.nodeDisp(3, 1) + ops.nodeDisp(13, 1))


def base_shear():
    ops.reactions()
    return -sum(ops.nodeReaction(10 * i, 1) for i in range(len(X)))


def push(steps):
    # Triangular pattern, floor force proportional to m_s z_s, a unit total.
    weights = [FLOOR_MASS * z for z in LEVELS]
    total = sum(weights)
    ops.timeSeries("Linear", 2)
    ops.pattern("Plain", 2, 2)
    for s, w in enumerate(weights, start=1):
        for i in range(len(X)):
            ops.load(10 * i + s, 0.5 * w / total, 0.0, 0.0)
    start = roof_x()
    target = TARGET_DRIFT * HEIGHT
    du = target / steps
    ops.test("NormDispIncr", 1e-8, 100)
    ops.algorithm("Newton")
    ops.integrator("DisplacementControl", 3, 1, du)
    ops.analysis("Static")
    rows = [(0.0, 0.0, base_shear() / 1e3)]
    # The control node is the roof's left joint; the control point, the
    # mean of the roof's two joints (rubble's mass-weighted roof, the beam
    # blocks symmetric about mid-span), runs slightly ahead of it as the
    # cracked beams lengthen: push until the mean reaches the target.
    while roof_x() - start < target - 1e-9:
        step = min(du, target - (roof_x() - start))
        if not robust_step(lambda cut: ops.integrator("DisplacementControl", 3, 1, step / cut)):
            print(f"stopped at {100 * (roof_x() - start) / HEIGHT:.3f} % drift: no convergence",
                  file=sys.stderr)
            break
        u = roof_x() - start
        rows.append((u / HEIGHT, u, base_shear() / 1e3))
    return rows


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--concrete", choices=["popovics", "kent-park"], default="popovics",
                   help="Concrete04 (Popovics, rubble's curve to the peak) or Concrete02")
    p.add_argument("--integration", choices=["lobatto", "rubble"], default="lobatto",
                   help="5 Gauss-Lobatto points a member, or rubble's interfaces weighted by l_r")
    p.add_argument("--section", choices=["fine", "rubble"], default="fine",
                   help="40 fibres through the depth, or one fibre per rubble spring")
    p.add_argument("--steps", type=int, default=2000, help="displacement steps to the target")
    p.add_argument("-o", "--output", required=True, help="CSV to write")
    a = p.parse_args()
    beams = build(a.concrete, a.integration, a.section)
    gravity(beams)
    axial = [ops.eleForce(1 + 3 * i, 2) for i in range(len(X))]
    print(f"gravity: base axial forces {axial[0] / 1e3:.1f}, {axial[1] / 1e3:.1f} kN "
          f"(weight {(3 * FLOOR_MASS + 2 * sum(COLUMN_CLEAR) * 0.25 * DENSITY) * G / 1e3:.1f} kN)")
    rows = push(a.steps)
    with open(a.output, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["roof_drift", "displacement_m", "base_shear_kn"])
        for r in rows:
            w.writerow([f"{r[0]:.6f}", f"{r[1]:.6f}", f"{r[2]:.4f}"])
    peak = max(rows, key=lambda r: r[2])
    print(f"{a.output}: {len(rows)} points to {100 * rows[-1][0]:.2f} % drift, "
          f"peak {peak[2]:.1f} kN at {100 * peak[0]:.2f} %; {HARD_STEPS[0]} steps "
          "(gravity and push) needed another algorithm or smaller parts")


if __name__ == "__main__":
    main()
