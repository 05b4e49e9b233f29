# BONDGRAN: the deck library of the fix bondgran/fracture tests (test_fracture.py):
# decks and their analytic expectations
# SPDX-License-Identifier: GPL-2.0-only
"""A scripted packing whose ruptures are known in advance.

Chains (tension): straight chains of spheres along x, neighbours placed at
GAP*(Ri+Rj) and bonded with bondgran/create gamma 1.01 (next neighbours are
twice as far: never bonded).  Atoms up to the weak link are type 1 (radius R1),
the rest type 2 (radius R2); only the single 1-2 bond has the low tensile
strength T (pair_coeff 1 2), the 1-1 and 2-2 bonds are STRONG times stronger.
The two end atoms are moved apart at speed v each (fix move); quasi-statically
all bonds carry the same force F, the end separation grows as 2 v t = F sum(1/kn),
so the weak bond breaks in tension at t* = T A sum(1/kn) / (2 v), A = pi R1^2.

Shear pairs: two kinematic spheres of type 3 (both moved by fix move, so the
history is exactly scripted): atom b slides past atom a along y at VS while
closing (compressive pair) or opening (tensile pair) at VN along x.  The bond
breaks in shear on the Mohr-Coulomb line fs = c A + Fn tan(phi_b), Fn signed
(compression positive).
The properties of this design that the expectations rest on are checked by
test_fracture.py (FractureDeckDesign).
"""
import math

from bondgran import readers

E = 5e9
RATIO = 0.333
T = 4.5e6          # tensile strength of the weak bonds
C = 5e6            # cohesion of the weak bonds
PHI = 18.0         # intact friction angle (deg)
STRONG = 100.0
R1, R2 = 1.0e-3, 1.5e-3
RHO = 2600.0
GAP = 1.005        # bonded at a gap: d0 = GAP * (Ri + Rj)
DT = 1.0e-7
NCHAIN = 10        # atoms per chain
# (weak link after atom index w of the chain (1-based), end speed v, y of chain)
CHAINS = [(5, 0.06, 0.000), (3, 0.03, 0.010), (7, 0.05, 0.020), (2, 0.04, 0.030)]
# shear pairs: (VN sign: -1 closing, +1 opening), y
VS, VN = 0.05, 0.005
SHEAR = [(-1, 0.040), (+1, 0.050)]
STEPS = 4000


def kn(ra, rb):
    return 2.0 * E * ra * rb / (ra + rb)


def chain_radii(w):
    return [R1 if k <= w else R2 for k in range(1, NCHAIN + 1)]


def chain_layout():
    """Atoms as (id, type, radius, x, y) and the expected events."""
    atoms, expect = [], []
    aid = 0
    for c, (w, v, y) in enumerate(CHAINS):
        radii = chain_radii(w)
        x = 0.0
        ids = []
        for k, r in enumerate(radii):
            if k > 0:
                x += GAP * (radii[k - 1] + r)
            aid += 1
            ids.append(aid)
            atoms.append((aid, 1 if k < w else 2, r, x, y))
        compliance = sum(1.0 / kn(radii[k], radii[k + 1]) for k in range(NCHAIN - 1))
        ft = T * math.pi * min(R1, R2) ** 2
        t_break = ft * compliance / (2.0 * v)
        expect.append(dict(kind="chain", chain=c, ids=ids, id1=ids[w - 1], id2=ids[w], mode=1,
                           ra=radii[w - 1], rb=radii[w], d0=GAP * (radii[w - 1] + radii[w]),
                           kn=kn(radii[w - 1], radii[w]), ft=ft, v=v, t_break=t_break,
                           step=t_break / DT))
    for s, (sign, y) in enumerate(SHEAR):
        a = aid + 1
        b = aid + 2
        aid += 2
        d0 = GAP * 2 * R1
        atoms.append((a, 3, R1, 0.0, y))
        atoms.append((b, 3, R1, d0, y))
        expect.append(dict(kind="shear", pair=s, ids=[a, b], id1=a, id2=b, mode=2, sign=sign,
                           d0=d0, kn=kn(R1, R1), ks=RATIO * kn(R1, R1), A=math.pi * R1 ** 2,
                           y=y))
    return atoms, expect


