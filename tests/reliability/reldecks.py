# BONDGRAN reliability tests: shared decks and helpers
# SPDX-License-Identifier: GPL-2.0-only
"""A small bonded block pulled apart (and sheared) by its top layer, damped:
the deck of the restart, kill and rank tests. 5 x 5 x 7 spheres on a jittered
simple-cubic lattice (spacing 2.06 m, diameters 1.96-2.04 m, hash of the id),
bonded with gamma 1.1 to their lattice neighbours; the bottom layer is held
(fix move linear 0 0 0), the top layer moves at (VX, 0, VZ) (fix move), the
rest is integrated by fix nve/sphere and damped by fix damping/cundall.

Bond rupture opening t pi R / E = 2.8e-3 m per bond, six bonds in series:
the first ruptures after about 6 x 2.8e-3 / VZ = 0.085 s = 420 steps of DT
(earlier, ~350, at the top where the damped block lags behind the pulled
layer); the block is torn apart within STEPS."""
import re

from bondgran import readers

E, RATIO, T, C, PHIB, PHIR = 5e9, 1.0 / 3.0, 4.5e6, 5e6, 18.0, 10.0
DT = 2.0e-4            # 0.22 of the block's critical estimate (9.2e-4 s)
VZ, VX = 0.2, 0.06     # top layer [m/s] (fix move units box: read_restart does not
                        # restore the lattice, so lattice units would change at a restart)
STEPS = 2000
NFRAC = 10             # fracture fix interval
NDUMP = 200            # dump interval
GAMMA_DAMP = 0.3
# ids of group mid: create_atoms numbers the lattice by z layer, 25 per layer
MID_IDS = (26, 150)

# bit-for-bit restarts need the atom order and the neighbour lists of the
# uninterrupted run (doc/reliability.md): no atom sorting, lists rebuilt every
# NEIGH_EVERY steps (restart steps multiples of it). The default settings
# (sort, check yes) give restarts that agree to round-off at the restart step.
EXACT = {"sort": "sort 0 0", "neigh": "every 10 delay 0 check no"}
DEFAULT = {"sort": "", "neigh": "every 1 delay 0 check yes"}
NEIGH_EVERY = 10

HEAD = """units si
atom_style sphere
atom_modify map array {sort}
boundary f f f
comm_modify vel yes
newton {newton}
"""

CREATE = """lattice sc 2.06
region box block -1 5 -1 5 -1 9
create_box 1 box
region blk block -0.1 4.1 -0.1 4.1 -0.1 6.1
create_atoms 1 region blk
displace_atoms all random 0.01 0.01 0.01 4711 units box
variable h atom sin(id*12.9898)*43758.5453
variable d atom 1.96+0.08*(v_h-floor(v_h))
set group all diameter v_d
set group all density 2650
region rbot block INF INF INF INF INF 0.5
region rtop block INF INF INF INF 5.5 INF
group bot region rbot
group top region rtop
group mid subtract all bot top
pair_style bondgran
pair_coeff * * {E} {ratio} {t} {c} {phib} {phir}
neighbor 0.1 bin
neigh_modify {neigh}
bondgran/create all gamma 1.1
timestep {dt}
"""

RESTART = """read_restart {restart}
comm_modify vel yes
neighbor 0.1 bin
neigh_modify {neigh}
"""

FIXES = """fix mvb bot move linear 0 0 0 units box
fix mvt top move linear {vx} 0 {vz} units box
fix integ mid nve/sphere
fix damp mid damping/cundall {g} {g}
fix fr all bondgran/fracture {nfrac} {fracfile} {append}
thermo_style custom step atoms f_fr[1] f_fr[2] f_fr[3] f_fr[4]
thermo_modify flush yes
thermo {nthermo}
dump d all custom {ndump} {dumpfile} id x y z vx vy vz omegax omegay omegaz
dump_modify d sort id format float %.17g
"""


def deck(newton="on", runs=(STEPS,), restart=None, append=False, tail="", dumpfile="pos.dump",
         nthermo=100, extra="", g=GAMMA_DAMP, between="", settings=EXACT, ndump=None, nfrac=NFRAC,
         fracfile="events.txt"):
    """runs: the run commands (write_restart after a run: "w<file>" entries);
    restart: start from this restart file instead of creating the block."""
    text = HEAD.format(newton=newton, sort=settings["sort"])
    if restart:
        text += RESTART.format(restart=restart, neigh=settings["neigh"])
    else:
        text += CREATE.format(E=E, ratio=RATIO, t=T, c=C, phib=PHIB, phir=PHIR, dt=DT,
                              neigh=settings["neigh"])
    text += extra
    text += FIXES.format(vx=VX, vz=VZ, g=g, nfrac=nfrac, append="append yes" if append else "",
                         nthermo=nthermo, ndump=ndump or NDUMP, dumpfile=dumpfile,
                         fracfile=fracfile)
    for r in runs:
        if isinstance(r, str) and r.startswith("w"):
            text += f"write_restart {r[1:]}\n"
        else:
            text += f"run {r}\n" + between
    return text + tail


def dump_text(path):
    """{step: the frame's atom lines (text, sorted by id)} (a later frame of a step wins)."""
    return {step: atoms for step, _, atoms in readers.dump_frames_text(path)}


def event_lines(path):
    """The event lines of a fracture log (no comments), as text (for bit-for-bit
    comparisons; bondgran.readers.read_fracture_log reads them into numbers)."""
    with open(path) as f:
        return [ln.rstrip("\n") for ln in f if ln.strip() and not ln.startswith("#")]


RE_ERROR = re.compile(r"^ERROR.*$", re.M)
