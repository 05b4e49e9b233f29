#!/usr/bin/python3
# BONDGRAN - a bonded packing: same bonds for 1 and 2 MPI ranks and newton on/off,
# same forces, and write_restart/read_restart continuing like an uninterrupted run.
# SPDX-License-Identifier: GPL-2.0-only
import os
import re
import unittest

from bondgran import readers
from bondgran.run import cleanup, run_text

# A periodic, jittered simple-cubic packing of 512 spheres with radii spread by a
# hash of the atom id (independent of the processor decomposition), bonded with
# gamma 1.03 (all neighbours at small gaps, none overlapping), then set in motion
# by velocity ramps: the jump of the ramps at the periodic seam breaks bonds
# there, the interior deforms elastically.
SETUP = """
units si
atom_style sphere
atom_modify map array sort 0 0
boundary p p p
newton {newton}
comm_modify vel yes
lattice sc 2.06
region box block 0 8 0 8 0 8
create_box 1 box
create_atoms 1 box
displace_atoms all random 0.01 0.01 0.01 4711 units box
variable h atom sin(id*12.9898)*43758.5453
variable d atom 1.96+0.08*(v_h-floor(v_h))
set group all diameter v_d
set group all density 2650
pair_style bondgran
pair_coeff * * 5e9 0.333333333 4.5e6 5e6 18 10
neighbor 0.02 bin
neigh_modify every 1 delay 0 check yes
bondgran/create all gamma 1.03
velocity all ramp vx -3.0 3.0 y 0 16.48 units box
velocity all ramp vy -2.4 2.4 z 0 16.48 units box sum yes
velocity all ramp vz -2.0 2.0 x 0 16.48 units box sum yes
"""

RUN = """
fix 1 all nve/sphere
timestep 1e-4
compute pl all pair/local p1
# local inputs need "inputs local" since LAMMPS 21Nov2023
if "$(version) >= 20231121" then "compute maxflag all reduce max c_pl inputs local" else "compute maxflag all reduce max c_pl"
compute erot all erotate/sphere
thermo_style custom step epair ke c_erot press c_maxflag
thermo_modify format float %.17g
thermo 50
"""

DUMPF = """
dump f all custom {every} forces.dump id fx fy fz tqx tqy tqz
dump_modify f sort id format float %.17g
"""

DUMPX = """
dump x all custom {every} pos.dump id x y z vx vy vz omegax omegay omegaz
dump_modify x sort id format float %.17g
"""


def bonds_created(out):
    m = re.search(r"bondgran/create: (\d+) bonds created", out)
    return int(m.group(1)) if m else None


def max_rel_diff(fa, fb):
    """max |a-b| over all atoms and columns, relative to the largest |a|."""
    scale = 0.0
    diff = 0.0
    for i, ra in fa.items():
        rb = fb[i]
        for a, b in zip(ra[1:], rb[1:]):
            scale = max(scale, abs(a))
            diff = max(diff, abs(a - b))
    if scale == 0.0:
        return diff
    return diff / scale


class Packing(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.runs = {}
        for np in (1, 2):
            for newton in ("on", "off"):
                deck = SETUP.format(newton=newton) + RUN + DUMPF.format(every=60) + "run 60\n"
                cls.runs[(np, newton)] = run_text(deck, np=np, name=f"pack-{np}-{newton}")

    def test_runs_succeed(self):
        for key, run in self.runs.items():
            self.assertEqual(run.rc, 0, f"{key}: {run.out[-3000:]}{run.err[-2000:]}")

    def test_same_bond_count(self):
        counts = {k: bonds_created(r.out) for k, r in self.runs.items()}
        ref = counts[(1, "on")]
        self.assertIsNotNone(ref)
        # a simple-cubic packing with this jitter bonds most lattice neighbours
        # (3 per atom at most): a sanity range, not a fitted value
        self.assertGreater(ref, 512)
        self.assertLessEqual(ref, 3 * 512)
        for k, c in counts.items():
            self.assertEqual(c, ref, f"bond count for {k}")

    def test_forces_agree(self):
        ref = readers.read_dump(os.path.join(self.runs[(1, "on")].cwd, "forces.dump"))
        self.assertEqual(len(ref), 2)
        for k, run in self.runs.items():
            other = readers.read_dump(os.path.join(run.cwd, "forces.dump"))
            for a, b in zip(ref, other):
                self.assertEqual(a.step, b.step)
                self.assertEqual(a.natoms, 512)
                self.assertLess(max_rel_diff(a.rows(), b.rows()), 1e-10, f"{k} step {a.step}")
            th_ref = self.runs[(1, "on")].thermo()
            th = run.thermo()
            for col in ("E_pair", "Press"):
                for a, b in zip(th_ref[col], th[col]):
                    self.assertLess(abs(a - b), 1e-10 * max(abs(a), 1e-30), f"{k} {col}")

    def test_bonds_break_in_this_scene(self):
        th = self.runs[(1, "on")].thermo()
        self.assertEqual(th["c_maxflag"][-1], 2.0, "expected some broken bonds (flag 2)")

    def test_energy_does_not_grow(self):
        # no damping: elastic bonds and contacts conserve energy, friction and
        # ruptures only remove it; velocity Verlet at 0.1 of the critical step
        # keeps the fluctuation of the total far below 1%
        th = self.runs[(1, "on")].thermo()
        tot = [a + b + c for a, b, c in zip(th["E_pair"], th["KinEng"], th["c_erot"])]
        for e in tot:
            self.assertLess(e, tot[0] * 1.01)


class Restart(unittest.TestCase):
    def _compare(self, np):
        full = SETUP.format(newton="on") + RUN + DUMPX.format(every=200) + "run 200\n"
        a = run_text(full, np=np, name=f"restart-full-{np}")
        self.assertEqual(a.rc, 0, a.out[-3000:])
        first = SETUP.format(newton="on") + RUN + "run 100\nwrite_restart state.restart\n"
        b = run_text(first, np=np, name=f"restart-a-{np}")
        self.assertEqual(b.rc, 0, b.out[-3000:])
        second = """
read_restart state.restart
comm_modify vel yes
neighbor 0.02 bin
neigh_modify every 1 delay 0 check yes
""" + RUN + DUMPX.format(every=100) + "run 100\n"
        c = run_text(second, np=np, cwd=b.cwd)
        self.assertEqual(c.rc, 0, c.out[-3000:])
        fa = readers.read_dump(os.path.join(a.cwd, "pos.dump"))
        fc = readers.read_dump(os.path.join(b.cwd, "pos.dump"))
        sa = {f.step: f.rows() for f in fa}
        sc = {f.step: f.rows() for f in fc}
        self.assertIn(200, sa)
        self.assertIn(200, sc)
        # positions to 1e-12 (relative to the box size 16), velocities/spins too
        worst = 0.0
        for i, ra in sa[200].items():
            rc = sc[200][i]
            for k in range(1, 4):
                worst = max(worst, abs(ra[k] - rc[k]))
        self.assertLess(worst, 1e-12 * 16.0)
        self.assertLess(max_rel_diff(sa[200], sc[200]), 1e-10)
        # the run did something: bonds broke before the restart point
        self.assertEqual(b.thermo()["c_maxflag"][-1], 2.0)
        cleanup(a.cwd)
        cleanup(b.cwd)

    def test_restart_serial(self):
        self._compare(1)

    def test_restart_two_ranks(self):
        self._compare(2)


if __name__ == "__main__":
    unittest.main(verbosity=2)