def deck(fixes="", run=STEPS, newton="on", nsync=10, extra="", head=None, tail=""):
    """Full deck.  `fixes` is inserted after the motion fixes, `extra` before `run`."""
    atoms, expect = chain_layout()
    lines = [
        "units si", "atom_style sphere", "atom_modify map array", "dimension 3",
        "boundary f f f", f"newton {newton}", "comm_modify vel yes", "processors * 1 1",
        "region box block -0.005 0.03 -0.005 0.055 -0.005 0.005",
        "create_box 3 box",
    ]
    for (i, t, r, x, y) in atoms:
        lines.append(f"create_atoms {t} single {x!r} {y!r} 0.0 units box")
    for (i, t, r, x, y) in atoms:
        lines.append(f"set atom {i} diameter {2 * r!r} density {RHO}")
    lines += [
        "neighbor 2e-4 bin", "neigh_modify every 1 delay 0 check yes",
        "pair_style bondgran",
        f"pair_coeff 1 1 {E} {RATIO} {T * STRONG} {C * STRONG} {PHI} 10",
        f"pair_coeff 2 2 {E} {RATIO} {T * STRONG} {C * STRONG} {PHI} 10",
        f"pair_coeff 1 2 {E} {RATIO} {T} {C} {PHI} 10",
        f"pair_coeff 3 3 {E} {RATIO} {T} {C} {PHI} 10",
        f"pair_coeff 1 3 {E} {RATIO} 0 0 {PHI} 10",
        f"pair_coeff 2 3 {E} {RATIO} 0 0 {PHI} 10",
        "bondgran/create all gamma 1.01",
    ]
    if head is not None:
        lines = head
    lines += motion(expect)
    lines += [f"timestep {DT}", fixes,
              "thermo_style custom step f_fr[1] f_fr[2] f_fr[3] f_fr[4] f_fr[5] f_fr[6]",
              "thermo_modify norm no", "thermo 500", extra, f"run {run}", tail]
    return "\n".join(lines) + "\n"


def motion(expect):
    """Groups and fix move commands (identical before and after a restart)."""
    lines = []
    ends, kin = [], []
    for e in expect:
        if e["kind"] == "chain":
            c, v = e["chain"], e["v"]
            lines.append(f"group l{c} id {e['ids'][0]}")
            lines.append(f"group r{c} id {e['ids'][-1]}")
            lines.append(f"group chain{c} id {e['ids'][0]}:{e['ids'][-1]}")
            lines.append(f"fix ml{c} l{c} move linear {-v} 0 0")
            lines.append(f"fix mr{c} r{c} move linear {v} 0 0")
            ends += [f"l{c}", f"r{c}"]
        else:
            p = e["pair"]
            lines.append(f"group sa{p} id {e['id1']}")
            lines.append(f"group sb{p} id {e['id2']}")
            lines.append(f"fix msa{p} sa{p} move linear 0 0 0")
            lines.append(f"fix msb{p} sb{p} move linear {e['sign'] * VN} {VS} 0")
            kin += [f"sa{p}", f"sb{p}"]
    lines.append("group kinematic union " + " ".join(ends + kin))
    lines.append("group mobile subtract all kinematic")
    lines.append("fix integ mobile nve/sphere")
    return lines


def restart_head():
    return ["read_restart restart.bin", "comm_modify vel yes", "neighbor 2e-4 bin",
            "neigh_modify every 1 delay 0 check yes"]


def read_events(path):
    """(header lines, event rows, text) of a fracture log; a row is the tuple
    (step, time, id1, id2, mode, x, y, z, nx, ny, nz, fn, fs, d0, energy)."""
    t = readers.read_fracture_log(path)
    with open(path) as f:
        text = f.read()
    rows = list(zip(*(t[c].tolist() for c in readers.FRACTURE_COLUMNS)))
    return t.header, rows, text
